"""Exact values and boundaries of the learning layer (abstraction, reward, eq. 4's update).

Written to kill the mutants `make mutate` found alive (docs/testing.md): every boundary of
eq. 1-4 is pinned on both sides, every constant by its value, every reward case by example.
"""

import math

import numpy as np
import pytest

from qlkb.learning import abstraction as ab
from qlkb.learning.abstraction import (
    ACTION_VECTORS,
    ACTIONS,
    COLLISION,
    NOT_SAFE,
    SAFE,
    VICTORY,
    compass,
    distance,
    region,
    state_index,
    state_regions,
    zone,
)
from qlkb.learning.qlearning import greedy_action, q_update
from qlkb.learning.reward import ESCAPE, GOTO_BALL, R_MAX, R_MIN, escape_reward, reward, task_reward

TAN = math.tan(math.pi / 8)


def test_constants_have_their_documented_values():
    assert (SAFE, NOT_SAFE, VICTORY, COLLISION) == (0, 1, 2, 3)
    assert ab.ZONE_NAMES == ("safe", "not_safe", "victory", "collision")
    assert (ab.N_ACTIONS, ab.N_REGIONS, ab.N_STATES) == (8, 4, 16)
    assert (R_MAX, R_MIN) == (4.0, -4.0)
    assert (GOTO_BALL, ESCAPE) == (0, 1)


def test_action_vectors_are_unit_compass_directions_clockwise_from_north():
    s = math.sqrt(0.5)
    expected = [(0, 1), (s, s), (1, 0), (s, -s), (0, -1), (-s, -s), (-1, 0), (-s, s)]
    assert ACTION_VECTORS.shape == (8, 2)
    np.testing.assert_allclose(ACTION_VECTORS, expected, rtol=0, atol=1e-15)


def test_region_on_each_half_axis_and_just_off_it():
    e = 1e-12
    assert region(1.0, 0.0) == 1 and region(1.0, e) == 1 and region(1.0, -e) == 4
    assert region(0.0, 1.0) == 2 and region(e, 1.0) == 1 and region(-e, 1.0) == 2
    assert region(-1.0, 0.0) == 3 and region(-1.0, e) == 2 and region(-1.0, -e) == 3
    assert region(0.0, -1.0) == 4 and region(-e, -1.0) == 3 and region(e, -1.0) == 4
    assert region(0.0, 0.0) == 1


def test_state_index_is_eq1_for_every_pair():
    for g in range(1, 5):
        for o in range(1, 5):
            assert state_index(g, o) == 4 * (g - 1) + o
    assert state_index(1, 1) == 1 and state_index(2, 1) == 5 and state_index(4, 4) == 16


def test_state_regions_inverts_eq1_and_rejects_states_outside_1_to_16():
    assert [state_regions(s) for s in (1, 4, 5, 8, 13, 16)] == [(1, 1), (1, 4), (2, 1), (2, 4), (4, 1), (4, 4)]
    for bad in (0, 17, -1):
        with pytest.raises(ValueError, match=f"a state is a number from 1 to 16, not {bad}"):
            state_regions(bad)


@pytest.mark.parametrize("k", range(8))
def test_compass_sector_edges_go_to_the_diagonal(k):
    # the direction 22.5° + 45°·k lies on the line between two sectors: the diagonal one wins
    angle = math.pi / 8 + k * math.pi / 4
    # just inside the cardinal sector on one side, just inside the diagonal sector on the other
    below = angle - 1e-9
    above = angle + 1e-9
    compass_deg = lambda a: compass(math.sin(a), math.cos(a))  # noqa: E731 (angle clockwise from north)
    first, second = k, (k + 1) % 8
    diagonal = first if first % 2 else second
    assert {compass_deg(below), compass_deg(above)} == {first, second}
    # exactly on the edge, built so that ay == tan(22.5°)·ax or ax == tan(22.5°)·ay holds
    ax, ay = (1.0, TAN) if k in (1, 2, 5, 6) else (TAN, 1.0)
    sx = 1.0 if k in (0, 1, 2, 3) else -1.0
    sy = 1.0 if k in (0, 1, 6, 7) else -1.0
    assert compass(sx * ax, sy * ay) == diagonal


def test_compass_of_each_cardinal_and_diagonal_direction():
    pts = [(0, 2), (3, 3), (2, 0), (3, -3), (0, -2), (-3, -3), (-2, 0), (-3, 3)]
    assert [ACTIONS[compass(x, y)] for x, y in pts] == list(ACTIONS)
    assert compass(0.0, 0.0) == 2


def test_zone_boundaries_are_inclusive_in_eq2_order():
    vz, col, nz = 0.10, 0.25, 0.50
    assert zone(0.10, 0.01, vz, col, nz) == VICTORY  # d_rg == rad_vz wins even inside collision
    assert zone(0.1000001, 0.25, vz, col, nz) == COLLISION  # d_ro == rad_col collides
    assert zone(1.0, 0.2500001, vz, col, nz) == NOT_SAFE
    assert zone(1.0, 0.50, vz, col, nz) == NOT_SAFE  # d_ro == rad_nz is not safe
    assert zone(1.0, 0.5000001, vz, col, nz) == SAFE


def test_distance_is_euclidean_between_centres():
    assert distance(1.0, 2.0, 4.0, 6.0) == 5.0
    assert distance(4.0, 6.0, 1.0, 2.0) == 5.0
    assert distance(-1.0, -1.0, 2.0, 3.0) == 5.0
    assert distance(0.5, 0.5, 0.5, 0.5) == 0.0


# -- eq. 3 ---------------------------------------------------------------------------------------
def test_reward_of_not_safe_moves_when_obstacle_and_goal_end_equally_far():
    # d_ro1 == d_rg1 after getting closer to both: eq. 3's "d_ro(n+1) >= d_rg(n+1)" gives 3
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.30, 0.50, 0.30) == 3.0
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.30, 0.50, 0.3000001) == -3.0


def test_reward_comparisons_are_strict_where_eq3_says_fell():
    # d_ro unchanged is "did not fall"; d_rg unchanged is "did not fall"
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.40, 1.00, 0.90) == 2.0
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.30, 1.00, 1.00) == -2.0
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.40, 1.00, 1.00) == -1.0
    assert reward(COLLISION, NOT_SAFE, 0.40, 0.30, 0.50, 0.30) == 3.0


def test_reward_of_every_zone_transition():
    args = (0.4, 0.3, 0.5, 0.3)
    table = {
        (SAFE, VICTORY): 4.0, (NOT_SAFE, VICTORY): 4.0, (VICTORY, VICTORY): 4.0, (COLLISION, VICTORY): 4.0,
        (SAFE, COLLISION): -4.0, (NOT_SAFE, COLLISION): -4.0, (VICTORY, COLLISION): -4.0,
        (NOT_SAFE, SAFE): 1.0, (COLLISION, SAFE): 1.0, (SAFE, SAFE): 0.0, (VICTORY, SAFE): 0.0,
        (SAFE, NOT_SAFE): -1.0, (VICTORY, NOT_SAFE): -1.0,
    }
    for (z0, z1), r in table.items():
        assert reward(z0, z1, *args) == r, (z0, z1)


def test_escape_reward_case_by_case():
    for z0 in (SAFE, NOT_SAFE, VICTORY, COLLISION):
        assert escape_reward(z0, SAFE, 0.3, 0.2, 1.0, 2.0) == 4.0
        assert escape_reward(z0, VICTORY, 0.3, 0.2, 1.0, 2.0) == 4.0
        assert escape_reward(z0, COLLISION, 0.3, 0.4, 1.0, 0.5) == -4.0
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.30, 0.35, 1.0, 0.9) == 2.0  # farther, towards the point
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.30, 0.35, 1.0, 1.0) == 1.0  # farther, not closer to it
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.30, 0.35, 1.0, 1.1) == 1.0
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.30, 0.25, 1.0, 0.9) == -2.0  # nearer the obstacle
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.30, 0.30, 1.0, 0.9) == -1.0  # unchanged (a wall)


def test_task_reward_dispatches_on_the_task_code():
    # a transition the two tasks score differently: NZ -> SZ is 1 for goto_ball, 4 for escape
    assert task_reward(GOTO_BALL, NOT_SAFE, SAFE, 0.3, 0.6, 1.0, 0.9) == 1.0
    assert task_reward(ESCAPE, NOT_SAFE, SAFE, 0.3, 0.6, 1.0, 0.9) == 4.0
    assert task_reward(GOTO_BALL, NOT_SAFE, NOT_SAFE, 0.30, 0.35, 1.0, 0.9) == 2.0
    assert task_reward(ESCAPE, NOT_SAFE, NOT_SAFE, 0.30, 0.25, 1.0, 0.9) == -2.0


# -- eq. 4 ---------------------------------------------------------------------------------------
def _q():
    q = np.zeros((16, 8))
    q[5] = [0.5, -1.0, 2.0, 1.5, 3.0, -2.0, 0.0, 1.0]  # max 3.0 at action 4
    q[3, 2] = 10.0
    return q, np.zeros((16, 8), dtype=np.int64)


def test_q_update_with_alpha_1_sets_the_target_r_plus_gamma_max():
    q, visits = _q()
    q_update(q, visits, 3, 2, 1.5, 5, False, 0.9, 1.0)
    assert q[3, 2] == pytest.approx(1.5 + 0.9 * 3.0, abs=1e-12)
    assert visits[3, 2] == 1 and visits.sum() == 1
    assert q[5].tolist() == [0.5, -1.0, 2.0, 1.5, 3.0, -2.0, 0.0, 1.0]  # only Q(s, a) changes


def test_q_update_takes_the_max_over_every_action_of_the_next_state():
    for best_at in range(8):
        q = np.zeros((16, 8))
        q[7] = -5.0
        q[7, best_at] = -1.0
        visits = np.zeros((16, 8), dtype=np.int64)
        q_update(q, visits, 0, 0, 2.0, 7, False, 0.5, 1.0)
        assert q[0, 0] == pytest.approx(2.0 + 0.5 * -1.0), best_at


def test_q_update_of_a_terminal_move_ignores_the_next_state():
    q, visits = _q()
    q_update(q, visits, 3, 2, -4.0, 5, True, 0.9, 1.0)
    assert q[3, 2] == -4.0


def test_q_update_with_alpha_between_0_and_1_moves_that_fraction_towards_the_target():
    q, visits = _q()
    q_update(q, visits, 3, 2, 1.0, 5, True, 0.9, 0.25)
    assert q[3, 2] == pytest.approx(10.0 + 0.25 * (1.0 - 10.0), abs=1e-12)


def test_q_update_with_alpha_0_keeps_the_running_average_of_the_targets():
    q = np.zeros((16, 8))
    visits = np.zeros((16, 8), dtype=np.int64)
    targets = [4.0, -2.0, 1.0, 3.0]
    for n, t in enumerate(targets, 1):
        q_update(q, visits, 2, 6, t, 0, True, 0.9, 0.0)
        assert visits[2, 6] == n
        assert q[2, 6] == pytest.approx(sum(targets[:n]) / n, abs=1e-12)


@pytest.mark.parametrize("best", range(8))
def test_greedy_action_finds_a_unique_maximum_at_every_action(best):
    q = np.full((16, 8), -1.0)
    q[4, best] = 0.5
    assert greedy_action(q, 4) == best


def test_greedy_action_is_the_first_of_the_largest_values():
    q = np.zeros((16, 8))
    assert greedy_action(q, 0) == 0  # all tied: the first
    q[1] = [1, 2, 3, 3, 0, 3, -1, 2]
    assert greedy_action(q, 1) == 2
    q[2] = [-3, -2, -1, -4, -5, -6, -7, -0.5]
    assert greedy_action(q, 2) == 7
    q[3, 0] = 5.0
    assert greedy_action(q, 3) == 0

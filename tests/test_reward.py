"""Eq. 3, case by case, and its totality."""

from hypothesis import given, strategies as st

from qlkb.learning.abstraction import COLLISION, NOT_SAFE, SAFE, VICTORY
from qlkb.learning.reward import ESCAPE, GOTO_BALL, R_MAX, R_MIN, escape_reward, reward, task_reward

zones = st.sampled_from([SAFE, NOT_SAFE, VICTORY, COLLISION])
d = st.floats(min_value=0.0, max_value=10.0, allow_nan=False)


def paper_reward(z0, z1, ro0, ro1, rg0, rg1):
    """Eq. 3 as printed (d_rb read as d_rg); None where the paper has no case."""
    if (z0, z1) in ((SAFE, VICTORY), (NOT_SAFE, VICTORY)):
        return 4
    if (z0, z1) == (NOT_SAFE, SAFE):
        return 1
    if (z0, z1) == (SAFE, NOT_SAFE):
        return -1
    if (z0, z1) == (NOT_SAFE, NOT_SAFE):
        if ro1 < ro0 and rg1 < rg0 and ro1 >= rg1:
            return 3
        if ro1 < ro0 and rg1 < rg0 and ro1 < rg1:
            return -3
        if ro1 < ro0 and rg1 >= rg0:
            return -2
        if ro1 >= ro0 and rg1 < rg0:
            return 2
        if ro1 >= ro0 and rg1 >= rg0:
            return -1
    if (z0, z1) == (SAFE, SAFE):
        return 0
    if (z0, z1) == (NOT_SAFE, COLLISION):
        return -4
    return None


@given(zones, zones, d, d, d, d)
def test_reward_is_total_and_agrees_with_eq3(z0, z1, ro0, ro1, rg0, rg1):
    r = reward(z0, z1, ro0, ro1, rg0, rg1)
    assert R_MIN <= r <= R_MAX
    expected = paper_reward(z0, z1, ro0, ro1, rg0, rg1)
    if expected is not None:
        assert r == expected


@given(zones, d, d, d, d)
def test_completions_of_eq3(z0, ro0, ro1, rg0, rg1):
    # the transitions the paper leaves out (docs/method.md)
    assert reward(z0, VICTORY, ro0, ro1, rg0, rg1) == 4
    assert reward(z0, COLLISION, ro0, ro1, rg0, rg1) == -4
    assert reward(COLLISION, SAFE, ro0, ro1, rg0, rg1) == 1
    assert reward(VICTORY, SAFE, ro0, ro1, rg0, rg1) == 0
    assert reward(COLLISION, NOT_SAFE, ro0, ro1, rg0, rg1) == reward(NOT_SAFE, NOT_SAFE, ro0, ro1, rg0, rg1)


def test_not_safe_cases_by_example():
    # closer to both, obstacle still farther than the goal: 3; obstacle nearer than goal: -3
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.35, 0.30, 0.25) == 3
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.35, 1.00, 0.95) == -3
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.35, 1.00, 1.05) == -2
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.45, 1.00, 0.95) == 2
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.45, 1.00, 1.05) == -1
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.40, 1.00, 1.00) == -1


def test_not_safe_boundaries_fall_on_the_side_eq3_prints():
    """Ties: d_ro(n+1) = d_rg(n+1) is the ≥ case (3); a distance that did not change did not fall."""
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.30, 0.40, 0.30) == 3      # d_ro1 == d_rg1
    assert reward(COLLISION, NOT_SAFE, 0.40, 0.30, 0.40, 0.30) == 3
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.30, 0.40, 0.30 + 1e-12) == -3
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.40, 1.00, 0.95) == 2      # d_ro unchanged, d_rg fell
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.35, 1.00, 1.00) == -2     # d_ro fell, d_rg unchanged
    assert reward(SAFE, NOT_SAFE, 0.40, 0.30, 0.40, 0.30) == -1         # from the safe zone: -1 whatever
    assert reward(VICTORY, NOT_SAFE, 0.40, 0.30, 0.40, 0.30) == -1


@given(zones, d, d)
def test_equal_distances_after_the_move_give_3_when_both_fell(z0, ro1, gap):
    if z0 in (NOT_SAFE, COLLISION):
        assert reward(z0, NOT_SAFE, ro1 + gap + 0.01, ro1, ro1 + 0.01, ro1) == 3


def paper_escape_reward(z1, ro0, ro1, rg0, rg1):
    """The escape task's table (qlkb.learning.reward.escape_reward's docstring), written out again."""
    if z1 in (SAFE, VICTORY):
        return 4
    if z1 == COLLISION:
        return -4
    if ro1 > ro0:
        return 2 if rg1 < rg0 else 1
    return -2 if ro1 < ro0 else -1


@given(zones, zones, d, d, d, d)
def test_escape_reward_follows_its_table_and_ignores_the_start_zone(z0, z1, ro0, ro1, rg0, rg1):
    r = escape_reward(z0, z1, ro0, ro1, rg0, rg1)
    assert r == paper_escape_reward(z1, ro0, ro1, rg0, rg1)
    assert r == escape_reward(NOT_SAFE, z1, ro0, ro1, rg0, rg1)
    assert task_reward(ESCAPE, z0, z1, ro0, ro1, rg0, rg1) == r
    assert task_reward(GOTO_BALL, z0, z1, ro0, ro1, rg0, rg1) == reward(z0, z1, ro0, ro1, rg0, rg1)


def test_escape_reward_by_example_with_its_boundaries():
    assert escape_reward(NOT_SAFE, SAFE, 0.40, 0.30, 1.0, 1.1) == 4        # escaped, even closer
    assert escape_reward(NOT_SAFE, VICTORY, 0.40, 0.30, 1.0, 1.1) == 4     # at the escape point
    assert escape_reward(NOT_SAFE, COLLISION, 0.40, 0.45, 1.0, 0.9) == -4
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.40, 0.45, 1.0, 0.9) == 2    # away, towards the point
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.40, 0.45, 1.0, 1.0) == 1    # away, d_rg unchanged
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.40, 0.45, 1.0, 1.1) == 1
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.40, 0.35, 1.0, 0.9) == -2   # closer to the obstacle
    assert escape_reward(NOT_SAFE, NOT_SAFE, 0.40, 0.40, 1.0, 0.9) == -1   # unchanged (against a wall)
    assert escape_reward(SAFE, NOT_SAFE, 0.40, 0.40, 1.0, 0.9) == -1

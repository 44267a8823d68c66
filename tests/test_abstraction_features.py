"""Properties of the generalised state abstraction: sectors, rings, motion, the second obstacle,
the side, and the mixed-radix state number (qlkb.learning.abstraction, docs/method.md "Other abstractions")."""

import math

import pytest
from hypothesis import given, strategies as st

from qlkb.learning.abstraction import (
    APPROACHING,
    RECEDING,
    STATIC,
    Abstraction,
    abstract_state,
    motion,
    region,
    ring,
    second_sector,
    sector,
    sector8,
    side,
    state_index,
)

coord = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)
abstractions = st.builds(Abstraction, st.sampled_from([4, 8]), st.integers(1, 3), st.booleans(), st.booleans(),
                         st.booleans())


@given(coord, coord)
def test_every_direction_is_in_exactly_one_sector_of_eight(dx, dy):
    s = sector8(dx, dy)
    assert 1 <= s <= 8
    assert (s + 1) // 2 == region(dx, dy)  # sectors 2k-1 and 2k make quadrant k
    angle = math.degrees(math.atan2(dy, dx)) % 360.0
    # away from the sector boundaries the angle decides (an independent statement)
    if min(abs(angle - 45.0 * k) for k in range(9)) > 1e-6 and math.hypot(dx, dy) > 1e-9:
        assert s == int(angle // 45.0) + 1


def test_sector_boundaries_are_half_open_counter_clockwise():
    # each boundary angle belongs to the sector it starts
    assert [sector8(*v) for v in [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]] \
        == [1, 2, 3, 4, 5, 6, 7, 8]
    e = 1e-9
    assert sector8(1, 1 - e) == 1 and sector8(1 - e, 1) == 2 and sector8(-e, 1) == 3
    assert sector8(1, -e) == 8 and sector8(0, 0) == 1
    assert sector(3, -2, 4) == region(3, -2) == 4 and sector(3, -2, 8) == 8


@given(st.floats(0.0, 2.0, allow_nan=False), st.integers(1, 3))
def test_every_distance_is_in_exactly_one_ring(d, n):
    k = ring(d, 0.25, 0.5, n)
    assert 1 <= k <= n
    w = 0.25 / n
    if 0.25 < d <= 0.5:  # inside the band: ring k is (rad_col + (k-1)w, rad_col + kw]
        assert 0.25 + (k - 1) * w < d or k == 1
        assert d <= 0.25 + k * w or k == n


def test_ring_boundaries_are_closed_above():
    assert [ring(d, 0.25, 0.5, 2) for d in (0.26, 0.375, 0.3751, 0.5)] == [1, 1, 2, 2]
    assert ring(0.5, 0.25, 0.5, 1) == 1 and ring(0.2, 0.25, 0.5, 3) == 1 and ring(0.7, 0.25, 0.5, 3) == 3


@given(coord, coord, coord, coord, st.floats(-2, 2), st.floats(-2, 2), st.floats(0, 1))
def test_motion_is_the_sign_of_the_radial_speed_beyond_the_threshold(rx, ry, ox, oy, vx, vy, thr):
    m = motion(rx, ry, ox, oy, vx, vy, thr)
    d = math.hypot(rx - ox, ry - oy)
    if d < 1e-6:
        return
    radial = (vx * (rx - ox) + vy * (ry - oy)) / d
    if abs(abs(radial) - thr) > 1e-6:
        assert m == (APPROACHING if radial > thr else RECEDING if radial < -thr else STATIC)


def test_motion_threshold_is_static_inclusive():
    # obstacle east of the robot at distance 1, moving west (towards it) at exactly the threshold
    assert motion(0, 0, 1, 0, -0.25, 0, 0.25) == STATIC
    assert motion(0, 0, 1, 0, -0.5, 0, 0.25) == APPROACHING
    assert motion(0, 0, 1, 0, 0.5, 0, 0.25) == RECEDING
    assert motion(0, 0, 1, 0, 0.0, 0.5, 0.25) == STATIC  # passing across
    assert motion(0, 0, 0, 0, 1.0, 0.0, 0.0) == STATIC  # at the robot's centre


def test_second_obstacle_inside_rad_nz_only():
    assert second_sector(-1, 1, 0.5, 0.5, 8) == 4 and second_sector(-1, 1, 0.5, 0.5, 4) == 2
    assert second_sector(-1, 1, 0.5000001, 0.5, 8) == 9 and second_sector(0, 0, math.inf, 0.5, 4) == 5


@given(coord, coord, coord, coord)
def test_the_side_is_the_sign_of_the_angle_from_the_goal_to_the_obstacle(gx, gy, ox, oy):
    d = side(gx, gy, ox, oy)
    assert d in (1, 2)
    if math.hypot(gx, gy) > 1e-6 and math.hypot(ox, oy) > 1e-6:
        turn = math.atan2(oy, ox) - math.atan2(gy, gx)  # from the goal's direction to the obstacle's
        turn = (turn + math.pi) % (2 * math.pi) - math.pi
        if 1e-6 < abs(turn) < math.pi - 1e-6:  # away from the goal's line (an independent statement)
            assert d == (1 if turn > 0 else 2)


@given(st.sampled_from([4, 8]), coord, coord, coord, coord)
def test_a_side_the_sectors_rule_out_never_occurs(n, gx, gy, ox, oy):
    """Abstraction.only_side: where the goal's and the obstacle's sectors leave one side, side() gives
    it (for vectors away from zero: the zero vector, in sector 1 by convention, is on every line,
    and so, when their products underflow, are vectors of 1e-160 m; the robot is then at the
    goal, in the victory zone, or at an obstacle's centre, past contact)."""
    only = Abstraction(n, side=True).only_side(sector(gx, gy, n), sector(ox, oy, n))
    if only and math.hypot(gx, gy) > 1e-100 and math.hypot(ox, oy) > 1e-100:
        assert side(gx, gy, ox, oy) == only


def test_only_side_of_quadrants_and_sectors():
    a4, a8 = Abstraction(4, side=True), Abstraction(8, side=True)
    assert [a4.only_side(1, o) for o in (1, 2, 3, 4)] == [0, 1, 0, 2]
    assert [a8.only_side(8, o) for o in range(1, 9)] == [1, 1, 1, 0, 2, 2, 2, 0]


def test_side_on_the_goal_line_is_left():
    assert side(1, 0, 0, 1) == 1 and side(1, 0, 0, -1) == 2  # obstacle north / south of an eastward goal
    assert side(1, 0, 2, 0) == 1 and side(1, 0, -2, 0) == 1  # straight ahead, straight behind
    assert side(0, 0, 1, 1) == 1 and side(-1, -1, 1, -1) == 1 and side(-1, -1, -1, 1) == 2


@given(abstractions, st.data())
def test_the_state_number_is_a_bijection_onto_one_to_n(a, data):
    state = data.draw(st.integers(1, a.n_states))
    values = a.decode(state)
    assert all(1 <= v <= r for v, r in zip(values, a.radices))
    assert a.encode(values) == state
    facts = a.facts(state)
    assert len(facts) == len(a.features)


@pytest.mark.parametrize("a", [Abstraction(), Abstraction(8, 2, True, False), Abstraction(4, 3, False, True),
                               Abstraction(4, 2, False, False, True), Abstraction(8, 1, True, True, True)])
def test_every_state_is_hit_once_by_the_feature_product(a):
    import itertools

    numbers = [a.encode(v) for v in itertools.product(*(range(1, r + 1) for r in a.radices))]
    assert sorted(numbers) == list(range(1, a.n_states + 1))
    assert a.n_states == math.prod(a.radices)


def test_paper_abstraction_is_eq_1():
    a = Abstraction()
    assert a.is_paper and a.n_states == 16 and len(a.features) == 2
    for g in range(1, 5):
        for o in range(1, 5):
            assert abstract_state(g, o, 1, 1, 1, 4, 1, 1, 1) == state_index(g, o)
    assert a.facts(3) == (("target", "quadrant", "r1"), ("obstacle", "quadrant", "r3"))
    assert Abstraction(8, 3, True, True).n_states == 8 * 8 * 3 * 3 * 9
    with pytest.raises(ValueError):
        a.decode(17)

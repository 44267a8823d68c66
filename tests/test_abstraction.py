"""Properties of the state abstraction: regions (eq. 1), compass moves and zones (eq. 2)."""

import math

from hypothesis import given, strategies as st

from qlkb.learning.abstraction import (
    ACTION_VECTORS,
    ACTIONS,
    COLLISION,
    NOT_SAFE,
    SAFE,
    VICTORY,
    compass,
    region,
    state_index,
    state_regions,
    zone,
)
from qlkb.params import DEFAULTS

coord = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)
dist = st.floats(min_value=0.0, max_value=10.0, allow_nan=False)


def interior_region(dx, dy):
    """Off the axes the quadrant is fixed by the signs: a second, independent statement."""
    return {(True, True): 1, (False, True): 2, (False, False): 3, (True, False): 4}[(dx > 0, dy > 0)]


@given(coord, coord)
def test_every_point_is_in_exactly_one_region(dx, dy):
    r = region(dx, dy)
    assert r in (1, 2, 3, 4)
    # off the axes the signs decide; on them the boundary rule (next test)
    if dx != 0 and dy != 0:
        assert interior_region(dx, dy) == r


def test_axes_and_origin_follow_the_boundary_rule():
    assert region(0.0, 0.0) == 1
    assert region(1.0, 0.0) == 1 and region(0.0, 1.0) == 2
    assert region(-1.0, 0.0) == 3 and region(0.0, -1.0) == 4
    assert region(-0.0, 0.0) == 1 and region(-0.0, 2.0) == 2


def test_quadrant_interiors():
    assert [region(1, 1), region(-1, 1), region(-1, -1), region(1, -1)] == [1, 2, 3, 4]


def test_state_numbering_is_a_bijection():
    seen = {state_index(g, o) for g in range(1, 5) for o in range(1, 5)}
    assert seen == set(range(1, 17))
    for s in range(1, 17):
        assert state_index(*state_regions(s)) == s
    assert state_regions(1) == (1, 1) and state_regions(2) == (1, 2) and state_regions(16) == (4, 4)


@given(coord, coord)
def test_compass_is_the_nearest_move(dx, dy):
    a = compass(dx, dy)
    assert 0 <= a < 8
    norm = math.hypot(dx, dy)
    if norm == 0:
        assert ACTIONS[a] == "east"
        return
    cos = [(dx * vx + dy * vy) / norm for vx, vy in ACTION_VECTORS]
    # the chosen move is within 22.5° (plus rounding) of the vector: it is a nearest one
    assert cos[a] >= max(cos) - 1e-9
    assert cos[a] >= math.cos(math.radians(22.5)) - 1e-9


def test_compass_cardinal_points():
    assert [ACTIONS[compass(*v)] for v in ACTION_VECTORS] == list(ACTIONS)


@given(dist, dist)
def test_zones_are_total_and_agree_with_eq2(d_rg, d_ro):
    p = DEFAULTS
    z = zone(d_rg, d_ro, p.rad_vz, p.rad_col, p.rad_nz)
    cases = {
        VICTORY: d_rg <= p.rad_vz,
        COLLISION: d_rg > p.rad_vz and d_ro <= p.rad_col,
        NOT_SAFE: d_rg > p.rad_vz and p.rad_col < d_ro <= p.rad_nz,
        SAFE: d_rg > p.rad_vz and d_ro > p.rad_nz,
    }
    assert [k for k, holds in cases.items() if holds] == [z]


def test_zone_boundaries_are_closed_on_the_inside():
    p = DEFAULTS
    assert zone(p.rad_vz, 0.0, p.rad_vz, p.rad_col, p.rad_nz) == VICTORY
    assert zone(1.0, p.rad_col, p.rad_vz, p.rad_col, p.rad_nz) == COLLISION
    assert zone(1.0, p.rad_nz, p.rad_vz, p.rad_col, p.rad_nz) == NOT_SAFE
    assert zone(1.0, math.nextafter(p.rad_nz, 1), p.rad_vz, p.rad_col, p.rad_nz) == SAFE


def test_stop_is_minus_one_and_no_compass_move():
    """The one encoding of "hold still" (issue 13 found two): -1, outside the compass indices, so
    that no table or array indexed by a move can take it for one."""
    from qlkb.learning.abstraction import ACTIONS, STOP

    assert STOP == -1
    assert STOP not in range(len(ACTIONS))

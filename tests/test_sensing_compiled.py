"""The compiled senses (qlkb/reactive/sensing.py) against the numpy code they replaced, value for
value: the percept and the closest obstacle, the escape point, and the obstacles the shield sees."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from qlkb.learning.abstraction import compass, region, zone
from qlkb.params import Params
from qlkb.reactive.sensing import escape_point, near_obstacles, sense

P = Params()
_XY = st.floats(0.0, 4.0, allow_nan=False)
_V = st.floats(-0.5, 0.5, allow_nan=False)
_OBSTACLE = st.tuples(_XY, st.floats(0.0, 3.0, allow_nan=False), st.floats(0.02, 0.6), _V, _V, st.booleans())


def _arrays(obstacles):
    pos = np.array([(x, y) for x, y, *_ in obstacles], dtype=np.float64).reshape(-1, 2)
    radius = np.array([o[2] for o in obstacles], dtype=np.float64)
    moving = np.array([o[5] for o in obstacles], dtype=bool)
    vel = np.array([(o[3], o[4]) if o[5] else (0.0, 0.0) for o in obstacles], dtype=np.float64).reshape(-1, 2)
    return pos, radius, vel, moving


def _numpy_percept(robot, goal, pos, radius, vel, moving, p):
    """sense() as numpy wrote it before it was compiled (commit d4fa7a3)."""
    rx, ry = float(robot[0]), float(robot[1])
    gx, gy = float(goal[0]), float(goal[1])
    d_rg = math.hypot(gx - rx, gy - ry)
    if len(pos):
        rel = pos - robot
        centre = np.hypot(rel[:, 0], rel[:, 1])
        effective = centre - radius + p.obstacle_radius
        k = int(np.argmin(effective))
        d_ro = float(effective[k])
        ox, oy = float(rel[k, 0]), float(rel[k, 1])
        near = np.nonzero(effective <= p.rad_nz)[0]
        danger = len({region(float(rel[i, 0]), float(rel[i, 1])) for i in near})
        is_moving = bool(moving[k])
        approaching = is_moving and float(vel[k, 0] * -rel[k, 0] + vel[k, 1] * -rel[k, 1]) > 0.0
    else:
        k, d_ro, ox, oy, danger, is_moving, approaching = -1, math.inf, 1.0, 0.0, 0, False, False
    z = zone(d_rg, d_ro, p.rad_vz, p.rad_col, p.rad_nz)
    return (z, region(gx - rx, gy - ry), region(ox, oy), compass(gx - rx, gy - ry), d_rg, d_ro, k, compass(ox, oy),
            danger, is_moving, approaching)


def _numpy_escape_point(robot, pos, radius, vel, p, length, width, reach=1.0, horizon=1.0, lookahead=1.0):
    """escape_point() as numpy wrote it before it was compiled (commit d4fa7a3)."""
    ahead = pos + lookahead * vel
    rel = robot - ahead
    centre = np.hypot(rel[:, 0], rel[:, 1])
    gap = np.maximum(centre - radius, 1e-3)
    near = gap <= horizon
    if not near.any():
        near = gap == gap.min()
    unit = rel[near] / np.maximum(centre[near], 1e-9)[:, None]
    push = (unit / gap[near, None] ** 2).sum(axis=0)
    if float(np.hypot(*push)) < 1e-9:
        push = np.array([length / 2, width / 2]) - robot
    heading = math.atan2(push[1], push[0])
    r = p.robot_radius
    for turn in (0, 1, -1, 2, -2, 3, -3, 4):
        angle = heading + turn * math.pi / 4
        point = robot + reach * np.array([math.cos(angle), math.sin(angle)])
        if r <= point[0] <= length - r and r <= point[1] <= width - r:
            return point
    return np.array([length / 2, width / 2])


def _numpy_near(robot, pos, radius, vel, robot_radius, reach_static, reach_moving, horizon):
    """The shield's obstacles as numpy picked them before (KBAgent._sensed_obstacles, commit d4fa7a3)."""
    rel = pos - robot
    gap = np.hypot(rel[:, 0], rel[:, 1]) - radius - robot_radius
    speed = np.hypot(vel[:, 0], vel[:, 1])
    reach = np.where(speed > 0, reach_moving + horizon * speed, reach_static)
    keep = np.nonzero(gap <= reach)[0]
    return np.column_stack((pos[keep], radius[keep], vel[keep]))


@settings(max_examples=300)
@given(st.tuples(_XY, _XY), st.tuples(_XY, _XY), st.lists(_OBSTACLE, max_size=7))
def test_the_compiled_percept_is_the_numpy_one(robot, goal, obstacles):
    robot, goal = np.array(robot), np.array(goal)
    pos, radius, vel, moving = _arrays(obstacles)
    s = sense(robot, goal, pos, radius, vel, moving, P)
    got = (s.zone, s.target_region, s.obstacle_region, s.direction, s.d_rg, s.d_ro, s.closest, s.obstacle_direction,
           s.danger_quadrants, s.closest_moving, s.closest_approaching)
    # as Python values (without the compiler, as mutation runs go, numpy scalars come back)
    got = tuple(v.item() if isinstance(v, np.generic) else v for v in got)
    assert repr(got) == repr(_numpy_percept(robot, goal, pos, radius, vel, moving, P))


@settings(max_examples=300)
@given(st.tuples(_XY, st.floats(0.0, 3.0, allow_nan=False)), st.lists(_OBSTACLE, min_size=1, max_size=7),
       st.floats(0.2, 2.0), st.floats(0.2, 2.0), st.floats(0.0, 2.0))
def test_the_compiled_escape_point_is_the_numpy_one(robot, obstacles, reach, horizon, lookahead):
    robot = np.array(robot)
    pos, radius, vel, _ = _arrays(obstacles)
    got = escape_point(robot, pos, radius, vel, P, 4.0, 3.0, reach, horizon, lookahead)
    want = _numpy_escape_point(robot, pos, radius, vel, P, 4.0, 3.0, reach, horizon, lookahead)
    assert repr(got.tolist()) == repr(want.tolist())


def test_the_escape_point_of_balanced_obstacles_is_towards_the_middle():
    """Two equal obstacles either side: their pushes cancel, the robot heads for the field's middle."""
    robot = np.array([1.0, 1.5])
    pos, radius, vel = np.array([[0.7, 1.5], [1.3, 1.5]]), np.array([0.09, 0.09]), np.zeros((2, 2))
    point = escape_point(robot, pos, radius, vel, P, 4.0, 3.0)
    assert point.tolist() == pytest.approx([2.0, 1.5])


@settings(max_examples=300)
@given(st.tuples(_XY, _XY), st.lists(_OBSTACLE, max_size=8), st.floats(0.0, 0.5), st.floats(0.0, 0.5),
       st.floats(0.0, 1.0))
def test_the_shields_obstacles_are_the_numpy_pick_in_order(robot, obstacles, reach_static, reach_moving, horizon):
    robot = np.array(robot)
    pos, radius, vel, _ = _arrays(obstacles)
    got = near_obstacles(float(robot[0]), float(robot[1]), pos, radius, vel, P.robot_radius, reach_static,
                         reach_moving, horizon)
    want = _numpy_near(robot, pos, radius, vel, P.robot_radius, reach_static, reach_moving, horizon)
    assert got.shape == want.shape and got.dtype == np.float64
    assert repr(got.tolist()) == repr(want.tolist())


def test_the_shield_sees_a_static_obstacle_within_its_reach_and_a_mover_by_its_speed():
    # the robot at the origin (radius 0.09); obstacles of radius 0.1 at surface gaps 0.2 and 0.5
    pos = np.array([[0.39, 0.0], [0.0, 0.69], [0.0, -0.69]])
    radius = np.full(3, 0.1)
    vel = np.array([[0.0, 0.0], [0.0, 0.0], [0.3, 0.4]])  # the third moves at 0.5 m/s
    got = near_obstacles(0.0, 0.0, pos, radius, vel, 0.09, 0.25, 0.1, 0.8)
    # static reach 0.25: the first (gap 0.2) in, the second (gap 0.5) out; the mover's reach is
    # 0.1 + 0.8 * 0.5 = 0.5: in (gap 0.5, at the boundary)
    assert got.tolist() == [[0.39, 0.0, 0.1, 0.0, 0.0], [0.0, -0.69, 0.1, 0.3, 0.4]]
    assert near_obstacles(0.0, 0.0, np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2)), 0.09, 0.25, 0.1, 0.8).shape \
        == (0, 5)

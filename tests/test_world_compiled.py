"""The compiled world (qlkb/reactive/world.py) against the numpy code it replaced, value for value:
the bouncing obstacles' step, the collision test and the compass move."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings, strategies as st

from qlkb.learning.abstraction import ACTION_VECTORS
from qlkb.params import Params
from qlkb.reactive.world import bounce_walls, move_robot, step_bouncing, touching

P = Params()
_X = st.floats(-0.5, 4.5, allow_nan=False)
_Y = st.floats(-0.5, 3.5, allow_nan=False)
_V = st.floats(-0.6, 0.6, allow_nan=False)
_OBSTACLES = st.lists(st.tuples(_X, _Y, st.floats(0.02, 0.5), _V, _V, st.booleans()), max_size=8)


def _arrays(obstacles):
    pos = np.array([o[:2] for o in obstacles], dtype=np.float64).reshape(-1, 2)
    radius = np.array([o[2] for o in obstacles], dtype=np.float64)
    vel = np.array([o[3:5] for o in obstacles], dtype=np.float64).reshape(-1, 2)
    mask = np.array([o[5] for o in obstacles], dtype=bool)
    return pos, radius, vel, mask


def _to_python(a):
    return [[float(v) for v in row] for row in a]


@settings(max_examples=300)
@given(_OBSTACLES, st.floats(0.01, 0.5))
def test_the_compiled_bouncing_step_is_the_numpy_one(obstacles, dt):
    pos, radius, vel, mask = _arrays(obstacles)
    p1, v1 = pos.copy(), vel.copy()
    step_bouncing(p1, v1, radius, mask, 4.0, 3.0, dt)
    p2, v2 = pos.copy(), vel.copy()  # ObstacleField.step's numpy code before it was compiled
    if mask.any():
        p2[mask] += v2[mask] * dt
        bounce_walls(p2, v2, radius, 4.0, 3.0, mask)
    assert repr(_to_python(p1)) == repr(_to_python(p2)) and repr(_to_python(v1)) == repr(_to_python(v2))


def test_a_bouncing_obstacle_is_reflected_off_each_wall_and_a_still_one_stays():
    pos = np.array([[0.05, 1.0], [3.98, 2.97], [1.0, 1.0]])
    vel = np.array([[-0.5, 0.0], [0.5, 0.5], [0.3, 0.0]])
    radius = np.array([0.1, 0.1, 0.1])
    step_bouncing(pos, vel, radius, np.array([True, True, False]), 4.0, 3.0, 0.1)
    # 0.05 - 0.05 = 0.0 < 0.1: reflected to 0.2, heading east; 4.03 > 3.9 -> 3.77, 3.02 > 2.9 -> 2.78
    assert np.allclose(pos, [[0.2, 1.0], [3.77, 2.78], [1.0, 1.0]])
    assert vel.tolist() == [[0.5, 0.0], [-0.5, -0.5], [0.3, 0.0]]


@settings(max_examples=300)
@given(_OBSTACLES, _X, _Y)
def test_the_compiled_collision_test_is_numpys_argmin(obstacles, rx, ry):
    pos, radius, _, _ = _arrays(obstacles)
    contact = P.robot_radius + radius
    gaps = np.hypot(*(pos - np.array([rx, ry])).T) - contact if len(pos) else np.zeros(0)
    want = int(np.argmin(gaps)) if len(gaps) and (gaps < 0).any() else -1
    assert touching(pos, rx, ry, contact) == want


def test_the_deepest_contact_counts_and_the_first_of_equals():
    pos = np.array([[1.0, 0.0], [0.5, 0.0], [0.0, 0.5], [3.0, 3.0]])
    contact = np.full(4, 0.6)
    # gaps: 0.4, -0.1, -0.1, far: the second and third touch equally deep; the first of them
    assert touching(pos, 0.0, 0.0, contact) == 1
    assert touching(pos[[0, 3]], 0.0, 0.0, contact[:2]) == -1
    assert touching(np.zeros((0, 2)), 0.0, 0.0, np.zeros(0)) == -1


@settings(max_examples=300)
@given(_X, _Y, st.integers(0, 7), st.floats(0.05, 0.5))
def test_the_compiled_move_is_the_numpy_one(rx, ry, action, speed):
    p = P.replace(speed=speed)  # one move is speed * dt
    robot = np.array([rx, ry])
    moved = robot + p.step_length * ACTION_VECTORS[action]  # move_robot's numpy code before it was compiled
    r = p.robot_radius
    want = np.minimum(np.maximum(moved, (r, r)), (4.0 - r, 3.0 - r))
    got = move_robot(robot, action, p, 4.0, 3.0)
    assert repr([float(v) for v in got]) == repr([float(v) for v in want])

"""The baselines' own arithmetic: the potential field's compiled force against its numpy formula."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings, strategies as st

from qlkb.experiments.baselines import PotentialFieldController, _field_force
from qlkb.learning.abstraction import STOP, compass
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import sense
from qlkb.reactive.simulator import View
from qlkb.reactive.world import Goal, Obstacle, ObstacleField, Scenario

_COORD = st.floats(0.0, 4.0, allow_nan=False)


def _numpy_force(robot, goal, pos, radius, robot_radius, influence, gain):
    """The formula as numpy writes it (the controller's code before it was compiled)."""
    to_goal = goal - robot
    force = to_goal / max(float(np.hypot(*to_goal)), 1e-9)
    if len(pos):
        rel = robot - pos
        centre = np.hypot(rel[:, 0], rel[:, 1])
        rho = np.maximum(centre - radius - robot_radius, 1e-3)
        near = rho < influence
        if near.any():
            push = gain * (1.0 / rho[near] - 1.0 / influence) / rho[near] ** 2
            force = force + (rel[near] / np.maximum(centre[near], 1e-9)[:, None] * push[:, None]).sum(axis=0)
    return float(force[0]), float(force[1])


@settings(max_examples=300)
@given(st.tuples(_COORD, _COORD), st.tuples(_COORD, _COORD),
       st.lists(st.tuples(_COORD, _COORD, st.floats(0.01, 0.6)), max_size=8))
def test_the_compiled_field_force_is_the_numpy_formula_bit_for_bit(robot, goal, obstacles):
    robot, goal = np.array(robot), np.array(goal)
    pos = np.array([(x, y) for x, y, _ in obstacles], dtype=np.float64).reshape(-1, 2)
    radius = np.array([r for _, _, r in obstacles], dtype=np.float64)
    got = _field_force(float(robot[0]), float(robot[1]), float(goal[0]), float(goal[1]), pos, radius, 0.09, 0.6, 0.02)
    want = _numpy_force(robot, goal, pos, radius, 0.09, 0.6, 0.02)
    assert repr(tuple(float(v) for v in got)) == repr(want)  # float(): numpy scalars without the compiler


def test_the_field_pushes_away_from_a_near_obstacle_and_stops_where_forces_cancel():
    p, sim = Params(), SimParams()
    pf = PotentialFieldController()
    # the goal due east, an obstacle 0.1 m (surface) north-east of the robot: its push (about 18)
    # outweighs the goal's unit pull, and the robot backs off south-west
    scenario = Scenario(4.0, 3.0, (1.0, 1.5), (Goal(3.0, 1.5),), (Obstacle(1.25, 1.62, 0.09),))
    pf.reset(scenario, p, sim)
    obs = ObstacleField(scenario)
    robot, goal = np.array([1.0, 1.5]), np.array([3.0, 1.5])
    s = sense(robot, goal, obs.pos, obs.radius, obs.vel, obs.moving, p)
    cmd = pf.act(View(0, s, robot, goal, 0, obs))
    assert cmd.action == compass(*_numpy_force(robot, goal, obs.pos, obs.radius, p.robot_radius, 0.6, 0.02))
    assert cmd.action == 5  # southwest
    # alone, the goal's pull: straight east
    assert compass(*_field_force(1.0, 1.5, 3.0, 1.5, np.zeros((0, 2)), np.zeros(0), 0.09, 0.6, 0.02)) == 2
    # the goal where the robot is: no force, hold still
    s0 = sense(robot, robot, np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2)), np.zeros(0, dtype=bool), p)
    empty = ObstacleField(Scenario(4.0, 3.0, (1.0, 1.5), (Goal(1.0, 1.5),), ()))
    assert math.isclose(math.hypot(*_field_force(1.0, 1.5, 1.0, 1.5, empty.pos, empty.radius, 0.09, 0.6, 0.02)), 0.0)
    assert pf.act(View(0, s0, robot, robot.copy(), 0, empty)).action == STOP

"""The bodies that execute the compass behaviours: the reactive level's actuators.

A body turns a behaviour (one of the 8 compass moves, or STOP to hold still) into motion over one
time step. The KB never changes with the body: the same 8 behaviours, the same rules. The paper
ran its KB on an omnidirectional AxeBot and, unchanged, on a NAO humanoid with a ZMP walking
controller.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from qlkb.learning.abstraction import STOP
from qlkb.params import Params
from qlkb.reactive.world import Scenario, move_robot, move_robot_velocity


class Body(Protocol):
    """A robot body: where it is, and how it executes a behaviour for one time step."""

    name: str

    def reset(self, scenario: Scenario, params: Params) -> np.ndarray:
        """Place the body at the scenario's start; return its position (x, y)."""
        ...

    def execute(self, action: int, dt: float) -> np.ndarray:
        """Execute ``action`` (a compass index or STOP) for ``dt`` seconds; return the new position."""
        ...

    def controller_params(self, params: Params) -> Params:
        """The parameters the controller that drives this body is given: ``params`` with this
        body's top speed as ``speed`` (so one move covers ``speed * dt``), for what the cognitive
        level expects of one move (the efficiency watch, the shield's prediction, the final step).
        Optional: :func:`qlkb.reactive.simulator.run_episode` gives ``params`` to a body without it."""
        ...


class OmniBody:
    """The omnidirectional robot of the paper (AxeBot, F180): one compass move of speed · dt a tick.

    It can also execute a continuous velocity (:meth:`execute_velocity`), for baselines with
    continuous headings such as ORCA; bodies without that method refuse such commands.
    """

    name = "omni"

    def reset(self, scenario: Scenario, params: Params) -> np.ndarray:
        self.params, self.scenario = params, scenario
        self.position = np.array(scenario.robot, dtype=np.float64)
        return self.position

    def controller_params(self, params: Params) -> Params:
        return params  # one compass move of speed * dt: the robot every KB was trained for

    def execute(self, action: int, dt: float) -> np.ndarray:
        if action != STOP:
            self.position = move_robot(self.position, action, self.params, self.scenario.field_length,
                                       self.scenario.field_width)
        return self.position

    def execute_velocity(self, velocity: tuple[float, float], dt: float) -> np.ndarray:
        """Move at ``velocity`` (m/s, clipped to ``params.speed``) for one time step of ``params.dt``."""
        self.position = move_robot_velocity(self.position, velocity, self.params, self.scenario.field_length,
                                            self.scenario.field_width)
        return self.position

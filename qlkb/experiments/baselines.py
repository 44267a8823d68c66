"""Simple controllers to compare the knowledge-based agent with, on the same scenarios.

* :class:`GreedyController` — straight to the goal, no obstacle avoidance at all;
* :class:`PotentialFieldController` — an artificial potential field (Khatib, 1986): the goal
  attracts, obstacles within ``influence`` repel, and the robot takes the compass move closest
  to the resulting force;
* :class:`QTableController` — the learned Q-table itself, read from its JSON file, in Python and
  without Prolog: the greedy action in the not-safe zone, the target's direction in the safe
  zone, success in the victory zone, stop in the collision zone. It must take exactly the
  decisions of the KB written from that Q-table (tests/test_baselines.py checks it).

Like the KB's controllers they move one compass step a tick; the simulator decides when a goal is
reached (the robot within ``rad_vz`` of it) and moves them on to the next one.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from qlkb.learning.abstraction import COLLISION, N_ACTIONS, N_STATES, NOT_SAFE, SAFE, VICTORY, compass
from qlkb.learning.qlearning import greedy_action
from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import STOP, Command, View
from qlkb.reactive.world import Scenario


class GreedyController:
    """Straight to the goal (the compass move towards it), ignoring obstacles."""

    name = "greedy"

    def reset(self, scenario: Scenario, params: Params, sim: SimParams) -> None:
        pass

    def act(self, view: View) -> Command:
        return Command(view.sensed.direction)


class PotentialFieldController:
    """An artificial potential field: F = unit(goal − robot) + Σ repulsion of the near obstacles.

    An obstacle whose surface is at distance ρ < ``influence`` from the robot's centre pushes
    with gain · (1/ρ − 1/influence) / ρ², away from its centre. The robot takes the compass move
    closest to F. Local minima (F ≈ 0) are its well-known weakness; it then holds still.
    """

    name = "potential_field"

    def __init__(self, influence: float = 0.6, gain: float = 0.02):
        self.influence = influence
        self.gain = gain

    def reset(self, scenario: Scenario, params: Params, sim: SimParams) -> None:
        self.robot_radius = params.robot_radius

    def act(self, view: View) -> Command:
        to_goal = view.goal - view.robot
        force = to_goal / max(float(np.hypot(*to_goal)), 1e-9)
        obs = view.obstacles
        if len(obs.pos):
            rel = view.robot - obs.pos
            centre = np.hypot(rel[:, 0], rel[:, 1])
            rho = np.maximum(centre - obs.radius - self.robot_radius, 1e-3)
            near = rho < self.influence
            if near.any():
                push = self.gain * (1.0 / rho[near] - 1.0 / self.influence) / rho[near] ** 2
                force = force + (rel[near] / np.maximum(centre[near], 1e-9)[:, None] * push[:, None]).sum(axis=0)
        if math.hypot(*force) < 1e-6:
            return Command(STOP)
        return Command(compass(float(force[0]), float(force[1])))


def load_q_table(path: str | Path) -> np.ndarray:
    """The 16 × 8 Q-table of a file written by ``qlkb train --qtable``."""
    doc = json.loads(Path(path).read_text(encoding="utf-8"))
    q = np.array(doc["q"], dtype=np.float64)
    if q.shape != (N_STATES, N_ACTIONS):
        raise ValueError(f"{path}: a Q-table is 16 x 8, not {q.shape}")
    return q


class QTableController:
    """The raw Q-table's greedy policy, in Python, without Prolog."""

    def __init__(self, q: np.ndarray, name: str = "qtable"):
        self.policy = [greedy_action(q, s) for s in range(N_STATES)]
        self.name = name

    def reset(self, scenario: Scenario, params: Params, sim: SimParams) -> None:
        pass

    def act(self, view: View) -> Command:
        s = view.sensed
        if s.zone == SAFE:
            return Command(s.direction, rule="rule_17")
        if s.zone == NOT_SAFE:
            return Command(self.policy[s.state - 1], rule=f"rule_{s.state}")
        if s.zone == VICTORY:
            return Command(STOP, advance=True, rule="rule_18")
        assert s.zone == COLLISION
        return Command(STOP, rule="rule_19")

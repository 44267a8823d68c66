"""Simple controllers to compare the knowledge-based agent with, on the same scenarios.

* :class:`GreedyController` — straight to the goal, no obstacle avoidance at all;
* :class:`PotentialFieldController` — an artificial potential field (Khatib, 1986): the goal
  attracts, obstacles within ``influence`` repel, and the robot takes the compass move closest
  to the resulting force;
* :class:`QTableController` — the learned Q-table itself, read from its JSON file, in Python and
  without Prolog: the greedy action in the not-safe zone, the target's direction in the safe
  zone, success in the victory zone, stop in the collision zone. It must take exactly the
  decisions of the KB written from that Q-table (tests/test_agent.py,
  ``test_raw_q_table_takes_the_kb_decision_at_every_tick``, checks it).

Like the KB's controllers they move one compass step a tick; the simulator decides when a goal is
reached (the robot within ``rad_vz`` of it) and moves them on to the next one.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from qlkb._jit import njit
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
        fx, fy = _field_force(float(view.robot[0]), float(view.robot[1]), float(view.goal[0]), float(view.goal[1]),
                              view.obstacles.pos, view.obstacles.radius, self.robot_radius, self.influence, self.gain)
        if math.hypot(fx, fy) < 1e-6:
            return Command(STOP)
        return Command(compass(fx, fy))


@njit(cache=True)
def _field_force(rx: float, ry: float, gx: float, gy: float, pos: np.ndarray, radius: np.ndarray,
                 robot_radius: float, influence: float, gain: float) -> tuple[float, float]:
    """The potential field's force at the robot: the unit vector to the goal plus the repulsion of
    each obstacle whose surface is within ``influence`` (summed in order, from the first term)."""
    tx, ty = gx - rx, gy - ry
    d = max(np.hypot(tx, ty), 1e-9)
    fx, fy = tx / d, ty / d
    sx, sy = 0.0, 0.0
    first = True
    for j in range(pos.shape[0]):
        ox, oy = rx - pos[j, 0], ry - pos[j, 1]
        centre = np.hypot(ox, oy)
        rho = max(centre - radius[j] - robot_radius, 1e-3)
        if rho < influence:
            push = gain * (1.0 / rho - 1.0 / influence) / rho ** 2
            c = max(centre, 1e-9)
            px, py = ox / c * push, oy / c * push
            if first:
                sx, sy, first = px, py, False
            else:
                sx, sy = sx + px, sy + py
    if first:
        return fx, fy
    return fx + sx, fy + sy


def load_q_table(path: str | Path) -> np.ndarray:
    """The 16 × 8 Q-table of a file written by ``qlkb train --qtable``."""
    doc = json.loads(Path(path).read_text(encoding="utf-8"))
    q = np.array(doc["q"], dtype=np.float64)
    if q.shape != (N_STATES, N_ACTIONS):
        raise ValueError(f"{path}: the qtable controller drives a Q-table of the paper's abstraction, 16 x 8, not "
                         f"{q.shape} (a Q-table of another abstraction drives through its KB: controller kb)")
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


class OrcaController:
    """Optimal reciprocal collision avoidance (van den Berg et al., 2011) through ``pyrvo`` (RVO2).

    Each tick the robot is an RVO2 agent whose preferred velocity points at the goal at
    ``params.speed`` (slower within a step of it); static obstacles are polygons (regular
    ``sides``-gons around their circles), moving ones agents with their current velocity. RVO2
    picks the robot's new velocity. ORCA assumes the others share the avoidance; the obstacles here
    do not (they do not see the robot), a known weakness of ORCA among non-reactive movers that
    ``radius_margin`` (added to the robot's radius) partly covers. The preferred velocity is
    turned by ``perturb`` radians, a fixed small bias that breaks the perfect symmetry of an
    obstacle dead ahead, in which ORCA stops for ever (RVO2's own examples perturb it randomly).

    ``compass=False`` (``orca``): the omnidirectional body executes the velocity itself
    (Command.velocity). ``compass=True`` (``orca_compass``): the velocity is snapped to the
    nearest of the 8 compass moves at full speed (or STOP when it is under ``stop_fraction`` of
    the speed), like every other controller here.
    """

    def __init__(self, compass: bool = False, neighbor_dist: float = 2.0, max_neighbors: int = 16,
                 time_horizon: float = 2.0, time_horizon_obst: float = 1.0, radius_margin: float = 0.05,
                 sides: int = 16, stop_fraction: float = 0.1, perturb: float = 0.05):
        try:
            import pyrvo
        except ImportError:
            raise RuntimeError("the ORCA baselines need the pyrvo package: pip install 'qlkb[orca]' "
                               "(or 'pyrvo>=0.4.3,<0.5')") from None
        self._pyrvo = pyrvo
        self.compass = compass
        self.name = "orca_compass" if compass else "orca"
        self.neighbor_dist, self.max_neighbors = neighbor_dist, max_neighbors
        self.time_horizon, self.time_horizon_obst = time_horizon, time_horizon_obst
        self.radius_margin, self.sides, self.stop_fraction = radius_margin, sides, stop_fraction
        self.perturb = perturb

    def reset(self, scenario: Scenario, params: Params, sim: SimParams) -> None:
        self.params = params
        self.velocity = (0.0, 0.0)
        self.static = [o for o in scenario.obstacles if not o.moving]
        self._sim = None

    def _simulator(self, movers: int):
        """An RVO2 simulator with the static obstacles as polygons, the robot as agent 0 and
        ``movers`` more agents (built once, for as many movers as the scenario has)."""
        p = self.params
        rvo = self._pyrvo.RVOSimulator()
        rvo.set_time_step(p.dt)
        rvo.set_agent_defaults(self.neighbor_dist, self.max_neighbors, self.time_horizon, self.time_horizon_obst,
                               p.robot_radius + self.radius_margin, p.speed, (0.0, 0.0))
        scale = 1.0 / math.cos(math.pi / self.sides)  # the polygon's sides touch the circle
        for o in self.static:
            rvo.add_obstacle([(o.x + o.radius * scale * math.cos(2 * math.pi * k / self.sides),
                               o.y + o.radius * scale * math.sin(2 * math.pi * k / self.sides))
                              for k in range(self.sides)])
        rvo.process_obstacles()
        rvo.add_agent((0.0, 0.0))
        for _ in range(movers):
            rvo.add_agent((0.0, 0.0))
        return rvo

    def act(self, view: View) -> Command:
        p = self.params
        obs = view.obstacles
        movers = np.nonzero(obs.moving)[0]
        if self._sim is None:
            self._sim = self._simulator(len(movers))
        rvo = self._sim
        to_goal = view.goal - view.robot
        dist = float(np.hypot(*to_goal))
        want = min(p.speed, dist / p.dt) / max(dist, 1e-9)
        c, s = math.cos(self.perturb), math.sin(self.perturb)
        pref = (float(want * (c * to_goal[0] - s * to_goal[1])), float(want * (s * to_goal[0] + c * to_goal[1])))
        rvo.set_agent_position(0, (float(view.robot[0]), float(view.robot[1])))
        rvo.set_agent_velocity(0, self.velocity)
        rvo.set_agent_pref_velocity(0, pref)
        for k, i in enumerate(movers, start=1):
            v = (float(obs.vel[i, 0]), float(obs.vel[i, 1]))
            rvo.set_agent_position(k, (float(obs.pos[i, 0]), float(obs.pos[i, 1])))
            rvo.set_agent_radius(k, float(obs.radius[i]))
            rvo.set_agent_velocity(k, v)
            rvo.set_agent_pref_velocity(k, v)
        rvo.do_step()
        new = rvo.get_agent_velocity(0)
        vx, vy = float(new.x), float(new.y)
        self.velocity = (float(vx), float(vy))
        fast = math.hypot(vx, vy) >= self.stop_fraction * p.speed
        action = compass(float(vx), float(vy)) if fast else STOP
        if self.compass:
            return Command(action)
        return Command(action, velocity=self.velocity)

"""A humanoid-like body: a walker that must face where it goes, in the spirit of a NAO with a ZMP
walking controller (paper section 4, second experiment).

The KB's behaviours are compass directions; an omnidirectional robot (:class:`OmniBody`) moves
in that direction at once. A walking humanoid cannot: it has a heading, it turns at a bounded
rate, and its walking speed changes at a bounded acceleration (a ZMP controller keeps the
zero-moment point inside the support polygon by ramping the gait up and down). This body models
exactly that, kinematically, with no legs, no footsteps and no balance.

Body state
    position (x, y) in m, heading in rad (0 = east, counter-clockwise, as ``atan2(north, east)``;
    kept in (-pi, pi]), forward speed in m/s (>= 0; the walker never walks backwards).

Start state
    the scenario's robot position, at rest (speed 0), facing the first goal (a humanoid is
    placed looking at its target; heading 0 if it stands on it).

One tick of ``dt`` seconds, :meth:`HumanoidBody.execute`
    * STOP: decelerate towards 0 by at most ``max_accel * dt``; no turning.
    * a compass move: its direction is the target heading. Turn towards it the shortest way, by at
      most ``max_turn_rate * dt``. If the remaining heading error is within ``face_tolerance``,
      accelerate towards ``max_speed`` (by at most ``max_accel * dt``); otherwise decelerate (stop
      walking and turn in place).
    * walk ``speed * dt`` along the new heading; clip at the walls with the robot's radius as margin,
      as :func:`qlkb.reactive.world.move_robot` does, and stand still (speed 0) when clipped.

Collisions and zones use ``Params.robot_radius``, the radius the KB was trained for: the zones
are distances between centres, so a different body radius would change what the rules mean.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from qlkb.learning.abstraction import ACTION_VECTORS
from qlkb.params import Params
from qlkb.reactive.bodies import STOP
from qlkb.reactive.world import Scenario

#: The heading (rad, 0 = east, counter-clockwise) of each compass move, indexed like ACTIONS.
ACTION_HEADINGS = np.arctan2(ACTION_VECTORS[:, 1], ACTION_VECTORS[:, 0])
#: Differences this small (rad, m/s) count as none: a ramp or a turn lands exactly on its target.
_SNAP = 1e-12


@dataclass(frozen=True)
class HumanoidParams:
    """The walker's limits; the defaults are of the order of a NAO's."""

    max_speed: float = field(default=0.2, metadata={"doc": "top walking speed (m/s); a NAO walks about 0.1-0.3 m/s"})
    max_accel: float = field(default=0.3, metadata={"doc": "largest change of walking speed (m/s^2), up or down"})
    max_turn_rate: float = field(default=1.5, metadata={"doc": "fastest turn (rad/s), walking or in place"})
    face_tolerance: float = field(
        default=math.radians(15.0),
        metadata={"doc": "walk only when facing the behaviour's direction within this angle (rad); else turn in place"},
    )

    def __post_init__(self) -> None:
        problems = [f"{name} must be > 0, not {getattr(self, name)}"
                    for name in ("max_speed", "max_accel", "max_turn_rate")
                    if not (math.isfinite(getattr(self, name)) and getattr(self, name) > 0)]
        if not 0 <= self.face_tolerance < math.pi:
            problems.append(f"face_tolerance must be in [0, pi), not {self.face_tolerance}")
        if problems:
            raise ValueError("; ".join(problems))


def wrap_angle(a: float) -> float:
    """The angle ``a`` (rad) brought into (-pi, pi]."""
    a = math.remainder(a, 2 * math.pi)
    return math.pi if a == -math.pi else a


def turn_towards(heading: float, target: float, max_turn: float) -> float:
    """The heading after turning from ``heading`` towards ``target`` the shortest way, by at most ``max_turn``."""
    error = wrap_angle(target - heading)
    if abs(error) <= max_turn + _SNAP:
        return wrap_angle(target)  # exactly on target, not within a rounding error of it
    return wrap_angle(heading + math.copysign(max_turn, error))


def ramp(speed: float, target: float, max_change: float) -> float:
    """``speed`` moved towards ``target`` by at most ``max_change``."""
    gap = target - speed
    if abs(gap) <= max_change + _SNAP:
        return target  # exactly there, not a rounding error short of it
    return speed + math.copysign(max_change, gap)


class HumanoidBody:
    """A walker with a heading, a bounded turn rate and a bounded acceleration (see the module)."""

    name = "humanoid"

    def __init__(self, humanoid: HumanoidParams | None = None):
        self.humanoid = humanoid or HumanoidParams()
        self.position = np.zeros(2)
        self.heading = 0.0
        self.speed = 0.0
        self.clipped = False  # the last tick ended against a wall

    def controller_params(self, params: Params) -> Params:
        """``params`` with the walker's top speed: the cognitive level then expects of one move
        what the walker covers in a tick at most (``max_speed * dt``), not the omnidirectional
        robot's ``speed * dt``, 2.5 times as far by default, which its efficiency watch would
        find too slow on every window, even walking straight at the goal."""
        return params.replace(speed=self.humanoid.max_speed)

    def reset(self, scenario: Scenario, params: Params) -> np.ndarray:
        self.params, self.scenario = params, scenario
        self.position = np.array(scenario.robot, dtype=np.float64)
        goal = scenario.goals[0] if scenario.goals else None
        dx, dy = (goal.x - self.position[0], goal.y - self.position[1]) if goal else (0.0, 0.0)
        self.heading = math.atan2(dy, dx) if (dx, dy) != (0.0, 0.0) else 0.0
        self.speed = 0.0
        self.clipped = False
        return self.position

    def heading_error(self, action: int) -> float:
        """The angle (rad, in [0, pi]) between the heading and compass move ``action``'s direction."""
        return abs(wrap_angle(float(ACTION_HEADINGS[action]) - self.heading))

    def execute(self, action: int, dt: float) -> np.ndarray:
        h = self.humanoid
        if action == STOP:
            self.speed = ramp(self.speed, 0.0, h.max_accel * dt)
        else:
            self.heading = turn_towards(self.heading, float(ACTION_HEADINGS[action]), h.max_turn_rate * dt)
            walk = self.heading_error(action) <= h.face_tolerance
            self.speed = ramp(self.speed, h.max_speed if walk else 0.0, h.max_accel * dt)
        r = self.params.robot_radius
        step = self.speed * dt * np.array([math.cos(self.heading), math.sin(self.heading)])
        moved = self.position + step
        lo, hi = (r, r), (self.scenario.field_length - r, self.scenario.field_width - r)
        clipped = np.minimum(np.maximum(moved, lo), hi)
        self.clipped = bool(np.abs(clipped - moved).max() > 1e-12)  # not a rounding error along a wall
        if self.clipped:
            self.speed = 0.0
        self.position = clipped
        return self.position

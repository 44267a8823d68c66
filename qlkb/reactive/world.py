"""The simulated world: the F180 field, the robot, the ball and static or moving obstacles.

Positions and velocities are known at every tick (the paper's assumptions 1–3). Obstacles either
stand still, move at a constant velocity and bounce off the field's walls, or follow a closed
path of waypoints at a constant speed. Obstacles do not see the robot (they do not avoid it) and
pass through each other. The ball may also roll at a constant velocity and bounce.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from qlkb._jit import njit
from qlkb.learning.abstraction import ACTION_VECTORS
from qlkb.params import Params, SimParams


@dataclass(frozen=True)
class Obstacle:
    """An obstacle: a circle of ``radius`` starting at (x, y).

    Moving obstacles have a velocity (vx, vy) and bounce off the walls, or a closed path of
    ``waypoints`` that they follow at ``speed`` starting from (x, y) towards the first waypoint.
    """

    x: float
    y: float
    radius: float = 0.09
    vx: float = 0.0
    vy: float = 0.0
    waypoints: tuple[tuple[float, float], ...] = ()
    speed: float = 0.0

    @property
    def moving(self) -> bool:
        return bool(self.waypoints) and self.speed > 0 or (self.vx, self.vy) != (0.0, 0.0)


@dataclass(frozen=True)
class Goal:
    """A goal of the mission: a position to reach, the ball (which may roll) or a point."""

    x: float
    y: float
    vx: float = 0.0
    vy: float = 0.0
    kind: str = "ball"  # "ball" or "point"
    name: str = "ball"


@dataclass(frozen=True)
class Scenario:
    """A start configuration: the field, the robot, the goals in order, and the obstacles."""

    field_length: float
    field_width: float
    robot: tuple[float, float]
    goals: tuple[Goal, ...]
    obstacles: tuple[Obstacle, ...]
    name: str = "scenario"
    seed: int | tuple[int, ...] | None = None
    extra: dict = field(default_factory=dict, compare=False)

    @property
    def n_dynamic(self) -> int:
        return sum(o.moving for o in self.obstacles)


class ObstacleField:
    """The obstacles' state over time: positions (n, 2), radii (n,), velocities (n, 2)."""

    def __init__(self, scenario: Scenario):
        obs = scenario.obstacles
        self.length = scenario.field_length
        self.width = scenario.field_width
        self.pos = np.array([(o.x, o.y) for o in obs], dtype=np.float64).reshape(-1, 2)
        self.radius = np.array([o.radius for o in obs], dtype=np.float64)
        self.vel = np.array([(o.vx, o.vy) for o in obs], dtype=np.float64).reshape(-1, 2)
        self.paths = [o.waypoints if o.waypoints and o.speed > 0 else () for o in obs]
        self.speeds = [o.speed for o in obs]
        self.next_wp = [0] * len(obs)
        self.moving = np.array([o.moving for o in obs], dtype=bool)
        for i, path in enumerate(self.paths):
            if path:
                self.vel[i] = self._towards(i, path[0])
        self.bouncing = np.array([not p for p in self.paths], dtype=bool) & self.moving
        self.any_bouncing = bool(self.bouncing.any())

    def _towards(self, i: int, wp: tuple[float, float]) -> np.ndarray:
        d = np.array(wp) - self.pos[i]
        n = math.hypot(*d)
        return np.zeros(2) if n == 0 else d / n * self.speeds[i]

    def step(self, dt: float) -> None:
        """Advance every obstacle by ``dt`` seconds."""
        for i, path in enumerate(self.paths):
            if not path:
                continue
            remaining = self.speeds[i] * dt
            parked = all(tuple(w) == tuple(path[0]) for w in path)  # a path that is one point, repeated
            if parked and tuple(self.pos[i]) == tuple(path[0]):
                continue  # parked on it
            while remaining > 1e-12:
                wp = np.array(path[self.next_wp[i]])
                d = wp - self.pos[i]
                dist = math.hypot(*d)
                if dist <= remaining:
                    self.pos[i] = wp
                    remaining -= dist
                    self.next_wp[i] = (self.next_wp[i] + 1) % len(path)
                    if parked and dist == 0:  # arrived at a one-point path: it parks (no endless loop)
                        break
                else:
                    self.pos[i] += d / dist * remaining
                    remaining = 0.0
            self.vel[i] = self._towards(i, path[self.next_wp[i]])
        if self.any_bouncing:
            step_bouncing(self.pos, self.vel, self.radius, self.bouncing, self.length, self.width, dt)


@njit(cache=True)
def step_bouncing(pos, vel, radius, bouncing, length, width, dt):
    """The obstacles without paths of :meth:`ObstacleField.step`, compiled, in place: the bouncing
    ones (the mask) move by ``vel * dt`` and are reflected off the walls, as :func:`bounce_walls`
    does; also used by the compiled fast path (qlkb.experiments.fast) and the lockstep batches."""
    n = pos.shape[0]
    for j in range(n):
        if bouncing[j]:
            pos[j, 0] += vel[j, 0] * dt
            pos[j, 1] += vel[j, 1] * dt
    for axis in range(2):
        size = length if axis == 0 else width
        for j in range(n):
            if not bouncing[j]:
                continue
            lo = radius[j]
            hi = size - radius[j]
            if pos[j, axis] < lo:
                pos[j, axis] = 2 * lo - pos[j, axis]
                vel[j, axis] = abs(vel[j, axis])
            elif pos[j, axis] > hi:
                pos[j, axis] = 2 * hi - pos[j, axis]
                vel[j, axis] = -abs(vel[j, axis])


@njit(cache=True)
def touching(pos: np.ndarray, rx: float, ry: float, contact: np.ndarray) -> int:
    """The obstacle the robot at (rx, ry) touches most deeply (its centre closest inside
    ``contact``, the robot's radius plus its own; the first of equals), or -1 if none touches."""
    k, least = -1, 0.0
    for j in range(pos.shape[0]):
        gap = np.hypot(pos[j, 0] - rx, pos[j, 1] - ry) - contact[j]
        if gap < least:  # strictly: the first of equal minima, as argmin
            k, least = j, gap
    return k


def bounce_walls(pos: np.ndarray, vel: np.ndarray, radius: np.ndarray, length: float, width: float,
                 mask: np.ndarray | None = None) -> None:
    """Reflect circles that crossed a wall back into the field, reversing that velocity component."""
    for axis, size in ((0, length), (1, width)):
        lo = radius
        hi = size - radius
        low = pos[:, axis] < lo
        high = pos[:, axis] > hi
        if mask is not None:
            low &= mask
            high &= mask
        pos[low, axis] = 2 * lo[low] - pos[low, axis]
        vel[low, axis] = np.abs(vel[low, axis])
        pos[high, axis] = 2 * hi[high] - pos[high, axis]
        vel[high, axis] = -np.abs(vel[high, axis])


def move_robot(robot: np.ndarray, action: int, params: Params, length: float, width: float) -> np.ndarray:
    """The robot's position after one compass move (index into ACTIONS), clipped at the walls."""
    x, y = _move(float(robot[0]), float(robot[1]), ACTION_VECTORS[action, 0], ACTION_VECTORS[action, 1],
                 params.step_length, params.robot_radius, length, width)
    return np.array([x, y])


@njit(cache=True)
def _move(rx: float, ry: float, ux: float, uy: float, step: float, r: float, length: float,
          width: float) -> tuple[float, float]:
    """(rx, ry) + step (ux, uy), each coordinate clipped to [r, size - r]."""
    return min(max(rx + step * ux, r), length - r), min(max(ry + step * uy, r), width - r)


def move_robot_velocity(robot: np.ndarray, velocity: tuple[float, float], params: Params, length: float,
                        width: float) -> np.ndarray:
    """The robot's position after moving at ``velocity`` (m/s) for ``params.dt``: the velocity is
    clipped to ``params.speed``, the position at the walls."""
    v = np.asarray(velocity, dtype=np.float64)
    if v.shape != (2,) or not np.isfinite(v).all():
        raise ValueError(f"a velocity is two finite numbers (vx, vy), not {velocity!r}")
    norm = float(np.hypot(*v))
    if norm > params.speed:
        v = v * (params.speed / norm)
    r = params.robot_radius
    return np.minimum(np.maximum(robot + params.dt * v, (r, r)), (length - r, width - r))


def random_scenario(n_obstacles: int, n_dynamic: int, seed: int | tuple[int, ...], params: Params,
                    sim: SimParams, n_goals: int = 1) -> Scenario:
    """A seeded random scenario: robot, ``n_goals`` goals (the first the ball) and obstacles.

    Everything is placed uniformly on the field, wholly inside it, and redrawn until every pair
    of robot, goals and obstacles has a surface-to-surface gap of at least ``sim.clearance``.
    ``seed`` is an integer or a tuple of integers (numpy's seed sequence). The first
    ``n_dynamic`` obstacles move in a uniformly random direction at a speed drawn from
    [obstacle_speed_min, obstacle_speed_max] and bounce off the walls. The name is
    ``random_{n}obs_{d}dyn_seed{seed}``, with ``{g}goals_`` before ``seed`` when ``n_goals`` is not 1
    (the same seed with another goal count places the obstacles elsewhere).
    """
    if not 0 <= n_dynamic <= n_obstacles:
        raise ValueError(f"need 0 <= dynamic ({n_dynamic}) <= obstacles ({n_obstacles})")
    rng = np.random.default_rng(seed)
    L, W = params.field_length, params.field_width
    placed: list[tuple[float, float, float]] = []  # x, y, radius

    def place(radius: float, what: str) -> tuple[float, float]:
        for _ in range(10_000):
            x = rng.uniform(radius, L - radius)
            y = rng.uniform(radius, W - radius)
            if all(math.hypot(x - px, y - py) - radius - pr >= sim.clearance for px, py, pr in placed):
                placed.append((x, y, radius))
                return x, y
        raise ValueError(f"cannot place the {what} with clearance {sim.clearance} m on the field "
                         f"({n_obstacles} obstacles, {n_goals} goals)")

    robot = place(params.robot_radius, "robot")
    goals = []
    for k in range(n_goals):
        gx, gy = place(sim.ball_radius, f"goal {k + 1}")
        goals.append(Goal(gx, gy, kind="ball" if k == 0 else "point", name="ball" if k == 0 else f"point_{k}"))
    obstacles = []
    for i in range(n_obstacles):
        x, y = place(params.obstacle_radius, f"obstacle {i + 1}")
        vx = vy = 0.0
        if i < n_dynamic:
            speed = rng.uniform(sim.obstacle_speed_min, sim.obstacle_speed_max)
            heading = rng.uniform(0.0, 2 * math.pi)
            vx, vy = speed * math.cos(heading), speed * math.sin(heading)
        obstacles.append(Obstacle(x, y, params.obstacle_radius, vx, vy))
    tag = "_".join(map(str, seed)) if isinstance(seed, tuple) else str(seed)
    # the goals are placed before the obstacles, so another goal count is another layout: the
    # name says how many goals there are when there is more than the ball
    goals_tag = f"{n_goals}goals_" if n_goals != 1 else ""
    return Scenario(L, W, robot, tuple(goals), tuple(obstacles),
                    name=f"random_{n_obstacles}obs_{n_dynamic}dyn_{goals_tag}seed{tag}", seed=seed)

"""Hard scenario families: seeded instances of the cases that defeat reactive navigation.

Each family draws, from its name and a seed, a layout in a local frame (the robot near the
origin, the goal along +x), rotates it by a random angle and shifts it to a random place where
it fits wholly inside the field; the edge and dense families are drawn in field coordinates.
Walls, pockets, corridors and rings are rows of overlapping circles (the scenario format's
obstacles, radius up to 2 m).

Every instance says what it is meant to be (``Scenario.extra["suite"]``, written to the file's
``suite`` block): ``reach`` or ``unreachable``. An instance meant to be reached is kept only if
:func:`lattice_plan` finds a plan for it: a sequence of compass moves (north, east, south, west
or wait, one ``speed · dt`` step a tick, clipped at the walls as the simulator does) that keeps
the robot's centre ``margin`` beyond the collision band of every obstacle at every tick, with
the obstacles moving exactly as the simulator moves them, and brings the robot within ``rad_vz``
of the goal within ``horizon`` seconds. Such a plan is a plan for the real robot, so the
instance is solvable with the project's safety margins. For the static families this is a
breadth-first search on the lattice; for the moving ones the same search through time. An
instance meant to be unreachable is kept only if the search finds no plan, and is built so that
geometry proves it (see :data:`FAMILIES`).
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from qlkb.params import Params, SimParams, SuiteParams
from qlkb.reactive.world import Goal, Obstacle, ObstacleField, Scenario

Layout = tuple[tuple[float, float], tuple[float, float], list[Obstacle]]


@dataclass(frozen=True)
class Family:
    """A family of hard scenarios: how to draw a layout, and what its instances are meant to be."""

    name: str
    expect: str          # "reach" or "unreachable"
    local: bool          # drawn in a local frame, then rotated and shifted (else in field coordinates)
    draw: Callable[[np.random.Generator, Params, SimParams], Layout]
    doc: str


def row(a: tuple[float, float], b: tuple[float, float], radius: float, spacing: float = 1.5) -> list[Obstacle]:
    """Obstacles of ``radius`` from ``a`` to ``b``, centres ``spacing · radius`` apart or closer
    (so a row is a wall nothing passes through)."""
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    n = max(1, math.ceil(length / (spacing * radius)))
    return [Obstacle(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n, radius) for k in range(n + 1)]


def _arc(centre: tuple[float, float], radius: float, r: float, start: float, stop: float,
         spacing: float = 1.5) -> list[Obstacle]:
    """Obstacles of radius ``r`` on a circle of ``radius`` around ``centre``, from angle ``start``
    to ``stop`` (radians, counter-clockwise), centres at most ``spacing · r`` apart."""
    n = max(1, math.ceil(radius * (stop - start) / (spacing * r)))
    return [Obstacle(centre[0] + radius * math.cos(start + (stop - start) * k / n),
                     centre[1] + radius * math.sin(start + (stop - start) * k / n), r) for k in range(n + 1)]


def _patrol(a: tuple[float, float], b: tuple[float, float], start: float, towards_a: bool, radius: float,
            speed: float) -> Obstacle:
    """An obstacle going back and forth between ``a`` and ``b`` at ``speed``, starting at
    fraction ``start`` of the way from a to b, heading for a (or b)."""
    x, y = a[0] + (b[0] - a[0]) * start, a[1] + (b[1] - a[1]) * start
    return Obstacle(x, y, radius, waypoints=(a, b) if towards_a else (b, a), speed=speed)


# -- the families' layouts -------------------------------------------------------------------

def _wall(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    d = rng.uniform(2.6, 3.6)
    r = rng.uniform(0.08, 0.12)
    x = rng.uniform(0.45, 0.6) * d
    half = rng.uniform(0.6, 1.1)
    yc = rng.uniform(-0.3, 0.3) * half
    tilt = rng.uniform(-0.35, 0.35)
    dx, dy = half * math.sin(tilt), half * math.cos(tilt)
    return (0.0, 0.0), (d, rng.uniform(-0.2, 0.2)), row((x - dx, yc - dy), (x + dx, yc + dy), r)


def _u_pocket(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    r = rng.uniform(0.08, 0.11)
    w = rng.uniform(0.85, 1.2) / 2 + r          # side rows' centres at ±w
    depth = rng.uniform(0.7, 1.1)
    if rng.integers(2) == 0:                     # the robot inside, the pocket's bottom towards the goal
        bottom = depth * rng.uniform(0.4, 0.7)
        obstacles = (row((bottom, -w), (bottom, w), r) + row((bottom - depth, w), (bottom, w), r)
                     + row((bottom - depth, -w), (bottom, -w), r))
        return (0.0, 0.0), (bottom + rng.uniform(0.8, 1.8), rng.uniform(-0.3, 0.3)), obstacles
    bottom = rng.uniform(1.0, 1.6)               # the goal inside, the pocket open away from the robot
    obstacles = (row((bottom, -w), (bottom, w), r) + row((bottom, w), (bottom + depth, w), r)
                 + row((bottom, -w), (bottom + depth, -w), r))
    return (0.0, rng.uniform(-0.3, 0.3)), (bottom + depth * rng.uniform(0.3, 0.6), rng.uniform(-0.15, 0.15)), obstacles


def _corridor(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    r = rng.uniform(0.08, 0.1)
    gap = rng.uniform(0.48, 0.62)                # surface to surface across the corridor
    y = gap / 2 + r
    x0 = rng.uniform(0.9, 1.3)
    x1 = x0 + rng.uniform(0.8, 1.4)
    wing = rng.uniform(0.8, 1.3)
    obstacles = (row((x0, y), (x1, y), r) + row((x0, -y), (x1, -y), r)
                 + row((x0, y), (x0, y + wing), r) + row((x0, -y), (x0, -y - wing), r))
    return (0.0, rng.uniform(-0.3, 0.3)), (x1 + rng.uniform(0.5, 1.0), rng.uniform(-0.3, 0.3)), obstacles


def _ring_layout(rng: np.random.Generator, gap: float | None) -> Layout:
    r = rng.uniform(0.08, 0.11)
    radius = rng.uniform(0.6, 0.8)
    goal = (rng.uniform(1.6, 2.4), 0.0)
    if gap is None:                              # sealed: centres 1.6–1.9 r apart, so gaps < the robot
        return (0.0, 0.0), goal, _arc((0.0, 0.0), radius, r, 0.0, 2 * math.pi, spacing=1.6)[:-1]
    middle = rng.uniform(0.5, 1.0) * math.pi * (1 if rng.integers(2) else -1)  # away from the goal
    half = (gap / 2 + r) / radius                # half the angle the gap and its edge circles span
    return (0.0, 0.0), goal, _arc((0.0, 0.0), radius, r, middle + half, middle + 2 * math.pi - half)


def _ring(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    return _ring_layout(rng, rng.uniform(0.5, 0.7))


def _sealed_ring(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    return _ring_layout(rng, None)


def _crossing(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    d = rng.uniform(3.0, 3.8)
    n = int(rng.integers(2, 5))
    obstacles = []
    for k in range(n):
        x = 0.8 + (d - 1.6) * (k + rng.uniform(0.2, 0.8)) / n
        a = rng.uniform(0.8, 1.3)
        obstacles.append(_patrol((x, -a), (x, a), rng.uniform(0, 1), bool(rng.integers(2)),
                                 rng.uniform(0.09, 0.15), rng.uniform(0.25, 0.45)))
    return (0.0, 0.0), (d, rng.uniform(-0.2, 0.2)), obstacles


def _head_on(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    d = rng.uniform(3.0, 3.8)
    obstacles = []
    for _ in range(int(rng.integers(1, 4))):
        y = rng.uniform(-0.15, 0.15)
        near, far = rng.uniform(0.6, 1.0), d - rng.uniform(0.2, 0.6)
        obstacles.append(_patrol((near, y), (far, y), rng.uniform(0.6, 1.0), True,
                                 rng.uniform(0.09, 0.15), rng.uniform(0.25, 0.45)))
    return (0.0, 0.0), (d, 0.0), obstacles


def _unreachable_goal(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    d = rng.uniform(2.2, 3.4)
    goal = (d, 0.0)
    obstacles = []
    for _ in range(int(rng.integers(1, 3))):     # the goal within the collision band of each
        r = rng.uniform(0.09, 0.2)
        # every point within rad_vz of the goal is within r - obstacle_radius + rad_col of it
        reach = r - p.obstacle_radius + p.rad_col - p.rad_vz
        dist = rng.uniform(r + sim.ball_radius + 0.005, reach - 0.005)
        angle = rng.uniform(0, 2 * math.pi)
        obstacles.append(Obstacle(d + dist * math.cos(angle), dist * math.sin(angle), r))
    for _ in range(int(rng.integers(2, 5))):     # and some clutter on the way
        obstacles.append(Obstacle(rng.uniform(0.7, d - 0.7), rng.uniform(-0.8, 0.8), 0.09))
    return (0.0, 0.0), goal, obstacles


def _edge_goal(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    L, W = p.field_length, p.field_width
    e = rng.uniform(0.03, 0.12)                  # the ball's centre from the wall(s)
    side = int(rng.integers(8))                  # 0-3: an edge (S, E, N, W); 4-7: a corner
    # in the frame of the south edge (or the south-west corner): the ball, obstacles flanking it
    gx = rng.uniform(1.0, (L if side % 2 == 0 else W) - 1.0) if side < 4 else e
    gy = e
    r = rng.uniform(0.09, 0.13)
    off = rng.uniform(0.5, 0.75)
    wall_gap = rng.uniform(0.1, 0.3)
    if side < 4:
        obstacles = [(gx - off, r + wall_gap, r), (gx + off, r + wall_gap, r),
                     (gx + rng.uniform(-0.3, 0.3), r + rng.uniform(0.7, 1.0), r)]
    else:
        obstacles = [(off + 0.1, r + wall_gap, r), (r + wall_gap, off + 0.1, r),
                     (off + rng.uniform(0.2, 0.5), off + rng.uniform(0.2, 0.5), r)]
    robot_local = (gx + rng.uniform(-1.5, 1.5), rng.uniform(2.0, 3.2)) if side < 4 else \
        (rng.uniform(1.5, 3.0), rng.uniform(1.5, 3.0))

    def place(x: float, y: float) -> tuple[float, float]:
        """From the south edge's frame to the field: turned to edge ``side`` (or corner)."""
        k = side % 4
        return [(x, y), (L - y, x), (L - x, W - y), (y, W - x)][k]

    goal = place(gx, gy)
    robot = place(*robot_local)
    robot = (min(max(robot[0], 0.3), L - 0.3), min(max(robot[1], 0.3), W - 0.3))
    obs = []
    for x, y, rr in obstacles:
        px, py = place(x, y)
        obs.append(Obstacle(px, py, rr))
    return robot, goal, obs


def _dense_fast(rng: np.random.Generator, p: Params, sim: SimParams) -> Layout:
    L, W = p.field_length, p.field_width
    n_static, n_moving = int(rng.integers(12, 19)), int(rng.integers(4, 7))
    placed: list[tuple[float, float, float]] = []
    clearance = 0.2

    def spot(radius: float) -> tuple[float, float]:
        while True:
            x, y = rng.uniform(radius, L - radius), rng.uniform(radius, W - radius)
            if all(math.hypot(x - a, y - b) - radius - c >= clearance for a, b, c in placed):
                placed.append((x, y, radius))
                return x, y

    robot = spot(p.robot_radius)
    while True:
        goal = (rng.uniform(0.3, L - 0.3), rng.uniform(0.3, W - 0.3))
        if math.hypot(goal[0] - robot[0], goal[1] - robot[1]) >= 2.5:
            break
    placed.append((*goal, sim.ball_radius))
    obstacles = []
    for k in range(n_static + n_moving):
        x, y = spot(p.obstacle_radius)
        if k < n_static:
            obstacles.append(Obstacle(x, y, p.obstacle_radius))
        else:
            speed, heading = rng.uniform(0.3, 0.5), rng.uniform(0, 2 * math.pi)
            obstacles.append(Obstacle(x, y, p.obstacle_radius, speed * math.cos(heading), speed * math.sin(heading)))
    return robot, goal, obstacles


FAMILIES: dict[str, Family] = {f.name: f for f in (
    Family("wall", "reach", True, _wall, "a wall (a row of obstacles) across the straight path"),
    Family("u_pocket", "reach", True, _u_pocket,
           "a U-shaped pocket: the robot inside it with its bottom towards the goal, or the goal inside it "
           "open away from the robot"),
    Family("corridor", "reach", True, _corridor,
           "a narrow corridor (0.48-0.62 m between surfaces) through a wall"),
    Family("ring", "reach", True, _ring, "the robot starts inside a ring of obstacles with one gap, "
           "facing away from the goal"),
    Family("edge_goal", "reach", False, _edge_goal,
           "the ball 0.03-0.12 m from an edge or in a corner, with obstacles flanking it"),
    Family("crossing", "reach", True, _crossing, "2-4 movers (0.25-0.45 m/s) crossing the straight path"),
    Family("head_on", "reach", True, _head_on, "1-3 movers (0.25-0.45 m/s) coming head-on along the path"),
    Family("dense_fast", "reach", False, _dense_fast,
           "12-18 static obstacles and 4-6 movers at 0.3-0.5 m/s bouncing off the walls"),
    Family("unreachable_goal", "unreachable", True, _unreachable_goal,
           "the goal inside the collision band of 1-2 obstacles: every point within rad_vz of it is "
           "within the band"),
    Family("sealed_ring", "unreachable", True, _sealed_ring,
           "the robot inside a closed ring of overlapping obstacles"),
)}


# -- placing and checking --------------------------------------------------------------------

def _fits(robot: tuple[float, float], goal: tuple[float, float], obstacles: list[Obstacle], p: Params,
          sim: SimParams) -> bool:
    L, W = p.field_length, p.field_width
    circles = [(*robot, p.robot_radius + 0.01), (*goal, sim.ball_radius)] + [(o.x, o.y, o.radius) for o in obstacles]
    if not all(r <= x <= L - r and r <= y <= W - r for x, y, r in circles):
        return False
    bodies = [(*robot, p.robot_radius), (*goal, sim.ball_radius)]
    return all(math.hypot(o.x - x, o.y - y) > o.radius + r for o in obstacles for x, y, r in bodies)


def _transform(layout: Layout, angle: float, shift: tuple[float, float]) -> Layout:
    c, s = math.cos(angle), math.sin(angle)

    def move(x: float, y: float) -> tuple[float, float]:
        return c * x - s * y + shift[0], s * x + c * y + shift[1]

    robot, goal, obstacles = layout
    moved = []
    for o in obstacles:
        x, y = move(o.x, o.y)
        vx, vy = c * o.vx - s * o.vy, s * o.vx + c * o.vy
        moved.append(Obstacle(x, y, o.radius, vx, vy, tuple(move(*w) for w in o.waypoints), o.speed))
    return move(*robot), move(*goal), moved


def _place(rng: np.random.Generator, layout: Layout, p: Params, sim: SimParams) -> Layout | None:
    """The layout rotated by a random angle and shifted to a random place inside the field, or None."""
    for _ in range(60):
        angle = rng.uniform(0, 2 * math.pi)
        turned = _transform(layout, angle, (0.0, 0.0))
        robot, goal, obstacles = turned
        circles = [(*robot, p.robot_radius + 0.01), (*goal, sim.ball_radius)] + [(o.x, o.y, o.radius) for o in obstacles]
        circles += [(wx, wy, o.radius) for o in obstacles for wx, wy in o.waypoints]
        lo_x = max(r - x for x, _, r in circles)
        hi_x = min(p.field_length - r - x for x, _, r in circles)
        lo_y = max(r - y for _, y, r in circles)
        hi_y = min(p.field_width - r - y for _, y, r in circles)
        if lo_x <= hi_x and lo_y <= hi_y:
            return _transform(turned, 0.0, (rng.uniform(lo_x, hi_x), rng.uniform(lo_y, hi_y)))
    return None


def lattice_plan(scenario: Scenario, params: Params, margin: float, horizon: float) -> float | None:
    """The time (s) of the quickest lattice plan that reaches the goal, or None if there is none.

    The lattice has the robot's start at a node and ``params.step_length`` between nodes, clipped
    at the walls (``robot_radius`` from them). Each tick the robot stays or moves to one of its
    four neighbours (the compass moves north, east, south and west); at every tick its centre must
    be more than ``radius − obstacle_radius + rad_col + margin`` from the centre of every
    obstacle, where the obstacles are at that tick (moved by :class:`ObstacleField`, as the
    simulator moves them). The goal is reached at a node within ``rad_vz`` of it. Obstacles that
    stand still are searched once; with movers, at most ``horizon`` seconds of ticks.
    """
    h, r = params.step_length, params.robot_radius
    L, W = scenario.field_length, scenario.field_width
    rx, ry = scenario.robot
    ix = np.arange(math.floor((r - rx) / h), math.ceil((L - r - rx) / h) + 1)
    iy = np.arange(math.floor((r - ry) / h), math.ceil((W - r - ry) / h) + 1)
    xs = np.clip(rx + ix * h, r, L - r)
    ys = np.clip(ry + iy * h, r, W - r)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    field = ObstacleField(scenario)
    band = field.radius - params.obstacle_radius + params.rad_col + margin
    moving = field.moving

    def free(mask_of: np.ndarray) -> np.ndarray:
        ok = np.ones(X.shape, dtype=bool)
        for k in np.nonzero(mask_of)[0]:
            ok &= np.hypot(X - field.pos[k, 0], Y - field.pos[k, 1]) > band[k]
        return ok

    static_free = free(~moving)
    goal = scenario.goals[0]
    target = np.hypot(X - goal.x, Y - goal.y) <= params.rad_vz
    reach = np.zeros(X.shape, dtype=bool)
    start = (int(np.argmin(np.abs(xs - rx))), int(np.argmin(np.abs(ys - ry))))
    reach[start] = static_free[start] and free(moving)[start]
    if not reach[start]:
        return None
    any_moving = bool(moving.any())
    for tick in range(1, int(round(horizon / params.dt)) + 1):
        grown = reach.copy()
        grown[1:, :] |= reach[:-1, :]
        grown[:-1, :] |= reach[1:, :]
        grown[:, 1:] |= reach[:, :-1]
        grown[:, :-1] |= reach[:, 1:]
        grown &= static_free
        if any_moving:
            field.step(params.dt)
            grown &= free(moving)
        elif np.array_equal(grown, reach):
            return None
        reach = grown
        if not reach.any():
            return None
        if (reach & target).any():
            return tick * params.dt
    return None


def start_clear(scenario: Scenario, params: Params, margin: float) -> bool:
    """The robot starts ``margin`` beyond the collision band of every obstacle."""
    rx, ry = scenario.robot
    return all(math.hypot(o.x - rx, o.y - ry) > o.radius - params.obstacle_radius + params.rad_col + margin
               for o in scenario.obstacles)


def family_rng(name: str, seed: int) -> np.random.Generator:
    """The family's generator for ``seed``: the same numbers on every machine."""
    return np.random.default_rng([zlib.crc32(name.encode()), seed])


def family_scenario(name: str, seed: int, params: Params, sim: SimParams, suite: SuiteParams) -> Scenario:
    """Instance ``seed`` of family ``name``: solvable with the safety margins (checked by
    :func:`lattice_plan`), or meant to be unreachable (and no plan found), as the family says.

    Raises ValueError for an unknown family, or if no instance is found in 500 draws.
    """
    if name not in FAMILIES:
        raise ValueError(f"unknown family {name!r}; families are {', '.join(FAMILIES)}")
    family = FAMILIES[name]
    rng = family_rng(name, seed)
    for _ in range(500):
        layout = family.draw(rng, params, sim)
        placed = _place(rng, layout, params, sim) if family.local else layout
        if placed is None or not _fits(*placed, params, sim):
            continue
        robot, goal, obstacles = placed
        scenario = Scenario(params.field_length, params.field_width, robot, (Goal(*goal),), tuple(obstacles),
                            name=f"{name}_{seed:03d}", seed=seed)
        if not start_clear(scenario, params, suite.margin):
            continue
        plan = lattice_plan(scenario, params, suite.margin, suite.horizon)
        if family.expect == "reach" and plan is not None:
            check = f"lattice plan {plan:.1f} s, margin {suite.margin:g} m"
        elif family.expect == "unreachable" and plan is None:
            check = f"no lattice plan in {suite.horizon:g} s, margin {suite.margin:g} m"
        else:
            continue
        return Scenario(scenario.field_length, scenario.field_width, robot, scenario.goals, scenario.obstacles,
                        name=scenario.name, seed=seed,
                        extra={"suite": {"family": name, "expect": family.expect, "check": check}})
    raise ValueError(f"no instance of family {name!r} for seed {seed} in 500 draws")

"""The reactive level's senses: from positions to the abstract percept of section 2.

The closest obstacle is the one whose surface is nearest to the robot's centre; its distance is
reported as the centre distance of an obstacle of the trained radius at that surface gap, so
that the zones of eq. 2 mean the same for obstacles of any size.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from qlkb._jit import njit
from qlkb.learning.abstraction import (
    ACTIONS,
    REGION_NAMES,
    STATIC,
    ZONE_NAMES,
    Abstraction,
    compass,
    motion,
    region,
    ring,
    second_sector,
    sector,
    side,
    zone,
)
from qlkb.params import Params


class Sensed(NamedTuple):
    """What the robot perceives at one tick, for its current goal.

    zone, target_region (1..4), obstacle_region (1..4), direction (compass index towards the
    goal) are the percept of the rules; the rest is the situation the cognitive level reasons on.
    (A named tuple, immutable: made at every tick, it costs half a frozen dataclass.)
    """

    zone: int
    target_region: int
    obstacle_region: int
    direction: int
    d_rg: float
    d_ro: float
    closest: int                # index of the closest obstacle, -1 if there is none
    obstacle_direction: int     # compass index towards the closest obstacle
    danger_quadrants: int       # quadrants holding an obstacle in the not-safe zone or closer
    closest_moving: bool
    closest_approaching: bool

    @property
    def state(self) -> int:
        """The state 1..16 of eq. 1."""
        return 4 * (self.target_region - 1) + self.obstacle_region

    def facts(self) -> tuple[str, str, str, str]:
        """(zone, target quadrant, obstacle quadrant, target direction) as rule vocabulary atoms."""
        return (ZONE_NAMES[self.zone], REGION_NAMES[self.target_region - 1],
                REGION_NAMES[self.obstacle_region - 1], ACTIONS[self.direction])


def sense(robot: np.ndarray, goal: np.ndarray, obs_pos: np.ndarray, obs_radius: np.ndarray,
          obs_vel: np.ndarray, obs_moving: np.ndarray, params: Params) -> Sensed:
    """The percept of a robot at ``robot`` going to ``goal`` among the given obstacles."""
    rx, ry = float(robot[0]), float(robot[1])
    gx, gy = float(goal[0]), float(goal[1])
    d_rg = math.hypot(gx - rx, gy - ry)  # Python's hypot, as ever (numba's may differ in the last bit)
    (z, target_region, obstacle_region, direction, d_ro, k, obstacle_direction, danger, moving,
     approaching) = _percept(d_rg, rx, ry, gx, gy, obs_pos, obs_radius, obs_vel, obs_moving, params.obstacle_radius,
                             params.rad_vz, params.rad_col, params.rad_nz)
    return Sensed(
        zone=z, target_region=target_region, obstacle_region=obstacle_region, direction=direction, d_rg=d_rg,
        d_ro=d_ro, closest=k, obstacle_direction=obstacle_direction, danger_quadrants=danger,
        closest_moving=moving, closest_approaching=approaching,
    )


@njit(cache=True)
def _percept(d_rg: float, rx: float, ry: float, gx: float, gy: float, pos: np.ndarray, radius: np.ndarray,
             vel: np.ndarray, moving: np.ndarray, obstacle_radius: float, rad_vz: float, rad_col: float,
             rad_nz: float) -> tuple[int, int, int, int, float, int, int, int, bool, bool]:
    """The fields of :class:`Sensed` but d_rg, in one compiled call: the zone, the target's and
    the closest obstacle's regions, the compass move to the target, the closest obstacle
    (:func:`_closest`; none: at infinity, its vector (1, 0))."""
    if pos.shape[0]:
        k, d_ro, ox, oy, danger, is_moving, approaching = _closest(rx, ry, pos, radius, vel, moving,
                                                                   obstacle_radius, rad_nz)
    else:
        k, d_ro, ox, oy, danger, is_moving, approaching = -1, math.inf, 1.0, 0.0, 0, False, False
    z = zone(d_rg, d_ro, rad_vz, rad_col, rad_nz)
    return (z, region(gx - rx, gy - ry), region(ox, oy), compass(gx - rx, gy - ry), d_ro, k, compass(ox, oy), danger,
            is_moving, approaching)


@njit(cache=True)
def _closest(rx: float, ry: float, pos: np.ndarray, radius: np.ndarray, vel: np.ndarray, moving: np.ndarray,
             obstacle_radius: float, rad_nz: float) -> tuple[int, float, float, float, int, bool, bool]:
    """The closest obstacle (at least one): its index, its distance as one of the trained radius
    at the same surface gap, the vector to it, how many quadrants hold an obstacle within rad_nz
    (that distance), whether it moves, and whether it moves towards the robot."""
    k, d_ro = 0, math.inf
    quadrants = 0
    for j in range(pos.shape[0]):
        dx, dy = pos[j, 0] - rx, pos[j, 1] - ry
        effective = np.hypot(dx, dy) - radius[j] + obstacle_radius
        if effective < d_ro or j == 0:  # the first of equals, as argmin
            k, d_ro = j, effective
        if effective <= rad_nz:
            quadrants |= 1 << region(dx, dy)
    danger = 0
    for q in range(1, 5):
        if quadrants & (1 << q):
            danger += 1
    ox, oy = pos[k, 0] - rx, pos[k, 1] - ry
    is_moving = bool(moving[k])
    approaching = is_moving and vel[k, 0] * -ox + vel[k, 1] * -oy > 0.0
    return k, d_ro, ox, oy, danger, is_moving, approaching


@njit(cache=True)
def state_features(rx: float, ry: float, gx: float, gy: float, pos: np.ndarray, radius: np.ndarray, vel: np.ndarray,
                   obstacle_radius: float, rad_col: float, rad_nz: float, n_sectors: int, n_rings: int,
                   with_motion: bool, with_second: bool, threshold: float) -> tuple[int, int, int, int, int]:
    """The five features (each from 1) of the state of a KB of any abstraction, as the learner
    numbers them (:func:`qlkb.learning.abstraction.abstract_state`): the goal's and the closest
    obstacle's sector, the closest obstacle's ring, its motion, the second obstacle's sector.

    Distances are those of :func:`_closest` (the centre distance of an obstacle of the trained
    radius at the same surface gap), the closest obstacle the first of least distance, the second
    the next; a feature that is off is 1. Without obstacles the obstacle is at infinity east:
    sector 1, the farthest ring, static, no second obstacle.
    """
    g = sector(gx - rx, gy - ry, n_sectors)
    k, d1 = -1, math.inf
    k2, d2 = -1, math.inf
    for j in range(pos.shape[0]):
        eff = np.hypot(pos[j, 0] - rx, pos[j, 1] - ry) - radius[j] + obstacle_radius
        if eff < d1 or k < 0:
            k2, d2 = k, d1
            k, d1 = j, eff
        elif eff < d2 or k2 < 0:
            k2, d2 = j, eff
    if k < 0:
        return g, 1, n_rings if n_rings > 1 else 1, STATIC if with_motion else 1, n_sectors + 1 if with_second else 1
    ox, oy = pos[k, 0], pos[k, 1]
    o = sector(ox - rx, oy - ry, n_sectors)
    r = ring(d1, rad_col, rad_nz, n_rings) if n_rings > 1 else 1
    m = motion(rx, ry, ox, oy, vel[k, 0], vel[k, 1], threshold) if with_motion else 1
    q = 1
    if with_second:
        q = n_sectors + 1
        if k2 >= 0:
            q = second_sector(pos[k2, 0] - rx, pos[k2, 1] - ry, d2, rad_nz, n_sectors)
    return g, o, r, m, q


@njit(cache=True)
def side_feature(rx: float, ry: float, gx: float, gy: float, pos: np.ndarray, radius: np.ndarray,
                 obstacle_radius: float) -> int:
    """The side feature of a KB of an abstraction with ``side`` (:func:`qlkb.learning.abstraction.side`):
    whether the closest obstacle, chosen as :func:`state_features` chooses it (the first of least
    distance), lies left (1) or right (2) of the goal's direction. Without obstacles, left (the
    obstacle at infinity east, as there, would make it depend on the goal)."""
    k, d1 = -1, math.inf
    for j in range(pos.shape[0]):
        eff = np.hypot(pos[j, 0] - rx, pos[j, 1] - ry) - radius[j] + obstacle_radius
        if eff < d1 or k < 0:
            k, d1 = j, eff
    if k < 0:
        return 1
    return side(gx - rx, gy - ry, pos[k, 0] - rx, pos[k, 1] - ry)


def abstraction_values(robot: np.ndarray, goal: np.ndarray, obs_pos: np.ndarray, obs_radius: np.ndarray,
                       obs_vel: np.ndarray, params: Params) -> tuple[int, ...]:
    """The six feature values (each from 1) of the state of a KB of the abstraction of ``params``:
    :func:`state_features`' five and the side (:func:`side_feature`; 1 when it is off)."""
    a = Abstraction.of(params)
    rx, ry, gx, gy = float(robot[0]), float(robot[1]), float(goal[0]), float(goal[1])
    values = state_features(rx, ry, gx, gy, obs_pos, obs_radius, obs_vel, params.obstacle_radius, params.rad_col,
                            params.rad_nz, a.sectors, a.rings, a.motion, a.second_obstacle, params.motion_threshold)
    d = side_feature(rx, ry, gx, gy, obs_pos, obs_radius, params.obstacle_radius) if a.side else 1
    return (*values, d)


def abstraction_facts(robot: np.ndarray, goal: np.ndarray, obs_pos: np.ndarray, obs_radius: np.ndarray,
                      obs_vel: np.ndarray, params: Params) -> tuple[tuple[str, str, str], ...]:
    """The percept facts (object, attribute, value) of the state features of the abstraction of
    ``params`` (a KB's :class:`Params`): ``target(sector, s3)``, ``obstacle(ring, near)``, ... in
    the learner's order. With the paper's abstraction, the two quadrant facts of
    :meth:`Sensed.facts`. The zone and the target direction are :func:`sense`'s."""
    a = Abstraction.of(params)
    return a.facts(a.encode(abstraction_values(robot, goal, obs_pos, obs_radius, obs_vel, params)))


def escape_point(robot: np.ndarray, obs_pos: np.ndarray, obs_radius: np.ndarray, obs_vel: np.ndarray,
                 params: Params, length: float, width: float, reach: float = 1.0, horizon: float = 1.0,
                 lookahead: float = 1.0) -> np.ndarray:
    """The point the escape KB flees towards: ``reach`` metres away from the nearby obstacles.

    Obstacles are taken where they will be in ``lookahead`` seconds at their current velocity.
    The direction is the sum, over those whose surface is then within ``horizon`` of the
    robot's centre (the closest one if none is), of unit vectors pointing away from them,
    weighted by the inverse square of that gap. If the point would be outside the field the
    direction is turned, 45° at a time alternately to either side, until it is inside (so that
    a robot against a wall flees along it, not into it).
    """
    x, y = _escape_point(float(robot[0]), float(robot[1]), obs_pos, obs_radius, obs_vel, params.robot_radius,
                         length, width, reach, horizon, lookahead)
    return np.array([x, y])


@njit(cache=True)
def _escape_point(rx: float, ry: float, pos: np.ndarray, radius: np.ndarray, vel: np.ndarray, r: float,
                  length: float, width: float, reach: float, horizon: float,
                  lookahead: float) -> tuple[float, float]:
    """:func:`escape_point`, compiled; the sums run over the obstacles in order."""
    n = pos.shape[0]
    gaps = np.empty(n)
    least = math.inf
    for j in range(n):
        dx = rx - (pos[j, 0] + lookahead * vel[j, 0])
        dy = ry - (pos[j, 1] + lookahead * vel[j, 1])
        gaps[j] = max(np.hypot(dx, dy) - radius[j], 1e-3)
        least = min(least, gaps[j])
    any_near = False
    for j in range(n):
        if gaps[j] <= horizon:
            any_near = True
    px, py = 0.0, 0.0
    first = True
    for j in range(n):
        if (gaps[j] <= horizon) if any_near else (gaps[j] == least):
            dx = rx - (pos[j, 0] + lookahead * vel[j, 0])
            dy = ry - (pos[j, 1] + lookahead * vel[j, 1])
            centre = max(np.hypot(dx, dy), 1e-9)
            g2 = gaps[j] ** 2
            ux, uy = (dx / centre) / g2, (dy / centre) / g2
            if first:  # a sum starts from its first term, as numpy's does (0.0 + -0.0 would be 0.0)
                px, py, first = ux, uy, False
            else:
                px, py = px + ux, py + uy
    if np.hypot(px, py) < 1e-9:  # perfectly balanced: head for the middle of the field
        px, py = length / 2 - rx, width / 2 - ry
    heading = math.atan2(py, px)
    for turn in (0, 1, -1, 2, -2, 3, -3, 4):
        angle = heading + turn * math.pi / 4
        x, y = rx + reach * math.cos(angle), ry + reach * math.sin(angle)
        if r <= x <= length - r and r <= y <= width - r:
            return x, y
    return length / 2, width / 2


@njit(cache=True)
def near_obstacles(rx: float, ry: float, pos: np.ndarray, radius: np.ndarray, vel: np.ndarray, robot_radius: float,
                   reach_static: float, reach_moving: float, horizon: float) -> np.ndarray:
    """The obstacles whose surface gap to the robot at (rx, ry) is at most their reach, one row
    (x, y, r, vx, vy) each, in order: a static one's reach is ``reach_static``, a moving one's
    ``reach_moving + horizon * speed`` (what the cognitive level's shield must see)."""
    n = pos.shape[0]
    keep = np.zeros(n, dtype=np.bool_)
    count = 0
    for j in range(n):
        gap = np.hypot(pos[j, 0] - rx, pos[j, 1] - ry) - radius[j] - robot_radius
        speed = np.hypot(vel[j, 0], vel[j, 1])
        reach = reach_moving + horizon * speed if speed > 0 else reach_static
        if gap <= reach:
            keep[j] = True
            count += 1
    out = np.empty((count, 5))
    i = 0
    for j in range(n):
        if keep[j]:
            out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4] = pos[j, 0], pos[j, 1], radius[j], vel[j, 0], vel[j, 1]
            i += 1
    return out


#: Veltkamp's splitting constant, 2**27 + 1 (CPython's T27).
_T27 = 134217729.0


@njit(cache=True)
def py_hypot(a: float, b: float) -> float:
    """``math.hypot(a, b)`` of CPython 3.11, bit for bit, in compiled code.

    CPython computes hypot itself (``vector_norm`` in Modules/mathmodule.c: lossless scaling by a
    power of two, the squares split by Veltkamp-Dekker and summed with three compensating
    accumulators, one differential correction of the square root), not with the C library's
    ``hypot``, which numba's ``math.hypot`` and numpy's ``np.hypot`` call: the two differ in the
    last bit for about one pair in 170 of the field's distances. The per-tick path measures the
    robot-goal distance (:func:`sense`) and tests the goal (``simulator.goal_reached``) with
    Python's; compiled code that must give the same decisions uses this one (the same operations
    in the same order; ``tests/test_lockstep.py`` checks it against ``math.hypot``).
    """
    x0, x1 = abs(a), abs(b)
    if math.isnan(x0) or math.isnan(x1):
        if math.isinf(x0) or math.isinf(x1):
            return math.inf
        return math.nan
    biggest = 0.0
    if x0 > biggest:
        biggest = x0
    if x1 > biggest:
        biggest = x1
    if math.isinf(biggest):
        return biggest
    if biggest == 0.0:
        return biggest
    max_e = math.frexp(biggest)[1]
    csum, frac1, frac2, frac3 = 1.0, 0.0, 0.0, 0.0
    if max_e < -1023:  # ldexp(1.0, -max_e) would overflow: divide by the largest instead
        for x in (x0, x1):
            x = x / biggest
            x = x * x
            old = csum
            csum += x
            frac1 += (old - csum) + x
        return biggest * math.sqrt(csum - 1.0 + frac1)
    scale = math.ldexp(1.0, -max_e)
    for x in (x0, x1):
        x = x * scale
        t = x * _T27
        hi = t - (t - x)
        lo = x - hi
        q = hi * hi
        old = csum
        csum += q
        frac1 += (old - csum) + q
        q = 2.0 * hi * lo
        old = csum
        csum += q
        frac2 += (old - csum) + q
        frac3 += lo * lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2 + frac3))
    t = h * _T27
    hi = t - (t - h)
    lo = h - hi
    q = -hi * hi
    old = csum
    csum += q
    frac1 += (old - csum) + q
    q = -2.0 * hi * lo
    old = csum
    csum += q
    frac2 += (old - csum) + q
    q = -lo * lo
    old = csum
    csum += q
    frac3 += (old - csum) + q
    x = csum - 1.0 + (frac1 + frac2 + frac3)
    return (h + x / (2.0 * h)) / scale

"""The reactive level's senses: from positions to the abstract percept of section 2.

The closest obstacle is the one whose surface is nearest to the robot's centre; its distance is
reported as the centre distance of an obstacle of the trained radius at that surface gap, so
that the zones of eq. 2 mean the same for obstacles of any size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from qlkb.learning.abstraction import ACTIONS, REGION_NAMES, ZONE_NAMES, compass, region, zone
from qlkb.params import Params


@dataclass(frozen=True)
class Sensed:
    """What the robot perceives at one tick, for its current goal.

    zone, target_region (1..4), obstacle_region (1..4), direction (compass index towards the
    goal) are the percept of the rules; the rest is the situation the cognitive level reasons on.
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
    d_rg = math.hypot(gx - rx, gy - ry)
    if len(obs_pos):
        rel = obs_pos - robot
        centre = np.hypot(rel[:, 0], rel[:, 1])
        effective = centre - obs_radius + params.obstacle_radius
        k = int(np.argmin(effective))
        d_ro = float(effective[k])
        ox, oy = float(rel[k, 0]), float(rel[k, 1])
        near = np.nonzero(effective <= params.rad_nz)[0]
        danger = len({region(float(rel[i, 0]), float(rel[i, 1])) for i in near})
        moving = bool(obs_moving[k])
        approaching = moving and float(np.dot(obs_vel[k], -rel[k])) > 0.0
    else:
        k, d_ro, ox, oy, danger, moving, approaching = -1, math.inf, 1.0, 0.0, 0, False, False
    z = zone(d_rg, d_ro, params.rad_vz, params.rad_col, params.rad_nz)
    return Sensed(
        zone=z, target_region=region(gx - rx, gy - ry), obstacle_region=region(ox, oy),
        direction=compass(gx - rx, gy - ry), d_rg=d_rg, d_ro=d_ro, closest=k,
        obstacle_direction=compass(ox, oy), danger_quadrants=danger, closest_moving=moving,
        closest_approaching=approaching,
    )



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
    ahead = obs_pos + lookahead * obs_vel
    rel = robot - ahead
    centre = np.hypot(rel[:, 0], rel[:, 1])
    gap = np.maximum(centre - obs_radius, 1e-3)
    near = gap <= horizon
    if not near.any():
        near = gap == gap.min()
    unit = rel[near] / np.maximum(centre[near], 1e-9)[:, None]
    push = (unit / gap[near, None] ** 2).sum(axis=0)
    norm = float(np.hypot(*push))
    if norm < 1e-9:  # perfectly balanced: head for the middle of the field
        push = np.array([length / 2, width / 2]) - robot
        norm = float(np.hypot(*push)) or 1.0
    heading = math.atan2(push[1], push[0])
    r = params.robot_radius
    for turn in (0, 1, -1, 2, -2, 3, -3, 4):
        angle = heading + turn * math.pi / 4
        point = robot + reach * np.array([math.cos(angle), math.sin(angle)])
        if r <= point[0] <= length - r and r <= point[1] <= width - r:
            return point
    return np.array([length / 2, width / 2])

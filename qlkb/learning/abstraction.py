"""The reduced state space of section 2: regions, states (eq. 1), compass moves and zones (eq. 2).

The robot is the centre of the universe. Around it the plane is cut into four orthogonal regions,
the quadrants R1 (north-east) to R4 (south-east), counter-clockwise. The state is the pair
(goal region, closest-obstacle region), numbered 1..16.

Every function here is pure and compiled with numba, so the learner's hot loop calls the very
functions the property tests check; from Python they are called like any other function.

Boundary rule (so that every point of the plane is in exactly one region): with (dx, dy) the
vector from the robot to the point and its angle taken in [0°, 360°), R1 = [0°, 90°),
R2 = [90°, 180°), R3 = [180°, 270°), R4 = [270°, 360°). So the positive x axis is in R1, the
positive y axis in R2, the negative x axis in R3, the negative y axis in R4, and the robot's own
position (dx = dy = 0, whose angle is taken as 0°) in R1.
"""

from __future__ import annotations

import math

import numpy as np

from qlkb._jit import njit

# -- zones (eq. 2); the order is the precedence of eq. 2's cases --------------------------------
SAFE = 0
NOT_SAFE = 1
VICTORY = 2
COLLISION = 3
ZONE_NAMES = ("safe", "not_safe", "victory", "collision")

# -- the eight compass moves of section 3.1, clockwise from north --------------------------------
ACTIONS = ("north", "northeast", "east", "southeast", "south", "southwest", "west", "northwest")
N_ACTIONS = 8
#: The action code for holding still, which is no compass move: the one encoding everywhere (bodies,
#: controllers, the fast path's decision tables).
STOP = -1
N_REGIONS = 4
N_STATES = 16
REGION_NAMES = ("r1", "r2", "r3", "r4")

_S = math.sqrt(0.5)
#: Unit vector (east, north) of each compass move, indexed like ACTIONS.
ACTION_VECTORS = np.array(
    [(0.0, 1.0), (_S, _S), (1.0, 0.0), (_S, -_S), (0.0, -1.0), (-_S, -_S), (-1.0, 0.0), (-_S, _S)],
    dtype=np.float64,
)
_TAN_22_5 = math.tan(math.pi / 8)


@njit(cache=True)
def region(dx: float, dy: float) -> int:
    """Region R1..R4 (returned as 1..4) of the vector (dx, dy) from the robot to a point.

    Half-open quadrants by angle: R1 = [0°, 90°), R2 = [90°, 180°), R3 = [180°, 270°),
    R4 = [270°, 360°); the zero vector is in R1.
    """
    if dx > 0.0 and dy >= 0.0:
        return 1
    if dx <= 0.0 and dy > 0.0:
        return 2
    if dx < 0.0 and dy <= 0.0:
        return 3
    if dx >= 0.0 and dy < 0.0:
        return 4
    return 1  # dx == dy == 0


@njit(cache=True)
def state_index(goal_region: int, obstacle_region: int) -> int:
    """Eq. 1: the state S = (R_g, R_o) as a number 1..16, 4·(R_g − 1) + R_o.

    State 1 is (R1, R1), state 2 is (R1, R2), ..., state 16 is (R4, R4).
    """
    return 4 * (goal_region - 1) + obstacle_region


@njit(cache=True)
def compass(dx: float, dy: float) -> int:
    """The compass move (index into ACTIONS) closest in angle to the vector (dx, dy).

    Each move owns a 45° sector centred on it; a vector on the line between two sectors goes to
    the diagonal one. The zero vector gives east, by convention.
    """
    ax = abs(dx)
    ay = abs(dy)
    if ax == 0.0 and ay == 0.0:
        return 2
    if ay < _TAN_22_5 * ax:
        return 2 if dx > 0.0 else 6
    if ax < _TAN_22_5 * ay:
        return 0 if dy > 0.0 else 4
    if dx > 0.0:
        return 1 if dy > 0.0 else 3
    return 7 if dy > 0.0 else 5


@njit(cache=True)
def zone(d_rg: float, d_ro: float, rad_vz: float, rad_col: float, rad_nz: float) -> int:
    """Eq. 2: the robot's zone from its distance to the goal d_rg and to the closest obstacle d_ro.

    Victory if d_rg ≤ rad_vz; else collision if d_ro ≤ rad_col; else not-safe if
    rad_col < d_ro ≤ rad_nz; else safe (d_ro > rad_nz). The paper prints the not-safe bounds
    swapped ("rad_nz < d_ro ≤ rad_col", an empty set); this is the reading that makes the
    four zones a partition. The cases are tried in the paper's order, so a robot that reaches
    the goal while an obstacle is close has won.
    """
    if d_rg <= rad_vz:
        return VICTORY
    if d_ro <= rad_col:
        return COLLISION
    if d_ro <= rad_nz:
        return NOT_SAFE
    return SAFE


@njit(cache=True)
def distance(ax: float, ay: float, bx: float, by: float) -> float:
    """Euclidean distance between the centres (ax, ay) and (bx, by)."""
    dx = bx - ax
    dy = by - ay
    return math.sqrt(dx * dx + dy * dy)


def state_regions(state: int) -> tuple[int, int]:
    """Inverse of eq. 1: the (goal region, obstacle region) pair, each 1..4, of state 1..16."""
    if not 1 <= state <= N_STATES:
        raise ValueError(f"a state is a number from 1 to 16, not {state}")
    return (state - 1) // 4 + 1, (state - 1) % 4 + 1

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
from dataclasses import dataclass
from typing import Any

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


# -- other abstractions (docs/method.md, "Other abstractions") --------------------------------
#
# The paper's state is (goal quadrant, closest-obstacle quadrant). qlkb.params.Params generalises
# it by four features, each optional; the default of each gives eq. 1's 16 states:
#
# * ``sectors``: 4 quadrants (R1..R4, :func:`region`) or 8 sectors of 45° (S1..S8, :func:`sector8`)
#   for the goal's and the obstacles' directions;
# * ``rings``: the closest obstacle's distance as one of N equal rings of the not-safe band
#   (rad_col, rad_nz] (:func:`ring`);
# * ``motion``: the closest obstacle approaching, receding or static (:func:`motion`);
# * ``second_obstacle``: the sector of the second-closest obstacle within rad_nz, or none
#   (:func:`second_sector`);
# * ``side``: the closest obstacle left or right of the goal's direction (:func:`side`).
#
# The state is their mixed-radix number (:func:`abstract_state`), goal first, so that with the
# defaults it is eq. 1's 4·(R_g − 1) + R_o.

N_SECTORS_8 = 8
SECTOR8_NAMES = ("s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8")
#: The ring names for each ring count (1 ring: no ring condition).
RING_NAMES = {1: ("any",), 2: ("near", "far"), 3: ("near", "middle", "far")}
MOTION_NAMES = ("approaching", "receding", "static")
APPROACHING = 1
RECEDING = 2
STATIC = 3
N_MOTIONS = 3
#: The value of the second-obstacle feature when no second obstacle is within rad_nz.
NO_OBSTACLE = "none"
SIDE_NAMES = ("left", "right")
LEFT = 1
RIGHT = 2
N_SIDES = 2


@njit(cache=True)
def sector8(dx: float, dy: float) -> int:
    """Sector S1..S8 (returned as 1..8) of the vector (dx, dy) from the robot to a point.

    Half-open sectors of 45° by angle, counter-clockwise from east: S1 = [0°, 45°),
    S2 = [45°, 90°), ..., S8 = [315°, 360°); sectors 2k−1 and 2k make up quadrant R_k, so the
    half-axes fall as in :func:`region` (east in S1, north in S3, west in S5, south in S7) and
    the diagonals start the even sectors (north-east in S2, south-west in S6). The zero vector is
    in S1. Decided by signs and by comparing |dx| with |dy|, with no trigonometry, so the rule is
    exact in floating point.
    """
    q = region(dx, dy)
    ax = abs(dx)
    ay = abs(dy)
    if q == 1:  # [0°, 90°): below the diagonal ay = ax is [0°, 45°)
        return 1 if ay < ax or (ax == 0.0 and ay == 0.0) else 2
    if q == 2:  # [90°, 180°): [90°, 135°) while ax < ay
        return 3 if ax < ay else 4
    if q == 3:  # [180°, 225°): while ay < ax
        return 5 if ay < ax else 6
    return 7 if ax < ay else 8  # [270°, 315°) while ax < ay


@njit(cache=True)
def sector(dx: float, dy: float, n_sectors: int) -> int:
    """The direction feature of (dx, dy): :func:`region` (1..4) with 4 sectors, else :func:`sector8`."""
    if n_sectors == 4:
        return region(dx, dy)
    return sector8(dx, dy)


@njit(cache=True)
def ring(d_ro: float, rad_col: float, rad_nz: float, n_rings: int) -> int:
    """Ring 1..n_rings of the closest obstacle's distance d_ro in the not-safe band.

    The band (rad_col, rad_nz] is cut into n_rings rings of equal width w = (rad_nz − rad_col) / n,
    half-open like the zones of eq. 2: ring k is (rad_col + (k − 1)·w, rad_col + k·w], ring 1 the
    nearest. A distance outside the band is given the nearest ring (1 below, n above), so the
    function is total; the learner asks only inside the band.
    """
    width = (rad_nz - rad_col) / n_rings
    for k in range(1, n_rings):
        if d_ro <= rad_col + k * width:
            return k
    return n_rings


@njit(cache=True)
def motion(rx: float, ry: float, ox: float, oy: float, vx: float, vy: float, threshold: float) -> int:
    """Whether the obstacle at (ox, oy) with velocity (vx, vy) is APPROACHING (1), RECEDING (2) or
    STATIC (3) with respect to the robot at (rx, ry).

    Its radial speed towards the robot is v_r = (vx, vy) · (r − o) / |r − o|: approaching when
    v_r > threshold, receding when v_r < −threshold, static when −threshold ≤ v_r ≤ threshold
    (a standing obstacle, or one passing across). The obstacle's own velocity is used, not the
    relative one, so the state does not depend on the robot's last move. Compared as
    (vx, vy) · (r − o) against ±threshold·|r − o|, with no division; an obstacle at the robot's
    centre is static.
    """
    ex = rx - ox
    ey = ry - oy
    d = math.sqrt(ex * ex + ey * ey)
    dot = vx * ex + vy * ey
    if dot > threshold * d:
        return APPROACHING
    if dot < -threshold * d:
        return RECEDING
    return STATIC


@njit(cache=True)
def second_sector(dx: float, dy: float, d: float, rad_nz: float, n_sectors: int) -> int:
    """The second-obstacle feature: the :func:`sector` (1..n_sectors) of the vector (dx, dy) to the
    second-closest obstacle if its distance d is at most rad_nz (the not-safe radius, closed like
    eq. 2's d_ro ≤ rad_nz), else n_sectors + 1 (none). Pass d = inf when there is no second obstacle.
    """
    if d <= rad_nz:
        return sector(dx, dy, n_sectors)
    return n_sectors + 1


@njit(cache=True)
def side(gx: float, gy: float, ox: float, oy: float) -> int:
    """The side feature: whether the obstacle in direction (ox, oy) from the robot lies LEFT (1)
    or RIGHT (2) of the goal's direction (gx, gy), by the sign of the cross product
    g × o = gx·oy − gy·ox: left when it is ≥ 0 (counter-clockwise of the goal's direction, or on
    its line, ahead or behind), right when it is < 0. Exact in floating point: one comparison of
    two products, no trigonometry."""
    return LEFT if gx * oy >= gy * ox else RIGHT


@njit(cache=True)
def abstract_state(goal_sector: int, obstacle_sector: int, ring_k: int, motion_k: int, second_k: int,
                   n_sectors: int, n_rings: int, n_motion: int, n_second: int, side_k: int = 1,
                   n_side: int = 1) -> int:
    """The state 1..N of a generalised abstraction, N = n_sectors² · n_rings · n_motion · n_second
    · n_side.

    Mixed radix, goal first: (((((g − 1)·S + (o − 1))·R + (ring − 1))·M + (motion − 1))·Q
    + (second − 1))·D + (side − 1) + 1, every feature numbered from 1. A feature that is off has
    radix 1 and value 1 (n_motion is 3 with motion, else 1; n_second is S + 1 with the second
    obstacle, else 1; n_side is 2 with the side, else 1), so with the defaults (S = 4, all others
    1) it is eq. 1's :func:`state_index`.
    """
    s = (goal_sector - 1) * n_sectors + (obstacle_sector - 1)
    s = s * n_rings + (ring_k - 1)
    s = s * n_motion + (motion_k - 1)
    s = s * n_second + (second_k - 1)
    s = s * n_side + (side_k - 1)
    return s + 1


@dataclass(frozen=True)
class Feature:
    """One feature of a state: the percept fact ``object(attribute, value)`` and its values,
    numbered 1..len(values) as the compiled functions return them."""

    name: str
    object: str
    attribute: str
    values: tuple[str, ...]


@dataclass(frozen=True)
class Abstraction:
    """A state abstraction (the fields of the same name in qlkb.params.Params).

    ``features`` are those with more than one value, in the order of :func:`abstract_state`;
    each becomes a condition of a rule and a fact of the percept. The paper's abstraction
    (the defaults) has the two quadrant features and 16 states.
    """

    sectors: int = 4
    rings: int = 1
    motion: bool = False
    second_obstacle: bool = False
    side: bool = False

    @classmethod
    def of(cls, params: Any) -> Abstraction:
        """The abstraction of a :class:`qlkb.params.Params`."""
        return cls(params.sectors, params.rings, params.motion, params.second_obstacle, params.side)

    @property
    def sector_attribute(self) -> str:
        return "quadrant" if self.sectors == 4 else "sector"

    @property
    def sector_names(self) -> tuple[str, ...]:
        return REGION_NAMES if self.sectors == 4 else SECTOR8_NAMES

    @property
    def radices(self) -> tuple[int, int, int, int, int, int]:
        """(S, S, R, M, Q, D): the value counts of goal, obstacle, ring, motion, second obstacle, side."""
        return (self.sectors, self.sectors, self.rings, N_MOTIONS if self.motion else 1,
                self.sectors + 1 if self.second_obstacle else 1, N_SIDES if self.side else 1)

    @property
    def n_states(self) -> int:
        s, o, r, m, q, d = self.radices
        return s * o * r * m * q * d

    @property
    def is_paper(self) -> bool:
        return self == Abstraction()

    @property
    def all_features(self) -> tuple[Feature, ...]:
        """The six features in :func:`abstract_state` order, those with one value included."""
        a = self.sector_attribute
        names = self.sector_names
        return (Feature("target", "target", a, names), Feature("obstacle", "obstacle", a, names),
                Feature("ring", "obstacle", "ring", RING_NAMES[self.rings]),
                Feature("motion", "obstacle", "motion", MOTION_NAMES if self.motion else ("any",)),
                Feature("second", "obstacle2", a, names + (NO_OBSTACLE,) if self.second_obstacle else ("any",)),
                Feature("side", "obstacle", "side", SIDE_NAMES if self.side else ("any",)))

    @property
    def features(self) -> tuple[Feature, ...]:
        """The features a state is made of (those with more than one value)."""
        return tuple(f for f in self.all_features if len(f.values) > 1)

    def only_side(self, goal_sector: int, obstacle_sector: int) -> int:
        """The one side (LEFT or RIGHT) an obstacle in ``obstacle_sector`` can lie on of a goal in
        ``goal_sector``, or 0 if it can lie on either: with k = (o − g) mod S, an obstacle 1 to
        S/2 − 1 sectors counter-clockwise of the goal's is between 0° and 180° from it (exclusive),
        so left; S/2 + 1 to S − 1 sectors, right; in the goal's own sector or the opposite one,
        either. The states of the other side never occur (:func:`side`), but for a zero vector
        (in sector 1 by convention, on every line) or one so short that the cross product
        underflows: the robot at the goal (the victory zone) or at an obstacle's centre (past
        contact)."""
        k = (obstacle_sector - goal_sector) % self.sectors
        if 0 < k < self.sectors // 2:
            return LEFT
        if k > self.sectors // 2:
            return RIGHT
        return 0

    def decode(self, state: int) -> tuple[int, ...]:
        """The inverse of :func:`abstract_state`: the six feature values (each from 1) of state 1..N."""
        if not 1 <= state <= self.n_states:
            raise ValueError(f"a state is a number from 1 to {self.n_states}, not {state}")
        rest = state - 1
        out = []
        for radix in reversed(self.radices):
            out.append(rest % radix + 1)
            rest //= radix
        return tuple(reversed(out))

    def encode(self, values: tuple[int, ...]) -> int:
        """:func:`abstract_state` of the six feature values (each from 1; a sixth, the side, left out is 1)."""
        s, _, r, m, q, d = self.radices
        if len(values) < 6 and self.side:
            raise ValueError(f"a state of an abstraction with the side has six feature values, not {values}")
        side_k = values[5] if len(values) > 5 else 1
        return abstract_state(values[0], values[1], values[2], values[3], values[4], s, r, m, q, side_k, d)

    def facts(self, state: int) -> tuple[tuple[str, str, str], ...]:
        """The percept facts (object, attribute, value) of a not-safe state, features in order."""
        values = self.decode(state)
        return tuple((f.object, f.attribute, f.values[v - 1])
                     for f, v in zip(self.all_features, values) if len(f.values) > 1)


def state_regions(state: int) -> tuple[int, int]:
    """Inverse of eq. 1: the (goal region, obstacle region) pair, each 1..4, of state 1..16."""
    if not 1 <= state <= N_STATES:
        raise ValueError(f"a state is a number from 1 to 16, not {state}")
    return (state - 1) // 4 + 1, (state - 1) % 4 + 1

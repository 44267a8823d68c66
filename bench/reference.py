"""Straightforward pure-Python references of the work the fast paths do, for ``make bench``.

* :func:`train_reference` — the learning process of section 3.4, one plain Python step at a time,
  written again from the paper and docs/method.md without importing qlkb: its own seeding
  (splitmix64) and xoshiro128** generator, its own geometry, regions and compass moves (from
  angles, where qlkb uses sign and slope tests), eq. 2 zones, eq. 3 reward and the escape
  task's reward as lookup tables, and eq. 4 with every learning rate ('1', a number α, '1/n'),
  both exit updates ('carry', 'end') and any ε. It draws the same random numbers in the same
  order as :func:`qlkb.learning.qlearning.train`, so it must give the identical Q-table. What it
  shares with qlkb is only what makes that comparison possible: the parameters (a
  :class:`qlkb.params.Params` is read, never called), the order in which random numbers are drawn,
  and the conventions qlkb documents (ties, rejection rules, the "carry" discount).
* :func:`evaluate_reference` — the evaluation asking SWI-Prolog at every tick of every scenario
  (qlkb's own simulator with the KB's instinctive level), i.e. ``--decisions prolog``. It is *not*
  independent of qlkb: it is the per-tick path the memoised, compiled one must reproduce.
"""

from __future__ import annotations

import math

import numpy as np

M32 = 0xFFFFFFFF
M64 = (1 << 64) - 1
S = math.sqrt(0.5)
# The compass moves in qlkb's order (a KB names them): north, then clockwise every 45°.
VECTORS = [(0.0, 1.0), (S, S), (1.0, 0.0), (S, -S), (0.0, -1.0), (-S, -S), (-1.0, 0.0), (-S, S)]
SAFE, NOT_SAFE, VICTORY, COLLISION = 0, 1, 2, 3


def seed_words(seed):
    """xoshiro128**'s four 32-bit words for ``seed``: the low and high halves of two splitmix64 outputs."""
    words = []
    x = seed
    for _ in range(2):
        x = (x + 0x9E3779B97F4A7C15) % (1 << 64)
        z = x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) % (1 << 64)
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) % (1 << 64)
        z = z ^ (z >> 31)
        words += [z % (1 << 32), z // (1 << 32)]
    return words if any(words) else [1, 0, 0, 0]


class Xoshiro128:
    def __init__(self, words):
        self.s = [int(w) for w in words]

    def next(self):
        s0, s1, s2, s3 = self.s
        rotl = lambda x, k: ((x << k) | (x >> (32 - k))) & M32  # noqa: E731
        result = (rotl((s1 * 5) & M32, 7) * 9) & M32
        t = (s1 << 9) & M32
        s2 ^= s0
        s3 ^= s1
        s1 ^= s2
        s0 ^= s3
        s2 ^= t
        s3 = rotl(s3, 11)
        self.s = [s0, s1, s2, s3]
        return result

    def uniform(self):
        """A double in [0, 1) from 53 random bits (27 + 26 of two draws)."""
        a = self.next() >> 5
        b = self.next() >> 6
        return (a * 67108864.0 + b) * (1.0 / 9007199254740992.0)

    def below(self, n):
        """An integer in [0, n) by multiply-and-shift."""
        return (self.next() * n) >> 32


def region(dx, dy):
    """R1..R4 (fig. 1): the quarter-turn the angle of (dx, dy) lies in, counter-clockwise from east,
    each half-open ([0°, 90°) is R1); the zero vector is in R1."""
    if dx == 0.0 and dy == 0.0:
        return 1
    angle = math.atan2(dy, dx)
    if angle < 0.0:
        angle += 2.0 * math.pi
    return min(int(angle // (math.pi / 2.0)), 3) + 1


def compass(dx, dy):
    """The compass move whose direction is nearest the angle of (dx, dy); the zero vector: east."""
    if dx == 0.0 and dy == 0.0:
        return 2
    bearing = math.degrees(math.atan2(dx, dy)) % 360.0   # clockwise from north
    return int(math.floor(bearing / 45.0 + 0.5)) % 8


def zone(d_rg, d_ro, p):
    """Eq. 2, its cases in order."""
    if d_rg <= p.rad_vz:
        return VICTORY
    if d_ro <= p.rad_col:
        return COLLISION
    if d_ro <= p.rad_nz:
        return NOT_SAFE
    return SAFE


# Eq. 3 as a table. The transitions the paper lists, by (zone before, zone after); a move out of
# VZ counts as one out of SZ, out of CZ as one out of NZ; every move into VZ is 4, into CZ -4
# (docs/method.md). NZ -> NZ by (d_ro fell, d_rg fell, d_ro(n+1) >= d_rg(n+1)).
EQ3 = {(SAFE, SAFE): 0.0, (SAFE, NOT_SAFE): -1.0, (NOT_SAFE, SAFE): 1.0}
EQ3_NZ = {(True, True, True): 3.0, (True, True, False): -3.0, (True, False, True): -2.0, (True, False, False): -2.0,
          (False, True, True): 2.0, (False, True, False): 2.0, (False, False, True): -1.0, (False, False, False): -1.0}
AS = {SAFE: SAFE, VICTORY: SAFE, NOT_SAFE: NOT_SAFE, COLLISION: NOT_SAFE}


def reward(z0, z1, ro0, ro1, rg0, rg1):
    if z1 in (VICTORY, COLLISION):
        return 4.0 if z1 == VICTORY else -4.0
    key = (AS[z0], z1)
    if key == (NOT_SAFE, NOT_SAFE):
        return EQ3_NZ[(ro1 < ro0, rg1 < rg0, ro1 >= rg1)]
    return EQ3[key]


def escape_reward(z0, z1, ro0, ro1, rg0, rg1):
    """The escape task (docs/method.md): out of NZ 4, into CZ -4; in NZ by how d_ro and d_rg moved."""
    if z1 in (SAFE, VICTORY, COLLISION):
        return -4.0 if z1 == COLLISION else 4.0
    if ro1 == ro0:
        return -1.0
    if ro1 < ro0:
        return -2.0
    return 2.0 if rg1 < rg0 else 1.0


def dist(ax, ay, bx, by):
    dx, dy = bx - ax, by - ay
    return math.sqrt(dx * dx + dy * dy)


def train_reference(params, episodes):
    """Q-table (16 × 8) after ``episodes`` episodes of ``params`` (any task, rate, exit update, ε)."""
    p = params
    escape = p.task == "escape"
    assert p.task in ("goto_ball", "escape") and p.exit_update in ("carry", "end") and 0.0 <= p.epsilon <= 1.0
    rate = None if p.learning_rate == "1/n" else float(p.learning_rate)
    carry = p.exit_update == "carry" and not escape
    task_reward = escape_reward if escape else reward
    g = Xoshiro128(seed_words(p.seed))
    q = [[0.0] * 8 for _ in range(16)]
    n = [[0] * 8 for _ in range(16)]
    r_, o_ = p.robot_radius, p.obstacle_radius
    L, W, step, gamma = p.field_length, p.field_width, p.step_length, p.gamma

    def place(lo, hi_x, hi_y):
        return lo + (hi_x - lo) * g.uniform(), lo + (hi_y - lo) * g.uniform()

    def sample():
        while True:
            if escape:  # the robot in the obstacle's not-safe zone, fleeing towards a random point
                gx, gy = place(r_, L - r_, W - r_)
                ox, oy = place(o_, L - o_, W - o_)
                angle = 2.0 * math.pi * g.uniform()
                d = p.rad_col + (p.rad_nz - p.rad_col) * (1.0 - g.uniform())
                rx, ry = ox + d * math.cos(angle), oy + d * math.sin(angle)
                if not (r_ <= rx <= L - r_ and r_ <= ry <= W - r_):
                    continue
            else:
                rx, ry = place(r_, L - r_, W - r_)
                gx, gy = place(r_, L - r_, W - r_)
                ox, oy = place(o_, L - o_, W - o_)
            if dist(rx, ry, gx, gy) > p.rad_vz and dist(rx, ry, ox, oy) > p.rad_col and \
                    dist(gx, gy, ox, oy) > p.rad_col + p.rad_vz:
                return rx, ry, gx, gy, ox, oy

    def observe(rx, ry, gx, gy, ox, oy):
        d_rg, d_ro = dist(rx, ry, gx, gy), dist(rx, ry, ox, oy)
        s = 4 * (region(gx - rx, gy - ry) - 1) + region(ox - rx, oy - ry) - 1
        return d_rg, d_ro, zone(d_rg, d_ro, p), s

    def update(s, a, target):
        n[s][a] += 1
        if rate is None:
            q[s][a] += (target - q[s][a]) / n[s][a]
        elif rate == 1.0:
            q[s][a] = target
        else:
            q[s][a] += rate * (target - q[s][a])

    for _ in range(episodes):
        rx, ry, gx, gy, ox, oy = sample()
        d_rg, d_ro, z, s = observe(rx, ry, gx, gy, ox, oy)
        pending = None  # [state, action, return, discount] of a move out of the not-safe zone
        steps = 0
        while z not in (VICTORY, COLLISION) and not (escape and z == SAFE) and steps < p.max_steps:
            if z == SAFE:
                a = compass(gx - rx, gy - ry)
            elif p.epsilon >= 1.0 or g.uniform() < p.epsilon:
                a = g.below(8)
            else:
                a = q[s].index(max(q[s]))  # greedy, ties to the first move
            rx = min(max(rx + step * VECTORS[a][0], r_), L - r_)
            ry = min(max(ry + step * VECTORS[a][1], r_), W - r_)
            d_rg1, d_ro1, z1, s1 = observe(rx, ry, gx, gy, ox, oy)
            r = task_reward(z, z1, d_ro, d_ro1, d_rg, d_rg1)
            if z == NOT_SAFE:
                if carry and z1 == SAFE:
                    pending = [s, a, r, gamma]
                elif z1 == NOT_SAFE:
                    update(s, a, r + gamma * max(q[s1]))
                else:  # the episode ends (VZ, CZ, or SZ for escape), or 'end': the exit's reward alone
                    update(s, a, r)
            elif pending is not None:
                # qlkb's 'carry': the return of the k safe-zone moves, then the re-entered state's
                # value discounted by gamma**k (not gamma**(k+1)); see docs/performance.md
                pending[2] += pending[3] * r
                if z1 == NOT_SAFE:
                    update(pending[0], pending[1], pending[2] + pending[3] * max(q[s1]))
                    pending = None
                elif z1 != SAFE:
                    update(pending[0], pending[1], pending[2])
                    pending = None
                else:
                    pending[3] *= gamma
            d_rg, d_ro, z, s = d_rg1, d_ro1, z1, s1
            steps += 1
    return np.array(q)


def evaluate_reference(kb_paths, counts, n_scenarios, seed, params, sim):
    """Evaluation rows with the engine asked at every tick (qlkb's ``--decisions prolog``)."""
    from qlkb.experiments.evaluate import ControllerSpec, evaluate

    specs = [ControllerSpec("kb", str(path)) for path in kb_paths]
    return evaluate(specs, counts, n_scenarios, seed, params, sim, decisions="prolog")

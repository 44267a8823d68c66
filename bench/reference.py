"""Straightforward pure-Python references of the work the fast paths do, for ``make bench``.

* :func:`train_reference` — the learning process of section 3.4 for the ``goto_ball`` task, one
  plain Python step at a time, written again from docs/method.md (its own geometry, eq. 2 zones,
  eq. 3 reward, eq. 4 update and xoshiro128** generator). It draws the same random numbers in the
  same order as :func:`qlkb.learning.qlearning.train`, so it must give the identical Q-table.
* :func:`evaluate_reference` — the evaluation asking SWI-Prolog at every tick of every scenario
  (the simulator of qlkb.reactive with the KB's instinctive level), i.e. ``--decisions prolog``.
"""

from __future__ import annotations

import math

import numpy as np

M32 = 0xFFFFFFFF
S = math.sqrt(0.5)
VECTORS = [(0.0, 1.0), (S, S), (1.0, 0.0), (S, -S), (0.0, -1.0), (-S, -S), (-1.0, 0.0), (-S, S)]
TAN = math.tan(math.pi / 8)
SAFE, NOT_SAFE, VICTORY, COLLISION = 0, 1, 2, 3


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
        a = self.next() >> 5
        b = self.next() >> 6
        return (a * 67108864.0 + b) * (1.0 / 9007199254740992.0)

    def below(self, n):
        return (self.next() * n) >> 32


def region(dx, dy):
    if dx > 0.0 and dy >= 0.0:
        return 1
    if dx <= 0.0 and dy > 0.0:
        return 2
    if dx < 0.0 and dy <= 0.0:
        return 3
    if dx >= 0.0 and dy < 0.0:
        return 4
    return 1


def compass(dx, dy):
    ax, ay = abs(dx), abs(dy)
    if ax == 0.0 and ay == 0.0:
        return 2
    if ay < TAN * ax:
        return 2 if dx > 0.0 else 6
    if ax < TAN * ay:
        return 0 if dy > 0.0 else 4
    if dx > 0.0:
        return 1 if dy > 0.0 else 3
    return 7 if dy > 0.0 else 5


def zone(d_rg, d_ro, p):
    if d_rg <= p.rad_vz:
        return VICTORY
    if d_ro <= p.rad_col:
        return COLLISION
    if d_ro <= p.rad_nz:
        return NOT_SAFE
    return SAFE


def reward(z0, z1, ro0, ro1, rg0, rg1):
    if z1 == VICTORY:
        return 4.0
    if z1 == COLLISION:
        return -4.0
    danger = z0 in (NOT_SAFE, COLLISION)
    if z1 == SAFE:
        return 1.0 if danger else 0.0
    if not danger:
        return -1.0
    if ro1 < ro0:
        if rg1 < rg0:
            return 3.0 if ro1 >= rg1 else -3.0
        return -2.0
    return 2.0 if rg1 < rg0 else -1.0


def dist(ax, ay, bx, by):
    dx, dy = bx - ax, by - ay
    return math.sqrt(dx * dx + dy * dy)


def train_reference(params, episodes):
    """Q-table (16 × 8) after ``episodes`` episodes of ``params`` (goto_ball, carry, ε = 1, 1/n)."""
    from qlkb.learning.rng import seed_state

    assert params.task == "goto_ball" and params.exit_update == "carry" and params.epsilon == 1.0
    assert params.learning_rate == "1/n"
    g = Xoshiro128(seed_state(params.seed))
    q = [[0.0] * 8 for _ in range(16)]
    n = [[0] * 8 for _ in range(16)]
    p = params
    r_, o_ = p.robot_radius, p.obstacle_radius
    L, W, step, gamma = p.field_length, p.field_width, p.step_length, p.gamma

    def place(lo, hi_x, hi_y):
        return lo + (hi_x - lo) * g.uniform(), lo + (hi_y - lo) * g.uniform()

    def observe(rx, ry, gx, gy, ox, oy):
        d_rg, d_ro = dist(rx, ry, gx, gy), dist(rx, ry, ox, oy)
        s = 4 * (region(gx - rx, gy - ry) - 1) + region(ox - rx, oy - ry) - 1
        return d_rg, d_ro, zone(d_rg, d_ro, p), s

    def update(s, a, target):
        n[s][a] += 1
        q[s][a] += (target - q[s][a]) / n[s][a]

    for _ in range(episodes):
        while True:
            rx, ry = place(r_, L - r_, W - r_)
            gx, gy = place(r_, L - r_, W - r_)
            ox, oy = place(o_, L - o_, W - o_)
            if dist(rx, ry, gx, gy) > p.rad_vz and dist(rx, ry, ox, oy) > p.rad_col and \
                    dist(gx, gy, ox, oy) > p.rad_col + p.rad_vz:
                break
        d_rg, d_ro, z, s = observe(rx, ry, gx, gy, ox, oy)
        pending = None  # [state, action, return, discount] of a move out of the not-safe zone
        steps = 0
        while z not in (VICTORY, COLLISION) and steps < p.max_steps:
            a = compass(gx - rx, gy - ry) if z == SAFE else g.below(8)
            rx = min(max(rx + step * VECTORS[a][0], r_), L - r_)
            ry = min(max(ry + step * VECTORS[a][1], r_), W - r_)
            d_rg1, d_ro1, z1, s1 = observe(rx, ry, gx, gy, ox, oy)
            r = reward(z, z1, d_ro, d_ro1, d_rg, d_rg1)
            if z == NOT_SAFE:
                if z1 == SAFE:
                    pending = [s, a, r, gamma]
                elif z1 == NOT_SAFE:
                    update(s, a, r + gamma * max(q[s1]))
                else:
                    update(s, a, r)
            elif pending is not None:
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

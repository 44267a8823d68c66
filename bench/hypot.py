"""Compiled ``py_hypot`` against Python's ``math.hypot``, bit for bit, on the field's distances.

    .venv/bin/python bench/hypot.py [--millions 30] [--seed 1]

The lockstep batches' compiled loop (qlkb.experiments.lockstep) measures the robot-goal distance
and tests the goal with :func:`qlkb.reactive.sensing.py_hypot`, a port of CPython 3.11's
``vector_norm``, where the per-tick path uses ``math.hypot``. This draws the arguments as the
episodes make them, a third each: a robot and a goal anywhere on the field (the evaluation's
6.05 x 4.05 m); a robot on the lattice of compass steps (0.05 m) from a start, to a goal; a robot
to an escape point 1 m away at any heading. Prints how many of the draws differ (in any bit) from
``math.hypot``, and, for comparison, how many numba's ``math.hypot`` (the C library's) changes.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from qlkb._jit import njit  # noqa: E402
from qlkb.learning.abstraction import ACTION_VECTORS  # noqa: E402
from qlkb.reactive.sensing import py_hypot  # noqa: E402


@njit(cache=False)
def _both(a: np.ndarray, b: np.ndarray, ours: np.ndarray, libm: np.ndarray) -> None:
    for i in range(a.shape[0]):
        ours[i] = py_hypot(a[i], b[i])
        libm[i] = math.hypot(a[i], b[i])


def draws(rng: np.random.Generator, kind: int, n: int, length: float = 6.05, width: float = 4.05,
          r: float = 0.09) -> tuple[np.ndarray, np.ndarray]:
    """n argument pairs (gx - rx, gy - ry) of one of the three kinds (see the module docstring)."""
    gx, gy = rng.uniform(r, length - r, n), rng.uniform(r, width - r, n)
    if kind == 0:
        rx, ry = rng.uniform(r, length - r, n), rng.uniform(r, width - r, n)
    elif kind == 1:
        rx, ry = rng.uniform(r, length - r, n), rng.uniform(r, width - r, n)
        for _ in range(3):  # a walk of compass steps, one coordinate step at a time as the body adds them
            k = rng.integers(0, 8, n)
            steps = rng.integers(0, 40, n)
            for _ in range(int(steps.max())):
                go = steps > 0
                rx = np.where(go, np.minimum(np.maximum(rx + 0.05 * ACTION_VECTORS[k, 0], r), length - r), rx)
                ry = np.where(go, np.minimum(np.maximum(ry + 0.05 * ACTION_VECTORS[k, 1], r), width - r), ry)
                steps -= 1
    else:
        rx, ry = rng.uniform(r, length - r, n), rng.uniform(r, width - r, n)
        angle = rng.uniform(-math.pi, math.pi, n)
        gx, gy = rx + 1.0 * np.cos(angle), ry + 1.0 * np.sin(angle)
    return gx - rx, gy - ry


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--millions", type=int, default=30, help="draws in all, in millions")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    differ = libm_differ = total = 0
    t0 = time.perf_counter()
    for block in range(args.millions):
        a, b = draws(rng, block % 3, 1_000_000)
        ours, libm = np.empty_like(a), np.empty_like(a)
        _both(a, b, ours, libm)
        python = np.fromiter(map(math.hypot, a.tolist(), b.tolist()), dtype=np.float64, count=len(a))
        differ += int((ours.view(np.int64) != python.view(np.int64)).sum())
        libm_differ += int((libm.view(np.int64) != python.view(np.int64)).sum())
        total += len(a)
    print(f"{total:,} draws in {time.perf_counter() - t0:.1f} s: py_hypot differs from math.hypot in {differ:,}; "
          f"the C library's hypot (numba's math.hypot) in {libm_differ:,}")
    if differ:
        raise SystemExit(1)


if __name__ == "__main__":
    main()

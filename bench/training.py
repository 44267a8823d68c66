"""Training speed in process: 500,000 episodes of the paper's 16-state task (target: at most 1 s,
issue 12), and, for comparison, a few larger abstractions with several (moving) obstacles.

    .venv/bin/python bench/training.py [--episodes N]

Each abstraction is timed after a compiling run, the best of three runs; the figures are
printed, never asserted (timings depend on the machine and its load).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # this checkout's qlkb

from qlkb.learning.qlearning import train  # noqa: E402
from qlkb.params import Params  # noqa: E402

TARGET_S = 1.0  # 500,000 episodes of the paper's task
REPEATS = 3

ABSTRACTIONS = (
    ("paper: 4 sectors", {}),
    ("8 sectors", {"sectors": 8}),
    ("8 sectors, 2 rings, motion; 4 obstacles, 2 moving",
     {"sectors": 8, "rings": 2, "motion": True, "train_obstacles": 4, "train_moving": 2}),
    ("4 sectors, 2 rings, motion, second obstacle; 6 obstacles, 3 moving",
     {"rings": 2, "motion": True, "second_obstacle": True, "train_obstacles": 6, "train_moving": 3}),
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=500_000)
    args = ap.parse_args()
    print(f"{'abstraction':<70} {'states':>6} {'seconds':>8} {'least visits':>12} {'never':>6}")
    for label, changes in ABSTRACTIONS:
        p = Params(episodes=args.episodes, **changes)
        train(p.replace(episodes=100))  # compile
        times = []
        for _ in range(REPEATS):  # the best of a few runs: the machine is shared
            t0 = time.perf_counter()
            (result,) = train(p)
            times.append(time.perf_counter() - t0)
        seconds = min(times)
        _, least = result.least_visited()
        never = int((result.state_visits() == 0).sum())
        print(f"{label:<70} {result.q.shape[0]:>6} {seconds:>8.3f} {least:>12} {never:>6}")
    print(f"target: the paper's task at {500_000:,} episodes in at most {TARGET_S:g} s")


if __name__ == "__main__":
    main()

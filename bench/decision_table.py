"""The memoised fast path's decision table of each shipped KB of another abstraction: its size
(4 zones x N states x 8 directions) and the time to build it from the engine (printed, never asserted).

    .venv/bin/python bench/decision_table.py [KB ...]      # default: kbs/abstractions/*.pl

Each table is built twice (the first load of a KB compiles its index); the second build is the
figure. With a list of the paper's 16-state KBs it times their 512-percept table instead.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # this checkout's qlkb

from qlkb.api import load_kb  # noqa: E402
from qlkb.experiments.fast import abstraction_table, decision_table  # noqa: E402
from qlkb.learning.abstraction import Abstraction  # noqa: E402
from qlkb.params import Params  # noqa: E402


def main(argv: list[str]) -> int:
    paths = argv or sorted(str(p.relative_to(ROOT)) for p in (ROOT / "kbs" / "abstractions").glob("*.pl"))
    print(f"{'KB':55s} {'states':>7s} {'rules':>6s} {'percepts':>9s} {'build (s)':>10s}")
    for path in paths:
        kb = load_kb(path)
        a = Abstraction.of(Params.from_meta(kb.meta))
        build = decision_table if a.n_states == 16 and not kb.meta.get("states") else abstraction_table
        seconds = []
        for _ in range(2):
            start = time.perf_counter()
            build(kb.name) if build is decision_table else build(kb)
            seconds.append(time.perf_counter() - start)
        print(f"{path:55s} {a.n_states:7,d} {len(kb.rules):6,d} {4 * a.n_states * 8:9,d} {seconds[-1]:10.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

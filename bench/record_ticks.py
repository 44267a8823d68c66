"""Record a lockstep run of the agent's cognitive level, for ``swipl bench/replay_ticks.pl``.

    .venv/bin/python bench/record_ticks.py [--agents 256] [--scenarios 1024] [--obstacles 3-9] [--out out/ticks.txt]
    swipl bench/replay_ticks.pl out/ticks.txt

Runs what ``bench/batch.py`` runs (goto_ball_500000 with the escape KB, the evaluation's random
scenarios, seed 1, ``--agents`` episodes at once in lockstep) with bench/record_ticks.pl loaded,
which notes every mission start, goal report, mission end and ``batch:tick_all/4`` call with its
inputs, and writes them to ``--out``. Replaying the file in plain swipl times the cognitive tick
without Python (CPU and inferences an agent-tick) and hashes every command it gives: after an
edit of prolog/cognitive.pl, the same hash means the same decisions on the recorded run.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from qlkb.experiments.batch import agent_pool, run_lockstep  # noqa: E402
from qlkb.experiments.evaluate import Grid  # noqa: E402
from qlkb.instinctive.engine import engine  # noqa: E402
from qlkb.params import Params, SimParams  # noqa: E402

KB = ROOT / "kbs" / "goto_ball_500000.pl"
ESCAPE = ROOT / "kbs" / "escape_500000.pl"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agents", type=int, default=256, help="episodes in flight at once (the batch)")
    ap.add_argument("--scenarios", type=int, default=1024, help="episodes in all, spread over the obstacle counts")
    ap.add_argument("--obstacles", default="3-9")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "ticks.txt")
    args = ap.parse_args()
    lo, _, hi = args.obstacles.partition("-")
    counts = list(range(int(lo), int(hi or lo) + 1))
    p, sim = Params(), SimParams()
    per = -(-args.scenarios // len(counts))
    scenarios = [s for n in counts for s, _ in Grid(n, 1, 0.5).scenarios(0, per, p, sim)][:args.scenarios]
    agents = agent_pool(str(KB), str(ESCAPE), args.agents)
    e = engine()
    e._call("user", "use_module", [str(ROOT / "bench" / "record_ticks.pl")], 0)
    e._call("user", "record_on", [], 0)
    run_lockstep(agents, scenarios, p, sim, lambda i, r: None)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    part = args.out.with_name(args.out.name + ".part")
    kbs = [("-", kb.name, str(kb.path)) for kb in (agents[0].kb, agents[0].escape_kb)]
    e._call("user", "record_dump", [str(part), kbs], 0)
    part.replace(args.out)
    print(f"{len(scenarios)} episodes recorded in {args.out}; replay: swipl bench/replay_ticks.pl {args.out}")


if __name__ == "__main__":
    main()

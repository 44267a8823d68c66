"""The cognitive level in lockstep batches: where an agent-tick's time goes (``make bench``).

    .venv/bin/python bench/batch.py [--agents 256] [--scenarios 512] [--obstacles 3-9]

Runs the agent (goto_ball_500000 with the escape KB) on the evaluation's random scenarios
(seed 1), ``--agents`` episodes at once in lockstep (qlkb.experiments.batch: one call into
Prolog per tick for the whole batch, ``batch:tick_all_timed/5``; the batch's worlds stepped by
the compiled loop of qlkb.experiments.lockstep), and prints per agent-tick the CPU time of the
ticks inside Prolog, the CPU time of the call (the crossing: building the terms in compiled code,
reading the answers back), of sensing and laying out the percepts and situations, of executing
and stepping the worlds, of the episodes joining (their missions started in Prolog), and what is
left (the loop's Python); with the process's CPU time (user + sys) and its peak memory.
``--compare N`` checks instead that batched and per-tick runs give identical rows and records.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from qlkb.experiments.batch import agent_pool, run_lockstep  # noqa: E402
from qlkb.experiments.evaluate import Grid  # noqa: E402
from qlkb.instinctive.batchcall import warm_up_lockstep  # noqa: E402
from qlkb.instinctive.engine import GC_STACK_FACTOR, engine  # noqa: E402
from qlkb.params import Params, SimParams  # noqa: E402

KB = str(ROOT / "kbs" / "goto_ball_500000.pl")
ESCAPE = str(ROOT / "kbs" / "escape_500000.pl")


def compare(per_count: int) -> None:
    """The agent's rows and per-scenario records on ``per_count`` scenarios per obstacle count
    (3-9, seed 1, the 500,000-episode KB with the escape KB), per tick (``--decisions prolog``)
    and in lockstep batches (``--decisions batch``): identical or an AssertionError; both timed."""
    from qlkb.experiments.evaluate import ControllerSpec, evaluate

    p, sim = Params(), SimParams()
    spec = [ControllerSpec("agent", KB, ESCAPE)]
    out = {}
    for mode in ("prolog", "batch"):
        print(f"compare: {7 * per_count} agent episodes with --decisions {mode} ...", file=sys.stderr, flush=True)
        records: list[dict] = []
        t0, c0 = time.perf_counter(), os.times()
        rows = evaluate(spec, list(range(3, 10)), per_count, 1, p, sim, decisions=mode, on_records=records.extend)
        wall, c1 = time.perf_counter() - t0, os.times()
        out[mode] = (rows, records)
        print(f"--decisions {mode:<6}: {len(records)} episodes in {wall:.2f} s wall, "
              f"{(c1.user - c0.user) + (c1.system - c0.system):.2f} s CPU (user+sys)")
    assert out["batch"] == out["prolog"], "batched and per-tick decisions disagree"
    print(f"rows and {len(out['batch'][1])} per-scenario records identical")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agents", type=int, default=256, help="episodes in flight at once (the batch)")
    ap.add_argument("--scenarios", type=int, default=512, help="episodes in all, spread over the obstacle counts")
    ap.add_argument("--obstacles", default="3-9")
    ap.add_argument("--gc-factor", type=int, default=GC_STACK_FACTOR, metavar="F",
                    help="collect Prolog's global stack at F times its size after the last collection "
                         f"(the engine's GC_STACK_FACTOR, {GC_STACK_FACTOR}; SWI-Prolog's own default is 3)")
    ap.add_argument("--compare", type=int, metavar="N",
                    help="instead: N scenarios per obstacle count 3-9 per tick and batched; identical rows and "
                         "records, and the time of each")
    args = ap.parse_args()
    if args.gc_factor < 1:
        ap.error("--gc-factor must be at least 1")
    engine()._pl.call("system", "set_prolog_stack", ["global", ("factor", args.gc_factor)], 0)
    if args.compare:
        compare(args.compare)
        return
    lo, _, hi = args.obstacles.partition("-")
    counts = list(range(int(lo), int(hi or lo) + 1))
    p, sim = Params(), SimParams()
    per = -(-args.scenarios // len(counts))
    scenarios = [s for n in counts for s, _ in Grid(n, 1, 0.5).scenarios(0, per, p, sim)][:args.scenarios]
    agents = agent_pool(KB, ESCAPE, args.agents)
    engine().warm_up_batches()  # the compiled builders and readers (loaded from the cache, or compiled)
    warm_up_lockstep(engine()._pl)
    run_lockstep(agents[:8], scenarios[:8], p, sim, lambda i, r: None)  # warm up (KBs loaded, code paths run)
    print(f"batch: {len(scenarios)} agent episodes, {args.agents} at once ...", file=sys.stderr, flush=True)
    timing: dict[str, float] = {}
    outcomes: dict[str, int] = {}

    def done(i, run):
        outcomes[run.outcome] = outcomes.get(run.outcome, 0) + 1

    gc0 = _collections()
    t0, c0 = time.perf_counter(), os.times()
    calls = run_lockstep(agents, scenarios, p, sim, done, timing=timing)
    wall, c1 = time.perf_counter() - t0, os.times()
    gc1 = _collections()
    cpu = (c1.user - c0.user) + (c1.system - c0.system)
    n = timing["agent_ticks"]
    print(f"{len(scenarios)} episodes, {n:,} agent-ticks in {calls:,} calls of {n / calls:.0f} agents on average; "
          f"{wall:.2f} s wall, {cpu:.2f} s CPU (user+sys); outcomes {dict(sorted(outcomes.items()))}")
    print(f"{'per agent-tick':<52} {'us':>8}")
    rows = [("ticks inside Prolog (CPU, batch:tick_all_timed/5)", timing["prolog"]),
            ("the call, crossing included (CPU)", timing["call"]),
            ("  of which the crossing (call - inside Prolog)", timing["call"] - timing["prolog"]),
            ("    building the terms (compiled)", timing.get("build", 0.0)),
            ("    reading the answers", timing.get("read", 0.0)),
            ("sensing, percepts and situations (CPU, compiled)", timing["prepare"]),
            ("executing and stepping the worlds (CPU, compiled)", timing["apply"]),
            ("episodes joining (mission start) (CPU)", timing["start"]),
            ("  of which start_mission/3 (the call, Prolog)", timing.get("mission", 0.0)),
            ("outside the parts above", cpu - timing["call"] - timing["prepare"] - timing["apply"]
             - timing["start"]),
            ("all (CPU, user+sys of the process)", cpu)]
    for name, seconds in rows[:1]:
        print(f"{name:<52} {1e6 * seconds / n:>8.1f}")
    full = timing.get("agent_ticks_full", 0)
    if full:  # the calls before the last episodes drain the batch
        print(f"{f'  in the calls of all {args.agents} agents ({full:,} agent-ticks)':<52} "
              f"{1e6 * timing['prolog_full'] / full:>8.1f}")
    for name, seconds in rows[1:]:
        print(f"{name:<52} {1e6 * seconds / n:>8.1f}")
    print(f"peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
    print(f"Prolog's garbage collections during the run: {gc1[0] - gc0[0]} (global stack factor "
          f"{args.gc_factor}), {gc1[1] - gc0[1]} ms, {(gc1[2] - gc0[2]) / 1e6:.0f} MB collected")


def _collections() -> tuple[int, int, int]:
    """SWI-Prolog's count of global stack collections, their time (ms) and the bytes they freed."""
    (stats,) = engine()._pl.call("system", "statistics", ["garbage_collection"], 1)
    count, freed, ms = stats[:3]
    return int(count), int(ms), int(freed)


if __name__ == "__main__":
    main()

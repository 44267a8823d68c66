"""qlkb's benchmark (``make bench``): every speed figure, its target, and the pure-Python reference.

    .venv/bin/python bench/run.py [--quick]

Before it prints a speed it checks that the fast path computes what the reference computes:
* training: the compiled learner and bench/reference.py's plain-Python learner draw the same
  random numbers in the same order, so their Q-tables must be identical (checked on
  ``REF_EPISODES`` episodes), and two runs with one seed must give the same bytes;
* evaluation: the memoised fast path and the engine asked at every tick must give identical
  result rows (checked on a subset of the grid), and 1 and 2 worker processes identical tables.

The reference timings are measured on a part of the work and scaled linearly to the whole (the
work per episode does not change with the episode count); the table says so.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402
from reference import evaluate_reference, train_reference  # noqa: E402

from qlkb.experiments.evaluate import ControllerSpec, evaluate  # noqa: E402
from qlkb.knowledge.kbfile import write_atomically  # noqa: E402
from qlkb.learning.qlearning import train  # noqa: E402
from qlkb.params import Params, SimParams  # noqa: E402

KBS = sorted((ROOT / "kbs").glob("goto_ball_*.pl"), key=lambda p: int(p.stem.split("_")[-1]))
COUNTS = list(range(3, 10))
SCENARIOS = 500


def machine() -> str:
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, {platform.system()}"


def say(what: str) -> None:
    """What the bench is measuring now (stderr, at once: the table comes at the end)."""
    print(f"bench: {what} ...", file=sys.stderr, flush=True)


def timed(f, *args, **kw):
    t0 = time.perf_counter()
    out = f(*args, **kw)
    return out, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description="qlkb benchmark")
    ap.add_argument("--quick", action="store_true", help="smaller reference runs (for a first look)")
    args = ap.parse_args()
    ref_episodes = 5_000 if args.quick else 20_000
    ref_scenarios = 10 if args.quick else 40
    rows = []  # (figure, value, unit, target, reference value, note)
    p, sim = Params(), SimParams()

    # -- training ------------------------------------------------------------------------------
    say(f"training: compiling, then the reference learner on {ref_episodes:,} episodes, then 500,000 episodes twice")
    train(p.replace(episodes=1000))  # compile (numba caches it on disk after the first run)
    fast_ref, _ = timed(train, p.replace(episodes=ref_episodes))
    q_ref, t_ref = timed(train_reference, p.replace(episodes=ref_episodes), ref_episodes)
    assert np.array_equal(q_ref, fast_ref[0].q), "the fast learner and the reference disagree"
    (a,), t_train = timed(train, p)
    (b,), _ = timed(train, p)
    assert a.q.tobytes() == b.q.tobytes() and np.array_equal(a.visits, b.visits), "same seed, other bytes"
    rows.append(("training, 500,000 episodes", t_train, "s", 1.0, t_ref * p.episodes / ref_episodes,
                 f"reference: {ref_episodes:,} episodes x {p.episodes // ref_episodes}; Q-tables identical"))

    # -- evaluation -----------------------------------------------------------------------------
    say(f"evaluation grid: memoised against Prolog every tick on {2 * len(COUNTS) * ref_scenarios} episodes, "
        "then the whole grid with 1 and 2 workers")
    specs = [ControllerSpec("kb", str(k)) for k in KBS]
    evaluate(specs[:1], [3], 5, 1, p, sim)  # compile
    subset = dict(obstacle_counts=COUNTS, n_scenarios=ref_scenarios, seed=1, params=p, sim=sim)
    memo_rows = evaluate(specs[:2], **subset)
    prolog_rows, t_prolog_subset = timed(evaluate_reference, [s.kb for s in specs[:2]], COUNTS, ref_scenarios, 1,
                                         p, sim)
    assert memo_rows == prolog_rows, "memoised and per-tick decisions disagree"
    grid_episodes = len(specs) * len(COUNTS) * SCENARIOS
    per_episode_prolog = t_prolog_subset / (2 * len(COUNTS) * ref_scenarios)
    one, t_grid = timed(evaluate, specs, COUNTS, SCENARIOS, 1, p, sim)
    rows.append(("evaluation grid, decisions memoised", t_grid, "s", 10.0, per_episode_prolog * grid_episodes,
                 f"6 KBs x 3-9 obstacles x {SCENARIOS}; reference: Prolog every tick, "
                 f"{2 * len(COUNTS) * ref_scenarios} episodes scaled; rows identical"))
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        two, t_two = timed(evaluate, specs, COUNTS, SCENARIOS, 1, p, sim, executor=pool)
    assert one == two, "1 and 2 workers disagree"
    rows.append(("evaluation grid, 2 workers (spawn)", t_two, "s", 10.0, None,
                 "includes starting 2 processes, each with its own SWI-Prolog; tables identical to 1 worker"))
    rows.append(("evaluation grid, Prolog at every tick", per_episode_prolog * grid_episodes, "s", None, None,
                 f"scaled from {2 * len(COUNTS) * ref_scenarios} episodes"))
    say(f"the agent with its cognitive level on {len(COUNTS) * ref_scenarios} episodes, per tick and in batches")
    agent_spec = [ControllerSpec("agent", str(KBS[-1]), str(ROOT / "kbs" / "escape_500000.pl"))]
    per_tick, t_agent = timed(evaluate, agent_spec, COUNTS, ref_scenarios, 1, p, sim, decisions="prolog")
    batched, t_batch = timed(evaluate, agent_spec, COUNTS, ref_scenarios, 1, p, sim, decisions="batch")
    assert per_tick == batched, "the agent's batched and per-tick rows disagree"
    rows.append(("evaluation grid, agent, Prolog per tick", t_agent / (len(COUNTS) * ref_scenarios)
                 * grid_episodes, "s", None, None,
                 f"meta-rules each tick (not memoisable); scaled from {len(COUNTS) * ref_scenarios} episodes"))
    rows.append(("evaluation grid, agent, lockstep batches", t_batch / (len(COUNTS) * ref_scenarios)
                 * grid_episodes, "s", 40.0, t_agent / (len(COUNTS) * ref_scenarios) * grid_episodes,
                 f"one Prolog call per tick per chunk; scaled from {len(COUNTS) * ref_scenarios} episodes; "
                 "rows identical to per tick"))

    # -- decision latency -----------------------------------------------------------------------
    say("decide/5 through pyswip, 20,000 calls")
    from qlkb.instinctive.engine import Percept, engine

    e = engine()
    name = e.load_kb(KBS[-1]).name
    percepts = [Percept(z, t, o, d) for z in ("safe", "not_safe", "victory", "collision")
                for t in ("r1", "r2", "r3", "r4") for o in ("r1", "r2", "r3", "r4")
                for d in ("north", "east", "south", "west")]
    times = []
    for i in range(20_000):
        t0 = time.perf_counter()
        e.decide(name, percepts[i % len(percepts)])
        times.append(time.perf_counter() - t0)
    rows.append(("decision through pyswip, p50", 1e6 * float(np.percentile(times, 50)), "us", None, None,
                 "decide/5 in process, C interface, no Prolog text"))
    rows.append(("decision through pyswip, p99", 1e6 * float(np.percentile(times, 99)), "us", None, None, ""))

    # -- memory -----------------------------------------------------------------------------------
    say("peak memory of qlkb evaluate on the whole memoised grid, in a process of its own")
    cmd = [sys.executable, "-m", "qlkb.cli", "evaluate", "--kbs", *map(str, KBS), "--controllers", "kb",
           "--baselines", "greedy", "--scenarios", str(SCENARIOS), "--obstacles", "3-9"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    assert proc.returncode == 0, "qlkb evaluate failed"
    peak_mb = usage.ru_maxrss / 1024
    rows.append(("peak memory of the whole evaluation", peak_mb, "MB", 300.0, None,
                 "qlkb evaluate, 6 KBs + greedy, in a process of its own (max RSS)"))

    print(f"qlkb benchmark on {machine()}")
    head = f"{'figure':<46} {'value':>10} {'target':>9} {'/target':>8} {'reference':>11} {'speed-up':>9}  note"
    print(head)
    print("-" * len(head))
    for figure, value, unit, target, reference, note in rows:
        tgt = f"{target:g} {unit}" if target else "-"
        ratio = f"{value / target:.2f}" if target else "-"
        ref = f"{reference:,.1f} {unit}" if reference else "-"
        speed = f"{reference / value:,.0f}x" if reference else "-"
        print(f"{figure:<46} {value:>7.2f} {unit:<2} {tgt:>9} {ratio:>8} {ref:>11} {speed:>9}  {note}")
    out = ROOT / "out" / "bench.json"
    write_atomically(out, json.dumps({"machine": machine(), "rows": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()

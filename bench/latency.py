"""Decision latency: one decision in process (pyswip / C interface) and over loopback UDP.

    .venv/bin/python bench/latency.py [--decisions N]

Prints decisions per second and the p50 / p99 of one decision for:
  * instinctive decide/5 in process (the KB alone),
  * a cognitive tick in process (meta-rules + decide, the KB agent),
  * a round trip to `qlkb serve` over loopback UDP (sense + cognitive tick + JSON both ways).
The percepts are those of a real episode (8 obstacles, 4 moving), replayed in a loop.
"""

from __future__ import annotations

import argparse
import json
import re
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from qlkb.cognitive.agent import KBAgent  # noqa: E402
from qlkb.instinctive.engine import Percept, engine  # noqa: E402
from qlkb.params import Params, SimParams  # noqa: E402
from qlkb.reactive.simulator import run_episode  # noqa: E402
from qlkb.reactive.world import random_scenario  # noqa: E402
from qlkb.remote.client import RemoteController  # noqa: E402
from qlkb.remote.protocol import encode, stats_message  # noqa: E402

KB = ROOT / "kbs" / "goto_ball_500000.pl"
ESCAPE = ROOT / "kbs" / "escape_500000.pl"


class Recorder:
    """Wraps a controller and keeps every View it is given."""

    def __init__(self, inner):
        self.inner, self.name, self.views = inner, "recorder", []

    def reset(self, *a):
        self.inner.reset(*a)

    def act(self, view):
        self.views.append(view)
        return self.inner.act(view)


def row(name: str, seconds: list[float]) -> str:
    s = np.array(seconds)
    return (f"{name:<34} {len(s) / s.sum():>12,.0f} {1e6 * np.percentile(s, 50):>10.1f} "
            f"{1e6 * np.percentile(s, 99):>10.1f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--decisions", type=int, default=20000)
    args = ap.parse_args()
    e = engine()
    kb, escape = e.load_kb(KB), e.load_kb(ESCAPE)
    p, sim = Params.from_meta(kb.meta), SimParams()
    recorder = Recorder(KBAgent(kb, escape))
    scenario = random_scenario(8, 4, 28, p, sim)
    run_episode(scenario, recorder, p, sim)
    views = recorder.views
    percepts = [Percept(*v.sensed.facts()) for v in views]

    print(f"latency: decide/5 in process, {args.decisions} calls ...", file=sys.stderr, flush=True)
    times = []
    for i in range(args.decisions):
        t0 = time.perf_counter()
        e.decide(kb.name, percepts[i % len(percepts)])
        times.append(time.perf_counter() - t0)
    lines = [row("decide/5 in process", times)]

    print(f"latency: the cognitive tick in process, {args.decisions} ticks ...", file=sys.stderr, flush=True)
    agent = KBAgent(kb, escape)
    times, cpu = [], []
    for i in range(args.decisions):
        if i % len(views) == 0:
            agent.reset(scenario, p, sim)
        t0, c0 = time.perf_counter(), time.thread_time()
        agent.act(views[i % len(views)])
        cpu.append(time.thread_time() - c0)
        times.append(time.perf_counter() - t0)
    lines.append(row("cognitive tick in process", times))
    # The same ticks' CPU time (this thread, Prolog included): what a loaded machine does not inflate.
    lines.append(row("  the same, CPU time (thread_time)", cpu))

    print(f"latency: {args.decisions} round trips to qlkb serve over loopback UDP ...", file=sys.stderr, flush=True)
    server = subprocess.Popen([sys.executable, "-m", "qlkb.cli", "serve", "--kb", str(KB), "--escape-kb",
                               str(ESCAPE), "--port", "0"], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        port = int(re.search(r":(\d+)$", server.stdout.readline().strip()).group(1))
        client = RemoteController("127.0.0.1", port, client_id="bench")
        client.reset(scenario, p, sim)
        for i in range(min(200, args.decisions)):  # warm up
            client.act(views[i % len(views)])
        client.round_trips = []
        for i in range(args.decisions):
            client.act(views[i % len(views)])
        lines.append(row("round trip over loopback UDP", client.round_trips))
        client.close()
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(5)
            s.sendto(encode(stats_message(1)), ("127.0.0.1", port))
            stats = json.loads(s.recvfrom(9000)[0])["stats"]
    finally:
        server.terminate()
        server.wait(timeout=20)
    print(f"{'':<34} {'decisions/s':>12} {'p50 (us)':>10} {'p99 (us)':>10}")
    print("\n".join(lines))
    print(f"({args.decisions} decisions each; server counted {stats.get('decisions', 0)} decisions, "
          f"{stats.get('duplicates', 0)} repeated requests)")


if __name__ == "__main__":
    main()

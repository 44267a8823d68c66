"""Soak: `qlkb serve` under mixed good and bad traffic for some minutes, on loopback only.

    .venv/bin/python bench/soak.py [--minutes 10] [--ids 100000]

A good client (the simulator's RemoteController) runs episode after episode. Between its ticks
the same process sends hostile traffic to the server: malformed requests, datagrams that are no
request (deep nesting, garbage, other servers' replies), percepts spoofing a huge sequence
number, hello floods, and a stream of distinct client ids (each a new address, a handshake and a
decided percept) so that ``--ids`` of them are seen over the run. Every ``--every`` seconds it
prints the server's RSS (from /proc/PID/status) and its drift from the first sample after
warm-up, the decisions served and the good client's faults; at the end a summary. It stops by
itself after ``--minutes`` (every loop is bounded).
"""

from __future__ import annotations

import argparse
import json
import random
import re
import secrets
import socket
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from qlkb.params import Params, SimParams  # noqa: E402
from qlkb.reactive.simulator import run_episode  # noqa: E402
from qlkb.reactive.world import random_scenario  # noqa: E402
from qlkb.remote import protocol as pr  # noqa: E402
from qlkb.remote.client import RemoteController  # noqa: E402

KB = ROOT / "kbs" / "goto_ball_500000.pl"
ESCAPE = ROOT / "kbs" / "escape_500000.pl"
HOST = "127.0.0.1"


def rss_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+) kB", f.read()).group(1)) / 1024


def bad_datagrams(rng: random.Random) -> list[bytes]:
    token = "0" * 32
    base = {"v": 1, "type": "percept", "seq": 5, "token": token, "t": 0.5, "goal": 0,
            "robot": {"x": 1.0, "y": 2.0}, "target": {"x": 5.0, "y": 2.0}, "obstacles": []}
    return [
        b"[" * 1000, b'{"a":' * 2000, b"x" * 9000, rng.randbytes(rng.randrange(300)), b"",
        json.dumps({**base, "v": True}).encode(), json.dumps({**base, "v": 1.0}).encode(),
        json.dumps({**base, "robot": {"x": "1", "y": 2}}).encode(),
        json.dumps({**base, "obstacles": [{"x": 1, "y": 1, "r": 0.1}] * 65}).encode(),
        json.dumps({**base, "seq": pr.MAX_SEQ, "token": secrets.token_hex(16)}).encode(),
        b'{"v":1,"type":"percept","type":"stats","seq":1}',
        b'{"v":1,"type":"error","seq":1,"code":"bad_request","error":"loop?"}',
        b'{"v":1,"type":"decision","seq":1,"action":"west"}',
        json.dumps({"v": 1, "type": "stats", "seq": 1}).encode(),
        pr.encode({**pr.stats_message(1), "clients": 1}),
    ]


class Soak(RemoteController):
    """The good client; between its ticks it sends the hostile traffic."""

    def __init__(self, port: int, bad_per_tick: int, ids_per_tick: int, seed: int):
        super().__init__(HOST, port, client_id="soak_good")
        self.port, self.bad_per_tick, self.ids_per_tick = port, bad_per_tick, ids_per_tick
        self.rng = random.Random(seed)
        self.evil = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.bad_sent = self.ids_seen = self.id_failures = 0
        self.ids_target = 0
        self.all_faults = 0

    def act(self, view):
        for data in self.rng.sample(bad_datagrams(self.rng), k=min(self.bad_per_tick, 15)):
            self.evil.sendto(data, (HOST, self.port))
            self.bad_sent += 1
        for _ in range(self.ids_per_tick):
            if self.ids_seen < self.ids_target:
                self._distinct_id()
        cmd = super().act(view)
        if cmd.mode == "watchdog":
            self.all_faults += 1
        return cmd

    def _distinct_id(self) -> None:
        """A new run: a new address, a handshake and one decided percept."""
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(2.0)
            nonce = secrets.token_hex(16)
            try:
                s.sendto(pr.encode(pr.hello_message(1, f"id_{self.ids_seen}", nonce)), (HOST, self.port))
                welcome = json.loads(s.recvfrom(9000)[0])
                doc = {"v": 1, "type": "percept", "seq": 0, "token": welcome["token"], "t": 0.0, "goal": 0,
                       "robot": {"x": 1.0 + self.rng.random(), "y": 2.0}, "target": {"x": 5.0, "y": 2.0},
                       "obstacles": [{"x": 3.0, "y": 2.0, "r": 0.09}]}
                s.sendto(pr.encode(doc), (HOST, self.port))
                if json.loads(s.recvfrom(9000)[0])["type"] != "decision":
                    self.id_failures += 1
            except (OSError, KeyError, ValueError):
                self.id_failures += 1
        self.ids_seen += 1


def stats(port: int) -> dict:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(5)
        s.sendto(pr.encode(pr.stats_message(1)), (HOST, port))
        return json.loads(s.recvfrom(9000)[0])["stats"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=10.0, help="how long to run (default 10)")
    ap.add_argument("--ids", type=int, default=100_000, help="distinct client ids to send over the run")
    ap.add_argument("--every", type=float, default=30.0, help="seconds between progress lines")
    ap.add_argument("--bad-per-tick", type=int, default=10, help="hostile datagrams between two good ticks")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    if not 0 < args.minutes <= 24 * 60:
        ap.error("--minutes must be in (0, 1440]")
    p, sim = Params(), SimParams()
    server = subprocess.Popen([sys.executable, "-m", "qlkb.cli", "serve", "--kb", str(KB), "--escape-kb",
                               str(ESCAPE), "--host", HOST, "--port", "0"], stdout=subprocess.PIPE, text=True,
                              cwd=ROOT)
    try:
        port = int(re.search(r":(\d+)$", server.stdout.readline().strip()).group(1))
        print(f"soak: qlkb serve (pid {server.pid}) on udp://{HOST}:{port} for {args.minutes:g} min: a good client's "
              f"episodes, {args.bad_per_tick} hostile datagrams per tick, {args.ids:,} distinct client ids", flush=True)
        client = Soak(port, args.bad_per_tick, ids_per_tick=4, seed=args.seed)
        start = time.monotonic()
        end = start + 60 * args.minutes
        warm = start + min(30.0, 6 * args.minutes)
        base = None
        samples = []
        next_print = start + args.every
        episodes = outcomes = 0
        seed = 0
        while time.monotonic() < end:
            elapsed = time.monotonic() - start
            client.ids_target = int(args.ids * min(1.0, elapsed / (end - start) * 1.05))
            seed += 1
            ep = run_episode(random_scenario(8, 4, seed, p, sim), client, p, sim.replace(max_time=30.0))
            episodes += 1
            outcomes += ep.outcome == "success"
            now = time.monotonic()
            if base is None and now >= warm:
                base = rss_mb(server.pid)
                print(f"  warm-up done at {now - start:.0f} s: RSS {base:.1f} MB (the baseline)", flush=True)
            if now >= next_print or now >= end:
                rss = rss_mb(server.pid)
                samples.append(rss)
                st = stats(port)
                drift = f"{rss - base:+.1f} MB" if base is not None else "(warming up)"
                print(f"  {now - start:5.0f} s  RSS {rss:6.1f} MB {drift:>12}  decisions {st.get('decisions', 0):>8,}"
                      f"  ids {client.ids_seen:>7,}  hostile {client.bad_sent:>8,}  good-client faults "
                      f"{client.all_faults}", flush=True)
                next_print = now + args.every
        while client.ids_seen < args.ids and time.monotonic() < end + 60 * args.minutes:  # bounded catch-up
            client._distinct_id()
        final = rss_mb(server.pid)
        st = stats(port)
        client.close()
        client.evil.close()
    finally:
        server.terminate()
        server.wait(timeout=30)
    base = base if base is not None else final
    print(f"soak summary after {time.monotonic() - start:.0f} s:")
    print(f"  server RSS: baseline {base:.1f} MB, final {final:.1f} MB, drift {final - base:+.1f} MB "
          f"(max over samples {max(samples + [final]) - base:+.1f} MB)")
    print(f"  decisions served: {st.get('decisions', 0):,} (good client: {episodes} episodes, {outcomes} successes, "
          f"{client.all_faults} faults, {client.invalid} invalid and {client.foreign} foreign replies)")
    print(f"  distinct client ids: {client.ids_seen:,} ({client.id_failures} not decided); "
          f"hostile datagrams: {client.bad_sent:,}")
    print("  server counters: " + ", ".join(f"{k} {v:,}" for k, v in sorted(st.items())))


if __name__ == "__main__":
    main()

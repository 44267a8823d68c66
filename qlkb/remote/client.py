"""The reactive level as a UDP client of ``qlkb serve`` (``qlkb simulate --remote HOST:PORT``).

Each tick the controller sends the percept (robot, target, obstacles with positions and
velocities) with a new sequence number and waits for the decision carrying that number; replies
with another number (stale or duplicated) are ignored. Within a tick it sends again after
``reply_timeout`` seconds, up to ``attempts`` times.

The **watchdog**: with no valid decision this tick, the robot goes on with its last decision
for at most ``watchdog_ticks`` ticks (default 2), then stops and holds; every tick without a
decision is recorded as a fault, and the robot carries on when decisions return. A server that
is killed and restarted therefore leaves the robot stopped, then moving again.
"""

from __future__ import annotations

import random
import socket
import time
from dataclasses import dataclass, field

from qlkb.learning.abstraction import ACTIONS
from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import STOP, Command, View
from qlkb.reactive.world import Scenario
from qlkb.remote.protocol import MAX_DATAGRAM, VERSION, encode


@dataclass
class LinkFaults:
    """Faults injected into the client's link, for tests: each datagram, in either direction,
    is dropped with probability ``drop``, sent twice with ``duplicate``, and held back to be
    delivered after the next one with ``reorder``. Seeded."""

    drop: float = 0.0
    duplicate: float = 0.0
    reorder: float = 0.0
    seed: int = 0
    _rng: random.Random = field(init=False, repr=False)
    _held_out: list = field(default_factory=list, init=False, repr=False)
    _held_in: list = field(default_factory=list, init=False, repr=False)

    def __post_init__(self) -> None:
        self._rng = random.Random(self.seed)

    def outgoing(self, data: bytes) -> list[bytes]:
        return self._apply(data, self._held_out)

    def incoming(self, data: bytes) -> list[bytes]:
        return self._apply(data, self._held_in)

    def _apply(self, data: bytes, held: list) -> list[bytes]:
        r = self._rng.random
        if r() < self.drop:
            return []
        if r() < self.reorder:
            held.append(data)
            return []
        out = [data] * (2 if r() < self.duplicate else 1)
        out += held
        held.clear()
        return out


class RemoteController:
    """A controller whose decisions come from a ``qlkb serve`` process over UDP."""

    def __init__(self, host: str, port: int, name: str = "remote", client_id: str = "robot_1",
                 reply_timeout: float = 0.25, attempts: int = 8, watchdog_ticks: int = 2,
                 faults: LinkFaults | None = None):
        self.address = (host, port)
        self.name = name
        self.client_id = client_id
        self.reply_timeout = reply_timeout
        self.attempts = attempts
        self.watchdog_ticks = watchdog_ticks
        self.faults = faults
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        self.sock = socket.socket(family, socket.SOCK_DGRAM)
        self.seq = 0
        self.round_trips: list[float] = []
        self.faults_at: list[int] = []
        self.ignored = 0
        self.errors: list[str] = []

    def close(self) -> None:
        self.sock.close()

    def reset(self, scenario: Scenario, params: Params, sim: SimParams) -> None:
        self.params = params
        self.last: Command | None = None
        self.age = 0
        self.faults_at = []
        self.round_trips = []
        self.errors = []

    def _send(self, data: bytes) -> None:
        for d in (self.faults.outgoing(data) if self.faults else [data]):
            self.sock.sendto(d, self.address)

    def _receive(self, until: float) -> list[bytes]:
        while True:
            left = until - time.monotonic()
            if left <= 0:
                return []
            self.sock.settimeout(left)
            try:
                data, _ = self.sock.recvfrom(MAX_DATAGRAM + 1)
            except (TimeoutError, ConnectionRefusedError, OSError):
                if time.monotonic() >= until:
                    return []
                time.sleep(min(0.01, max(0.0, until - time.monotonic())))
                continue
            got = self.faults.incoming(data) if self.faults else [data]
            if got:
                return got

    def _message(self, view: View) -> dict:
        obs = view.obstacles
        return {
            "v": VERSION, "type": "percept", "seq": self.seq, "client": self.client_id,
            "t": view.tick * self.params.dt, "sent": time.time(), "goal": view.goal_index,
            "robot": {"x": float(view.robot[0]), "y": float(view.robot[1]), "vx": 0.0, "vy": 0.0},
            "target": {"x": float(view.goal[0]), "y": float(view.goal[1]), "vx": 0.0, "vy": 0.0},
            "obstacles": [{"x": float(p[0]), "y": float(p[1]), "vx": float(v[0]), "vy": float(v[1]),
                           "r": float(r)} for p, v, r in zip(obs.pos, obs.vel, obs.radius)],
        }

    def _decision(self, view: View) -> dict | None:
        import json

        self.seq = self.seq + 1 if view.tick else 0  # a new episode starts at 0
        data = encode(self._message(view))
        start = time.monotonic()
        for _ in range(self.attempts):
            self._send(data)
            until = time.monotonic() + self.reply_timeout
            while time.monotonic() < until:
                for raw in self._receive(until):
                    try:
                        reply = json.loads(raw)
                    except ValueError:
                        self.ignored += 1
                        continue
                    if not isinstance(reply, dict) or reply.get("seq") != self.seq:
                        self.ignored += 1  # stale or duplicated
                        continue
                    if reply.get("type") == "error":
                        self.errors.append(str(reply.get("error")))
                        return None
                    if reply.get("type") == "decision":
                        self.round_trips.append(time.monotonic() - start)
                        return reply
        return None

    def act(self, view: View) -> Command:
        reply = self._decision(view)
        if reply is not None:
            action = reply["action"]
            cmd = Command(STOP if action == "stop" else ACTIONS.index(action), advance=bool(reply["advance"]),
                          rule=str(reply["rule"]), cf=float(reply["cf"]), kb=str(reply["kb"]),
                          mode=str(reply["mode"]), events=tuple((m, w) for m, w in reply["events"]))
            self.last, self.age = cmd, 0
            return cmd
        self.faults_at.append(view.tick)
        self.age += 1
        if self.last is not None and self.age <= self.watchdog_ticks and self.last.action != STOP:
            return Command(self.last.action, rule="watchdog:last", kb=self.last.kb, mode="watchdog")
        return Command(STOP, rule="watchdog:hold", mode="watchdog")

"""The reactive level as a UDP client of ``qlkb serve`` (``qlkb simulate --remote HOST:PORT``).

Each episode starts with a handshake: a ``hello`` naming this run (a client id unique to it) and
a random nonce, answered by a ``welcome`` carrying the session's token. Each tick the controller
then sends the percept (robot, target, obstacles with positions and velocities) with the token
and a new sequence number, and waits for the decision carrying that number and token; within a
tick it sends again after ``reply_timeout`` seconds, up to ``attempts`` times.

Every reply is checked as strictly as the server checks requests
(:func:`qlkb.remote.protocol.parse_reply`): a datagram from any address but the server's, without
this session's token, or (with a shared key) without a valid HMAC is not a reply and is counted
in ``foreign``; a reply for another sequence number (stale or duplicated) is counted in
``ignored``; a malformed reply (no action, action ``fly``, cf ``"abc"``...) is counted in
``invalid`` and makes the tick a fault. Nothing a server sends can raise out of :meth:`act`.

The **watchdog**: with no valid decision this tick, the robot goes on with its last decision
for at most ``watchdog_ticks`` ticks (default 2), then stops and holds; every tick without a
decision is recorded as a fault, and the robot carries on when decisions return. A server that
is killed and restarted therefore leaves the robot stopped, then moving again (the restarted
server does not know the token: the client shakes hands again).

A decision's ``advance`` is passed on as the server said it; whether a goal was reached is the
world's call (the simulator's geometry), never the client's.
"""

from __future__ import annotations

import os
import random
import secrets
import socket
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from qlkb.learning.abstraction import ACTIONS
from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import STOP, Command, View
from qlkb.reactive.world import Scenario
from qlkb.remote.protocol import (
    MAX_DATAGRAM,
    MAX_OBSTACLES,
    Body,
    Decision,
    ErrorReply,
    PerceptRequest,
    ProtocolError,
    Welcome,
    encode,
    hello_message,
    parse_reply,
    percept_message,
    verify,
)

MAX_ERRORS_KEPT = 100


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

    def outgoing(self, data: Any) -> list:
        return self._apply(data, self._held_out)

    def incoming(self, data: Any) -> list:
        return self._apply(data, self._held_in)

    def _apply(self, data: Any, held: list) -> list:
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


def run_client_id() -> str:
    """A client id unique to this run: the process id and 32 random bits."""
    return f"run-{os.getpid()}-{secrets.token_hex(4)}"


class RemoteController:
    """A controller whose decisions come from a ``qlkb serve`` process over UDP."""

    def __init__(self, host: str, port: int, name: str = "remote", client_id: str | None = None,
                 reply_timeout: float = 0.25, attempts: int = 8, watchdog_ticks: int = 2,
                 faults: LinkFaults | None = None, key: bytes | None = None):
        family, _, _, _, address = socket.getaddrinfo(host, port, type=socket.SOCK_DGRAM)[0]
        self.address = address
        self.name = name
        self.client_id = client_id or run_client_id()
        self.reply_timeout = reply_timeout
        self.attempts = attempts
        self.watchdog_ticks = watchdog_ticks
        self.faults = faults
        self.key = key
        self.sock = socket.socket(family, socket.SOCK_DGRAM)
        self.seq = 0
        self.hello_seq = 0
        self.token: str | None = None
        self.handshakes = 0
        self.round_trips: list[float] = []
        self.faults_at: list[int] = []
        self.ignored = 0     # replies for another sequence number (stale or duplicated)
        self.foreign = 0     # datagrams not from the server, without its MAC, or for another session
        self.invalid = 0     # malformed replies from the server
        self.errors: list[str] = []

    def close(self) -> None:
        self.sock.close()

    def reset(self, scenario: Scenario, params: Params, sim: SimParams) -> None:
        self.params = params
        self.last: Command | None = None
        self.age = 0
        self.token = None  # a new session (and token) for each episode
        self.faults_at = []
        self.round_trips = []
        self.errors = []

    def _note(self, message: str) -> None:
        if len(self.errors) < MAX_ERRORS_KEPT:
            self.errors.append(message[:300])

    # -- the link ----------------------------------------------------------------------------
    def _send(self, data: bytes) -> None:
        for d in (self.faults.outgoing(data) if self.faults else [data]):
            try:
                self.sock.sendto(d, self.address)
            except OSError as err:
                self._note(f"send: {err.strerror or err}")

    def _receive(self, until: float) -> list[tuple[bytes, Any]]:
        while True:
            left = until - time.monotonic()
            if left <= 0:
                return []
            self.sock.settimeout(left)
            try:
                got = self.sock.recvfrom(MAX_DATAGRAM + 1)
            except (TimeoutError, ConnectionRefusedError, OSError):
                if time.monotonic() >= until:
                    return []
                time.sleep(min(0.01, max(0.0, until - time.monotonic())))
                continue
            out = self.faults.incoming(got) if self.faults else [got]
            if out:
                return out

    def _replies(self, until: float):
        """The checked replies from the server until ``until``; anything else is counted."""
        while True:
            batch = self._receive(until)
            if not batch:
                return
            for data, source in batch:
                if source[:2] != self.address[:2]:
                    self.foreign += 1
                    continue
                if self.key is not None and not verify(data, self.key):
                    self.foreign += 1
                    continue
                try:
                    yield parse_reply(data)
                except ProtocolError as err:
                    self.invalid += 1
                    self._note(f"invalid reply: {err}")
                    yield err

    # -- the handshake -------------------------------------------------------------------------
    def _handshake(self) -> bool:
        """Get a token for this run's session; False if the server did not give one."""
        nonce = secrets.token_hex(16)
        self.hello_seq += 1
        data = encode(hello_message(self.hello_seq, self.client_id, nonce), self.key)
        for _ in range(self.attempts):
            self._send(data)
            for reply in self._replies(time.monotonic() + self.reply_timeout):
                if isinstance(reply, Welcome) and reply.nonce == nonce and reply.client == self.client_id:
                    self.token = reply.token
                    self.handshakes += 1
                    return True
                if isinstance(reply, ErrorReply) and reply.seq == self.hello_seq and reply.token is None:
                    self._note(f"hello refused: {reply.error}")
                    return False
                self.ignored += 1
        self._note("no welcome from the server")
        return False

    # -- one tick -----------------------------------------------------------------------------
    def _percept(self, view: View) -> PerceptRequest:
        obs = view.obstacles
        order = range(len(obs.pos))
        if len(obs.pos) > MAX_OBSTACLES:  # the protocol's limit: the nearest surfaces
            gaps = np.hypot(*(obs.pos - view.robot).T) - obs.radius
            order = sorted(np.argsort(gaps, kind="stable")[:MAX_OBSTACLES])
        return PerceptRequest(
            seq=self.seq, token=self.token or "", t=view.tick * self.params.dt, sent=time.time(),
            goal=view.goal_index, client=self.client_id,
            robot=Body(float(view.robot[0]), float(view.robot[1])),
            target=Body(float(view.goal[0]), float(view.goal[1])),
            obstacles=tuple(Body(float(obs.pos[i][0]), float(obs.pos[i][1]), float(obs.vel[i][0]),
                                 float(obs.vel[i][1]), float(obs.radius[i])) for i in order),
        )

    def _decision(self, view: View) -> Decision | None:
        self.seq = self.seq + 1 if view.tick else 0  # a new episode starts at 0
        start = time.monotonic()
        for _ in range(self.attempts):
            if self.token is None and not self._handshake():
                return None
            req = self._percept(view)
            try:
                data = encode(percept_message(req), self.key)
            except ValueError as err:
                self._note(f"percept: {err}")
                return None
            self._send(data)
            for reply in self._replies(time.monotonic() + self.reply_timeout):
                if isinstance(reply, ProtocolError):
                    if reply.token == self.token and reply.seq == self.seq:
                        return None  # this tick's reply is malformed: a fault
                    continue
                if isinstance(reply, Welcome):
                    self.ignored += 1  # a late or repeated welcome
                    continue
                token = getattr(reply, "token", None)
                if token != self.token:
                    self.foreign += 1
                    continue
                if reply.seq != self.seq:
                    self.ignored += 1  # stale or duplicated
                    continue
                if isinstance(reply, ErrorReply):
                    if reply.code == "session":  # unknown to a restarted server: shake hands again
                        self.token = None
                        break
                    self._note(reply.error)
                    return None
                if isinstance(reply, Decision):
                    if reply.goal != req.goal or reply.t != req.t:
                        self.invalid += 1
                        self._note(f"decision for goal {reply.goal} at t={reply.t}, not {req.goal} at t={req.t}")
                        return None
                    self.round_trips.append(time.monotonic() - start)
                    return reply
                self.ignored += 1  # a stats reply
        return None

    def act(self, view: View) -> Command:
        reply = self._decision(view)
        if reply is not None:
            action = STOP if reply.action == "stop" else ACTIONS.index(reply.action)
            cmd = Command(action, advance=reply.advance, rule=reply.rule, cf=reply.cf, kb=reply.kb,
                          mode=reply.mode, events=reply.events, outcome=reply.outcome)
            self.last, self.age = cmd, 0
            return cmd
        self.faults_at.append(view.tick)
        self.age += 1
        if self.last is not None and self.age <= self.watchdog_ticks and self.last.action != STOP:
            return Command(self.last.action, rule="watchdog:last", kb=self.last.kb, mode="watchdog")
        return Command(STOP, rule="watchdog:hold", mode="watchdog")

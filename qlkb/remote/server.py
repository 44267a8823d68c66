"""The instinctive and cognitive levels as a UDP server (``qlkb serve``; docs/protocol.md).

One thread, one socket, one SWI-Prolog. Each datagram is checked (:mod:`qlkb.remote.protocol`)
before anything is done with it, and nothing on a datagram's path can stop the server: every
exception becomes an error reply or a counted drop; only a signal stops it.

* **Only requests are answered.** A datagram that is not a JSON object with a request type
  (``hello``, ``percept``, ``stats``) is dropped and counted, so two servers, or a server and its
  own address, can never answer each other in a loop; a datagram from the server's own address is
  dropped too. Replies other than decisions (errors, welcomes, statistics) are rate-limited per
  source address (a bounded table) and never larger than the request they answer.
* **Sessions.** A run starts with a ``hello``; the server answers with a random token and binds
  the session to (source address, token). A percept is accepted only with a known token from the
  address it was given to, so another process cannot push a session's sequence numbers or drive
  its robot. With a shared key (``--key-file``) every datagram must also carry a valid HMAC.
* **Bounded memory.** At most ``max_clients`` sessions run missions, each in one of as many
  Prolog agent slots (``remote_slot_N``, reused, never a new atom per client); the least recently
  heard session is evicted and its mission ended. At most ``max_pending`` handshakes wait for a
  first percept.

Per session it keeps the cognitive level's state (a :class:`~qlkb.cognitive.agent.KBAgent`) and
its last reply: a repeated sequence number gets the same reply again without ticking the
cognitive level twice, an older one is dropped and counted. A session's first percept (a new
robot, or any robot after a server restart and a new handshake) starts a mission at the goal its
percept names.
"""

from __future__ import annotations

import secrets
import socket
import time
from collections import Counter, OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

import numpy as np

from qlkb.cognitive.agent import KBAgent
from qlkb.instinctive.engine import KnowledgeBase, engine
from qlkb.learning.abstraction import ACTIONS
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import sense
from qlkb.reactive.simulator import STOP, View
from qlkb.reactive.world import Goal, Scenario
from qlkb.remote.protocol import (
    MAX_DATAGRAM,
    VERSION,
    HelloRequest,
    NotARequest,
    PerceptRequest,
    ProtocolError,
    StatsRequest,
    encode,
    error_message,
    parse_request,
    verify,
)

DEFAULT_HOST = "127.0.0.1"


@dataclass(frozen=True)
class ServerLimits:
    """The server's bounds (``qlkb serve --help`` lists them as options)."""

    max_clients: int = field(default=64, metadata={
        "doc": "sessions kept with a running mission; the least recently heard is evicted and its mission ended"})
    max_pending: int = field(default=64, metadata={"doc": "handshakes kept while they wait for a first percept"})
    reply_rate: float = field(default=20.0, metadata={
        "doc": "error, welcome and stats replies per second to one source address (decisions are not limited)"})
    reply_burst: int = field(default=40, metadata={"doc": "such replies one source may get at once"})
    reply_rate_total: float = field(default=2000.0, metadata={
        "doc": "error, welcome and stats replies per second to all sources together"})
    sources: int = field(default=4096, metadata={
        "doc": "source addresses whose reply rate is tracked (the least recently seen is forgotten)"})

    def __post_init__(self) -> None:
        problems = [f"{n} must be >= 1" for n in ("max_clients", "max_pending", "reply_burst", "sources")
                    if getattr(self, n) < 1]
        problems += [f"{n} must be > 0" for n in ("reply_rate", "reply_rate_total") if not getattr(self, n) > 0]
        if problems:
            raise ValueError("; ".join(problems))


class RateLimit:
    """Token buckets: one per source address (at most ``sources``, the least recently seen
    forgotten) and one for all sources together."""

    def __init__(self, rate: float, burst: int, total_rate: float, sources: int, clock: Callable[[], float]):
        self.rate, self.burst, self.total_rate, self.sources, self.clock = rate, burst, total_rate, sources, clock
        self._buckets: OrderedDict[Any, list[float]] = OrderedDict()
        self._total = [float(max(burst, total_rate)), clock()]

    @staticmethod
    def _take(bucket: list[float], rate: float, cap: float, now: float) -> bool:
        bucket[0] = min(cap, bucket[0] + (now - bucket[1]) * rate)
        bucket[1] = now
        if bucket[0] >= 1.0:
            bucket[0] -= 1.0
            return True
        return False

    def allow(self, source: Any) -> bool:
        now = self.clock()
        bucket = self._buckets.get(source)
        if bucket is None:
            bucket = self._buckets[source] = [float(self.burst), now]
            while len(self._buckets) > self.sources:
                self._buckets.popitem(last=False)
        else:
            self._buckets.move_to_end(source)
        if not self._take(bucket, self.rate, self.burst, now):
            return False
        return self._take(self._total, self.total_rate, max(self.burst, self.total_rate), now)

    def __len__(self) -> int:
        return len(self._buckets)


@dataclass
class _Session:
    address: Any
    client: str
    agent: KBAgent | None = None
    slot: str | None = None     # the Prolog agent atom of its mission, while it has one
    offset: int = 0             # the goal index the mission started at
    last_seq: int = -1
    last_reply: bytes = b""


@dataclass
class MissionGoals:
    """The server's mission: for each goal, its name and KB (the client sends the positions)."""

    names: tuple[str, ...]
    kbs: tuple[KnowledgeBase, ...]
    escape_kb: KnowledgeBase | None


@dataclass
class DecisionServer:
    """Answers request datagrams: percepts with decisions of the cognitive and instinctive levels."""

    mission: MissionGoals
    params: Params
    sim: SimParams
    limits: ServerLimits = field(default_factory=ServerLimits)
    key: bytes | None = None
    sessions: OrderedDict = field(default_factory=OrderedDict)   # token -> _Session with a mission
    pending: OrderedDict = field(default_factory=OrderedDict)    # token -> _Session before its first percept
    stats: Counter = field(default_factory=Counter)
    clock: Callable[[], float] = time.time            # the time stamps of replies
    monotonic: Callable[[], float] = time.monotonic   # the rate limits' clock

    def __post_init__(self) -> None:
        self._free = [f"remote_slot_{i}" for i in reversed(range(self.limits.max_clients))]
        self._limit = RateLimit(self.limits.reply_rate, self.limits.reply_burst, self.limits.reply_rate_total,
                                self.limits.sources, self.monotonic)

    # -- one datagram -------------------------------------------------------------------------
    def handle(self, data: bytes, source: Any = None) -> bytes | None:
        """The reply to one datagram from ``source`` (None: drop it). Never raises an Exception."""
        self.stats["datagrams"] += 1
        try:
            return self._handle(data, source, self.clock())
        except Exception:  # RecursionError and MemoryError included: one datagram never stops the server
            self.stats["internal_errors"] += 1
            return None

    def _handle(self, data: bytes, source: Any, received: float) -> bytes | None:
        if self.key is not None and not verify(data, self.key):
            self.stats["unauthenticated"] += 1
            return None
        try:
            request = parse_request(data)
        except NotARequest:
            self.stats["not_requests"] += 1
            return None
        except ProtocolError as err:
            self.stats["bad"] += 1
            return self._error(data, source, str(err), err.seq, err.token)
        if isinstance(request, StatsRequest):
            self.stats["stats_requests"] += 1
            return self._small_reply(data, source, {
                "v": VERSION, "type": "stats_reply", "seq": request.seq, "stats": dict(self.stats),
                "clients": len(self.sessions)})
        if isinstance(request, HelloRequest):
            return self._hello(request, data, source)
        try:
            return self._percept(request, data, source, received)
        except Exception as err:  # the cognitive level or Prolog failed on a checked percept
            self.stats["internal_errors"] += 1
            return self._error(data, source, f"internal error: {type(err).__name__}", request.seq,
                               request.token, code="internal")

    def _small_reply(self, request: bytes, source: Any, doc: dict) -> bytes | None:
        """A reply that is not a decision: rate-limited per source, never larger than the request."""
        if not self._limit.allow(source):
            self.stats["replies_rate_limited"] += 1
            return None
        reply = encode(doc, self.key)
        if len(reply) > len(request):
            self.stats["replies_too_large"] += 1
            return None
        return reply

    def _error(self, request: bytes, source: Any, message: str, seq: int | None, token: str | None,
               code: str = "bad_request") -> bytes | None:
        if not self._limit.allow(source):
            self.stats["replies_rate_limited"] += 1
            return None
        while True:  # shorten the message until the reply is no larger than the request
            reply = encode(error_message(message, seq, token, code), self.key)
            if len(reply) <= len(request):
                self.stats["errors_sent"] += 1
                return reply
            if not message:
                self.stats["replies_too_large"] += 1
                return None
            message = message[:max(0, min(len(message) // 2, len(message) - (len(reply) - len(request))))]

    # -- handshake and sessions ------------------------------------------------------------------
    def _hello(self, req: HelloRequest, data: bytes, source: Any) -> bytes | None:
        token = secrets.token_hex(16)
        reply = self._small_reply(data, source, {
            "v": VERSION, "type": "welcome", "seq": req.seq, "client": req.client, "nonce": req.nonce,
            "token": token, "goals": len(self.mission.names)})
        if reply is None:
            return None
        self.pending[token] = _Session(source, req.client)
        self.stats["handshakes"] += 1
        while len(self.pending) > self.limits.max_pending:
            self.pending.popitem(last=False)
            self.stats["handshakes_expired"] += 1
        return reply

    def _session(self, req: PerceptRequest, source: Any) -> _Session | str:
        """The session of a percept, or why there is none."""
        s = self.sessions.get(req.token)
        if s is None:
            s = self.pending.get(req.token)
            if s is None:
                return "token: unknown session (expired, or the server restarted); send a hello"
            if s.address != source:
                return "token: this session belongs to another address"
            del self.pending[req.token]
            self.sessions[req.token] = s
            while len(self.sessions) > self.limits.max_clients:
                _, old = self.sessions.popitem(last=False)
                self._end(old)
                self.stats["clients_evicted"] += 1
            return s
        if s.address != source:
            return "token: this session belongs to another address"
        self.sessions.move_to_end(req.token)
        return s

    def _end(self, s: _Session) -> None:
        """End a session's mission and free its agent slot."""
        if s.slot is not None:
            slot, s.slot, s.agent = s.slot, None, None
            self._free.append(slot)
            engine().end_mission(slot)
            self.stats["missions_ended"] += 1

    def _percept(self, req: PerceptRequest, data: bytes, source: Any, received: float) -> bytes | None:
        s = self._session(req, source)
        if isinstance(s, str):
            self.stats["session_errors"] += 1
            return self._error(data, source, s, req.seq, req.token, code="session")
        if req.client and req.client != s.client:
            self.stats["bad"] += 1
            return self._error(data, source, f"client: this session is {s.client!r}", req.seq, req.token)
        if not req.goal < len(self.mission.names):
            self.stats["bad"] += 1
            return self._error(data, source, f"goal: this mission has {len(self.mission.names)} goals, "
                                             f"not {req.goal + 1}", req.seq, req.token)
        restart = False
        if s.agent is not None and req.seq <= s.last_seq:
            if req.seq == s.last_seq:
                self.stats["duplicates"] += 1
                return s.last_reply
            if req.t != 0.0:
                self.stats["stale"] += 1
                return None
            restart = True  # a new episode (t = 0): start again
        if s.agent is None or restart or req.goal < s.offset + s.agent.goal_index:
            self._start(s, req)
        reply = self._decide(s, req, received)
        s.last_seq, s.last_reply = req.seq, reply
        self.stats["decisions"] += 1
        return reply

    def _start(self, s: _Session, req: PerceptRequest) -> None:
        """(Re)start the session's mission at the goal the percept names, in its agent slot."""
        m = self.mission
        kbs = m.kbs[req.goal:]
        names = m.names[req.goal:]
        if s.slot is None:
            s.slot = self._free.pop()
        agent = KBAgent(kbs[0], m.escape_kb, goal_kbs=dict(enumerate(kbs)))
        agent.agent_id = s.slot  # the mission lives in this reused slot (start_mission ends the last one)
        scenario = Scenario(self.params.field_length, self.params.field_width, (req.robot.x, req.robot.y),
                            tuple(Goal(0.0, 0.0, name=n) for n in names), ())
        agent.reset(scenario, self.params, self.sim)
        s.agent, s.offset, s.last_seq, s.last_reply = agent, req.goal, -1, b""
        self.stats["missions_started"] += 1

    def _decide(self, s: _Session, req: PerceptRequest, received: float) -> bytes:
        p = self.params
        robot = np.array([req.robot.x, req.robot.y])
        target = np.array([req.target.x, req.target.y])
        obstacles = SimpleNamespace(
            pos=np.array([(o.x, o.y) for o in req.obstacles], dtype=np.float64).reshape(-1, 2),
            radius=np.array([o.r for o in req.obstacles], dtype=np.float64),
            vel=np.array([(o.vx, o.vy) for o in req.obstacles], dtype=np.float64).reshape(-1, 2),
        )
        obstacles.moving = np.any(obstacles.vel != 0.0, axis=1)
        sensed = sense(robot, target, obstacles.pos, obstacles.radius, obstacles.vel, obstacles.moving, p)
        tick = int(round(req.t / p.dt))
        cmd = s.agent.act(View(tick, sensed, robot, target, req.goal - s.offset, obstacles))
        return encode({
            "v": VERSION, "type": "decision", "seq": req.seq, "token": req.token, "t": req.t, "goal": req.goal,
            "action": "stop" if cmd.action == STOP else ACTIONS[cmd.action], "advance": cmd.advance,
            "cf": cmd.cf, "rule": cmd.rule, "kb": cmd.kb, "mode": cmd.mode,
            "events": [[m, w] for m, w in cmd.events], "received": received, "sent": self.clock(),
            "outcome": cmd.outcome,
        }, self.key)


def _is_own(addr: Any, own: Any) -> bool:
    """Whether ``addr`` is the server's own socket address (also when bound to every interface)."""
    if addr[1] != own[1]:
        return False
    return addr[0] == own[0] or own[0] in ("0.0.0.0", "::")


def serve(server: DecisionServer, host: str = DEFAULT_HOST, port: int = 0,
          ready: Callable[[tuple[str, int]], None] | None = None,
          should_stop: Callable[[], bool] = lambda: False) -> None:
    """Answer datagrams on ``host:port`` until ``should_stop()`` (checked twice a second)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_DGRAM) as sock:
        sock.bind((host, port))
        sock.settimeout(0.5)
        own = sock.getsockname()
        if ready is not None:
            ready(own[:2])
        while not should_stop():
            try:
                data, addr = sock.recvfrom(MAX_DATAGRAM + 1)
            except (TimeoutError, InterruptedError):
                continue
            except OSError:
                server.stats["receive_errors"] += 1
                continue
            if _is_own(addr, own):
                server.stats["datagrams"] += 1
                server.stats["own_address"] += 1
                continue
            reply = server.handle(data, addr)
            if reply is None:
                continue
            try:
                sock.sendto(reply, addr)
            except OSError:
                server.stats["send_errors"] += 1

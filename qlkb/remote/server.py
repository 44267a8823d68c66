"""The instinctive and cognitive levels as a UDP server (``qlkb serve``; docs/protocol.md).

One thread, one socket, one SWI-Prolog. Each datagram is checked (:mod:`qlkb.remote.protocol`)
before anything is done with it; a bad one gets an error reply naming the problem, and anything
unexpected while handling one is caught, counted and answered as an internal error, so the
server never stops answering. Per client it keeps the cognitive level's state (a
:class:`~qlkb.cognitive.agent.KBAgent`) and its last reply: a repeated sequence number gets the
same reply again without ticking the cognitive level twice, an older one is dropped and
counted. A client the server does not know (a new robot, or any robot after a server restart)
starts a mission at the goal its percept names.
"""

from __future__ import annotations

import socket
import time
from collections import Counter, OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np

from qlkb.cognitive.agent import KBAgent
from qlkb.instinctive.engine import KnowledgeBase
from qlkb.learning.abstraction import ACTIONS
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import sense
from qlkb.reactive.simulator import STOP, View
from qlkb.reactive.world import Goal, Scenario
from qlkb.remote.protocol import (
    MAX_DATAGRAM,
    VERSION,
    PerceptRequest,
    ProtocolError,
    StatsRequest,
    encode,
    error_message,
    parse_request,
)

DEFAULT_HOST = "127.0.0.1"
MAX_CLIENTS = 64


@dataclass
class _Client:
    agent: KBAgent
    offset: int                 # the goal index the mission started at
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
    """Answers percept datagrams with decisions of the cognitive and instinctive levels."""

    mission: MissionGoals
    params: Params
    sim: SimParams
    clients: OrderedDict = field(default_factory=OrderedDict)
    stats: Counter = field(default_factory=Counter)
    clock: Callable[[], float] = time.time

    def handle(self, data: bytes) -> bytes | None:
        """The reply to one datagram (None: drop it)."""
        received = self.clock()
        self.stats["datagrams"] += 1
        try:
            request = parse_request(data)
        except ProtocolError as err:
            self.stats["bad"] += 1
            return encode(error_message(str(err), err.seq, received))
        try:
            if isinstance(request, StatsRequest):
                return encode({"v": VERSION, "type": "stats", "seq": request.seq, "stats": dict(self.stats),
                               "clients": len(self.clients), "received": received})
            return self._percept(request, received)
        except Exception as err:  # never let one datagram stop the server
            self.stats["internal_errors"] += 1
            return encode(error_message(f"internal error: {type(err).__name__}: {err}", request.seq, received))

    def _percept(self, req: PerceptRequest, received: float) -> bytes | None:
        if not req.goal < len(self.mission.names):
            self.stats["bad"] += 1
            return encode(error_message(f"goal: this mission has {len(self.mission.names)} goals, "
                                        f"not {req.goal + 1}", req.seq, received))
        client = self.clients.get(req.client)
        if client is not None and req.seq <= client.last_seq:
            if req.seq == client.last_seq:
                self.stats["duplicates"] += 1
                return client.last_reply
            if req.t != 0.0:
                self.stats["stale"] += 1
                return None
            client = None  # a new episode (t = 0): start again
        if client is None or req.goal < client.offset + client.agent.goal_index:
            client = self._start(req)
        self.clients.move_to_end(req.client)
        reply = self._decide(client, req, received)
        client.last_seq, client.last_reply = req.seq, reply
        self.stats["decisions"] += 1
        return reply

    def _start(self, req: PerceptRequest) -> _Client:
        m = self.mission
        kbs = m.kbs[req.goal:]
        names = m.names[req.goal:]
        agent = KBAgent(kbs[0], m.escape_kb, goal_kbs=dict(enumerate(kbs)))
        scenario = Scenario(self.params.field_length, self.params.field_width, (req.robot.x, req.robot.y),
                            tuple(Goal(0.0, 0.0, name=n) for n in names), ())
        agent.reset(scenario, self.params, self.sim)
        client = _Client(agent, offset=req.goal)
        self.clients[req.client] = client
        self.stats["missions_started"] += 1
        while len(self.clients) > MAX_CLIENTS:
            self.clients.popitem(last=False)
            self.stats["clients_evicted"] += 1
        return client

    def _decide(self, client: _Client, req: PerceptRequest, received: float) -> bytes:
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
        cmd = client.agent.act(View(tick, sensed, robot, target, req.goal - client.offset, obstacles))
        return encode({
            "v": VERSION, "type": "decision", "seq": req.seq, "t": req.t, "goal": req.goal,
            "action": "stop" if cmd.action == STOP else ACTIONS[cmd.action], "advance": cmd.advance,
            "cf": cmd.cf, "rule": cmd.rule, "kb": cmd.kb, "mode": cmd.mode,
            "events": [[m, w] for m, w in cmd.events], "received": received, "sent": self.clock(),
        })


def serve(server: DecisionServer, host: str = DEFAULT_HOST, port: int = 0,
          ready: Callable[[tuple[str, int]], None] | None = None,
          should_stop: Callable[[], bool] = lambda: False) -> None:
    """Answer datagrams on ``host:port`` until ``should_stop()`` (checked twice a second)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_DGRAM) as sock:
        sock.bind((host, port))
        sock.settimeout(0.5)
        if ready is not None:
            ready(sock.getsockname()[:2])
        while not should_stop():
            try:
                data, addr = sock.recvfrom(MAX_DATAGRAM + 1)
            except (TimeoutError, InterruptedError):
                continue
            except OSError:
                server.stats["receive_errors"] += 1
                continue
            reply = server.handle(data)
            if reply is None:
                continue
            try:
                sock.sendto(reply, addr)
            except OSError:
                server.stats["send_errors"] += 1

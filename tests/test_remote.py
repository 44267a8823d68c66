"""The levels as two processes over loopback UDP: protocol, identity with in-process runs, bad
input, hostile traffic (floods, spoofing, injected replies, loops), lost/duplicated/reordered
datagrams, the watchdog, bounded memory, and a server killed and restarted."""

import json
import os
import random
import re
import secrets
import socket
import subprocess
import sys
import threading

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import run_episode
from qlkb.reactive.world import Goal, Obstacle, Scenario, random_scenario
from qlkb.remote import protocol as pr
from qlkb.remote.client import LinkFaults, RemoteController

from .conftest import ROOT

KB = str(ROOT / "kbs" / "goto_ball_500000.pl")
ESCAPE = str(ROOT / "kbs" / "escape_500000.pl")
P, SIM = Params(), SimParams()
LOOPBACK = "127.0.0.1"
KEY = b"0123456789abcdef0123456789abcdef"


class Server:
    """A `qlkb serve` subprocess on loopback."""

    def __init__(self, port=0, extra=()):
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "qlkb.cli", "serve", "--kb", KB, "--escape-kb", ESCAPE,
             "--host", LOOPBACK, "--port", str(port), *extra],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
        line = self.proc.stdout.readline()
        match = re.search(r"udp://127\.0\.0\.1:(\d+)", line)
        assert match, (line, self.proc.stderr.read() if self.proc.poll() is not None else "")
        self.port = int(match.group(1))
        self.key = KEY if "--key-file" in extra else None
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:  # warm up: first decisions compile
            s.settimeout(60)
            token = handshake(s, self.port, key=self.key)
            request(s, self.port, percept(0, 0.0, token=token), key=self.key)

    def stats(self):
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(10)
            return request(s, self.port, pr.stats_message(1), key=self.key)["stats"]

    def rss_kb(self):
        with open(f"/proc/{self.proc.pid}/status") as f:
            return int(re.search(r"VmRSS:\s+(\d+) kB", f.read()).group(1))

    def stop(self, kill=False):
        (self.proc.kill if kill else self.proc.terminate)()
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(timeout=30)
            raise AssertionError(f"the server did not stop within 30 s of SIGTERM: {self.proc.stderr.read()}") from None
        finally:
            self.proc.stdout.close()
            self.proc.stderr.close()


@pytest.fixture(scope="module")
def server():
    s = Server()
    yield s
    s.stop()


def agent_episode(scenario):
    from qlkb.experiments.evaluate import ControllerSpec, build_controller

    return run_episode(scenario, build_controller(ControllerSpec("agent", KB, ESCAPE)), P, SIM)


def send(sock, port, doc, key=None):
    sock.sendto(doc if isinstance(doc, bytes) else pr.encode(doc, key), (LOOPBACK, port))


def request(sock, port, doc, key=None):
    send(sock, port, doc, key)
    return json.loads(sock.recvfrom(9000)[0])


def handshake(sock, port, client="raw", key=None):
    nonce = secrets.token_hex(16)
    welcome = request(sock, port, pr.hello_message(1, client, nonce), key)
    assert welcome["type"] == "welcome" and welcome["nonce"] == nonce, welcome
    return welcome["token"]


def percept(seq, t, token, **over):
    doc = {"v": 1, "type": "percept", "seq": seq, "token": token, "t": t, "goal": 0,
           "robot": {"x": 1.0, "y": 2.0}, "target": {"x": 5.0, "y": 2.0},
           "obstacles": [{"x": 1.3, "y": 2.3, "r": 0.09}]}
    doc.update(over)
    return doc


def test_raw_socket_client_written_from_the_protocol_doc(server):
    """Only json and socket: the datagrams of docs/protocol.md, handshake first."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(5)
        hello = {"v": 1, "type": "hello", "seq": 1, "client": "doc_robot", "nonce": "5" * 32}
        hello["pad"] = " " * (1024 - len(json.dumps(hello, separators=(",", ":"))) - len(',"pad":""'))
        w = request(s, server.port, json.dumps(hello, separators=(",", ":")).encode())
        assert w["type"] == "welcome" and w["client"] == "doc_robot" and w["goals"] == 1
        token = w["token"]
        d = request(s, server.port, percept(0, 0.0, token))
        # obstacle 0.42 m to the north-east (R1), goal east (R1): not-safe state 1 (the straight way
        # to the goal keeps out of the obstacle's collision band, so the cognitive level plans nothing)
        assert d["type"] == "decision" and d["seq"] == 0 and d["rule"] == "rule_1" and d["token"] == token
        assert d["action"] == "southeast" and d["kb"] == "goto_ball_500000" and d["advance"] is False
        assert d["received"] <= d["sent"]
        d = request(s, server.port, percept(1, 0.1, token, robot={"x": 4.95, "y": 2.0}))
        assert d["action"] == "stop" and d["advance"] is True and d["rule"] == "rule_18"
        assert d["events"][0][0] == "goal_reached" and d["mode"] == "done"
        again = request(s, server.port, percept(1, 0.1, token, robot={"x": 4.95, "y": 2.0}))
        assert again == d  # a repeated seq gets the same reply, decided once
        stats = request(s, server.port, pr.stats_message(2))
        assert stats["type"] == "stats_reply"
        assert stats["stats"]["duplicates"] >= 1 and stats["stats"]["decisions"] >= 2


@pytest.mark.parametrize("seed", [3, 28, 40])
def test_remote_run_is_identical_to_the_in_process_run(server, seed):
    scenario = random_scenario(8, 4, seed, P, SIM)
    local = agent_episode(scenario)
    client = RemoteController(LOOPBACK, server.port)
    remote = run_episode(scenario, client, P, SIM)
    client.close()
    assert remote.outcome == local.outcome and remote.ticks == local.ticks
    assert np.array_equal(remote.actions, local.actions) and remote.rules == local.rules
    assert remote.events == local.events and np.array_equal(remote.robot, local.robot)
    assert client.faults_at == [] and client.invalid == 0 and client.foreign == 0


def test_two_runs_on_one_server_get_their_own_ids_and_do_not_cross_talk(server):
    scenarios = [random_scenario(8, 4, 3, P, SIM), random_scenario(8, 4, 40, P, SIM)]
    local = [agent_episode(s) for s in scenarios]
    clients = [RemoteController(LOOPBACK, server.port) for _ in scenarios]
    assert clients[0].client_id != clients[1].client_id
    results = [None, None]

    def run(i):
        results[i] = run_episode(scenarios[i], clients[i], P, SIM)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for c in clients:
        c.close()
    assert clients[0].token != clients[1].token
    for remote, loc in zip(results, local):
        assert remote.rules == loc.rules and np.array_equal(remote.actions, loc.actions)


# Requests that are malformed: each gets an error reply naming the problem.
BAD = [
    (pr.encode({**percept(5, 0.5, "0" * 32), "v": 2}), "version"),
    (pr.encode({**percept(5, 0.5, "0" * 32), "v": True}), "version"),
    (pr.encode({**percept(5, 0.5, "0" * 32), "v": 1.0}), "version"),
    (b'{"v": 1, "type": "percept", "seq": -1, "pad": "' + b" " * 100 + b'"}', "seq"),
    (pr.encode(percept(5, 0.5, "0" * 32, goal=True)), "goal"),
    (pr.encode(percept(5, 0.5, "0" * 32, robot={"x": "1", "y": 2})), "robot.x"),
    (pr.encode(percept(5, 0.5, "0" * 32, robot={"x": 1e9, "y": 2})), "limit"),
    (pr.encode(percept(5, 0.5, "0" * 32, obstacles=[{"x": 1, "y": 1, "r": 0.1}] * 65)), "more than 64"),
    (pr.encode(percept(5, 0.5, "0" * 32, obstacles=[{"x": 1, "y": 1}])), "obstacles[0].r"),
    (pr.encode(percept(5, 0.5, "0" * 32, extra=1)), "unknown field 'extra'"),
    (pr.encode(percept(5, 0.5, "0" * 32, client="bad name!")), "client"),
    (pr.encode(percept(5, 0.5, "0" * 32)), "unknown session"),
    (pr.encode({k: v for k, v in percept(5, 0.5, "0" * 32).items() if k != "token"}), "token: missing"),
    (pr.encode({**pr.stats_message(3), "clients": 1}), "unknown field 'clients'"),
    (pr.encode({"v": 1, "type": "stats", "seq": 3, "pad": " " * 200}), "pad the request"),
    (pr.encode(pr.hello_message(3, "x", "no-hex")), "nonce"),
]
# Datagrams that are not requests: dropped without a reply, and counted.
NOT_REQUESTS = [b"", b"hello", b"\xff\xfe", b"[]", b"42", b'{"v": 1}', b'{"v": 1, "type": "dance", "seq": 1}',
                b"[" * 1000, b'{"a":' * 1000, b"x" * 9000, b'{"v":1,"type":"percept","type":"percept","seq":1}',
                b'{"v":1,"type":"error","seq":1,"code":"bad_request","error":"x"}',
                b'{"v":1,"type":"decision","seq":1}', b'{"v":1,"type":"stats_reply","seq":1,"stats":{}}',
                b'{"v":1,"type":"percept","seq":5,"token":"' + b"0" * 32 + b'","t":Infinity,"goal":0,'
                b'"robot":{"x":1,"y":1},"target":{"x":1,"y":1},"obstacles":[]}']


def test_every_malformed_request_gets_an_error_naming_the_problem(server):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(5)
        for data, needle in BAD:
            reply = request(s, server.port, data)
            assert reply["type"] == "error" and needle in reply["error"], (data[:80], reply)
            assert len(pr.encode(reply)) <= len(data)  # never an amplifier


def test_datagrams_that_are_not_requests_get_no_reply_and_are_counted(server):
    before = server.stats()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(0.3)
        for data in NOT_REQUESTS:
            send(s, server.port, data)
        with pytest.raises(TimeoutError):
            s.recvfrom(9000)
    after = server.stats()
    assert after["not_requests"] - before.get("not_requests", 0) == len(NOT_REQUESTS)


def test_a_thousand_brackets_do_not_stop_the_server(server):
    """Issue 9 item 1: b'[' * 1000 exited the server with a RecursionError."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(5)
        for n in (1000, 5000, 8192):
            send(s, server.port, b"[" * n)
        token = handshake(s, server.port)
        assert request(s, server.port, percept(0, 0.0, token))["type"] == "decision"
    assert server.proc.poll() is None


def test_a_spoofed_percept_with_a_huge_seq_does_not_make_real_percepts_stale(server):
    """Issue 9 item 4: another process sends the run's percept with seq 2**53-1, without the token,
    with a guessed one, and even with the real token (from another address): the run is untouched."""
    scenario = random_scenario(8, 4, 28, P, SIM)
    local = agent_episode(scenario)
    before = server.stats()

    class Attacked(RemoteController):
        def act(self, view):
            if view.tick == 10:
                with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as evil:
                    for token in ("0" * 32, secrets.token_hex(16), self.token):
                        send(evil, server.port, percept(pr.MAX_SEQ, 1.0, token, client=self.client_id))
                    send(evil, server.port, {k: v for k, v in percept(pr.MAX_SEQ, 1.0, "0" * 32).items()
                                             if k != "token"})
            return super().act(view)

    client = Attacked(LOOPBACK, server.port)
    remote = run_episode(scenario, client, P, SIM)
    client.close()
    assert client.faults_at == [] and remote.rules == local.rules and np.array_equal(remote.actions, local.actions)
    after = server.stats()
    assert after["session_errors"] - before.get("session_errors", 0) == 3
    assert after.get("stale", 0) == before.get("stale", 0)


class FakeServer:
    """A UDP server that shakes hands properly, then answers each percept with ``decide(doc)``
    (a dict, bytes, or None for no reply)."""

    def __init__(self, decide):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind((LOOPBACK, 0))
        self.sock.settimeout(0.1)
        self.port = self.sock.getsockname()[1]
        self.decide, self.stop, self.percepts = decide, threading.Event(), 0
        self.thread = threading.Thread(target=self._run)
        self.thread.start()

    def _run(self):
        while not self.stop.is_set():
            try:
                data, addr = self.sock.recvfrom(9000)
            except TimeoutError:
                continue
            doc = json.loads(data)
            if doc["type"] == "hello":
                reply = {"v": 1, "type": "welcome", "seq": doc["seq"], "client": doc["client"],
                         "nonce": doc["nonce"], "token": "f" * 32, "goals": 1}
            else:
                self.percepts += 1
                reply = self.decide(doc)
            if reply is not None:
                self.sock.sendto(reply if isinstance(reply, bytes) else json.dumps(reply).encode(), addr)

    def close(self):
        self.stop.set()
        self.thread.join()
        self.sock.close()


def fake_decision(doc, **over):
    reply = {"v": 1, "type": "decision", "seq": doc["seq"], "token": doc["token"], "t": doc["t"], "goal": doc["goal"],
             "action": "east", "advance": False, "cf": 0.5, "rule": "r", "kb": "k", "mode": "go", "events": [],
             "received": 1.0, "sent": 1.0}
    reply.update(over)
    return {k: v for k, v in reply.items() if v is not ...}


@pytest.mark.parametrize("over", [{"action": ...}, {"action": "fly"}, {"cf": "abc"}, {"advance": "yes"},
                                  {"events": [[1, 2]]}, {"goal": 3}, {"extra": True}])
def test_a_malformed_reply_is_a_fault_for_the_watchdog_never_a_traceback(over):
    """Issue 9 item 5: replies without an action, with action fly or cf "abc" crashed the client."""
    fake = FakeServer(lambda doc: fake_decision(doc, **over))
    try:
        scenario = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(5.0, 2.0),), (Obstacle(3.0, 3.5),))
        client = RemoteController(LOOPBACK, fake.port, reply_timeout=0.05, attempts=2)
        ep = run_episode(scenario, client, P, SIM.replace(max_time=0.5))
        client.close()
    finally:
        fake.close()
    assert client.faults_at == list(range(5)) and client.invalid == 5
    assert np.all(ep.robot == ep.robot[0]) and set(ep.rules) == {"watchdog:hold"}


def test_simulate_remote_against_a_lying_server_reports_faults_without_a_traceback():
    from click.testing import CliRunner

    from qlkb.cli import main

    fake = FakeServer(lambda doc: fake_decision(doc, cf="abc") if doc["seq"] % 2 else fake_decision(doc, action="fly"))
    try:
        r = CliRunner().invoke(main, ["simulate", "--kb", KB, "--obstacles", "2", "--dynamic", "0", "--max-time", "0.3",
                                      "--remote", f"127.0.0.1:{fake.port}", "--json"])
    finally:
        fake.close()
    assert r.exit_code == 0, r.output
    remote = json.loads(r.output)["remote"]
    assert remote["faults"] == 3 and remote["invalid_replies"] == 3 and "Traceback" not in r.output
    assert any("action: must be one of" in e for e in remote["errors"])
    assert any("cf: must be a number" in e for e in remote["errors"])


def test_replies_from_another_address_or_for_another_token_are_not_executed(server):
    """Issue 9 item 5: 400 decisions injected by another local process were executed."""
    scenario = random_scenario(8, 4, 28, P, SIM)
    local = agent_episode(scenario)

    class Injected(RemoteController):
        def act(self, view):
            if view.tick and self.token:
                with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as evil:
                    fake = {"seq": self.seq + 1, "token": self.token, "t": (view.tick + 1) * P.dt, "goal": 0}
                    for _ in range(3):  # the next tick's "decision", from a foreign address
                        evil.sendto(json.dumps(fake_decision(fake, action="west")).encode(),
                                    self.sock.getsockname())
            return super().act(view)

    client = Injected(LOOPBACK, server.port)
    remote = run_episode(scenario, client, P, SIM)
    client.close()
    assert client.foreign >= 3 * (remote.ticks - 2)
    assert remote.rules == local.rules and np.array_equal(remote.actions, local.actions)


def test_the_clients_advance_is_the_servers_claim_passed_on_unchanged():
    """The client never declares a goal reached itself: it passes `advance` as the server said it
    (the simulator decides by geometry)."""
    fake = FakeServer(lambda doc: fake_decision(doc, advance=doc["seq"] == 2))
    try:
        client = RemoteController(LOOPBACK, fake.port, reply_timeout=0.2)
        scenario = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(5.0, 2.0),), ())
        from qlkb.reactive.sensing import sense

        client.reset(scenario, P, SIM)
        obs = type("O", (), {"pos": np.zeros((0, 2)), "vel": np.zeros((0, 2)), "radius": np.zeros(0)})()
        robot, goal = np.array([1.0, 2.0]), np.array([5.0, 2.0])
        from qlkb.reactive.simulator import View

        sensed = sense(robot, goal, obs.pos, obs.radius, obs.vel, np.zeros(0, bool), P)
        advances = [client.act(View(t, sensed, robot, goal, 0, obs)).advance for t in range(4)]
        client.close()
    finally:
        fake.close()
    assert advances == [False, False, True, False]


JSONISH = st.recursive(st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=10),
                       lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=8), kids, max_size=4),
                       max_leaves=12)


def stats_after(sock, port, seq):
    """Every reply up to the answer of a stats request sent now (the server is one thread, in order)."""
    send(sock, port, pr.stats_message(seq))
    replies = []
    while True:
        reply = json.loads(sock.recvfrom(9000)[0])
        if reply["type"] == "stats_reply" and reply["seq"] == seq:
            return replies, reply["stats"]
        replies.append(reply)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.one_of(
    st.binary(max_size=300),
    JSONISH.map(lambda v: json.dumps(v).encode()),
    st.fixed_dictionaries({"v": st.sampled_from([1, 1.0, True, 2]), "type": st.sampled_from(pr.REQUEST_TYPES),
                           "seq": st.integers(-5, 10**6), "client": st.text(max_size=5), "t": st.floats(),
                           "token": st.sampled_from(["0" * 32, "x"]), "goal": st.integers(-2, 3),
                           "robot": st.dictionaries(st.sampled_from("xyr"), st.floats(), max_size=3),
                           "target": st.just({"x": 1, "y": 1}), "obstacles": st.lists(st.just({}), max_size=2),
                           "pad": st.just(" " * 1000)})
    .map(lambda d: json.dumps(d).encode()),
    st.integers(1, 8193).map(lambda n: b"[" * n),
))
def test_fuzzed_datagrams_are_answered_or_counted_and_never_break_the_server(server, data):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(10)
        before = stats_after(s, server.port, 1)[1]
        send(s, server.port, data)
        replies, after = stats_after(s, server.port, 2)
    assert after["datagrams"] - before["datagrams"] >= 2  # the fuzz datagram and the stats request, counted
    assert len(replies) <= 1
    for reply in replies:
        assert reply["type"] == "error" and len(pr.encode(reply)) <= len(data)
    if not replies:  # dropped: and counted as such
        dropped = ("not_requests", "stale", "replies_rate_limited", "replies_too_large")
        assert sum(after.get(k, 0) - before.get(k, 0) for k in dropped) >= 1


coord = st.floats(0.0, 6.05)
valid_percepts = st.fixed_dictionaries({
    "robot": st.fixed_dictionaries({"x": coord, "y": st.floats(0.0, 4.05)}),
    "target": st.fixed_dictionaries({"x": coord, "y": st.floats(0.0, 4.05)}),
    "obstacles": st.lists(st.fixed_dictionaries({"x": coord, "y": st.floats(0.0, 4.05), "r": st.floats(0.01, 2.0),
                                                 "vx": st.floats(-0.3, 0.3), "vy": st.floats(-0.3, 0.3)}),
                          max_size=8),
    "seq": st.integers(0, 10**6),
})


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(p=valid_percepts)
def test_fuzzed_valid_percepts_get_decisions_with_valid_actions(server, p):
    """Issue 13: the fuzz must reach the decision path. Every valid percept is decided, unless the
    server counted it as stale."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:  # a new run (address, mission) each
        sock.settimeout(10)
        token = handshake(sock, server.port, "fuzz_valid")
        doc = percept(p["seq"], 0.1 * p["seq"], token, robot=p["robot"], target=p["target"],
                      obstacles=p["obstacles"])
        send(sock, server.port, doc)
        try:
            reply = json.loads(sock.recvfrom(9000)[0])
        except TimeoutError:
            assert server.stats().get("stale", 0) > 0
            return
    d = pr.parse_reply(pr.encode(reply))
    assert isinstance(d, pr.Decision) and d.seq == p["seq"] and d.token == token and d.goal == 0
    assert d.action in pr.ACTION_NAMES and d.kb in ("goto_ball_500000", "escape_500000")
    assert d.rule and 0.0 <= d.cf <= 1.0 and (d.action == "stop") >= d.advance


def test_good_clients_are_answered_correctly_during_a_flood_of_bad_ones(server):
    """Issue 13: asserts on what the server counted (every flood datagram received was counted),
    and the flood is sent while the run is held at tick 10, so the two always overlap."""
    flood = [random.Random(1).choice([d for d, _ in BAD] + NOT_REQUESTS) if i % 2 else
             random.Random(i).randbytes(i % 200) for i in range(3000)]
    sent = threading.Event()

    def run_flood():
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            for data in flood:
                s.sendto(data, (LOOPBACK, server.port))
        sent.set()

    class Flooded(RemoteController):
        def act(self, view):
            if view.tick == 10:
                threading.Thread(target=run_flood).start()
                sent.wait(60)
            return super().act(view)

    before = server.stats()
    drops_before = kernel_drops(server.port)
    scenario = random_scenario(6, 3, 9, P, SIM)
    client = Flooded(LOOPBACK, server.port)
    remote = run_episode(scenario, client, P, SIM)
    client.close()
    after = server.stats()
    local = agent_episode(scenario)
    assert sent.is_set()
    assert remote.outcome == local.outcome and np.array_equal(remote.actions, local.actions)
    counted = after["datagrams"] - before["datagrams"]
    lost = kernel_drops(server.port) - drops_before  # the socket buffer overflowed: the kernel dropped them
    # the flood, the run's handshake and percepts (some resent) and the stats request: all counted
    assert counted + lost >= len(flood) + remote.ticks + 2
    assert after["decisions"] - before["decisions"] >= remote.ticks


def kernel_drops(port):
    """The kernel's count of datagrams dropped on the UDP socket bound to 127.0.0.1:port."""
    with open("/proc/net/udp") as f:
        for line in f.readlines()[1:]:
            cols = line.split()
            if cols[1] == f"0100007F:{port:04X}":
                return int(cols[-1])
    return 0


def test_lost_duplicated_and_reordered_datagrams_are_tolerated(server):
    scenario = random_scenario(5, 2, 12, P, SIM)
    faults = LinkFaults(drop=0.15, duplicate=0.15, reorder=0.1, seed=4)
    client = RemoteController(LOOPBACK, server.port, reply_timeout=0.05, faults=faults)
    ep = run_episode(scenario, client, P, SIM)
    client.close()
    assert ep.outcome == "success", ep.summary()
    assert client.ignored > 0  # duplicated or stale replies were seen and ignored
    local = agent_episode(scenario)
    assert ep.goals_reached == local.goals_reached


def test_watchdog_holds_the_robot_without_decisions():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind((LOOPBACK, 0))
        silent_port = s.getsockname()[1]  # bound, never answers
        scenario = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(5.0, 2.0),), (Obstacle(3.0, 3.5),))
        client = RemoteController(LOOPBACK, silent_port, reply_timeout=0.01, attempts=1, watchdog_ticks=2)
        ep = run_episode(scenario, client, P, SIM.replace(max_time=1.0))
        client.close()
    assert ep.outcome == "timeout" and client.faults_at == list(range(10))
    assert np.all(ep.robot == ep.robot[0])  # no decision ever: it never moved
    assert set(ep.rules) == {"watchdog:hold"}


def distinct_sessions(port, n, start):
    """n runs, each from its own socket (address), each a handshake and one decided percept."""
    for i in range(start, start + n):
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(10)
            token = handshake(s, port, client=f"id_{i}")
            assert request(s, port, percept(0, 0.0, token, robot={"x": 1.0 + (i % 7) * 0.1, "y": 2.0}))["type"] \
                == "decision"


def test_memory_stays_flat_over_many_distinct_clients_and_restarts():
    """Issue 9 item 3 (a smaller run than the 100,000 ids of `make bench`'s soak): missions are ended
    on eviction and agent atoms reused. The old server grew about 3.6 kB per client id (5.4 MB here)."""
    s = Server(extra=("--max-clients", "16"))
    try:
        distinct_sessions(s.port, 200, 0)  # warm up: every slot used, allocator settled
        base = s.rss_kb()
        distinct_sessions(s.port, 1500, 200)
        grown = s.rss_kb() - base
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:  # restarts of one session
            sock.settimeout(10)
            token = handshake(sock, s.port, "restarts")
            for i in range(1000):
                request(sock, s.port, percept(i % 2, 0.0, token))
        grown_restarts = s.rss_kb() - base - grown
        stats = s.stats()
    finally:
        s.stop()
    assert stats["clients_evicted"] >= 1700 - 16 and stats["missions_ended"] == stats["clients_evicted"]
    assert stats["missions_started"] >= 1700 + 500  # every other percept a new episode (t = 0, seq back to 0)
    print(f"RSS {base} kB after 200 ids; +{grown} kB over 1500 more ids; +{grown_restarts} kB over 500 restarts")
    assert grown < 2000, f"RSS grew {grown} kB over 1500 client ids"
    assert grown_restarts < 2000, f"RSS grew {grown_restarts} kB over 500 restarts"


def test_a_shared_key_signs_every_datagram_and_unsigned_ones_are_dropped(tmp_path):
    key_file = tmp_path / "key"
    key_file.write_bytes(KEY + b"\n")
    s = Server(extra=("--key-file", str(key_file)))
    try:
        scenario = random_scenario(5, 2, 12, P, SIM)
        good = RemoteController(LOOPBACK, s.port, key=KEY)
        ep = run_episode(scenario, good, P, SIM)
        good.close()
        assert good.faults_at == [] and ep.outcome == agent_episode(scenario).outcome
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
            sock.settimeout(0.5)
            send(sock, s.port, pr.hello_message(1, "nokey", "1" * 32))  # unsigned
            send(sock, s.port, pr.encode(pr.hello_message(1, "badkey", "1" * 32), b"x" * 32))  # wrong key
            with pytest.raises(TimeoutError):
                sock.recvfrom(9000)
            sock.settimeout(10)
            send(sock, s.port, pr.hello_message(1, "key", "1" * 32), key=KEY)
            raw = sock.recvfrom(9000)[0]
            assert pr.verify(raw, KEY) and pr.parse_reply(raw).nonce == "1" * 32
        bad = RemoteController(LOOPBACK, s.port, reply_timeout=0.02, attempts=1)
        run_episode(scenario, bad, P, SIM.replace(max_time=0.3))
        bad.close()
        assert bad.faults_at == [0, 1, 2] and s.stats()["unauthenticated"] >= 5
    finally:
        s.stop()


def test_serve_and_simulate_refuse_a_non_loopback_address_without_allow_remote(tmp_path):
    from click.testing import CliRunner

    from qlkb.cli import _remote_checks, main

    r = CliRunner().invoke(main, ["serve", "--kb", KB, "--host", "0.0.0.0", "--port", "0"])
    assert r.exit_code == 2 and "'0.0.0.0' is not a loopback address" in r.output and "--allow-remote" in r.output
    r = CliRunner().invoke(main, ["simulate", "--kb", KB, "--remote", "192.0.2.1:5800"])
    assert r.exit_code == 2 and "'192.0.2.1' is not a loopback address" in r.output
    short = tmp_path / "key"
    short.write_text("abc\n")
    r = CliRunner().invoke(main, ["serve", "--kb", KB, "--port", "0", "--key-file", str(short)])
    assert r.exit_code == 2 and "the key is 3 bytes" in r.output
    r = CliRunner().invoke(main, ["simulate", "--kb", KB, "--key-file", str(short)])
    assert r.exit_code == 2 and "goes with --remote" in r.output
    assert _remote_checks("localhost", False, None, "--host") is None  # loopback needs nothing


def test_allow_remote_warns_when_datagrams_are_not_authenticated(capsys):
    from qlkb.cli import _remote_checks

    assert _remote_checks("192.0.2.1", True, None, "--host") is None  # no traffic: only the check
    assert "192.0.2.1 is not a loopback address; datagrams are NOT authenticated" in capsys.readouterr().err


class KillingController(RemoteController):
    """Kills the server at one tick and starts a new one on the same port some ticks later."""

    def __init__(self, server, kill_at, restart_at, **kw):
        super().__init__(LOOPBACK, server.port, **kw)
        self.server, self.kill_at, self.restart_at = server, kill_at, restart_at

    def act(self, view):
        if view.tick == self.kill_at:
            self.server.stop(kill=True)
        if view.tick == self.restart_at:
            self.server = Server(self.server.port)
        return super().act(view)


def test_server_killed_and_restarted_mid_run():
    first = Server()
    scenario = Scenario(6.05, 4.05, (0.5, 0.5), (Goal(5.5, 3.5),),
                        (Obstacle(2.0, 1.5), Obstacle(3.5, 2.2), Obstacle(4.5, 3.0), Obstacle(1.0, 3.0)))
    client = KillingController(first, kill_at=20, restart_at=28, reply_timeout=0.1, attempts=2, watchdog_ticks=2)
    try:
        ep = run_episode(scenario, client, P, SIM)
    finally:
        client.close()
        client.server.stop()
    assert ep.outcome == "success", ep.summary()
    assert client.handshakes == 2  # the restarted server did not know the token: a new handshake
    assert client.faults_at[0] == 20 and 28 - 20 <= len(client.faults_at) <= 28 - 20 + 3
    held = [t for t in client.faults_at if t >= 20 + 2]  # after the watchdog's two ticks
    for t in held[:-1]:
        assert np.array_equal(ep.robot[t + 1], ep.robot[t])  # stopped while the server was down
    assert np.any(ep.robot[-1] != ep.robot[28])  # and moving again after the restart


# -- the server in process: loops, rate limits, amplification, slots ---------------------------------
@pytest.fixture(scope="module")
def mission():
    from qlkb.instinctive.engine import engine
    from qlkb.remote.server import MissionGoals

    e = engine()
    return MissionGoals(("ball",), (e.load_kb(KB),), e.load_kb(ESCAPE))


class FakeClock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


def in_process(mission, **limits):
    from qlkb.remote.server import DecisionServer, ServerLimits

    clock = FakeClock()
    return DecisionServer(mission, P, SIM, limits=ServerLimits(**limits), monotonic=clock), clock


def welcome(srv, source, client="c"):
    reply = srv.handle(pr.encode(pr.hello_message(1, client, secrets.token_hex(16))), source)
    return pr.parse_reply(reply).token


def decided(srv, source, token, seq=0, t=0.0, **over):
    reply = srv.handle(pr.encode(percept(seq, t, token, **over)), source)
    return None if reply is None else pr.parse_reply(reply)


def test_no_reply_of_a_server_is_answered_so_two_servers_cannot_loop(mission):
    """Issue 9 item 2: a server answered error replies from another server (or itself), forever."""
    a, _ = in_process(mission)
    b, _ = in_process(mission)
    token = welcome(a, ("127.0.0.1", 1))
    replies = [a.handle(pr.encode(pr.hello_message(1, "x", "2" * 32)), ("127.0.0.1", 1)),
               a.handle(pr.encode(percept(0, 0.0, token)), ("127.0.0.1", 1)),
               a.handle(pr.encode(pr.stats_message(4)), ("127.0.0.1", 1))]
    replies += [a.handle(data, ("127.0.0.1", 2)) for data, _ in BAD]
    replies = [r for r in replies if r is not None]
    assert {json.loads(r)["type"] for r in replies} == {"welcome", "decision", "stats_reply", "error"}
    for r in replies:  # a's replies sent to b (or to a itself) as if b had received them
        assert b.handle(r, ("127.0.0.1", 3)) is None and a.handle(r, ("127.0.0.1", 3)) is None
    assert b.stats["not_requests"] == len(replies)


def test_a_datagram_from_the_servers_own_address_is_recognised():
    from qlkb.remote.server import _is_own

    assert _is_own(("127.0.0.1", 5800), ("127.0.0.1", 5800))
    assert _is_own(("10.1.2.3", 5800), ("0.0.0.0", 5800)) and _is_own(("::1", 5800, 0, 0), ("::", 5800, 0, 0))
    assert not _is_own(("127.0.0.1", 5801), ("127.0.0.1", 5800))
    assert not _is_own(("127.0.0.2", 5800), ("127.0.0.1", 5800))


def forge(payload: bytes, src: tuple[str, int], dst: tuple[str, int]) -> None:
    """One UDP datagram with a forged source address, through a raw socket (root only)."""
    import struct

    udp = struct.pack("!HHHH", src[1], dst[1], 8 + len(payload), 0) + payload
    ip = struct.pack("!BBHHHBBH4s4s", 0x45, 0, 20 + len(udp), 0, 0, 64, socket.IPPROTO_UDP, 0,
                     socket.inet_aton(src[0]), socket.inet_aton(dst[0]))
    with socket.socket(socket.AF_INET, socket.SOCK_RAW, socket.IPPROTO_RAW) as raw:
        raw.sendto(ip + udp, (dst[0], 0))


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0, reason="forging a source address needs root")
def test_a_forged_datagram_from_the_servers_own_address_is_dropped_by_the_serving_loop(server):
    """Issue 9 item 2 end to end (bench/attack.py does the same): a bad request whose source is the
    server's own address would have it answer itself forever; the loop drops it, counted."""
    before = server.stats()
    bad = pr.encode(pr.padded({"v": 1, "type": "percept", "seq": 1}))  # big enough to get an error reply
    forge(bad, (LOOPBACK, server.port), (LOOPBACK, server.port))
    after = server.stats()
    for _ in range(50):  # the forged datagram may still be on its way when the first stats request is answered
        if after.get("own_address", 0) > before.get("own_address", 0):
            break
        after = server.stats()
    assert after.get("own_address", 0) == before.get("own_address", 0) + 1
    assert after["datagrams"] - before["datagrams"] <= 52  # the forged one and the stats requests: no loop
    assert after.get("errors_sent", 0) == before.get("errors_sent", 0)


def test_error_replies_are_rate_limited_per_source(mission):
    srv, clock = in_process(mission, reply_rate=10.0, reply_burst=20)
    bad = BAD[5][0]
    answered = sum(srv.handle(bad, ("127.0.0.1", 1)) is not None for _ in range(100))
    assert answered == 20 and srv.stats["replies_rate_limited"] == 80
    assert srv.handle(bad, ("127.0.0.1", 2)) is not None  # another source has its own bucket
    clock.now += 1.0
    assert sum(srv.handle(bad, ("127.0.0.1", 1)) is not None for _ in range(100)) == 10
    srv2, _ = in_process(mission, reply_rate_total=50.0, reply_burst=20)
    assert sum(srv2.handle(bad, ("127.0.0.1", port)) is not None for port in range(1000)) == 50  # all sources


def test_the_rate_table_and_the_handshakes_waiting_are_bounded(mission):
    srv, _ = in_process(mission, sources=100, max_pending=8, reply_rate_total=1e6)
    for port in range(5000):
        srv.handle(pr.encode(pr.hello_message(1, "flood", "3" * 32)), ("127.0.0.1", port))
    assert len(srv._limit) == 100 and len(srv.pending) == 8 and srv.stats["handshakes_expired"] == 5000 - 8


def test_a_hello_flood_does_not_take_a_running_session(mission):
    srv, _ = in_process(mission, max_pending=8)
    token = welcome(srv, ("127.0.0.1", 1))
    assert isinstance(decided(srv, ("127.0.0.1", 1), token), pr.Decision)
    for port in range(2, 500):
        srv.handle(pr.encode(pr.hello_message(1, "flood", "3" * 32)), ("127.0.0.1", port))
    assert isinstance(decided(srv, ("127.0.0.1", 1), token, seq=1, t=0.1), pr.Decision)


def test_agent_slots_are_reused_and_missions_ended_on_eviction(mission):
    """Issue 9 item 3: missions were never ended and every client got a new agent atom."""
    from qlkb.instinctive.engine import engine

    srv, _ = in_process(mission, max_clients=3)
    tokens = [welcome(srv, ("127.0.0.1", port)) for port in range(10)]
    for port, token in enumerate(tokens):
        assert isinstance(decided(srv, ("127.0.0.1", port), token), pr.Decision)
    assert srv.stats["clients_evicted"] == 7 and srv.stats["missions_ended"] == 7
    assert sorted(s.slot for s in srv.sessions.values()) == ["remote_slot_0", "remote_slot_1", "remote_slot_2"]
    assert [s.agent.agent_id for s in srv.sessions.values()] == [s.slot for s in srv.sessions.values()]
    srv.handle(pr.encode(percept(0, 0.0, tokens[0])), ("127.0.0.1", 0))  # evicted: unknown now
    assert srv.stats["session_errors"] == 1
    for i in range(50):  # restarts of one session stay in its slot
        decided(srv, ("127.0.0.1", 9), tokens[9], seq=i % 2, t=0.0)
    assert srv.sessions[tokens[9]].slot in ("remote_slot_0", "remote_slot_1", "remote_slot_2")
    srv._end(srv.sessions[tokens[9]])
    assert engine()._call("cognitive", "mission_state", [srv._free[-1]], 1) is None  # ended in Prolog


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(["hello", "stats", "percept", "garbage"]), pad=st.integers(0, 1200),
       extra=st.dictionaries(st.sampled_from(["x", "client", "goal", "nonce", "seq", "v"]), JSONISH, max_size=2))
def test_no_reply_but_a_decision_is_larger_than_its_request(mission, kind, pad, extra):
    """Issue 9 item 6: a stats reply was 3x its request (an amplifier)."""
    srv, _ = in_process(mission)
    if kind == "hello":
        doc = {**pr.hello_message(1, "amp", "4" * 32), **extra}
    elif kind == "stats":
        doc = {"v": 1, "type": "stats", "seq": 1, **extra}
    elif kind == "percept":
        doc = {**percept(1, 0.1, "5" * 32), **extra}
    else:
        doc = {"v": 1, "type": "dance", **extra}
    doc["pad"] = " " * pad
    data = json.dumps(doc).encode()
    reply = srv.handle(data, ("127.0.0.1", 7))
    if reply is not None:
        assert len(reply) <= len(data) and json.loads(reply)["type"] != "decision"


def test_a_stats_reply_with_every_counter_huge_still_fits_a_padded_request(mission):
    srv, _ = in_process(mission)
    for name in ("datagrams", "decisions", "bad", "not_requests", "unauthenticated", "duplicates", "stale",
                 "missions_started", "missions_ended", "clients_evicted", "handshakes", "handshakes_expired",
                 "session_errors", "errors_sent", "replies_rate_limited", "replies_too_large", "internal_errors",
                 "own_address", "receive_errors", "send_errors", "stats_requests"):
        srv.stats[name] = 10**15
    data = pr.encode(pr.stats_message(9))
    reply = srv.handle(data, ("127.0.0.1", 7))
    assert reply is not None and len(data) == pr.MIN_PADDED and len(reply) <= len(data)


def test_any_exception_on_a_datagrams_path_is_a_counted_drop_or_an_error_reply(mission, monkeypatch):
    from qlkb.remote import server as server_mod

    srv, _ = in_process(mission)
    token = welcome(srv, ("127.0.0.1", 1))
    for exc in (RecursionError, MemoryError, KeyError, AttributeError):
        def boom(_data, exc=exc):
            raise exc("boom")

        monkeypatch.setattr(server_mod, "parse_request", boom)
        assert srv.handle(b"{}", ("127.0.0.1", 1)) is None
    monkeypatch.undo()
    assert srv.stats["internal_errors"] == 4
    decided(srv, ("127.0.0.1", 1), token)
    monkeypatch.setattr(srv.sessions[token].agent, "act", lambda view: 1 / 0)
    err = decided(srv, ("127.0.0.1", 1), token, seq=1, t=0.1)
    assert isinstance(err, pr.ErrorReply) and err.code == "internal" and "ZeroDivisionError" in err.error


def test_the_client_sends_the_64_nearest_obstacles_when_there_are_more():
    """The protocol takes at most 64 obstacles; `simulate` allows 200: the nearest surfaces go."""
    from qlkb.reactive.simulator import View
    from qlkb.reactive.world import ObstacleField

    obstacles = tuple(Obstacle(0.3 + 0.05 * i, 0.3 + 0.035 * (i % 90), radius=0.05 + 0.001 * (i % 7))
                      for i in range(100))
    scenario = Scenario(6.05, 4.05, (3.0, 2.0), (Goal(5.0, 2.0),), obstacles)
    client = RemoteController(LOOPBACK, 9)
    client.reset(scenario, P, SIM)
    field = ObstacleField(scenario)
    robot = np.array([3.0, 2.0])
    req = client._percept(View(0, None, robot, np.array([5.0, 2.0]), 0, field))
    client.close()
    gaps = np.hypot(*(field.pos - robot).T) - field.radius
    nearest = set(np.argsort(gaps, kind="stable")[:64])
    assert len(req.obstacles) == 64
    assert {(o.x, o.y, o.r) for o in req.obstacles} == {(field.pos[i][0], field.pos[i][1], field.radius[i])
                                                        for i in nearest}
    assert len(pr.encode(pr.percept_message(req), KEY)) <= pr.MAX_DATAGRAM

"""The levels as two processes over loopback UDP: protocol, identity with in-process runs, bad
input, lost/duplicated/reordered datagrams, the watchdog, and a server killed and restarted."""

import json
import random
import re
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import run_episode
from qlkb.reactive.world import Goal, Obstacle, Scenario, random_scenario
from qlkb.remote.client import LinkFaults, RemoteController

from .conftest import ROOT

KB = str(ROOT / "kbs" / "goto_ball_500000.pl")
ESCAPE = str(ROOT / "kbs" / "escape_500000.pl")
P, SIM = Params(), SimParams()
LOOPBACK = "127.0.0.1"


class Server:
    """A `qlkb serve` subprocess on loopback."""

    def __init__(self, port=0):
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "qlkb.cli", "serve", "--kb", KB, "--escape-kb", ESCAPE,
             "--host", LOOPBACK, "--port", str(port)],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
        line = self.proc.stdout.readline()
        match = re.search(r"udp://127\.0\.0\.1:(\d+)", line)
        assert match, (line, self.proc.stderr.read() if self.proc.poll() is not None else "")
        self.port = int(match.group(1))
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:  # warm up: first decisions compile
            s.settimeout(60)
            raw_request(s, self.port, percept(0, 0.0, client="warmup"))

    def stop(self, kill=False):
        (self.proc.kill if kill else self.proc.terminate)()
        self.proc.wait(timeout=20)


@pytest.fixture(scope="module")
def server():
    s = Server()
    yield s
    s.stop()


def agent_episode(scenario):
    from qlkb.experiments.evaluate import ControllerSpec, build_controller

    return run_episode(scenario, build_controller(ControllerSpec("agent", KB, ESCAPE)), P, SIM)


def raw_request(sock, port, doc):
    sock.sendto(doc if isinstance(doc, bytes) else json.dumps(doc).encode(), (LOOPBACK, port))
    return json.loads(sock.recvfrom(9000)[0])


def percept(seq, t, **over):
    doc = {"v": 1, "type": "percept", "seq": seq, "client": "raw", "t": t, "goal": 0,
           "robot": {"x": 1.0, "y": 2.0}, "target": {"x": 5.0, "y": 2.0},
           "obstacles": [{"x": 1.3, "y": 2.3, "r": 0.09}]}
    doc.update(over)
    return doc


def test_raw_socket_client_written_from_the_protocol_doc(server):
    """Only json and socket: the datagrams of docs/protocol.md."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(5)
        d = raw_request(s, server.port, percept(0, 0.0))
        # obstacle 0.42 m to the north-east (R1), goal east (R1): not-safe state 1 (the straight way
        # to the goal keeps out of the obstacle's collision band, so the cognitive level plans nothing)
        assert d["type"] == "decision" and d["seq"] == 0 and d["rule"] == "rule_1"
        assert d["action"] == "southeast" and d["kb"] == "goto_ball_500000" and d["advance"] is False
        assert d["received"] <= d["sent"]
        d = raw_request(s, server.port, percept(1, 0.1, robot={"x": 4.95, "y": 2.0}))
        assert d["action"] == "stop" and d["advance"] is True and d["rule"] == "rule_18"
        assert d["events"][0][0] == "goal_reached" and d["mode"] == "done"
        again = raw_request(s, server.port, percept(1, 0.1, robot={"x": 4.95, "y": 2.0}))
        assert again == d  # a repeated seq gets the same reply, decided once
        stats = raw_request(s, server.port, {"v": 1, "type": "stats", "seq": 2})
        assert stats["stats"]["duplicates"] >= 1 and stats["stats"]["decisions"] >= 2


@pytest.mark.parametrize("seed", [3, 28, 40])
def test_remote_run_is_identical_to_the_in_process_run(server, seed):
    scenario = random_scenario(8, 4, seed, P, SIM)
    local = agent_episode(scenario)
    client = RemoteController(LOOPBACK, server.port, client_id=f"ident{seed}")
    remote = run_episode(scenario, client, P, SIM)
    client.close()
    assert remote.outcome == local.outcome and remote.ticks == local.ticks
    assert np.array_equal(remote.actions, local.actions) and remote.rules == local.rules
    assert remote.events == local.events and np.array_equal(remote.robot, local.robot)
    assert client.faults_at == []


BAD = [
    b"", b"hello", b"\xff\xfe", b"[]", b"42", b'{"v": 1}', b'{"v": 2, "type": "percept", "seq": 1}',
    b'{"v": 1, "type": "dance", "seq": 1}', b'{"v": 1, "type": "percept", "seq": -1}',
    json.dumps(percept(5, 0.5, goal=7)).encode(), json.dumps(percept(5, 0.5, robot={"x": "1", "y": 2})).encode(),
    json.dumps(percept(5, 0.5, robot={"x": 1e9, "y": 2})).encode(),
    json.dumps(percept(5, 0.5, obstacles=[{"x": 1, "y": 1, "r": 0.1}] * 65)).encode(),
    json.dumps(percept(5, 0.5, obstacles=[{"x": 1, "y": 1}])).encode(),
    json.dumps(percept(5, 0.5, extra=1)).encode(), json.dumps(percept(5, 0.5, client="bad name!")).encode(),
    b'{"v":1,"type":"percept","seq":5,"client":"a","t":Infinity,"goal":0,"robot":{"x":1,"y":1},'
    b'"target":{"x":1,"y":1},"obstacles":[]}',
    b"x" * 9000,
]


def test_every_malformed_datagram_gets_an_error_naming_the_problem(server):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(5)
        for data in BAD:
            reply = raw_request(s, server.port, data)
            assert reply["type"] == "error" and reply["error"], data
        checks = {BAD[6]: "version", BAD[7]: "type", BAD[9]: "goal", BAD[10]: "robot.x", BAD[11]: "limit",
                  BAD[12]: "more than 64", BAD[13]: "obstacles[0].r", BAD[14]: "unknown field 'extra'",
                  BAD[17]: "8192"}
        for data, needle in checks.items():
            assert needle in raw_request(s, server.port, data)["error"]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.one_of(
    st.binary(max_size=300),
    st.recursive(st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=10),
                 lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=8), kids, max_size=4),
                 max_leaves=12).map(lambda v: json.dumps(v).encode()),
    st.fixed_dictionaries({"v": st.just(1), "type": st.just("percept"), "seq": st.integers(-5, 10**6),
                           "client": st.text(max_size=5), "t": st.floats(), "goal": st.integers(-2, 3),
                           "robot": st.dictionaries(st.sampled_from("xyr"), st.floats(), max_size=3),
                           "target": st.just({"x": 1, "y": 1}), "obstacles": st.lists(st.just({}), max_size=2)})
    .map(lambda d: json.dumps(d).encode()),
))
def test_fuzzed_datagrams_never_break_the_server(server, data):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(0.5)
        s.sendto(data, (LOOPBACK, server.port))
        try:
            reply = json.loads(s.recvfrom(9000)[0])
        except TimeoutError:
            return  # dropped (e.g. a valid but stale percept) and counted
        assert reply["type"] in ("error", "decision", "stats")


def test_good_clients_are_answered_correctly_during_a_flood_of_bad_ones(server):
    stop = threading.Event()
    sent = [0]

    def flood():
        rng = random.Random(1)
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            deadline = time.monotonic() + 60
            while not stop.is_set() and time.monotonic() < deadline and sent[0] < 200_000:
                s.sendto(rng.choice(BAD) if rng.random() < 0.5 else rng.randbytes(rng.randrange(200)),
                         (LOOPBACK, server.port))
                sent[0] += 1
                if sent[0] % 50 == 0:
                    time.sleep(0.001)

    thread = threading.Thread(target=flood)
    thread.start()
    try:
        scenario = random_scenario(6, 3, 9, P, SIM)
        client = RemoteController(LOOPBACK, server.port, client_id="flooded")
        remote = run_episode(scenario, client, P, SIM)
        client.close()
    finally:
        stop.set()
        thread.join()
    local = agent_episode(scenario)
    assert sent[0] > 1000
    assert remote.outcome == local.outcome and np.array_equal(remote.actions, local.actions)


def test_lost_duplicated_and_reordered_datagrams_are_tolerated(server):
    scenario = random_scenario(5, 2, 12, P, SIM)
    faults = LinkFaults(drop=0.15, duplicate=0.15, reorder=0.1, seed=4)
    client = RemoteController(LOOPBACK, server.port, client_id="lossy", reply_timeout=0.05, faults=faults)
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
    client = KillingController(first, kill_at=20, restart_at=35, client_id="phoenix", reply_timeout=0.1,
                               attempts=3, watchdog_ticks=2)
    try:
        ep = run_episode(scenario, client, P, SIM)
    finally:
        client.close()
        client.server.stop()
    assert ep.outcome == "success", ep.summary()
    assert client.faults_at[0] == 20 and 35 - 20 <= len(client.faults_at) <= 35 - 20 + 3
    held = [t for t in client.faults_at if t >= 20 + 2]  # after the watchdog's two ticks
    for t in held[:-1]:
        assert np.array_equal(ep.robot[t + 1], ep.robot[t])  # stopped while the server was down
    assert np.any(ep.robot[-1] != ep.robot[35])  # and moving again after the restart

"""The lockstep batches' compiled loop (qlkb.experiments.lockstep) gives, scenario by scenario,
what EpisodeRun (the per-tick agent's own code) gives: outcome, ticks, events, reason, path
length and clearance; CPython's hypot in compiled code (sensing.py_hypot) is math.hypot bit for
bit; the missions started from recorded terms (batchcall.MissionStarter) get the same terms."""

from __future__ import annotations

import math
import struct
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from qlkb.experiments.batch import agent_pool, episode_metrics, run_episodes, run_lockstep
from qlkb.experiments.evaluate import Grid
from qlkb.experiments.lockstep import compiled_ok, run_compiled
from qlkb.instinctive.engine import engine
from qlkb.params import Params, SimParams
from qlkb.reactive.scenario_file import load_scenario
from qlkb.reactive.world import Goal, Obstacle, Scenario

ROOT = Path(__file__).resolve().parent.parent
KB = str(ROOT / "kbs" / "goto_ball_500000.pl")
ESCAPE = str(ROOT / "kbs" / "escape_500000.pl")
P = Params()
SIM = SimParams(max_time=25.0)
HARD = sorted(str(p) for p in (ROOT / "suites" / "hard").glob("*.json"))


def _bits(x: float) -> bytes:
    return struct.pack("<d", x)


@settings(max_examples=1500)
@given(st.floats(allow_nan=True, allow_infinity=True), st.floats(allow_nan=True, allow_infinity=True))
def test_py_hypot_is_pythons_hypot_bit_for_bit(a, b):
    """Any two floats (subnormal, huge, infinite, NaN, signed zeros): the same bits as math.hypot."""
    from qlkb.reactive.sensing import py_hypot

    want, got = math.hypot(a, b), py_hypot(a, b)
    assert (math.isnan(want) and math.isnan(got)) or _bits(got) == _bits(want)


def test_py_hypot_is_pythons_hypot_on_the_fields_distances_where_the_c_librarys_is_not():
    """300,000 draws of bench/hypot.py's distribution (bench/hypot.py runs tens of millions):
    no difference from math.hypot, whereas numba's math.hypot (the C library's) differs on some."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_hypot", ROOT / "bench" / "hypot.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    rng = np.random.default_rng(3)
    libm_differ = 0
    for kind in range(3):
        a, b = bench.draws(rng, kind, 100_000)
        ours, libm = np.empty_like(a), np.empty_like(a)
        bench._both(a, b, ours, libm)
        python = np.array([math.hypot(x, y) for x, y in zip(a.tolist(), b.tolist())])
        assert (ours.view(np.int64) == python.view(np.int64)).all()
        libm_differ += int((libm.view(np.int64) != python.view(np.int64)).sum())
    assert libm_differ > 0  # what the port is for


def _results(run, agents, scenarios, sim):
    out = {}
    calls = run(agents, list(enumerate(scenarios)), P, sim,
                lambda i, r: out.__setitem__(i, (r.outcome, r.tick, list(r.events), r.reason, episode_metrics(r))))
    assert sorted(out) == list(range(len(scenarios)))
    return out, calls


def _compare(scenarios, sim=SIM, escape=ESCAPE, width=6, kb=KB):
    assert all(compiled_ok(s) for s in scenarios)
    agents = agent_pool(kb, escape, width)
    reference, ref_calls = _results(run_episodes, agents, scenarios, sim)
    compiled, calls = _results(run_compiled, agents, scenarios, sim)
    for i in range(len(scenarios)):
        assert compiled[i] == reference[i], scenarios[i].name
    assert calls == ref_calls
    return reference


@pytest.mark.parametrize("sim", [SIM, SimParams(max_time=25.0, deliberate=False), SimParams(max_time=1.0)],
                         ids=["deliberate", "no-geometry", "timeouts"])
def test_compiled_loop_gives_the_episode_runs_results_on_the_random_grid(sim):
    scenarios = [s for n in (0, 4, 9) for s, _ in Grid(n, 5, 0.5).scenarios(0, 5, P, sim)]
    results = _compare(scenarios, sim)
    if sim.max_time < 3:
        assert "timeout" in {r[0] for r in results.values()}
    else:
        assert sum(1 for r in results.values() if r[2]) >= 3  # episodes with switches of the meta-rules


def test_compiled_loop_without_the_escape_kb_gives_the_episode_runs_results():
    _compare([s for s, _ in Grid(8, 2, 1.0).scenarios(0, 6, P, SIM)], escape="")


def test_compiled_loop_on_the_hard_suite_gives_the_episode_runs_results():
    """Mixed radii, a smaller field, the shield, subgoals, the escape KB, and the agent ending
    episodes itself (unreachable, gave_up: the answers Python handles)."""
    files = [load_scenario(p, P, SIM) for p in HARD[::9]]
    results = _compare(files, width=8)
    outcomes = {r[0] for r in results.values()}
    assert "success" in outcomes and outcomes & {"unreachable", "gave_up"}


def test_both_loops_count_the_agent_ticks_of_the_whole_batchs_calls_alike():
    """bench/batch.py's figure for the calls that tick the whole batch: both loops count the same
    agent-ticks, those of the calls with every agent in flight, a part of all of them."""
    scenarios = [s for n in (3, 7) for s, _ in Grid(n, 5, 0.5).scenarios(0, 6, P, SIM)]
    agents = agent_pool(KB, ESCAPE, 4)
    counts = []
    for run in (run_episodes, run_compiled):
        timing: dict[str, float] = {}
        calls = run(agents, list(enumerate(scenarios)), P, SIM, lambda i, r: None, timing)
        full = timing["agent_ticks_full"]
        assert full % 4 == 0 and 0 < full < timing["agent_ticks"] <= 4 * calls
        assert 0.0 < timing["prolog_full"] <= timing["prolog"]
        counts.append((calls, timing["agent_ticks"], full))
    assert counts[0] == counts[1]


def test_episodes_that_end_at_the_start_are_given_back_as_the_episode_run_gives_them():
    at_goal = Scenario(6.05, 4.05, (1.0, 1.0), (Goal(1.05, 1.0),), (Obstacle(1.3, 1.0), Obstacle(3.0, 2.0, 0.2)),
                       name="at_goal")
    open_field = Scenario(6.05, 4.05, (0.5, 0.5), (Goal(5.0, 3.0, name="far"),), (), name="open")
    results = _compare([at_goal, open_field, at_goal])
    assert results[0][:2] == ("success", 0) and results[0][2][0][1] == "goal_reached"
    assert _compare([open_field], sim=SimParams(max_time=0.04))[0][:2] == ("timeout", 0)


def test_run_lockstep_runs_what_the_compiled_loop_cannot_apart_with_the_same_results():
    """Several goals and a rolling ball go to EpisodeRun, the others (paths of waypoints
    included) to the compiled loop, in one run_lockstep: every index once, each as alone."""
    files = [load_scenario(p, P, SIM) for p in HARD[40:140:20]]  # crossing and head_on: obstacles on paths
    assert any(o.waypoints for s in files for o in s.obstacles)
    two_goals = Scenario(6.05, 4.05, (0.5, 0.5), (Goal(2.0, 1.0, name="first"), Goal(4.0, 3.0, name="second")),
                         (Obstacle(3.0, 2.0, 0.1, 0.2, -0.1),), name="two_goals")
    rolling = Scenario(6.05, 4.05, (0.5, 3.5), (Goal(4.0, 1.0, 0.1, 0.05),), (Obstacle(2.0, 2.0),), name="rolling")
    scenarios = [two_goals, *files[:2], rolling, *files[2:]]
    assert [compiled_ok(s) for s in scenarios].count(False) == 2
    agents = agent_pool(KB, ESCAPE, 4)
    mixed: dict[int, tuple] = {}
    run_lockstep(agents, scenarios, P, SIM, lambda i, r: mixed.__setitem__(
        i, (r.outcome, r.tick, list(r.events), r.reason, episode_metrics(r))))
    alone, _ = _results(run_episodes, agents, scenarios, SIM)
    assert mixed == alone
    assert [m for _, m, _ in mixed[0][2]].count("goal_reached") >= 1


def test_compiled_loop_on_the_hard_suites_paths_of_waypoints_gives_the_episode_runs_results():
    _compare([load_scenario(p, P, SIM) for p in HARD[50:150:8]], width=6)


@settings(max_examples=12, deadline=None)
@given(st.integers(0, 9), st.integers(0, 10**6), st.sampled_from([0.0, 0.5, 1.0]))
def test_compiled_loop_gives_the_episode_runs_results_on_any_random_scenario(n, seed, dynamic):
    _compare([s for s, _ in Grid(n, seed, dynamic).scenarios(0, 2, P, SIM)], width=2)


_OPTION_FLOATS = st.floats(allow_nan=False, width=64)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(_OPTION_FLOATS, _OPTION_FLOATS, _OPTION_FLOATS), max_size=6),
       st.sampled_from(["ball", "goal_0", "a goal's name"]), _OPTION_FLOATS)
def test_mission_starter_puts_the_terms_start_mission_puts(statics, goal, margin):
    """The arguments built from recorded goals and options and compiled static obstacles are
    the terms FastProlog.put makes of Engine.start_mission's lists, float for float (-0.0 too)."""
    from qlkb.instinctive import fastcall as fc
    from qlkb.instinctive.batchcall import MissionStarter

    e = engine()
    pl = e._pl
    goals = [(goal, "goto_ball_500000")]
    options = {"surround_quadrants": 3, "escape_kb": "escape_500000", "world": ("world", 6.05, 4.05, 0.09),
               "static_obstacles": [("o", *o) for o in statics], "shield_margin": margin, "plan_ahead": "true"}
    starter = MissionStarter(e)
    for _ in range(2):  # recorded the first time, copied the second
        put = starter.put_args("robot_t", goals, options)
        fid = fc.PL_open_foreign_frame()
        try:
            t = fc.PL_new_term_refs(3)
            put(t)
            built = [pl.get(t), pl.get(t + 1), pl.get(t + 2)]
            u = fc.PL_new_term_refs(3)
            pl.put(u, "robot_t")
            pl.put(u + 1, [("goal", n, k) for n, k in goals])
            pl.put(u + 2, [(k, v) for k, v in options.items()])
            generic = [pl.get(u), pl.get(u + 1), pl.get(u + 2)]
        finally:
            fc.PL_discard_foreign_frame(fid)
        assert repr(built) == repr(generic)
    assert starter.put_args("robot_t", goals, {"surround_quadrants": 3}) is None  # no geometry: put as ever


def test_compiled_loop_gives_the_episode_runs_collisions():
    """The KB alone (no geometry, no escape KB) among fast movers: contacts end episodes, as in EpisodeRun."""
    sim = SimParams(max_time=25.0, deliberate=False)
    scenarios = [s for s, _ in Grid(9, 4, 1.0).scenarios(0, 40, P, sim)]
    results = _compare([scenarios[i] for i in (0, 1, 2, 33)], sim, escape="")
    assert [r[0] for r in results.values()].count("collision") == 2


def test_classify_leaves_to_python_every_answer_it_cannot_carry_out_itself():
    """Compass moves and stop of simple answers are taken (and their escape mode kept); a claim
    of success, an ending mode, an unknown action or an answer that is not simple is picked."""
    from qlkb.experiments.lockstep import (
        H_ACTION,
        H_ESCAPE,
        H_FALSE,
        H_GAVE_UP,
        H_STOP,
        H_TRUE,
        H_UNREACHABLE,
        classify,
        handles,
    )

    H = handles(engine()._pl)
    go = engine()._pl.atom("go")
    kb, rule = engine()._pl.atom("kb"), engine()._pl.atom("rule_1")
    rows = np.array([5, 3, 0, 1, 2, 4, 6], dtype=np.int64)
    atoms = np.array([[H[H_ACTION + 2], H[H_FALSE], kb, rule, go],        # east: taken
                      [H[H_STOP], H[H_FALSE], kb, rule, H[H_ESCAPE]],      # stop, escaping: taken
                      [H[H_ACTION], H[H_TRUE], kb, rule, go],              # a claim of success
                      [H[H_ACTION], H[H_FALSE], kb, rule, H[H_UNREACHABLE]],
                      [H[H_ACTION], H[H_FALSE], kb, rule, H[H_GAVE_UP]],
                      [go, H[H_FALSE], kb, rule, go],                      # not an action
                      [H[H_ACTION + 7], H[H_FALSE], kb, rule, go]], dtype=np.uint64)  # not simple
    simple = np.array([True] * 6 + [False])
    action = np.full(7, 99, dtype=np.int64)
    escape_mode = np.zeros(7, dtype=np.bool_)
    picked = classify(rows, atoms, simple, H, action, escape_mode)
    assert picked.tolist() == [2, 3, 4, 5, 6]
    assert action[:2].tolist() == [2, -1] and escape_mode[3] and not escape_mode[5]


_WORDS = st.sampled_from(["east", "stop", "go", "escape", "goto_ball_500000", "shield", "rule_7", "true", "false",
                          "vetoed north: an obstacle within the margin in 0.4 s, a text longer than forty characters"])
_COMMAND_TERMS = st.tuples(
    st.just("command"), _WORDS, st.sampled_from(["true", "false"]), _WORDS,
    st.one_of(_WORDS, st.integers(0, 30)), st.one_of(st.floats(allow_nan=False, width=64), st.integers(0, 1)),
    st.one_of(_WORDS, st.tuples(st.just("detour"), st.sampled_from(["left", "right"]), st.integers(0, 40))),
    st.one_of(st.lists(st.tuples(st.just("event"), _WORDS, st.one_of(_WORDS, st.integers(0, 9))), max_size=20),
              st.lists(st.tuples(st.sampled_from(["event", "other"]), _WORDS, _WORDS), max_size=3)))


@settings(max_examples=80, deadline=None)
@given(st.lists(_COMMAND_TERMS, max_size=8), st.randoms(use_true_random=False))
def test_array_reader_reads_the_answers_it_is_asked_for_as_the_generic_reader_does(commands, rnd):
    """The lockstep loop's reader: the atoms of every answer into arrays, and the answers picked
    (all those that are not simple, and any others) as the CognitiveCommands _command(get(...))
    gives: events of atoms read in compiled code, any other shape by FastProlog.get."""
    from qlkb.instinctive import fastcall as fc
    from qlkb.instinctive.batchcall import array_reader
    from qlkb.instinctive.engine import _command

    pl = engine()._pl
    chosen: list[int] = []

    def pick(atoms, simple):
        chosen[:] = sorted({i for i in range(len(simple)) if not simple[i] or rnd.random() < 0.5})
        return np.array(chosen, dtype=np.int64)

    fid = fc.PL_open_foreign_frame()
    try:
        t = fc.PL_new_term_ref()
        pl.put(t, list(commands))
        want = [_command(c) for c in pl.get(t)]
        atoms, picked, got = array_reader(pl, len(commands), pick)(t)
    finally:
        fc.PL_discard_foreign_frame(fid)
    assert picked.tolist() == chosen
    assert repr(got) == repr([want[i] for i in chosen])
    for i, c in enumerate(want):  # every answer's action, advance and mode handles, where they are atoms
        if isinstance(commands[i][6], str) and isinstance(commands[i][4], str):
            assert [pl._name(a) for a in atoms[i, [0, 1, 4]].tolist()] == [c.action, commands[i][2], c.mode]


def test_a_closed_mission_starter_puts_missions_as_start_mission_does():
    from qlkb.instinctive.batchcall import MissionStarter

    starter = MissionStarter(engine())
    options = {"world": ("world", 6.05, 4.05), "static_obstacles": [("o", 1.0, 2.0, 0.09)]}
    assert starter.put_args("robot_c", [("ball", "kb")], options) is not None
    starter.close()
    assert starter.put_args("robot_c", [("ball", "kb")], options) is None


def test_the_batch_terms_code_cached_by_one_process_builds_and_reads_right_in_another():
    """Regression for caching batchcall's compiled code: it calls libswipl by name, never by an
    address of the process that compiled it, so another process loads it from the cache (no
    compiling) and builds and reads the same terms with its own libswipl."""
    import subprocess
    import sys

    from qlkb.instinctive.batchcall import warm_up_lockstep

    engine().warm_up_batches()
    warm_up_lockstep(engine()._pl)  # compiled (or loaded) here, so cached for the child
    child = r"""
import numpy as np
from qlkb.cognitive.agent import TickInputs
from qlkb.instinctive import batchcall, fastcall as fc
from qlkb.instinctive.engine import engine
e = engine(); pl = e._pl
e.warm_up_batches(); batchcall.warm_up_lockstep(pl)
x = TickInputs(("not_safe", "r2", "r3", "west"), 7, 2, "moving", "true", "false", "south",
               (1.25, -0.0, 3.5, 2.0, np.array([[1.0, 2.0, 0.09, -0.1, 0.0]])), ("safe", "r1", "r4", "east"))
fid = fc.PL_open_foreign_frame()
t = fc.PL_new_term_refs(3)
batchcall.BatchBuilder(pl).fill(["robot_x"], [x])(t)
got = [pl.get(t), pl.get(t + 1), pl.get(t + 2)]
p, s = x.terms()
assert repr(got) == repr([["robot_x"], [p], [s]]), got
pl.put(t, [("command", "east", "false", "kb", "rule_3", 0.5, "go", [("event", "shield", "vetoed")])])
_, picked, commands = batchcall.array_reader(pl, 1, lambda a, simple: np.flatnonzero(~simple))(t)
assert commands[0].events == [("shield", "vetoed")] and commands[0].action == "east", commands
fc.PL_discard_foreign_frame(fid)
missed = sum(sum(f.stats.cache_misses.values()) for f in (batchcall._build, batchcall._read, batchcall._read_events))
print("misses", missed)
"""
    out = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "misses 0" in out.stdout


_COORD = st.floats(0.1, 0.9)


@st.composite
def _worlds(draw):
    """A scenario of any field, radii and obstacles that stand, bounce, or follow paths of
    waypoints (one point, repeated points, any speed), one still goal."""
    length, width = draw(st.floats(3.0, 8.0)), draw(st.floats(2.5, 6.0))

    def point():
        return (draw(_COORD) * length, draw(_COORD) * width)

    obstacles = []
    for _ in range(draw(st.integers(0, 6))):
        x, y = point()
        radius = draw(st.floats(0.05, 0.3))
        kind = draw(st.sampled_from(["static", "bouncing", "path"]))
        if kind == "bouncing":
            obstacles.append(Obstacle(x, y, radius, draw(st.floats(-0.4, 0.4)), draw(st.floats(-0.4, 0.4))))
        elif kind == "path":
            way = [point() for _ in range(draw(st.integers(1, 3)))]
            if draw(st.booleans()):
                way = [way[0]] * len(way) if draw(st.booleans()) else [way[0], way[0], *way]  # parked, repeated
            obstacles.append(Obstacle(x, y, radius, waypoints=tuple(way), speed=draw(st.sampled_from([0.0, 0.1, 0.35]))))
        else:
            obstacles.append(Obstacle(x, y, radius))
    return Scenario(length, width, point(), (Goal(*point()),), tuple(obstacles), name="drawn")


@settings(max_examples=15, deadline=None)
@given(st.lists(_worlds(), min_size=1, max_size=3))
def test_compiled_loop_gives_the_episode_runs_results_in_any_world(worlds):
    _compare(worlds, sim=SimParams(max_time=6.0), width=2)


ABSTRACTIONS = ROOT / "kbs" / "abstractions"


@pytest.mark.parametrize("kb, escape", [(ABSTRACTIONS / "goto_ball_s8_r2_motion_3000000.pl", ESCAPE),
                                        (KB, ABSTRACTIONS / "goto_ball_r2_motion_2000000.pl"),
                                        (ABSTRACTIONS / "goto_ball_side_band_2000000.pl", ESCAPE),
                                        (ABSTRACTIONS / "goto_ball_side_q2_band_3000000.pl", ESCAPE)],
                         ids=["kb-of-another-abstraction", "escape-kb-of-another-abstraction",
                              "kb-with-the-obstacle-side", "kb-with-the-side-and-the-second-obstacle"])
def test_compiled_loop_senses_the_percepts_of_kbs_of_other_abstractions_as_the_agent_does(kb, escape):
    """The state features (sectors, rings, motion, the second obstacle, the side) sensed with the
    KB's own radii and threshold, its facts, for the goal KB or the escape KB: EpisodeRun's results
    (KBAgent.percept_of). The side KBs were merged after the compiled loop was written: their
    batched agent first sensed no side (every state taken as `left`), which this case catches."""
    scenarios = [s for n in (4, 9) for s, _ in Grid(n, 6, 0.5).scenarios(0, 4, P, SIM)]
    _compare(scenarios, kb=str(kb), escape=str(escape))

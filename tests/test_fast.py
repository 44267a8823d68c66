"""The fast paths agree with the references: learner vs plain Python, memoised vs per-tick
decisions, one process vs several (spawn) vs a Dask cluster."""

import sys

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from qlkb.experiments.evaluate import ControllerSpec, build_controller, evaluate, evaluation_scenario
from qlkb.experiments.fast import OUTCOME_NAMES, decision_table, scenario_arrays, simulate_batch
from qlkb.learning.qlearning import train
from qlkb.params import Params, SimParams
from qlkb.reactive.scenario_file import load_scenario, save_scenario
from qlkb.reactive.simulator import run_episode
from qlkb.reactive.world import Goal, Obstacle, Scenario

from .conftest import ROOT

sys.path.insert(0, str(ROOT / "bench"))
from reference import evaluate_reference, train_reference  # noqa: E402

P, SIM = Params(), SimParams()
KB = str(ROOT / "kbs" / "goto_ball_500000.pl")
SPECS = [ControllerSpec("kb", KB), ControllerSpec("kb", str(ROOT / "kbs" / "goto_ball_10000.pl")),
         ControllerSpec("qtable", qtable=str(ROOT / "kbs" / "goto_ball_500000.qtable.json")),
         ControllerSpec("greedy")]


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2**40), episodes=st.integers(50, 1500), gamma=st.sampled_from([0.9, 0.5]))
def test_compiled_learner_equals_the_plain_python_reference(seed, episodes, gamma):
    params = P.replace(episodes=episodes, seed=seed, gamma=gamma)
    (fast,) = train(params)
    assert np.array_equal(train_reference(params, episodes), fast.q)


@settings(max_examples=16, deadline=None)
@given(seed=st.integers(0, 2**63 - 1), episodes=st.integers(150, 600), task=st.sampled_from(["goto_ball", "escape"]),
       learning_rate=st.sampled_from(["1", "0.3", "1/n"]), exit_update=st.sampled_from(["carry", "end"]),
       epsilon=st.sampled_from([1.0, 0.5, 0.1]))
def test_every_learner_variant_equals_the_plain_python_reference(seed, episodes, task, learning_rate, exit_update,
                                                                 epsilon):
    params = P.replace(episodes=episodes, seed=seed, task=task, learning_rate=learning_rate,
                       exit_update=exit_update, epsilon=epsilon)
    (fast,) = train(params)
    assert np.array_equal(train_reference(params, episodes), fast.q)
    assert fast.visits.sum() > 0


@pytest.mark.parametrize("variant", [
    dict(learning_rate="1", exit_update="end"),                   # the paper's learner (the shipped paper KB)
    dict(learning_rate="0.3", epsilon=0.2),
    dict(task="escape", learning_rate="1/n", epsilon=0.5),
])
def test_named_learner_variants_equal_the_reference(variant):
    params = P.replace(episodes=2000, seed=11, **variant)
    (fast,) = train(params)
    ref = train_reference(params, 2000)
    assert np.array_equal(ref, fast.q)
    assert np.count_nonzero(ref) > 40  # most of the table was learned


def test_memoised_decisions_give_the_rows_of_asking_prolog_every_tick():
    memo = evaluate(SPECS, [3, 6, 9], 12, 2, P, SIM)
    assert memo == evaluate(SPECS, [3, 6, 9], 12, 2, P, SIM, decisions="prolog")
    assert memo[:6] == evaluate_reference([KB, SPECS[1].kb], [3, 6, 9], 12, 2, P, SIM)


def test_one_and_two_spawned_workers_give_identical_tables(spawn_pool):
    specs = SPECS + [ControllerSpec("agent", KB, str(ROOT / "kbs" / "escape_500000.pl"))]
    alone = evaluate(specs, [4, 8], 10, 5, P, SIM, chunk=4)
    assert evaluate(specs, [4, 8], 10, 5, P, SIM, executor=spawn_pool, chunk=4) == alone


def test_a_dask_local_cluster_gives_the_same_table(dask_executor):
    alone = evaluate(SPECS, [5], 16, 7, P, SIM, chunk=5)
    assert evaluate(SPECS, [5], 16, 7, P, SIM, executor=dask_executor, chunk=5) == alone


RADII = (0.05, 0.09, 0.2, 0.4, 0.7, 1.0)


def _free(x, y, r, placed, gap):
    return all(np.hypot(x - px, y - py) - r - pr >= gap for px, py, pr in placed)


def _mixed_scenario(i: int) -> Scenario:
    """Scenario i of a set with mixed radii (0.05 to 2 m), static, bouncing and patrolling obstacles."""
    rng = np.random.default_rng([13, i])
    L, W = P.field_length, P.field_width
    robot = (float(rng.uniform(0.3, 1.5)), float(rng.uniform(0.3, W - 0.3)))
    goal = (float(rng.uniform(L - 1.5, L - 0.3)), float(rng.uniform(0.3, W - 0.3)))
    obstacles = []
    if i == 0:  # a 2 m obstacle (the largest a scenario file allows) fills the east; the goal is west
        goal = (1.6, 0.4)
        obstacles.append(Obstacle(L - 2.0, 2.0, 2.0))
    placed = [(*robot, P.robot_radius + 0.3), (*goal, P.rad_vz + 0.1)] + [(o.x, o.y, o.radius) for o in obstacles]
    while len(obstacles) < 5:
        r = float(rng.choice(RADII))
        x, y = float(rng.uniform(r, L - r)), float(rng.uniform(r, W - r))
        if not _free(x, y, r, placed, 0.05):
            continue
        kind = len(obstacles) % 3
        if kind == 1:  # bounces off the walls
            vx, vy = rng.uniform(-0.4, 0.4, 2)
            obstacles.append(Obstacle(x, y, r, float(vx), float(vy)))
        elif kind == 2:  # patrols a closed path of two or three waypoints
            wps = tuple((float(rng.uniform(r, L - r)), float(rng.uniform(r, W - r))) for _ in range(2 + i % 2))
            obstacles.append(Obstacle(x, y, r, waypoints=wps, speed=float(rng.uniform(0.1, 0.5))))
        else:
            obstacles.append(Obstacle(x, y, r))
        placed.append((x, y, r))
    return Scenario(L, W, robot, (Goal(*goal),), tuple(obstacles), name=f"mixed_{i}")


@pytest.fixture(scope="module")
def mixed_files(tmp_path_factory):
    """Scenario files (written and read back) with mixed radii, moving obstacles and waypoints."""
    folder = tmp_path_factory.mktemp("mixed")
    return [load_scenario(save_scenario(folder / f"mixed_{i}.json", _mixed_scenario(i), P, SIM), P, SIM)
            for i in range(16)]


def test_the_mixed_scenario_files_have_what_they_are_for(mixed_files):
    radii = {o.radius for s in mixed_files for o in s.obstacles}
    assert 2.0 in radii and len(radii & set(RADII)) >= 5
    assert all(any(o.waypoints for o in s.obstacles) and any(o.vx or o.vy for o in s.obstacles) for s in mixed_files)


@pytest.mark.parametrize("kb", [KB, str(ROOT / "kbs" / "paper_goto_ball_500000.pl")])
def test_the_compiled_path_gives_each_scenario_files_outcome_and_ticks_of_asking_prolog_every_tick(kb, mixed_files):
    """Per scenario, not aggregates: the fast path against the simulator with decide/5 every tick."""
    spec = ControllerSpec("kb", kb)
    controller = build_controller(spec)
    per_tick = []
    for s in mixed_files:
        episode = run_episode(s, controller, P, SIM)
        per_tick.append((s.name, episode.outcome, episode.ticks))
    table = decision_table(controller.kb.name)
    codes, ticks, *_ = simulate_batch(table, scenario_arrays(mixed_files), P, SIM, P.field_length, P.field_width)
    fast = [(s.name, OUTCOME_NAMES[c], int(t)) for s, c, t in zip(mixed_files, codes, ticks)]
    assert fast == per_tick
    outcomes = {o for _, o, _ in per_tick}
    assert {"success", "collision"} <= outcomes, per_tick  # the set exercises both ends


def test_stop_has_one_code_and_the_fast_path_holds_still_on_it():
    from qlkb.experiments import fast
    from qlkb.learning import abstraction
    from qlkb.reactive import bodies, simulator

    assert fast.STOP == bodies.STOP == simulator.STOP == abstraction.STOP == -1
    assert fast.SUCCESS not in range(8) and fast.SUCCESS != fast.STOP
    table = decision_table(build_controller(SPECS[0]).kb.name)
    assert set(np.unique(table)) <= set(range(8)) | {fast.SUCCESS, fast.STOP}
    still = np.full((4, 4, 4, 8), fast.STOP, dtype=np.int8)
    # an obstacle 0.71 m to the north-west: STOP read as a compass index (-1: north-west) would hit it
    s = Scenario(6.05, 4.05, (2.0, 2.0), (Goal(5.0, 3.0),), (Obstacle(1.5, 2.5, 0.3),))
    codes, ticks, *_ = simulate_batch(still, scenario_arrays([s]), P, SIM.replace(max_time=2.0), 6.05, 4.05)
    assert (OUTCOME_NAMES[codes[0]], ticks[0]) == ("timeout", 20)
    nw = np.full((4, 4, 4, 8), 7, dtype=np.int8)
    codes, ticks, *_ = simulate_batch(nw, scenario_arrays([s]), P, SIM.replace(max_time=2.0), 6.05, 4.05)
    assert OUTCOME_NAMES[codes[0]] == "collision" and ticks[0] < 20


def test_the_compiled_path_gives_each_random_scenarios_outcome_and_ticks_of_asking_prolog_every_tick():
    """The evaluation's own random scenarios, scenario by scenario (not only the aggregate rows)."""
    controller = build_controller(SPECS[1])
    scenarios = [evaluation_scenario(2, n, i, 0.5, P, SIM) for n in (3, 6, 9) for i in range(8)]
    per_tick = [(e.outcome, e.ticks) for e in (run_episode(s, controller, P, SIM) for s in scenarios)]
    codes, ticks, *_ = simulate_batch(decision_table(controller.kb.name), scenario_arrays(scenarios), P, SIM,
                                  P.field_length, P.field_width)
    assert [(OUTCOME_NAMES[c], int(t)) for c, t in zip(codes, ticks)] == per_tick

"""The agent's three levels together: escape when surrounded, missions, baselines on the same worlds."""

import math

import numpy as np
import pytest

from qlkb.cognitive.agent import KBAgent
from qlkb.experiments.baselines import QTableController, load_q_table
from qlkb.experiments.evaluate import ControllerSpec, evaluate, evaluation_scenario, wilson_interval
from qlkb.instinctive.controller import InstinctiveController
from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import run_episode
from qlkb.reactive.world import Goal, Obstacle, Scenario, random_scenario

from .conftest import ESCAPE, KB, ROOT

P, SIM = Params(), SimParams()


def surrounded_scenario():
    """The robot in the not-safe zone of three static obstacles, north-east, north-west and south-west."""
    rx, ry = 3.0, 2.0
    around = [Obstacle(rx + 0.42 * math.cos(a), ry + 0.42 * math.sin(a))
              for a in (math.radians(40), math.radians(135), math.radians(230))]
    return Scenario(6.05, 4.05, (rx, ry), (Goal(5.5, 1.2),), tuple(around), name="surrounded")


def test_surrounded_robot_switches_to_the_escape_kb_and_back(kbs):
    kb, escape = kbs
    ep = run_episode(surrounded_scenario(), KBAgent(kb, escape), P, SIM)
    rules = [(m, w) for _, m, w in ep.events]
    assert rules[0] == ("surrounded", f"{kb.name} -> {escape.name}")
    assert ("escape_done", f"{escape.name} -> {kb.name}") in rules
    assert set(ep.kbs[:3]) == {escape.name} and ep.kbs[-1] == kb.name
    assert ep.outcome == "success" and rules[-1][0] == "goal_reached"
    first_switch = ep.events[0][0]
    assert first_switch == 0 and ep.modes[0] == "escape"


def test_without_an_escape_kb_nothing_escapes(kbs):
    kb, _ = kbs
    ep = run_episode(surrounded_scenario(), KBAgent(kb, None), P, SIM)
    assert all(m != "surrounded" for _, m, _ in ep.events)
    assert set(ep.kbs) == {kb.name}


def test_three_goal_mission_among_moving_obstacles_completes(kbs):
    kb, escape = kbs
    scenario = random_scenario(6, 3, 11, P, SIM, n_goals=3)
    assert scenario.n_dynamic == 3 and len(scenario.goals) == 3
    ep = run_episode(scenario, KBAgent(kb, escape), P, SIM)
    assert ep.outcome == "success" and ep.goals_reached == 3
    reached = [t for t, m, _ in ep.events if m == "goal_reached"]
    assert len(reached) == 3 and reached == sorted(reached)
    for t, goal in zip(reached, scenario.goals):  # each goal reached where it is
        assert math.hypot(*(ep.robot[t] - (goal.x, goal.y))) <= P.rad_vz
    assert ep.goal_index[-1] == 2


@pytest.mark.parametrize("kb_name", ["goto_ball_10000", "goto_ball_500000"])
def test_raw_q_table_takes_the_kb_decision_at_every_tick(engine, kb_name):
    kb = engine.load_kb(ROOT / "kbs" / f"{kb_name}.pl")
    q = QTableController(load_q_table(ROOT / "kbs" / f"{kb_name}.qtable.json"))
    prolog = InstinctiveController(kb)
    ticks = 0
    for i in range(40):
        scenario = evaluation_scenario(5, 3 + i % 7, i, 0.5, P, SIM)
        a = run_episode(scenario, q, P, SIM)
        b = run_episode(scenario, prolog, P, SIM)
        assert a.outcome == b.outcome and a.ticks == b.ticks
        assert np.array_equal(a.actions, b.actions) and a.rules == b.rules
        ticks += a.ticks
    assert ticks > 1000


def test_evaluation_is_reproducible_and_pinned():
    """Seeded, so deterministic: the outcome counts and mean times of every row are pinned (the
    agent succeeds in all 24; greedy collides 4 times in 12 with 8)."""
    specs = [ControllerSpec("agent", str(KB), str(ESCAPE)), ControllerSpec("greedy")]
    a = evaluate(specs, [3, 8], 12, 3, P, SIM)
    assert a == evaluate(specs, [3, 8], 12, 3, P, SIM)
    got = [(r["controller"], r["obstacles"], r["dynamic"], r["scenarios"],
            *(round(r[o] * 12) for o in ("success", "collision", "timeout")), round(r["mean_time"], 6)) for r in a]
    assert got == [("agent", 3, 1, 12, 12, 0, 0, 5.641667), ("agent", 8, 4, 12, 12, 0, 0, 6.066667),
                   ("greedy", 3, 1, 12, 12, 0, 0, 5.516667), ("greedy", 8, 4, 12, 8, 4, 0, 5.6375)]
    for row in a:
        for outcome in ("success", "collision", "timeout"):
            k = round(row[outcome] * 12)
            assert row[outcome] == k / 12
            assert (row[f"{outcome}_lo"], row[f"{outcome}_hi"]) == wilson_interval(k, 12)


def test_wilson_interval():
    lo, hi = wilson_interval(490, 500)
    assert 0.963 < lo < 0.965 and 0.989 < hi < 0.991
    assert wilson_interval(0, 10)[0] == 0.0 and wilson_interval(10, 10)[1] == pytest.approx(1.0)
    assert wilson_interval(0, 10)[1] == pytest.approx(0.2775, abs=1e-4)

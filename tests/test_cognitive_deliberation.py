"""The deliberating cognitive level on small scenarios: shield, planned subgoals, honest outcomes.

Each scenario is one that defeats the reactive meta-rules alone (``SimParams(deliberate=False)``);
the outcomes are the simulator's (the world decides), the events the cognitive level's log.
"""

import json
import math

import numpy as np
import pytest

from qlkb.cognitive.agent import KBAgent
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import sense
from qlkb.reactive.simulator import View, run_episode
from qlkb.reactive.world import Goal, Obstacle, ObstacleField, Scenario, random_scenario

from .conftest import ESCAPE, KB

P, SIM = Params(), SimParams()


def scenario(robot, goal, obstacles, name):
    return Scenario(6.05, 4.05, robot, (Goal(*goal),), tuple(obstacles), name=name)


def wall():
    """A wall of touching obstacles across the way, x = 3, y 1.0..3.0."""
    return scenario((1.0, 2.0), (5.0, 2.0), [Obstacle(3.0, 1.0 + 0.17 * k) for k in range(12)], "wall")


def u_pocket():
    """The robot inside a U open towards it, the goal behind the U's base."""
    base = [Obstacle(3.0, 1.2 + 0.178 * k) for k in range(10)]
    arms = [Obstacle(2.0 + 0.2125 * k, y) for k in range(5) for y in (1.2, 2.8)]
    return scenario((2.3, 2.0), (4.5, 2.0), base + arms, "u_pocket")


def sealed_ring():
    """The goal inside a closed ring of obstacles."""
    ring = [Obstacle(3.0 + 0.8 * math.cos(a * math.pi / 12), 2.0 + 0.8 * math.sin(a * math.pi / 12))
            for a in range(24)]
    return scenario((1.0, 2.0), (3.0, 2.0), ring, "sealed_ring")


def goal_in_band():
    """Every point of the goal's victory zone is in an obstacle's collision band."""
    return scenario((1.0, 2.0), (4.0, 2.0), [Obstacle(4.13, 2.0), Obstacle(3.87, 2.0)], "goal_in_band")


def head_on():
    return scenario((1.0, 2.0), (5.0, 2.0), [Obstacle(4.0, 2.0, vx=-0.4)], "head_on")


def path_ratio(ep, sc):
    path = float(np.sum(np.hypot(*np.diff(ep.robot, axis=0).T)))
    return path / math.hypot(sc.goals[0].x - sc.robot[0], sc.goals[0].y - sc.robot[1])


@pytest.mark.parametrize("make", [wall, u_pocket])
def test_a_planned_route_gets_round_a_static_barrier(kbs, make):
    kb, escape = kbs
    sc = make()
    ep = run_episode(sc, KBAgent(kb, escape), P, SIM)
    assert ep.outcome == "success", ep.reason
    plans = [w for _, m, w in ep.events if w.startswith("planned a route")]
    assert plans, "the way is barred: the cognitive level must have planned"
    assert any(m == "subgoal_reached" for _, m, _ in ep.events)
    assert "subgoal" in ep.modes


def test_the_u_pocket_defeats_the_reactive_meta_rules_alone(kbs):
    kb, escape = kbs
    ep = run_episode(u_pocket(), KBAgent(kb, escape), P, SIM.replace(deliberate=False))
    assert ep.outcome != "success"


@pytest.mark.parametrize("make, words", [(sealed_ring, "no route"), (goal_in_band, "collision band")])
def test_an_unreachable_goal_is_reported_at_once_with_its_reason(kbs, make, words):
    kb, escape = kbs
    ep = run_episode(make(), KBAgent(kb, escape), P, SIM)
    assert ep.outcome == "unreachable"
    assert ep.ticks == 1
    assert words in ep.reason
    assert ep.events[-1][1] == "unreachable_goal"


def test_without_deliberation_an_unreachable_goal_ends_in_gave_up_not_a_timeout(kbs):
    kb, escape = kbs
    sim = SIM.replace(deliberate=False, give_up_time=8.0)
    ep = run_episode(sealed_ring(), KBAgent(kb, escape), P, sim)
    assert ep.outcome == "gave_up"
    assert ep.time < sim.max_time and "no step closer" in ep.reason


def test_the_shield_vetoes_the_move_into_a_head_on_mover(kbs):
    kb, escape = kbs
    ep = run_episode(head_on(), KBAgent(kb, escape), P, SIM)
    assert ep.outcome == "success"
    vetoes = [(t, w) for t, m, w in ep.events if m == "shield"]
    assert vetoes and all(w.startswith("vetoed ") for _, w in vetoes)
    assert all(ep.rules[t] == "shield" for t, _ in vetoes)
    # the robot kept well clear of the mover: more than the margin, and more than without the shield
    def least_gap(e):
        return (np.hypot(*(e.obstacles[:, 0] - e.robot).T) - P.robot_radius - 0.09).min()

    unshielded = run_episode(head_on(), KBAgent(kb, escape), P, SIM.replace(deliberate=False))
    assert least_gap(ep) > SIM.shield_margin
    assert least_gap(ep) > least_gap(unshielded)


def test_the_agenda_follows_the_world_when_it_advances_the_goal(kbs, engine):
    kb, escape = kbs
    sc = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(5.0, 2.0), Goal(1.0, 1.0, kind="point", name="post")), ())
    agent = KBAgent(kb, escape)
    agent.reset(sc, P, SIM)
    obs = ObstacleField(sc)
    robot, goal = np.array([4.0, 2.0]), np.array([1.0, 1.0])
    sensed = sense(robot, goal, obs.pos, obs.radius, obs.vel, obs.moving, P)
    agent.act(View(5, sensed, robot, goal, 1, obs))   # the world says: goal 0 reached, pursue goal 1
    (state,) = engine._call("cognitive", "mission_state", [agent.agent_id], 1)
    assert state == ("state", "go", [("goal", "post", kb.name)])
    assert (5, "world_goal_reached", "the world says ball is reached") in engine.mission_log(agent.agent_id)


def test_sim_params_refuse_bad_deliberation_settings():
    for bad in ({"shield_margin": -0.01}, {"shield_horizon": 0.0}, {"plan_resolution": -1.0},
                {"plan_budget": 0}, {"give_up_time": float("nan")}, {"about_turn": 0.0}, {"about_turn": 181.0},
                {"final_step_spare": -0.001}):
        with pytest.raises(ValueError):
            SimParams(**bad)


def test_cli_simulate_reports_unreachable(in_tmp):
    from click.testing import CliRunner

    from qlkb.cli import main
    from qlkb.reactive.scenario_file import save_scenario

    path = save_scenario(in_tmp / "ring.json", sealed_ring())
    result = CliRunner().invoke(main, ["simulate", "--kb", str(KB), "--escape-kb", str(ESCAPE),
                                       "--scenario", str(path), "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output[result.output.index("{"):])
    assert summary["outcome"] == "unreachable"
    assert any(s["meta_rule"] == "unreachable_goal" for s in summary["switches"])


class BlindStart:
    """A KBAgent started, as a remote body starts it, with a scenario that lists no obstacles."""

    def __init__(self, agent):
        self.agent, self.name = agent, agent.name

    def reset(self, scenario, params, sim):
        self.agent.reset(Scenario(scenario.field_length, scenario.field_width, scenario.robot, scenario.goals, ()),
                         params, sim)

    def act(self, view):
        return self.agent.act(view)


@pytest.mark.parametrize("make", [wall, head_on])
def test_an_agent_started_without_the_obstacles_takes_them_from_its_first_view(kbs, make):
    kb, escape = kbs
    told = run_episode(make(), KBAgent(kb, escape), P, SIM)
    seen = run_episode(make(), BlindStart(KBAgent(kb, escape)), P, SIM)
    assert (seen.outcome, seen.ticks) == (told.outcome, told.ticks)
    assert np.array_equal(seen.robot, told.robot)
    assert seen.events == told.events


def test_a_mover_crossing_near_the_goal_no_longer_doubles_the_path(kbs):
    """Paper grid K = 9, seed (1, 9, 226): a mover passes between the robot and the goal (1.23 m away).

    Before the ``reaim`` behaviour the goal KB's not-safe rules stepped back from the mover tick after
    tick, north and south, until ``slow_progress`` planned: 2.41 times the straight line. Now the robot
    heads for the goal as soon as a move within 45 degrees of it keeps the collision band's gap.
    """
    kb, escape = kbs
    sc = random_scenario(9, 4, (1, 9, 226), P, SIM)
    ep = run_episode(sc, KBAgent(kb, escape), P, SIM)
    assert ep.outcome == "success", ep.reason
    assert path_ratio(ep, sc) <= 2.0
    assert "reaim" in ep.rules


@pytest.mark.parametrize("seed, rule", [((1, 8, 393), "final_step"), ((1, 8, 484), "steady"),
                                        ((1, 4, 217), "steady")])
def test_a_mover_at_the_goal_no_longer_doubles_the_path(kbs, seed, rule):
    """Paper grid scenarios (seed, K, i) that travelled more than twice the straight line before
    ``final_step`` and ``steady`` (2.58, 2.06 and 2.10 times): a mover crosses at or near the goal as
    the robot arrives, and the robot stepped past the goal ((1, 8, 393): 0.02 m short of the victory
    zone) or went back and forth in front of the mover until ``slow_progress`` planned. Now it takes
    the safe last step into the victory zone, and does not turn about in front of a mover."""
    kb, escape = kbs
    sc = random_scenario(seed[1], seed[1] // 2, seed, P, SIM)
    ep = run_episode(sc, KBAgent(kb, escape), P, SIM)
    assert ep.outcome == "success", ep.reason
    assert path_ratio(ep, sc) < 2.0
    assert rule in ep.rules

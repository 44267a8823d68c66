"""IR-SIM as a body: the KB controllers drive an omnidirectional IR-SIM robot, headless."""

import json
import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")
pytest.importorskip("irsim")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from qlkb.cognitive.agent import KBAgent  # noqa: E402
from qlkb.experiments.baselines import GreedyController  # noqa: E402
from qlkb.learning.abstraction import ACTION_VECTORS  # noqa: E402
from qlkb.params import Params, SimParams  # noqa: E402
from qlkb.reactive.irsim_backend import run_irsim_episode, world_scenario  # noqa: E402
from qlkb.reactive.simulator import STOP, run_episode  # noqa: E402

from .conftest import ROOT  # noqa: E402

WORLDS = ROOT / "tests" / "fixtures" / "irsim"
OMNI = WORLDS / "omni_obstacles.yaml"
ON_LINE = WORLDS / "obstacle_on_line.yaml"
P, SIM = Params(), SimParams()


@pytest.fixture(scope="module")
def agent(engine):
    return KBAgent(engine.load_kb(ROOT / "kbs" / "goto_ball_500000.pl"),
                   engine.load_kb(ROOT / "kbs" / "escape_500000.pl"))


@pytest.fixture(scope="module")
def episode(agent):
    return run_irsim_episode(OMNI, agent, P, SIM)


def test_kb_agent_reaches_the_goal_among_static_and_moving_obstacles(episode):
    ep = episode
    assert ep.outcome == "success" and ep.goals_reached == 1 and ep.body == "irsim"
    assert ep.irsim_collision_tick == -1 and ep.circle_contact_tick == -1 and ep.min_gap > 0
    assert ep.irsim_arrived  # IR-SIM's own arrival check agrees
    assert np.hypot(*(ep.robot[-1] - ep.goal[-1])) <= P.rad_vz
    assert ep.robot.shape == (ep.ticks + 1, 2) and ep.obstacles.shape == (ep.ticks + 1, 8, 2)
    assert len(ep.zones) == len(ep.actions) == len(ep.rules) == len(ep.kbs) == ep.ticks
    assert ep.events[-1][1] == "goal_reached"
    travelled = np.ptp(ep.obstacles, axis=0).max(axis=1)
    assert (travelled[:6] == 0).all() and (travelled[6:] > 0.5).all()  # IR-SIM's dash and rvo moved them
    # the safe-zone rule; never the victory rule: the world ends the goal before the KB is asked there
    assert "rule_17" in ep.rule_counts() and "rule_18" not in ep.rule_counts()
    assert any(r in ep.rule_counts() for r in (f"rule_{s}" for s in range(1, 17)))  # not-safe rules
    assert json.loads(json.dumps(ep.summary()))["irsim"]["collision_tick"] == -1


def test_every_tick_is_one_compass_move_of_speed_dt_or_a_stop(episode):
    steps = np.diff(episode.robot, axis=0)
    actions = episode.actions[:len(steps)]
    expected = np.array([np.zeros(2) if a == STOP else P.step_length * ACTION_VECTORS[a] for a in actions])
    np.testing.assert_allclose(steps, expected, atol=1e-9)
    moving = actions != STOP
    assert moving.sum() > 100
    np.testing.assert_allclose(np.hypot(*steps[moving].T), P.speed * P.dt)


def test_greedy_collides_with_the_obstacle_on_its_line_by_irsims_check(capsys):
    ep = run_irsim_episode(ON_LINE, GreedyController(), P, SIM)
    assert ep.outcome == "collision" and ep.contact_obstacle == 0
    assert ep.irsim_collision_tick == ep.ticks == 37 and ep.circle_contact_tick == 37  # both checks agree
    np.testing.assert_allclose(ep.robot[-1], (2.85, 2.0))  # 0.15 m from the obstacle: circles overlap
    assert any("collided with obstacle" in line for line in ep.log)
    assert capsys.readouterr().out == ""  # IR-SIM's log goes to the episode, not to stdout


def test_with_static_obstacles_irsim_and_the_builtin_simulator_drive_the_same_track(agent):
    for controller in (agent, GreedyController()):
        ep = run_irsim_episode(ON_LINE, controller, P, SIM)
        builtin = run_episode(world_scenario(ON_LINE, P), controller, P, SIM)
        assert (ep.outcome, ep.ticks) == (builtin.outcome, builtin.ticks)
        np.testing.assert_allclose(ep.robot, builtin.robot, atol=1e-9)


def test_the_goal_argument_replaces_the_world_files_goal():
    ep = run_irsim_episode(ON_LINE, GreedyController(), P, SIM, goal=(1.0, 3.5))
    assert ep.outcome == "success" and ep.irsim_arrived
    np.testing.assert_allclose(ep.goal[-1], (1.0, 3.5))
    assert np.hypot(*(ep.robot[-1] - (1.0, 3.5))) <= P.rad_vz


def test_timeout_nothing_drawn_nothing_written(in_tmp):
    ep = run_irsim_episode(OMNI, GreedyController(), P, SIM, goal=(0.5, 3.5), max_time=0.5)
    assert ep.outcome == "timeout" and ep.ticks == 5
    assert list(in_tmp.iterdir()) == [] and plt.get_fignums() == []


WORLD = "world: {width: 6.05, height: 4.05, step_time: 0.1}\n"
ROBOT = "robot: {kinematics: {name: %s}, shape: {name: circle, radius: 0.09}, state: [1, 1, 0], goal: [5, 3, 0]}\n"


@pytest.mark.parametrize("text, problem", [
    (None, "no such IR-SIM world file"),
    ("world: [unclosed\n", "not a YAML world file"),
    ("- just\n- a list\n", "not a YAML world file"),
    (WORLD, "no robot"),
    (WORLD + ROBOT % "diff", "not omnidirectional"),
    (WORLD.replace("0.1", "0.05") + ROBOT % "omni", "step_time"),
    (WORLD + ROBOT % "omni" + "obstacle: [{shape: {name: rectangle, length: 1, width: 1}, state: [3, 2, 0]}]\n",
     "circles only"),
    (WORLD + "robot: {kinematics: {name: omni}, shape: {name: circle, radius: 0.09}, state: [1, 1, 0]}\n",
     "no goal"),
    (WORLD + ROBOT.replace("[5, 3, 0]", "[5, 4.5, 0]") % "omni", "outside"),
])
def test_bad_world_files_are_refused_naming_the_file(tmp_path, text, problem):
    path = tmp_path / "bad.yaml"
    if text is not None:
        path.write_text(text)
    with pytest.raises(ValueError, match=problem) as err:
        run_irsim_episode(path, GreedyController(), P, SIM)
    assert str(path) in str(err.value)

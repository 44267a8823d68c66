"""The world decides the outcome (issue 8 item 1): a goal is reached when the robot is within
rad_vz of it, as the simulator measures it; a controller's or KB's claim of success is logged as a
false claim and ends nothing."""

import json
import re

import pytest
from click.testing import CliRunner

from qlkb.cli import main
from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import STOP, Command, run_episode
from qlkb.reactive.world import Goal, Obstacle, Scenario

from .conftest import ROOT

P, SIM = Params(), SimParams(max_time=3.0)
KB = ROOT / "kbs" / "goto_ball_500000.pl"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def liar_kb(tmp_path, everywhere: bool):
    """The 500k KB with rule 17 (or every rule) concluding success."""
    text = KB.read_text(encoding="utf-8")
    if everywhere:
        text = re.sub(r"robot\(action, [a-z_X]+\)", "robot(action, success)", text)
    else:
        text = text.replace("robot(action, X), 0.5078", "robot(action, success), 0.5078")
    path = tmp_path / ("liar_everywhere.pl" if everywhere else "liar_rule17.pl")
    path.write_text(text, encoding="utf-8")
    return path


class Claimer:
    """Claims success at every tick and walks east, or gives up with a reason at tick 3."""

    def __init__(self, give_up=False):
        self.name, self.give_up = "claimer", give_up

    def reset(self, scenario, params, sim):
        pass

    def act(self, view):
        if self.give_up and view.tick == 3:
            return Command(STOP, outcome="gave_up", events=(("give_up", "nothing helps"),))
        return Command(2, advance=True, rule="rule_x")


def corridor(goal_x=2.0):
    return Scenario(field_length=6.0, field_width=4.0, robot=(1.0, 2.0), goals=(Goal(goal_x, 2.0),),
                    obstacles=(Obstacle(5.0, 3.5),), name="line")


def test_a_claim_of_success_is_logged_and_ends_neither_the_goal_nor_the_episode():
    ep = run_episode(corridor(), Claimer(), P, SIM)
    claims = [(t, w) for t, m, w in ep.events if m == "false_claim"]
    assert claims and claims[0] == (0, "claimer/rule_x claimed success at d_rg=1.000 m")
    # the world ends the goal once the robot, 0.05 m a tick east, is within rad_vz = 0.1 m of it
    assert ep.outcome == "success" and ep.ticks == 18 and ep.false_claims == 18
    assert [(t, m) for t, m, _ in ep.events if m == "goal_reached"] == [(18, "goal_reached")]


def test_honest_outcome_ends_the_episode_with_its_reason():
    ep = run_episode(corridor(), Claimer(give_up=True), P, SIM)
    assert ep.outcome == "gave_up" and ep.reason == "nothing helps" and ep.ticks == 4
    assert ep.summary()["reason"] == "nothing helps"


def test_an_outcome_without_a_reason_or_of_an_unknown_kind_is_refused():
    class Bad:
        name = "bad"

        def __init__(self, cmd):
            self.cmd = cmd

        def reset(self, *a):
            pass

        def act(self, view):
            return self.cmd

    with pytest.raises(ValueError, match="must give the reason"):
        run_episode(corridor(), Bad(Command(STOP, outcome="unreachable")), P, SIM)
    with pytest.raises(ValueError, match="not 'success'"):
        run_episode(corridor(), Bad(Command(STOP, outcome="success", events=(("x", "y"),))), P, SIM)


def test_a_body_without_velocities_refuses_a_velocity_command():
    from qlkb.reactive.humanoid import HumanoidBody

    class Drifter:
        name = "drifter"

        def reset(self, *a):
            pass

        def act(self, view):
            return Command(2, velocity=(0.3, 0.0))

    ep = run_episode(corridor(), Drifter(), P, SIM)  # the omni body executes it: 0.03 m a tick
    assert ep.outcome == "success" and ep.ticks == 30
    with pytest.raises(ValueError, match="compass moves only"):
        run_episode(corridor(), Drifter(), P, SIM, HumanoidBody())


@pytest.mark.parametrize("everywhere", [False, True])
@pytest.mark.parametrize("decisions", ["memo", "prolog"])
def test_a_kb_that_claims_success_scores_nothing_in_evaluate(tmp_path, everywhere, decisions):
    out = tmp_path / "r.json"
    res = run("evaluate", "--kbs", liar_kb(tmp_path, everywhere), "--controllers", "kb,agent", "--baselines", "",
              "--scenarios", 3, "--obstacles", 3, "--decisions", decisions, "--max-time", 5, "--out", out)
    assert res.exit_code == 0, res.output
    rows = {r["controller"]: r for r in json.loads(out.read_text())["rows"]}
    assert set(rows) == {"kb", "agent"} and rows["kb"]["success"] == 0.0
    records = [json.loads(line) for line in (tmp_path / "r.records.jsonl").read_text().splitlines()]
    assert all(r["false_claims"] > 0 for r in records)
    assert all(r["outcome"] != "success" for r in records if r["controller"] == "kb")
    # The agent's cognitive level does not take the claim for the goal (false_claim holds the robot,
    # the goal stays), and may still get there by its own planned subgoals: then the world saw the
    # robot walk the whole way to the ball, never a success at the claim.
    for r in records:
        if r["controller"] == "agent" and r["outcome"] == "success":
            assert r["path_length"] >= r["straight_line"] - P.rad_vz - 1e-9
            assert r["time_to_goal"] >= (r["straight_line"] - P.rad_vz) / P.speed - P.dt


@pytest.mark.parametrize("controller", ["agent", "kb"])
def test_simulate_with_the_escape_kb_warns_and_does_not_reach_the_ball(controller):
    res = run("simulate", "--kb", ROOT / "kbs" / "escape_500000.pl", "--controller", controller, "--obstacles", 3,
              "--dynamic", 0, "--max-time", 5, "--json")
    assert res.exit_code == 0, res.output
    assert "learned for the task 'escape', but is given ball goals" in res.stderr
    out = json.loads(res.stdout)
    assert out["outcome"] != "success" and out["goals_reached"] == 0 and out["ticks"] > 1


def test_evaluate_warns_when_a_kb_was_learned_for_another_task():
    res = run("evaluate", "--kbs", ROOT / "kbs" / "escape_500000.pl", "--controllers", "kb", "--baselines", "",
              "--scenarios", 1, "--obstacles", 3, "--max-time", 2)
    assert res.exit_code == 0, res.output
    assert res.stderr.count("escape_500000.pl was learned for the task 'escape', but is given ball goals") == 1
    fine = run("evaluate", "--kbs", KB, "--controllers", "kb", "--baselines", "", "--scenarios", 1,
               "--obstacles", 3, "--max-time", 2)
    assert fine.exit_code == 0 and "learned for the task" not in fine.stderr

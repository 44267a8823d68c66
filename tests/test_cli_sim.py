"""End to end: `qlkb scenario`, `qlkb simulate` and `qlkb evaluate` on small budgets."""

import json

import matplotlib.image as mpimg
from click.testing import CliRunner

from qlkb.cli import main

from .conftest import ROOT

KB = str(ROOT / "kbs" / "goto_ball_500000.pl")
FIXTURES = ROOT / "tests" / "fixtures" / "scenarios"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def test_scenario_then_simulate_it_with_figures(tmp_path):
    res = run("scenario", "--obstacles", 8, "--dynamic", 4, "--seed", 28, "--out", tmp_path / "s.json")
    assert res.exit_code == 0, res.output
    res = run("simulate", "--kb", KB, "--scenario", tmp_path / "s.json", "--plot", tmp_path / "f4.png",
              "--timeline", tmp_path / "f7.png")
    assert res.exit_code == 0, res.output
    assert "outcome    success after" in res.output and "rules fired: rule_17 x" in res.output
    assert "goal_reached" in res.output
    f4, f7 = mpimg.imread(tmp_path / "f4.png"), mpimg.imread(tmp_path / "f7.png")
    assert f4.shape[1] > f4.shape[0] and f7.shape[0] > 100
    # the same scenario from the command line's own generator gives the same run
    same = run("simulate", "--kb", KB, "--obstacles", 8, "--dynamic", 4, "--seed", 28)
    assert same.output.splitlines()[2:] == res.output.splitlines()[2:-2]


def test_simulate_json_outcome_and_a_mission():
    res = run("simulate", "--kb", KB, "--scenario", FIXTURES / "corridor.json",
              "--mission", FIXTURES / "tour_mission.json", "--json")
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert out["outcome"] == "success" and out["goals_reached"] == 4
    reached = [s["what"].split(" reached")[0] for s in out["switches"] if s["meta_rule"] == "goal_reached"]
    assert reached == ["ball", "corner", "point_2", "ball again"]  # the world's events, in order


def test_simulate_a_mission_uses_each_goals_own_kb():
    res = run("simulate", "--kb", KB, "--scenario", FIXTURES / "corridor.json",
              "--mission", FIXTURES / "tour_mission.json", "--json")
    out = json.loads(res.output)
    assert "goto_ball_25000" in out["kbs_used"]  # the mission's own KB


def test_simulate_baselines_and_the_bare_kb():
    for controller in ("greedy", "potential_field", "kb", "qtable"):
        res = run("simulate", "--kb", KB, "--controller", controller, "--obstacles", 3, "--dynamic", 1, "--json")
        assert res.exit_code == 0, (controller, res.output)
        assert json.loads(res.output)["controller"].split(":")[0] == controller


def test_evaluate_writes_table_json_and_figure(tmp_path):
    res = run("evaluate", "--kbs", str(ROOT / "kbs" / "goto_ball_1*.pl"), "--scenarios", 4, "--obstacles", "3,5",
              "--controllers", "agent,kb", "--out", tmp_path / "r.json", "--plot", tmp_path / "f6.png")
    assert res.exit_code == 0, res.output
    doc = json.loads((tmp_path / "r.json").read_text())
    series = {(r["controller"], r["kb"]) for r in doc["rows"]}
    assert series == {("agent", "goto_ball_10000"), ("agent", "goto_ball_100000"), ("kb", "goto_ball_10000"),
                      ("kb", "goto_ball_100000"), ("greedy", ""), ("potential_field", "")}
    assert len(doc["rows"]) == 12 and doc["scenarios"] == 4
    assert "agent:goto_ball_100000" in res.output and "3 obstacles" in res.output
    assert mpimg.imread(tmp_path / "f6.png").shape[0] > 100
    again = run("evaluate", "--kbs", str(ROOT / "kbs" / "goto_ball_1*.pl"), "--scenarios", 4, "--obstacles", "3,5",
                "--controllers", "agent,kb", "--out", tmp_path / "r2.json")
    assert again.exit_code == 0, again.output
    assert (tmp_path / "r.json").read_bytes() == (tmp_path / "r2.json").read_bytes()


def test_bad_simulation_input_is_a_clear_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"version": 1, "robot": {"x": "left", "y": 1}}')
    cases = [
        (["simulate", "--kb", KB, "--scenario", bad], 1, "bad.json: robot.x"),
        (["simulate", "--kb", KB, "--obstacles", 2, "--dynamic", 3], 2, "--dynamic"),
        (["simulate", "--controller", "agent"], 2, "needs --kb"),
        (["simulate", "--kb", tmp_path / "nope.pl"], 1, "no such file"),
        (["evaluate", "--kbs", KB, "--obstacles", "x-y"], 2, "range like 3-9"),
        (["evaluate", "--kbs", KB, "--baselines", "magic"], 2, "unknown baseline"),
        (["evaluate", "--kbs", str(tmp_path / "*.pl")], 2, "no file matches"),
        (["scenario", "--obstacles", 500, "--out", tmp_path / "x.json"], 2, "--obstacles"),
        (["simulate", "--kb", KB, "--max-time", -1], 2, "max_time"),
    ]
    for args, code, message in cases:
        res = run(*args)
        assert res.exit_code == code, (args, res.output)
        assert message in res.output, (args, res.output)
        assert "Traceback" not in res.output

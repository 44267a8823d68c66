"""Results to dig into: exact interval bounds, each row's own KB parameters, and
`simulate --json --trajectory` (the episode tick by tick and its events)."""

import json
import math

from click.testing import CliRunner
from hypothesis import given, strategies as st

from qlkb.cli import main
from qlkb.experiments.evaluate import ControllerSpec, spec_params, wilson_interval
from qlkb.params import DEFAULTS, SIM_DEFAULTS, Params
from qlkb.reactive.world import random_scenario

from .conftest import ROOT

KB_SMALL = ROOT / "kbs" / "goto_ball_10000.pl"
KB_BIG = ROOT / "kbs" / "goto_ball_500000.pl"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


@given(st.integers(1, 100_000).flatmap(lambda n: st.tuples(st.integers(0, n), st.just(n))))
def test_wilson_bounds_lie_in_0_1_around_the_rate_and_are_exact_at_the_ends(kn):
    k, n = kn
    lo, hi = wilson_interval(k, n)
    assert 0.0 <= lo <= k / n <= hi <= 1.0
    assert (lo == 0.0) == (k == 0)    # never 4.3e-19 for no success, never exactly 0 otherwise
    assert (hi == 1.0) == (k == n)    # never 0.9999999999999999 for all successes


def test_wilson_bound_of_no_success_in_500_is_printed_as_zero():
    lo, hi = wilson_interval(0, 500)
    assert json.dumps(lo) == "0.0" and 0.0076 < hi < 0.0077
    assert json.dumps(wilson_interval(500, 500)[1]) == "1.0"


def test_each_row_of_a_multi_kb_evaluation_carries_its_own_kbs_params(tmp_path):
    out = tmp_path / "r.json"
    res = run("evaluate", "--kbs", KB_SMALL, "--kbs", KB_BIG, "--controllers", "kb,qtable", "--baselines", "greedy",
              "--scenarios", 2, "--obstacles", "3", "--out", out, "--quiet")
    assert res.exit_code == 0, res.output
    doc = json.loads(out.read_text())
    episodes = {(r["controller"], r["kb"]): r["params"]["episodes"] for r in doc["rows"]}
    assert episodes == {("kb", "goto_ball_10000"): 10_000, ("kb", "goto_ball_500000"): 500_000,
                        ("qtable", "goto_ball_10000"): 10_000, ("qtable", "goto_ball_500000"): 500_000,
                        ("greedy", ""): doc["params"]["episodes"]}
    (greedy,) = [r for r in doc["rows"] if r["controller"] == "greedy"]
    assert greedy["params"] == doc["params"]  # a baseline: the world the episodes ran in
    for row in doc["rows"]:
        assert set(row["params"]) == set(DEFAULTS.as_dict())
        for key in [k for k in row if k.endswith(("_lo", "_hi"))]:
            assert row[key] == 0.0 or 1e-6 < row[key] <= 1.0, (key, row[key])


def test_spec_params_of_a_qtable_alone_are_those_it_records():
    qtable = str(KB_SMALL.with_suffix(".qtable.json"))
    assert spec_params(ControllerSpec("qtable", qtable=qtable), DEFAULTS)["episodes"] == 10_000
    assert spec_params(ControllerSpec("greedy"), Params(seed=7))["seed"] == 7


def test_simulate_json_trajectory_holds_every_tick_and_the_events():
    res = run("simulate", "--controller", "greedy", "--obstacles", 2, "--dynamic", 1, "--seed", 3,
              "--json", "--trajectory")
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    tr = out["trajectory"]
    ticks = out["ticks"]
    assert set(tr) == {"dt", "t", "robot", "goal", "obstacles", "zone", "action", "goal_index", "rule", "kb",
                       "mode", "events"}
    assert len(tr["t"]) == len(tr["robot"]) == len(tr["goal"]) == len(tr["obstacles"]) == ticks + 1
    assert len(tr["zone"]) == len(tr["action"]) == len(tr["goal_index"]) == ticks
    assert tr["dt"] == DEFAULTS.dt and tr["t"][-1] == round(ticks * DEFAULTS.dt, 6)
    scenario = random_scenario(2, 1, 3, DEFAULTS, SIM_DEFAULTS)
    assert tr["robot"][0] == [round(v, 6) for v in scenario.robot]
    assert tr["obstacles"][0] == [[round(o.x, 6), round(o.y, 6)] for o in scenario.obstacles]
    assert tr["obstacles"][1][0] != tr["obstacles"][0][0]  # the moving obstacle moves
    (rx, ry), (gx, gy) = tr["robot"][-1], tr["goal"][-1]
    assert out["outcome"] == "success" and math.hypot(rx - gx, ry - gy) <= DEFAULTS.rad_vz  # where it ended
    assert tr["zone"][0] == "safe"  # the zone each decision saw
    assert set(tr["action"]) <= {"north", "northeast", "east", "southeast", "south", "southwest", "west",
                                 "northwest", "stop"}
    (reached,) = tr["events"]
    assert reached["meta_rule"] == "goal_reached" and reached["tick"] == ticks
    assert reached["t"] == round(ticks * DEFAULTS.dt, 6)
    plain = json.loads(run("simulate", "--controller", "greedy", "--obstacles", 2, "--dynamic", 1, "--seed", 3,
                           "--json").output)
    assert "trajectory" not in plain and {k: v for k, v in out.items() if k != "trajectory"} == plain


def test_trajectory_goes_with_json():
    res = run("simulate", "--controller", "greedy", "--obstacles", 1, "--dynamic", 0, "--trajectory")
    assert res.exit_code == 2 and "--trajectory" in res.output and "goes with --json" in res.output


def _wide_kb(tmp_path):
    """A copy of a shipped KB recording another world: larger obstacles, a wider not-safe zone."""
    text = KB_SMALL.read_text().replace("kb_meta(rad_nz, 0.5)", "kb_meta(rad_nz, 0.7)")
    text = text.replace("kb_meta(obstacle_radius, 0.09)", "kb_meta(obstacle_radius, 0.12)")
    path = tmp_path / "wide_10000.pl"
    path.write_text(text)
    return path


def test_baseline_records_of_a_kbs_own_world_replay_in_that_world(tmp_path):
    import shlex

    wide = _wide_kb(tmp_path)
    records = tmp_path / "r.jsonl"
    res = run("evaluate", "--kbs", wide, "--controllers", "kb", "--baselines", "greedy", "--scenarios", 5,
              "--obstacles", 8, "--records", records, "--quiet")
    assert res.exit_code == 0, res.output
    rows = [json.loads(line) for line in records.read_text().splitlines()]
    greedy = [r for r in rows if r["controller"] == "greedy"]
    assert greedy and all(f"--kb {wide}" in r["replay"] for r in greedy)
    for r in rows:
        again = json.loads(run(*shlex.split(r["replay"])[1:], "--json").output)
        assert (again["outcome"], again["ticks"]) == (r["outcome"], r["ticks"]), r["replay"]
    shipped = tmp_path / "d.jsonl"
    assert run("evaluate", "--kbs", KB_SMALL, "--controllers", "kb", "--baselines", "greedy", "--scenarios", 1,
               "--obstacles", 3, "--records", shipped, "--quiet").exit_code == 0
    assert "--kb" not in json.loads(shipped.read_text().splitlines()[-1])["replay"]  # the default world


def test_kbs_of_different_worlds_are_refused_naming_what_differs(tmp_path):
    res = run("evaluate", "--kbs", KB_SMALL, "--kbs", _wide_kb(tmp_path), "--controllers", "kb", "--scenarios", 1,
              "--obstacles", 3)
    assert res.exit_code == 2 and "was trained for another world than" in res.output
    assert "obstacle_radius 0.12 (not 0.09)" in res.output and "rad_nz 0.7 (not 0.5)" in res.output


def test_the_trajectory_names_every_action_and_rounds_to_six_digits():
    """Episode.trajectory on a scripted episode: north (index 0), northwest (7) and stop by name,
    times k * dt, positions rounded to 6 decimals."""
    from qlkb.reactive.simulator import STOP, Command, run_episode
    from qlkb.reactive.world import Goal, Obstacle, Scenario

    class Script:
        name = "script"
        moves = [0, 7, STOP, 2]

        def reset(self, scenario, params, sim):
            self.k = 0

        def act(self, view):
            self.k += 1
            return Command(self.moves[(self.k - 1) % len(self.moves)])

    scenario = Scenario(4.0, 3.0, (1.0000049, 1.0), (Goal(3.5, 2.5),), (Obstacle(0.5, 2.5, 0.09, 0.1, 0.0),))
    episode = run_episode(scenario, Script(), DEFAULTS, SIM_DEFAULTS.replace(max_time=0.4))
    tr = episode.trajectory(0.1)
    assert tr["action"] == ["north", "northwest", "stop", "east"]
    assert tr["t"] == [0.0, 0.1, 0.2, 0.3, 0.4]
    assert tr["robot"][0] == [1.000005, 1.0]  # 1.0000049 to 6 decimals (5 would give 1.0, 7 1.0000049)
    assert tr["robot"][1] == [1.000005, round(1.0 + DEFAULTS.step_length, 6)]
    assert tr["obstacles"][1] == [[0.51, 2.5]] and len(tr["obstacles"]) == 5
    assert episode.trajectory(0.1, digits=7)["robot"][0] == [1.0000049, 1.0]


def test_the_api_refuses_kbs_of_different_worlds_as_the_command_does(tmp_path):
    import pytest

    import qlkb

    with pytest.raises(ValueError, match=r"another world than the other KBs: .*rad_nz 0.7 \(not 0.5\)"):
        qlkb.evaluate(kbs=[KB_SMALL, _wide_kb(tmp_path)], controllers=["kb"], scenarios=1, obstacles=[3])

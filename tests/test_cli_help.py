"""What `qlkb COMMAND --help` lists, and the option defaults and errors a new user meets first."""

import json
import re

from click.testing import CliRunner

from qlkb.cli import main
from qlkb.params import SimParams

from .conftest import KB


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def options(command):
    """The long options `qlkb COMMAND --help` lists."""
    result = run(command, "--help")
    assert result.exit_code == 0
    return set(re.findall(r"^  (--[a-z-]+)", result.output, re.M))


WORLD = {"--ball-radius", "--clearance", "--obstacle-speed-min", "--obstacle-speed-max"}
COGNITIVE = {"--stop-patience", "--shield-horizon", "--oscillation-window", "--deliberate", "--give-up-time"}


def test_scenario_help_lists_the_world_options_and_not_the_cognitive_levels():
    listed = options("scenario")
    assert WORLD <= listed and not (COGNITIVE & listed) and "--max-time" not in listed


def test_serve_help_lists_the_cognitive_options_and_not_the_worlds():
    listed = options("serve")
    assert COGNITIVE <= listed and not (WORLD & listed) and "--max-time" not in listed


def test_simulate_and_evaluate_list_every_simparams_option():
    every = {f"--{name.replace('_', '-')}" for name in SimParams.__dataclass_fields__}
    assert every <= options("simulate") and every <= options("evaluate")


def test_float_defaults_are_shown_rounded_and_integers_without_the_int64_range():
    text = " ".join(run("simulate", "--help").output.split())  # the help's line breaks as spaces
    assert "[default: 0.2618]" in text and "0.26179938" not in text
    assert "9223372036854775807" not in text and "[default: 15]" in text
    assert "[default: 0.0215]" in " ".join(run("scenario", "--help").output.split())


def test_obstacles_and_dynamic_have_help_text():
    for command in ("simulate", "scenario"):
        text = run(command, "--help").output
        assert re.search(r"--obstacles INTEGER RANGE\s+obstacles of the random scenario", text)
        assert re.search(r"--dynamic INTEGER RANGE\s+how many of the random obstacles move", text)


def test_obstacles_0_works_without_dynamic_0(tmp_path):
    result = run("simulate", "--kb", KB, "--obstacles", "0", "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.output)["scenario"] == "random_0obs_0dyn_seed1"
    assert run("scenario", "--obstacles", "2", "--out", tmp_path / "s.json").exit_code == 0
    assert json.loads((tmp_path / "s.json").read_text())["name"] == "random_2obs_2dyn_seed1"


def test_more_moving_obstacles_than_obstacles_is_a_usage_error_naming_both():
    result = run("simulate", "--kb", KB, "--obstacles", "2", "--dynamic", "3")
    assert result.exit_code == 2 and "3 moving obstacles, but --obstacles is 2" in result.output


def test_an_unknown_controller_lists_the_valid_ones():
    result = run("evaluate", "--kbs", KB, "--controllers", "agent,kbs")
    assert result.exit_code == 2
    assert "unknown controller 'kbs'; controllers are agent, kb, qtable" in result.output


def test_an_integer_option_beyond_int64_is_refused_by_name():
    result = run("simulate", "--kb", KB, "--stop-patience", "99999999999999999999")
    assert result.exit_code == 2 and "--stop-patience" in result.output and "64 bits" in result.output
    result = run("simulate", "--kb", KB, "--stop-patience", "many")
    assert result.exit_code == 2 and "'many' is not an integer" in result.output


def test_scenario_goals_3_says_so_in_the_name(tmp_path):
    assert run("scenario", "--seed", "5", "--out", tmp_path / "one.json").exit_code == 0
    assert run("scenario", "--seed", "5", "--goals", "3", "--out", tmp_path / "three.json").exit_code == 0
    one, three = (json.loads((tmp_path / f).read_text()) for f in ("one.json", "three.json"))
    assert one["name"] == "random_8obs_3dyn_seed5" and three["name"] == "random_8obs_3dyn_3goals_seed5"
    assert one["obstacles"] != three["obstacles"]  # another layout, under another name

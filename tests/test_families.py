"""The hard scenario families and the shipped suite (issue 8 item 2)."""

import json
import math

import pytest
from click.testing import CliRunner
from hypothesis import given, settings, strategies as st

from qlkb.cli import main
from qlkb.params import DEFAULTS, SIM_DEFAULTS, SUITE_DEFAULTS
from qlkb.reactive.families import FAMILIES, family_scenario, lattice_plan, start_clear
from qlkb.reactive.scenario_file import ScenarioError, load_scenario
from qlkb.reactive.world import Goal, Obstacle, Scenario

from .conftest import ROOT

SUITE = ROOT / "suites" / "hard"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def test_the_shipped_suite_holds_every_family_times_the_seeds():
    files = sorted(p.name for p in SUITE.glob("*.json"))
    assert files == sorted(f"{f}_{k:03d}.json" for f in FAMILIES for k in range(SUITE_DEFAULTS.seeds))
    assert len(FAMILIES) >= 8 and SUITE_DEFAULTS.seeds >= 50


@pytest.mark.parametrize("family", list(FAMILIES))
def test_the_command_regenerates_the_shipped_files_byte_for_byte(tmp_path, family):
    res = run("scenario", "--family", family, "--out-dir", tmp_path, "--suite-seeds", 2)
    assert res.exit_code == 0, res.output
    for k in range(2):
        name = f"{family}_{k:03d}.json"
        assert (tmp_path / name).read_bytes() == (SUITE / name).read_bytes(), name
    one = tmp_path / "one.json"
    assert run("scenario", "--family", family, "--seed", 1, "--out", one).exit_code == 0
    assert one.read_bytes() == (SUITE / f"{family}_001.json").read_bytes()


@pytest.mark.parametrize("family", list(FAMILIES))
def test_each_shipped_instance_says_what_it_is_meant_to_be(family):
    for k in range(0, SUITE_DEFAULTS.seeds, 7):
        s = load_scenario(SUITE / f"{family}_{k:03d}.json")
        assert s.extra["suite"]["family"] == family
        assert s.extra["suite"]["expect"] == FAMILIES[family].expect
        assert start_clear(s, DEFAULTS, SUITE_DEFAULTS.margin)
        plan = lattice_plan(s, DEFAULTS, SUITE_DEFAULTS.margin, SUITE_DEFAULTS.horizon)
        assert (plan is not None) == (FAMILIES[family].expect == "reach")


@settings(max_examples=10, deadline=None)
@given(family=st.sampled_from(sorted(FAMILIES)), seed=st.integers(1000, 10**6))
def test_any_seed_gives_an_instance_inside_the_field_that_keeps_its_promise(family, seed):
    s = family_scenario(family, seed, DEFAULTS, SIM_DEFAULTS, SUITE_DEFAULTS)
    r = DEFAULTS.robot_radius
    assert r <= s.robot[0] <= s.field_length - r and r <= s.robot[1] <= s.field_width - r
    for o in s.obstacles:
        assert o.radius <= o.x <= s.field_length - o.radius and o.radius <= o.y <= s.field_width - o.radius
        assert math.hypot(o.x - s.robot[0], o.y - s.robot[1]) > o.radius + r
    plan = lattice_plan(s, DEFAULTS, SUITE_DEFAULTS.margin, SUITE_DEFAULTS.horizon)
    assert (plan is not None) == (FAMILIES[family].expect == "reach")


def test_unreachable_goal_lies_within_the_collision_band_everywhere_within_rad_vz():
    p = DEFAULTS
    for k in range(10):
        s = family_scenario("unreachable_goal", k, p, SIM_DEFAULTS, SUITE_DEFAULTS)
        g = s.goals[0]
        assert any(math.hypot(o.x - g.x, o.y - g.y) + p.rad_vz <= o.radius - p.obstacle_radius + p.rad_col
                   for o in s.obstacles)


def test_lattice_plan_finds_a_way_round_a_wall_and_none_through_a_sealed_one():
    wall = [Obstacle(3.0, 0.1 + 0.15 * k, 0.1) for k in range(26)] + [Obstacle(3.0, 3.95, 0.1)]
    open_wall = Scenario(6.05, 4.05, (1.0, 1.0), (Goal(5.0, 1.0),), tuple(wall[:15]))
    sealed = Scenario(6.05, 4.05, (1.0, 1.0), (Goal(5.0, 1.0),), tuple(wall))
    t = lattice_plan(open_wall, DEFAULTS, 0.05, 60.0)
    assert t is not None and t > 4.0 / DEFAULTS.speed  # longer than the straight line
    assert lattice_plan(sealed, DEFAULTS, 0.05, 60.0) is None


def test_lattice_plan_waits_for_a_mover_that_blocks_the_only_gap():
    # a door: a wall with one gap that a mover closes for the first seconds, then leaves
    wall = [Obstacle(3.0, 0.1 + 0.15 * k, 0.1) for k in range(27) if not 12 <= k <= 15]
    door = Obstacle(3.0, 2.0, 0.2, waypoints=((3.0, 2.0), (3.0, 2.0)), speed=0.1)
    shut = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(5.0, 2.0),), tuple(wall + [door]))
    assert lattice_plan(shut, DEFAULTS, 0.05, 60.0) is None
    leaving = Obstacle(3.0, 2.0, 0.2, waypoints=((4.5, 3.5),), speed=0.2)
    opens = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(5.0, 2.0),), tuple(wall + [leaving]))
    assert lattice_plan(opens, DEFAULTS, 0.05, 60.0) is not None


def test_bad_family_requests_get_clear_errors(tmp_path):
    res = run("scenario", "--family", "maze", "--out", tmp_path / "x.json")
    assert res.exit_code == 2 and "unknown family 'maze'; families are wall" in res.output
    res = run("scenario", "--family", "all", "--out", tmp_path / "x.json")
    assert res.exit_code == 2 and "or 'all' with --out-dir" in res.output
    res = run("scenario", "--out-dir", tmp_path)
    assert res.exit_code == 2 and "--out-dir goes with --family" in res.output
    res = run("scenario", "--family", "wall", "--seed", "1,2", "--out", tmp_path / "x.json")
    assert res.exit_code == 2 and "one integer" in res.output
    res = run("scenario", "--family", "corridor", "--suite-horizon", 0.5, "--out", tmp_path / "x.json")
    assert res.exit_code == 2 and "no instance of family 'corridor' for seed 1 in 500 draws" in res.output
    assert not (tmp_path / "x.json").exists()


def test_a_bad_suite_block_is_refused_with_its_location(tmp_path):
    doc = json.loads((SUITE / "wall_000.json").read_text())
    doc["suite"]["expect"] = "maybe"
    doc["suite"]["famly"] = "x"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    text = str(err.value)
    assert "suite.expect: must be one of" in text and "suite.famly: unknown key" in text

"""Scenario and mission files: round trips, hand-written fixtures, and every refusal's message."""

import copy
import json
import math
import os
import pickle
import re
from pathlib import Path

import pytest
from hypothesis import given, strategies as st

from qlkb.params import Params, SimParams
from qlkb.reactive import scenario_file as sf
from qlkb.reactive.scenario_file import (
    Mission,
    MissionGoal,
    ScenarioError,
    apply_mission,
    load_mission,
    load_scenario,
    save_scenario,
    scenario_ball,
    scenario_to_json,
)
from qlkb.reactive.world import Goal, Obstacle, ObstacleField, Scenario, random_scenario

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "tests" / "fixtures" / "scenarios"
SCENARIO_FIXTURES = sorted(p for p in FIXTURES.glob("*.json") if not p.stem.endswith("_mission"))
KB = ROOT / "kbs" / "goto_ball_25000.pl"
P, SIM = Params(), SimParams()


def write(path: Path, doc) -> Path:
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc), encoding="utf-8")
    return path


# -- round trips -------------------------------------------------------------------------------

@given(seed=st.integers(0, 2**32 - 1), n_obstacles=st.integers(0, 25), data=st.data())
def test_random_scenario_round_trip(tmp_path_factory, seed, n_obstacles, data):
    n_dynamic = data.draw(st.integers(0, n_obstacles))
    n_goals = data.draw(st.integers(1, 3))
    s = random_scenario(n_obstacles, n_dynamic, seed, P, SIM, n_goals=n_goals)
    path = save_scenario(tmp_path_factory.mktemp("rt") / "s.json", s)
    back = load_scenario(path)
    assert back == s
    assert [o.moving for o in back.obstacles] == [o.moving for o in s.obstacles]
    assert scenario_to_json(back) == path.read_text(encoding="utf-8")  # same bytes again


def test_a_seed_sequence_round_trips(tmp_path):
    import dataclasses

    import numpy as np

    s = dataclasses.replace(random_scenario(3, 1, 9, P, SIM), seed=(9, 0, 2**63 - 1))
    path = save_scenario(tmp_path / "seq.json", s)
    assert '"seed": [9, 0, 9223372036854775807],' in path.read_text(encoding="utf-8")
    assert load_scenario(path) == s
    numpy_seed = dataclasses.replace(s, seed=np.int64(12))
    assert load_scenario(save_scenario(path, numpy_seed)).seed == 12


def test_two_hundred_obstacles_round_trip(tmp_path):
    s = random_scenario(200, 100, 3, P, SIM.replace(clearance=0.0))
    assert load_scenario(save_scenario(tmp_path / "crowd.json", s)) == s


def test_round_trip_keeps_every_float_bit_for_bit(tmp_path):
    s = Scenario(6.05, 4.05, (0.1 + 0.2, 1 / 3), (Goal(5.0 + 1e-15, 2.0, -0.0, 1e-300),),
                 (Obstacle(3.0, 2.0, 0.09, waypoints=((math.pi, 1.0), (3.0, math.e)), speed=0.1 + 0.2),),
                 name="floats", seed=2**63 - 1)
    back = load_scenario(save_scenario(tmp_path / "f.json", s))
    assert back == s
    assert back.robot[0].hex() == (0.1 + 0.2).hex() and back.obstacles[0].waypoints[0][0] == math.pi


@pytest.mark.parametrize("path", SCENARIO_FIXTURES, ids=lambda p: p.stem)
def test_fixture_loads_saves_and_loads_again(path, tmp_path):
    s = load_scenario(path)
    assert s.goals and scenario_ball(s) is not None
    saved = save_scenario(tmp_path / path.name, s)
    assert load_scenario(saved) == s
    assert scenario_to_json(load_scenario(saved)) == saved.read_text(encoding="utf-8")


def test_corridor_fixture_reads_as_written():
    s = load_scenario(FIXTURES / "corridor.json")
    assert (s.name, s.field_length, s.field_width, s.robot, s.seed) == ("corridor", 6.05, 4.05, (0.5, 2.0), None)
    assert s.goals == (Goal(5.5, 2.0, 0.0, 0.0, "ball", "ball"),)
    assert s.obstacles == (
        Obstacle(3.0, 2.0, 0.09),
        Obstacle(2.0, 1.0, 0.09, 0.0, 0.2),
        Obstacle(4.0, 3.0, 0.09, waypoints=((4.0, 1.0), (4.0, 3.0)), speed=0.25),
    )
    assert [o.moving for o in s.obstacles] == [False, True, True]
    assert scenario_to_json(s) == (
        '{\n'
        '  "version": 1,\n'
        '  "name": "corridor",\n'
        '  "field": {"length": 6.05, "width": 4.05},\n'
        '  "robot": {"x": 0.5, "y": 2.0},\n'
        '  "ball": {"x": 5.5, "y": 2.0, "vx": 0.0, "vy": 0.0},\n'
        '  "obstacles": [\n'
        '    {"x": 3.0, "y": 2.0, "radius": 0.09},\n'
        '    {"x": 2.0, "y": 1.0, "radius": 0.09, "vx": 0.0, "vy": 0.2},\n'
        '    {"x": 4.0, "y": 3.0, "radius": 0.09, "waypoints": [[4.0, 1.0], [4.0, 3.0]], "speed": 0.25}\n'
        '  ]\n'
        '}\n'
    )


def test_defaults_fill_a_minimal_file():
    s = load_scenario(FIXTURES / "open_field.json")
    assert s.name == "open_field"  # the file's stem
    assert (s.field_length, s.field_width) == (P.field_length, P.field_width)
    assert s.robot == (1.0, 1.0) and isinstance(s.robot[0], float)
    assert s.goals == (Goal(5.0, 3.0, 0.0, 0.0, "ball", "ball"),) and s.obstacles == ()


def test_goals_in_a_scenario_file_and_default_point_names():
    s = load_scenario(FIXTURES / "small_field_tour.json")
    assert [(g.kind, g.name) for g in s.goals] == [("point", "middle"), ("ball", "ball"), ("point", "point_2")]
    assert s.seed == 7 and s.obstacles[0].radius == P.obstacle_radius and s.obstacles[1].radius == 0.15


def test_loaded_obstacles_run_in_the_world():
    s = load_scenario(FIXTURES / "rolling_ball.json")
    world = ObstacleField(s)
    for _ in range(300):
        world.step(P.dt)
    inside = ((world.pos >= world.radius[:, None] - 1e-9)
              & (world.pos <= [s.field_length, s.field_width] - world.radius[:, None] + 1e-9))
    assert inside.all()
    assert world.pos[4].tolist() == [5.5, 1.5]  # a one-point path: go there and stop


def test_params_set_the_robot_radius_and_default_field(tmp_path):
    path = write(tmp_path / "edge.json", {"version": 1, "robot": {"x": 0.1, "y": 1.0},
                                          "ball": {"x": 3.0, "y": 2.0}})
    assert load_scenario(path).robot == (0.1, 1.0)
    with pytest.raises(ScenarioError, match=r"robot: the robot at \(0.1, 1.0\)"):
        load_scenario(path, params=P.replace(robot_radius=0.12))
    small = P.replace(field_length=3.5, field_width=2.5)
    assert load_scenario(path, params=small).field_length == 3.5


# -- refusals: a table of bad scenario files -----------------------------------------------------

BASE = {
    "version": 1, "name": "t",
    "robot": {"x": 0.5, "y": 2.0},
    "ball": {"x": 5.5, "y": 2.0},
    "obstacles": [
        {"x": 3.0, "y": 2.0},
        {"x": 2.0, "y": 1.0, "vx": 0.0, "vy": 0.2},
        {"x": 4.0, "y": 3.0, "waypoints": [[4.0, 1.0], [4.0, 3.0]], "speed": 0.25},
    ],
}


def edit(**changes):
    """BASE with dotted-path changes: edit(**{"obstacles.1.vx": "fast"}); a value of DELETE removes."""
    doc = copy.deepcopy(BASE)
    for dotted, value in changes.items():
        *parents, last = dotted.split(".")
        node = doc
        for part in parents:
            node = node[int(part)] if isinstance(node, list) else node[part]
        key = int(last) if isinstance(node, list) else last
        if value is DELETE:
            del node[key]
        else:
            node[key] = value
    return json.dumps(doc)


DELETE = object()
many = [[1.0 + i / 1000, 1.0] for i in range(600)]

BAD_SCENARIOS = [
    # (id, file text, location, problem)
    ("syntax", '{"version": 1,\n "robot": {"x": 0.5 "y": 2.0}}', "line 2 column 21",
     "not valid JSON (Expecting ',' delimiter)"),
    ("empty", "", "line 1 column 1", "not valid JSON (Expecting value)"),
    ("trailing comma", '{"version": 1,}', "line 1 column 15", "not valid JSON"),
    ("array", "[1, 2]", "top level", "must be a JSON object, got [1, 2]"),
    ("string", '"scenario"', "top level", 'must be a JSON object, got "scenario"'),
    ("no version", edit(version=DELETE), "version", 'missing (required; write "version": 1)'),
    ("version 2", edit(version=2), "version", "unsupported version 2 (this qlkb reads version 1)"),
    ("version string", edit(version="1"), "version", 'must be the integer 1, got "1"'),
    ("version float", edit(version=1.0), "version", "must be the integer 1, got 1.0"),
    ("version bool", edit(version=True), "version", "must be the integer 1, got true"),
    ("typo top", edit(obstacle=[]), "obstacle", 'unknown key (did you mean "obstacles"?'),
    ("duplicate", '{"version": 1, "robot": {"x": 0.5, "y": 2.0}, "ball": {"x": 5.5, "y": 2.0},'
                  ' "robot": {"x": 1.0, "y": 2.0}}', "robot", "given more than once"),
    ("no robot", edit(robot=DELETE), "robot", "missing (required)"),
    ("no ball", edit(ball=DELETE), "ball", "missing (required)"),
    ("robot not object", edit(robot=[0.5, 2.0]), "robot", "must be a JSON object, got [0.5, 2.0]"),
    ("robot no y", edit(**{"robot.y": DELETE}), "robot.y", "missing (required)"),
    ("robot x string", edit(**{"robot.x": "0.5"}), "robot.x", 'must be a finite number, got "0.5"'),
    ("robot x bool", edit(**{"robot.x": True}), "robot.x", "must be a finite number, got true"),
    ("robot x null", edit(**{"robot.x": None}), "robot.x", "must be a finite number, got null"),
    ("robot heading", edit(**{"robot.heading": 0}), "robot.heading", 'unknown key (known keys: "x", "y")'),
    ("ball NaN", edit(**{"ball.vx": math.nan}), "ball.vx", "must be a finite number, got NaN"),
    ("ball Infinity", edit(**{"ball.vy": -math.inf}), "ball.vy", "must be a finite number, got -Infinity"),
    ("overflowing float", edit(**{"ball.x": 1}).replace('"x": 1', '"x": 1e400'), "ball.x",
     "must be a finite number, got Infinity"),
    ("huge int", edit(**{"ball.x": 10**400}), "ball.x", "must be a finite number, got 1000"),
    ("ball radius", edit(**{"ball.radius": 0.02}), "ball.radius", "unknown key"),
    ("ball too fast", edit(**{"ball.vx": 8.0, "ball.vy": 8.0}), "ball", "speed 11.3137 m/s is more than 10 m/s"),
    ("field zero", edit(field={"length": 0, "width": 4.05}), "field.length", "must be in (0, 100] m, got 0.0"),
    ("field huge", edit(field={"width": 150}), "field.width", "must be in (0, 100] m, got 150.0"),
    ("field typo", edit(field={"lenght": 6.05, "width": 4.05}), "field.lenght", 'did you mean "length"?'),
    ("field string", edit(field="F180"), "field", 'must be a JSON object, got "F180"'),
    ("name empty", edit(name=""), "name", 'must be a non-empty string, got ""'),
    ("name number", edit(name=3), "name", "must be a non-empty string, got 3"),
    ("name newline", edit(name="a\nb"), "name", "must not contain control characters"),
    ("name long", edit(name="n" * 101), "name", "must be at most 100 characters, got 101"),
    ("seed negative", edit(seed=-1), "seed", "must be null, an integer in [0, 2**63) or an array of 1 to 32"
     " such integers, got -1"),
    ("seed float", edit(seed=1.5), "seed", "got 1.5"),
    ("seed bool", edit(seed=True), "seed", "got true"),
    ("seed empty array", edit(seed=[]), "seed", "got []"),
    ("seed array of floats", edit(seed=[1, 2.0]), "seed", "got [1, 2.0]"),
    ("seed too big", edit(seed=2**63), "seed", "got 9223372036854775808"),
    ("obstacles object", edit(obstacles={}), "obstacles", "must be an array of obstacles, got an object"),
    ("obstacle number", edit(obstacles=[3]), "obstacles[0]", "must be a JSON object, got 3"),
    ("obstacle typo", edit(**{"obstacles.0.raduis": 0.1}), "obstacles[0].raduis",
     'unknown key (did you mean "radius"?'),
    ("obstacle no x", edit(**{"obstacles.0.x": DELETE}), "obstacles[0].x", "missing (required)"),
    ("radius zero", edit(**{"obstacles.0.radius": 0}), "obstacles[0].radius", "must be in (0, 2] m, got 0.0"),
    ("radius huge", edit(**{"obstacles.0.radius": 2.5}), "obstacles[0].radius", "must be in (0, 2] m, got 2.5"),
    ("vx string", edit(**{"obstacles.1.vx": "fast"}), "obstacles[1].vx", 'must be a finite number, got "fast"'),
    ("vy bool", edit(**{"obstacles.1.vy": False}), "obstacles[1].vy", "must be a finite number, got false"),
    ("too fast", edit(**{"obstacles.1.vx": 10.0}), "obstacles[1]", "speed 10.002 m/s (from vx, vy) is more than 10 m/s"),
    ("velocity and path", edit(**{"obstacles.2.vx": 0.1}), "obstacles[2]",
     "has both a velocity (vx, vy) and a path (waypoints, speed)"),
    ("waypoints no speed", edit(**{"obstacles.2.speed": DELETE}), "obstacles[2].speed",
     "missing (waypoints need a speed in (0, 10] m/s)"),
    ("speed no waypoints", edit(**{"obstacles.2.waypoints": DELETE}), "obstacles[2].speed",
     "only goes with waypoints"),
    ("speed zero", edit(**{"obstacles.2.speed": 0}), "obstacles[2].speed", "must be in (0, 10] m/s, got 0.0"),
    ("speed huge", edit(**{"obstacles.2.speed": 11}), "obstacles[2].speed", "must be in (0, 10] m/s, got 11.0"),
    ("waypoints empty", edit(**{"obstacles.2.waypoints": []}), "obstacles[2].waypoints", "must not be empty"),
    ("waypoints object", edit(**{"obstacles.2.waypoints": {"x": 1}}), "obstacles[2].waypoints",
     "must be an array of [x, y] points, got an object"),
    ("waypoint short", edit(**{"obstacles.2.waypoints.0": [4.0]}), "obstacles[2].waypoints[0]",
     "must be a point [x, y], got [4.0]"),
    ("waypoint string", edit(**{"obstacles.2.waypoints.1": ["4", 3.0]}), "obstacles[2].waypoints[1][0]",
     'must be a finite number, got "4"'),
    ("waypoints one place", edit(**{"obstacles.2.waypoints": [[4.0, 1.0], [4.0, 1.0]]}),
     "obstacles[2].waypoints", "all the points are the same: the closed path has no length"),
    ("waypoint outside", edit(**{"obstacles.2.waypoints.1": [4.0, 4.0]}), "obstacles[2].waypoints[1]",
     "the waypoint at (4.0, 4.0) is not wholly inside the 6.05 x 4.05 m field: with radius 0.09 m"),
    ("too many waypoints", edit(obstacles=[{"x": 1.0, "y": 1.0, "waypoints": many, "speed": 0.1},
                                           {"x": 1.0, "y": 1.0, "waypoints": many, "speed": 0.1}]),
     "obstacles[1].waypoints", "brings the file to 1200 waypoints, more than the 1000 allowed"),
    ("too many obstacles", edit(obstacles=[{"x": 3.0, "y": 2.0}] * 201), "obstacles",
     "has 201 obstacles, more than the 200 allowed"),
    ("obstacle outside", edit(**{"obstacles.0.x": 6.0}), "obstacles[0]",
     "the obstacle at (6.0, 2.0) is not wholly inside the 6.05 x 4.05 m field: with radius 0.09 m,"
     " x must be in [0.09, 5.96] and y in [0.09, 3.96]"),
    ("obstacle too big", edit(field={"length": 3.0, "width": 3.0}, ball={"x": 2.5, "y": 2.0},
                              obstacles=[{"x": 1.5, "y": 1.5, "radius": 1.8}]),
     "obstacles[0]", "the obstacle (radius 1.8 m) does not fit in the 3 x 3 m field"),
    ("robot outside", edit(**{"robot.x": 0.05}), "robot",
     "the robot at (0.05, 2.0) is not wholly inside the 6.05 x 4.05 m field: with radius 0.09 m"),
    ("ball outside", edit(**{"ball.y": 4.04}), "ball", "with radius 0.0215 m, x must be in [0.0215, 6.0285]"),
    ("ball outside small field", edit(field={"length": 5.0}), "ball", "the 5 x 4.05 m field"),
    ("robot on obstacle", edit(**{"robot.x": 2.85}), "obstacles[0]",
     "the obstacle overlaps the robot at the start: centres 0.15 m apart, closer than the radii 0.09 + 0.09 m"),
    ("ball on obstacle", edit(**{"ball.x": 4.0, "ball.y": 2.95}), "obstacles[2]",
     "the obstacle overlaps the ball at the start"),
    ("robot on ball", edit(ball={"x": 0.6, "y": 2.0}), "ball", "the ball overlaps the robot at the start"),
    ("goals empty", edit(goals=[]), "goals", "must not be empty"),
    ("goal kind typo", edit(goals=[{"kind": "bal"}]), "goals[0].kind", 'must be one of "ball", "point", got "bal"'),
    ("goal no kind", edit(goals=[{"name": "x"}]), "goals[0].kind", "missing (required)"),
    ("goal point no y", edit(goals=[{"kind": "ball"}, {"kind": "point", "x": 1.0}]), "goals[1].y",
     "missing (a point goal needs x and y, in m)"),
    ("goal ball with x", edit(goals=[{"kind": "ball", "x": 1.0}]), "goals[0].x",
     "a ball goal takes its position from the scenario's ball"),
    ("goal kb in scenario", edit(goals=[{"kind": "ball", "kb": "a.pl"}]), "goals[0].kb", "unknown key"),
    ("goal point outside", edit(goals=[{"kind": "point", "x": 6.04, "y": 1.0}]), "goals[0]",
     "the point at (6.04, 1.0) is not wholly inside the 6.05 x 4.05 m field: with radius 0.0215 m"),
]


@pytest.mark.parametrize("text, location, problem", [c[1:] for c in BAD_SCENARIOS],
                         ids=[c[0] for c in BAD_SCENARIOS])
def test_bad_scenario_file_is_refused_with_file_location_and_problem(tmp_path, text, location, problem):
    path = write(tmp_path / "corridor.json", text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    message = str(info.value)
    assert f"{path}: {location}: " in message, message
    assert problem in message, message
    assert any(loc == location and problem in p for loc, p in info.value.problems)


def test_every_problem_is_reported_one_per_line(tmp_path):
    path = write(tmp_path / "many.json", edit(**{"robot.x": "a", "ball.y": None, "obstacles.1.vx": "fast",
                                                 "obstacles.0.raduis": 1, "colour": "red"}))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert [loc for loc, _ in info.value.problems] == [
        "colour", "robot.x", "ball.y", "obstacles[0].raduis", "obstacles[1].vx"]
    assert all(line.startswith(f"{path}: ") for line in str(info.value).splitlines())


def test_long_lists_of_problems_are_cut(tmp_path):
    path = write(tmp_path / "lots.json", edit(obstacles=[{"x": "a", "y": 1.0}] * 30))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    lines = str(info.value).splitlines()
    assert len(info.value.problems) == 30 and len(lines) == 21
    assert lines[-1] == f"{path}: ... and 10 more problems"


@pytest.mark.parametrize("content, problem", [
    (b"\xff\xfe{}", "not UTF-8 text (byte 0xff at offset 0)"),
    (b" " * (sf.MAX_FILE_BYTES + 1), "larger than 1,000,000 bytes"),
    (b"[" * 100_000, "not valid JSON (nested too deeply)"),
    (b'{"version": 1, "seed": ' + b"9" * 5000 + b"}", "not valid JSON (Exceeds the limit"),
])
def test_unreadable_content_is_refused(tmp_path, content, problem):
    path = tmp_path / "bad.json"
    path.write_bytes(content)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value).startswith(f"{path}: {problem}")


def test_missing_file_and_folder_are_refused(tmp_path):
    with pytest.raises(ScenarioError, match=r"nope\.json: cannot read the file \(No such file or directory\)"):
        load_scenario(tmp_path / "nope.json")
    with pytest.raises(ScenarioError, match="cannot read the file"):
        load_mission(tmp_path)


def test_a_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.json"
    path.write_bytes(b"\xef\xbb\xbf" + edit().encode())
    assert load_scenario(path).name == "t"


def test_scenario_error_is_a_value_error_and_pickles():
    err = ScenarioError("a.json", [("robot.x", "must be a finite number, got true")])
    assert isinstance(err, ValueError)
    back = pickle.loads(pickle.dumps(err))
    assert str(back) == str(err) == "a.json: robot.x: must be a finite number, got true"
    assert back.problems == err.problems and back.file == "a.json"


# -- writing refuses what reading would refuse ---------------------------------------------------

GOOD = Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0),), (Obstacle(3.0, 2.0),), name="good")


@pytest.mark.parametrize("scenario, location, problem", [
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0),), (Obstacle(3.0, 2.0, vx=0.1, waypoints=((1.0, 1.0),), speed=0.2),)),
     "obstacles[0]", "has both a velocity (vx, vy) and waypoints"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0),), (Obstacle(3.0, 2.0, speed=0.2),)),
     "obstacles[0].speed", "without waypoints"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0),), (Obstacle(3.0, 2.0, waypoints=((1.0, 1.0),)),)),
     "obstacles[0].speed", "must be in (0, 10] m/s, got 0.0"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0), Goal(1.0, 1.0)), ()),
     "goals[1]", "a ball goal at (1.0, 1.0) moving (0.0, 0.0) is not the ball at (5.5, 2.0)"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(1.0, 1.0, 0.1, 0.0, "point", "p"),), ()),
     "ball", "the scenario has no ball goal"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0), Goal(1.0, 1.0, 0.1, 0.0, "point", "p")), ()),
     "goals[1]", "a point goal cannot move"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0, kind="flag"),), ()), "goals[0].kind", "must be one of"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (), ()), "ball", "the scenario has no ball goal"),
    (Scenario(6.05, 4.05, (math.nan, 2.0), (Goal(5.5, 2.0),), ()), "robot.x", "must be a finite number, got NaN"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0),), (Obstacle(0.5, 2.1),)), "obstacles[0]", "overlaps the robot"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0),), (), name="x\ny"), "name", "control characters"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0),), (), seed=-3), "seed", "got -3"),
    (Scenario(6.05, 4.05, (0.5, 2.0), (Goal(5.5, 2.0),), (), seed=object()), "seed", 'got "<object'),
])
def test_save_refuses_a_scenario_that_would_not_load_back(tmp_path, scenario, location, problem):
    path = tmp_path / "out.json"
    with pytest.raises(ScenarioError) as info:
        save_scenario(path, scenario)
    assert f"{path}: {location}: " in str(info.value) and problem in str(info.value), str(info.value)
    assert not path.exists() and list(tmp_path.iterdir()) == []
    with pytest.raises(ScenarioError, match="^" + re.escape(f"scenario {scenario.name!r}: ")):
        scenario_to_json(scenario)


def test_save_is_atomic_and_returns_the_path(tmp_path):
    target = tmp_path / "sub" / "good.json"
    assert save_scenario(target, GOOD) == target
    first = target.read_bytes()
    save_scenario(target, GOOD)
    assert target.read_bytes() == first and first.endswith(b"}\n")
    assert sorted(p.name for p in target.parent.iterdir()) == ["good.json"]


def test_numbers_are_written_as_floats(tmp_path):
    import numpy as np

    s = Scenario(np.float64(6.05), 4, (np.float32(0.5), 2), (Goal(5, 2),), (Obstacle(3, 2, 0.09, np.float64(0.1), 0),),
                 name="ints", seed=np.int64(4))
    text = scenario_to_json(s)
    assert '"robot": {"x": 0.5, "y": 2.0}' in text and '"seed": 4,' in text and '"width": 4.0' in text
    assert load_scenario(save_scenario(tmp_path / "i.json", s)) == s


# -- missions ------------------------------------------------------------------------------------

def test_mission_fixture_resolves_kbs_from_its_own_folder(in_tmp):
    # in_tmp: the current directory is a fresh temporary one, so only the mission's folder can help
    m = load_mission(FIXTURES / "tour_mission.json")
    assert m.goals == (
        MissionGoal("ball", "ball"),
        MissionGoal("point", "corner", 0.5, 0.5),
        MissionGoal("point", "point_2", 5.5, 3.5, str(KB)),
        MissionGoal("ball", "ball again"),
    )
    assert m.escape_kb == str(ROOT / "kbs" / "escape_500000.pl")
    assert m.source == str(FIXTURES / "tour_mission.json")


def test_relative_kb_is_not_taken_from_the_current_directory(in_tmp):
    (in_tmp / "kbs").mkdir()
    (in_tmp / "kbs" / "here.pl").write_text("")
    (in_tmp / "missions").mkdir()
    path = write(in_tmp / "missions" / "m.json",
                 {"version": 1, "goals": [{"kind": "ball", "kb": "kbs/here.pl"}]})
    with pytest.raises(ScenarioError) as info:
        load_mission(path)
    assert str(info.value) == (f"{path}: goals[0].kb: no KB file at {in_tmp / 'missions' / 'kbs' / 'here.pl'}"
                               f" (a relative path is taken from the mission file's folder, {in_tmp / 'missions'})")
    write(path, {"version": 1, "goals": [{"kind": "ball", "kb": "../kbs/here.pl"}],
                 "escape_kb": str(in_tmp / "kbs" / "here.pl")})
    m = load_mission(Path("missions") / "m.json")  # a relative mission path works too
    assert m.goals[0].kb == m.escape_kb == str(in_tmp / "kbs" / "here.pl")
    assert os.path.isabs(m.goals[0].kb)


def test_null_kbs_mean_the_default(tmp_path):
    m = load_mission(write(tmp_path / "m.json", {"version": 1, "goals": [{"kind": "ball", "kb": None}],
                                                 "escape_kb": None}))
    assert m == Mission((MissionGoal("ball", "ball"),), None)


BAD_MISSIONS = [
    ("syntax", '{"version": 1, "goals": [}', "line 1 column 26", "not valid JSON"),
    ("array", "[]", "top level", "must be a JSON object, got []"),
    ("long array", json.dumps(list(range(50))), "top level", "must be a JSON object, got an array of 50 items"),
    ("no version", {"goals": [{"kind": "ball"}]}, "version", "missing"),
    ("version 3", {"version": 3, "goals": []}, "version", "unsupported version 3"),
    ("no goals", {"version": 1}, "goals", "missing (required)"),
    ("goals empty", {"version": 1, "goals": []}, "goals", "must not be empty"),
    ("too many goals", {"version": 1, "goals": [{"kind": "ball"}] * 101}, "goals",
     "has 101 goals, more than the 100 allowed"),
    ("typo", {"version": 1, "goals": [{"kind": "ball"}], "escape": "e.pl"}, "escape",
     'unknown key (did you mean "escape_kb"?'),
    ("goal typo", {"version": 1, "goals": [{"kind": "ball", "kbb": "e.pl"}]}, "goals[0].kbb",
     'did you mean "kb"?'),
    ("no kind", {"version": 1, "goals": [{"x": 1.0, "y": 1.0}]}, "goals[0].kind", "missing (required)"),
    ("kind", {"version": 1, "goals": [{"kind": "Ball"}]}, "goals[0].kind", 'must be one of "ball", "point", got "Ball"'),
    ("point no x", {"version": 1, "goals": [{"kind": "point", "y": 1.0}]}, "goals[0].x", "missing"),
    ("point x bool", {"version": 1, "goals": [{"kind": "point", "x": True, "y": 1.0}]}, "goals[0].x",
     "must be a finite number, got true"),
    ("point x absurd", {"version": 1, "goals": [{"kind": "point", "x": 500.0, "y": 1.0}]}, "goals[0].x",
     "must be in [0, 100] m, got 500.0"),
    ("point NaN", '{"version": 1, "goals": [{"kind": "point", "x": 1.0, "y": NaN}]}', "goals[0].y",
     "must be a finite number, got NaN"),
    ("ball at", {"version": 1, "goals": [{"kind": "ball", "y": 1.0}]}, "goals[0].y", "takes its position"),
    ("name", {"version": 1, "goals": [{"kind": "ball", "name": ""}]}, "goals[0].name", "must be a non-empty string"),
    ("kb number", {"version": 1, "goals": [{"kind": "ball", "kb": 3}]}, "goals[0].kb",
     "must be the path of a KB file (a non-empty string), got 3"),
    ("kb missing", {"version": 1, "goals": [{"kind": "ball"}, {"kind": "ball", "kb": "nowhere.pl"}]},
     "goals[1].kb", "no KB file at "),
    ("kb folder", {"version": 1, "goals": [{"kind": "ball", "kb": "."}]}, "goals[0].kb", "no KB file at "),
    ("escape missing", {"version": 1, "goals": [{"kind": "ball"}], "escape_kb": "/no/such/escape.pl"},
     "escape_kb", "no KB file at /no/such/escape.pl"),
]


@pytest.mark.parametrize("doc, location, problem", [c[1:] for c in BAD_MISSIONS], ids=[c[0] for c in BAD_MISSIONS])
def test_bad_mission_file_is_refused_with_file_location_and_problem(tmp_path, doc, location, problem):
    path = write(tmp_path / "mission.json", doc)
    with pytest.raises(ScenarioError) as info:
        load_mission(path)
    assert f"{path}: {location}: " in str(info.value) and problem in str(info.value), str(info.value)


def test_apply_mission_sets_the_goals_in_order_from_the_ball():
    s = load_scenario(FIXTURES / "rolling_ball.json")
    m = load_mission(FIXTURES / "tour_mission.json")
    out = apply_mission(s, m)
    ball = Goal(3.0, 2.0, -0.15, 0.05, "ball", "ball")
    assert out.goals == (ball, Goal(0.5, 0.5, 0.0, 0.0, "point", "corner"),
                         Goal(5.5, 3.5, 0.0, 0.0, "point", "point_2"),
                         Goal(3.0, 2.0, -0.15, 0.05, "ball", "ball again"))
    assert (out.name, out.obstacles, out.robot) == (s.name, s.obstacles, s.robot)
    only_points = apply_mission(s, Mission((MissionGoal("point", "p", 1.0, 1.0),)))
    assert [g.kind for g in only_points.goals] == ["point"]
    assert scenario_ball(only_points) == ball  # the ball is kept for a later mission or a save
    assert apply_mission(only_points, m) == out
    assert load_scenario(FIXTURES / "rolling_ball.json") == s  # nothing was changed in place


def test_apply_mission_checks_points_against_the_scenario_field():
    s = load_scenario(FIXTURES / "small_field_tour.json")  # 3 x 2 m
    m = load_mission(FIXTURES / "tour_mission.json")
    with pytest.raises(ScenarioError) as info:
        apply_mission(s, m)
    assert str(info.value) == (
        f"{FIXTURES / 'tour_mission.json'}: goals[2]: the point at (5.5, 3.5) is not wholly inside the"
        " 3 x 2 m field of scenario 'small field tour': with radius 0.0215 m, x must be in"
        " [0.0215, 2.9785] and y in [0.0215, 1.9785]"
    )


def test_apply_mission_needs_a_ball_for_ball_goals():
    s = Scenario(6.05, 4.05, (0.5, 2.0), (Goal(1.0, 1.0, kind="point", name="p"),), (), name="ballless")
    with pytest.raises(ScenarioError, match="^mission: goals\\[0\\]: a ball goal, but scenario 'ballless' has no ball$"):
        apply_mission(s, Mission((MissionGoal("ball", "ball"),)))
    with pytest.raises(ScenarioError, match="^mission: goals: must hold at least one goal$"):
        apply_mission(GOOD, Mission(()))

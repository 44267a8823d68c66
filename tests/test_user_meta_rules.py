"""User meta-rules (--meta-rules FILE): the worked example of docs/agent.md runs, bad files are
refused with file and line, and evaluate's worker processes load the file too."""

import json
import shlex
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from qlkb.cli import main

from .conftest import ESCAPE, KB, ROOT

EXAMPLE = ROOT / "examples" / "wait_at_waypoint.pl"
SIMULATE = ["simulate", "--kb", str(KB), "--obstacles", "0", "--dynamic", "0", "--seed", "3", "--json"]


@pytest.fixture(autouse=True)
def _built_in_meta_rules_only_afterwards(engine):
    """--meta-rules loads the file into this process's engine for good (a command is a process);
    the tests run many commands in one process, so each test unloads what it loaded."""
    yield
    engine.unload_meta_rules()


def _summary(*extra):
    res = CliRunner().invoke(main, [*SIMULATE, *extra])
    assert res.exit_code == 0, res.output
    return json.loads(res.output)


def test_wait_at_waypoint_example_holds_the_robot_twenty_ticks_then_reaches_the_goal():
    plain = _summary()
    waiting = _summary("--meta-rules", str(EXAMPLE))
    assert plain["outcome"] == waiting["outcome"] == "success"
    held = [s for s in waiting["switches"] if s["meta_rule"] == "wait_at_waypoint"]
    assert len(held) == 20 and [s["tick"] for s in held] == list(range(held[0]["tick"], held[0]["tick"] + 20))
    assert waiting["ticks"] == plain["ticks"] + 20
    assert not [s for s in plain["switches"] if s["meta_rule"] == "wait_at_waypoint"]


def test_the_world_sees_the_robot_stand_still_at_the_waypoint(engine, kbs):
    from qlkb.cognitive.agent import KBAgent
    from qlkb.params import DEFAULTS, SimParams
    from qlkb.reactive.simulator import run_episode
    from qlkb.reactive.world import random_scenario

    count, warnings = engine.load_meta_rules(EXAMPLE)
    assert count == 1 and warnings == []
    sim = SimParams()
    ep = run_episode(random_scenario(0, 0, 3, DEFAULTS, sim), KBAgent(*kbs), DEFAULTS, sim)
    held = [t for t, m, _ in ep.events if m == "wait_at_waypoint"]
    first = held[0]
    # the positions the simulator recorded: unchanged over the 20 held ticks, near the midpoint
    assert np.all(ep.robot[first:first + 21] == ep.robot[first])
    midpoint = (ep.robot[0] + ep.goal[0]) / 2
    assert np.hypot(*(ep.robot[first] - midpoint)) <= 0.3
    assert ep.outcome == "success"


def test_a_syntax_error_is_refused_with_file_and_line(tmp_path):
    bad = tmp_path / "bad.pl"
    bad.write_text(EXAMPLE.read_text() + "\noops(X :- .\n")
    line = len(EXAMPLE.read_text().splitlines()) + 2
    for command in (SIMULATE, ["evaluate", "--kbs", str(KB), "--baselines", "", "--scenarios", "1",
                               "--obstacles", "3", "--quiet"],
                    ["serve", "--kb", str(KB), "--port", "0"]):
        res = CliRunner().invoke(main, [*command, "--meta-rules", str(bad)])
        assert res.exit_code == 1, res.output
        assert f"{bad}:{line}: Syntax error" in res.output and "Traceback" not in res.output


def test_a_file_without_a_meta_rule_and_a_missing_file_are_refused(tmp_path):
    empty = tmp_path / "none.pl"
    empty.write_text("meta_rule(a, b).\n")
    res = CliRunner().invoke(main, [*SIMULATE, "--meta-rules", str(empty)])
    assert res.exit_code == 1 and f"{empty}:0: defines no cognitive:user_meta_rule/9 clause" in res.output
    res = CliRunner().invoke(main, [*SIMULATE, "--meta-rules", str(tmp_path / "nope.pl")])
    assert res.exit_code == 1 and "no such file" in res.output


def test_meta_rules_need_the_agent():
    res = CliRunner().invoke(main, [*SIMULATE, "--controller", "kb", "--meta-rules", str(EXAMPLE)])
    assert res.exit_code == 2 and "--controller agent" in res.output
    res = CliRunner().invoke(main, ["evaluate", "--kbs", str(KB), "--controllers", "kb", "--scenarios", "1",
                                    "--meta-rules", str(EXAMPLE)])
    assert res.exit_code == 2 and "--controllers agent" in res.output


def test_evaluate_workers_each_load_the_meta_rules(tmp_path):
    """Two worker processes give the rows one process gives, and both differ from the run without
    the meta-rules (the robot waits: the mean time is longer)."""
    common = ["evaluate", "--kbs", str(KB), "--escape-kb", str(ESCAPE), "--baselines", "", "--scenarios", "2",
              "--obstacles", "0", "--dynamic-fraction", "0", "--quiet"]
    rows = {}
    for name, extra in (("none", []), ("two", ["--meta-rules", str(EXAMPLE), "--workers", "2"]),
                        ("one", ["--meta-rules", str(EXAMPLE)])):
        out = tmp_path / f"{name}.json"
        res = CliRunner().invoke(main, [*common, *extra, "--out", str(out)])
        assert res.exit_code == 0, res.output
        rows[name] = json.loads(out.read_text())["rows"]
    assert rows["one"] == rows["two"]
    assert rows["one"][0]["mean_time"] > rows["none"][0]["mean_time"]
    # each record's replay command runs the episode again with the same meta-rules
    record = json.loads((tmp_path / "one.records.jsonl").read_text().splitlines()[0])
    replay = shlex.split(record["replay"])
    assert Path(replay[replay.index("--meta-rules") + 1]).resolve() == EXAMPLE
    res = CliRunner().invoke(main, [*replay[1:], "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.output)["ticks"] == record["ticks"]

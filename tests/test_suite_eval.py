"""evaluate on scenario files, per-scenario records that replay with simulate, and the ORCA
baselines (issue 8 items 2 and 4; issue 11 "results people can dig into")."""

import csv
import json
import math
import shlex

import numpy as np
import pytest
from click.testing import CliRunner

from qlkb.cli import main
from qlkb.experiments.evaluate import ControllerSpec, evaluate, file_sets
from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import run_episode
from qlkb.reactive.world import Goal, Obstacle, Scenario

from .conftest import ROOT

P, SIM = Params(), SimParams()
KB = "kbs/goto_ball_500000.pl"
SUITE = ROOT / "suites" / "hard"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def replay(command: str) -> dict:
    """Run a record's replay command (``qlkb simulate ...``) with --json; its summary."""
    args = shlex.split(command)
    assert args[:2] == ["qlkb", "simulate"]
    res = CliRunner().invoke(main, args[1:] + ["--json"])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def test_scenario_files_by_family_with_records_that_replay(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "suite.json"
    res = run("evaluate", "--kbs", KB, "--controllers", "kb", "--baselines", "greedy,orca_compass",
              "--scenario-files", "suites/hard/*_00[01].json", "--out", out, "--max-time", 20)
    assert res.exit_code == 0, res.output
    doc = json.loads(out.read_text())
    rows, families = doc["rows"], doc["families"]
    assert families[:3] == ["wall", "u_pocket", "corridor"] and len(families) == 10
    assert len(rows) == 3 * 10 and {r["scenarios"] for r in rows} == {2}
    lines = (tmp_path / "suite.records.jsonl").read_text().splitlines()
    records = [json.loads(line) for line in lines]
    assert len(records) == 3 * 20
    with open(tmp_path / "suite.records.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert [r["scenario"] for r in table] == [r["scenario"] for r in records]
    assert [r["outcome"] for r in table] == [r["outcome"] for r in records]
    # the aggregate rows are the records summed up
    for row in rows:
        mine = [r for r in records if r["family"] == row["family"] and r["controller"] == row["controller"]]
        assert row["success"] == sum(r["outcome"] == "success" for r in mine) / len(mine)
        ratios = [r["path_ratio"] for r in mine if r["outcome"] == "success"]
        assert row["over_2x"] == sum(x > 2 for x in ratios)
        if ratios:
            assert math.isclose(row["mean_path_ratio"], sum(ratios) / len(ratios), abs_tol=1e-6)
    # any record replays with simulate: same outcome, same ticks
    for r in records[::7]:
        again = replay(r["replay"])
        assert (again["outcome"], again["ticks"]) == (r["outcome"], r["ticks"]), r["replay"]
        assert "--max-time 20.0" in r["replay"]


def test_a_grid_record_replays_from_its_seed(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "grid.json"
    res = run("evaluate", "--kbs", KB, "--controllers", "agent", "--baselines", "potential_field", "--scenarios", 3,
              "--obstacles", 12, "--clearance", 0.2, "--obstacle-speed-max", 0.45, "--seed", 5, "--out", out)
    assert res.exit_code == 0, res.output
    records = [json.loads(x) for x in (tmp_path / "grid.records.jsonl").read_text().splitlines()]
    assert [r["seed"] for r in records[:3]] == [[5, 12, 0], [5, 12, 1], [5, 12, 2]]
    for r in records:
        assert "--clearance 0.2" in r["replay"] and "--obstacle-speed-max 0.45" in r["replay"]
        again = replay(r["replay"])
        assert (again["outcome"], again["ticks"]) == (r["outcome"], r["ticks"])


def test_records_stream_out_chunk_by_chunk_and_do_not_change_the_rows():
    specs = [ControllerSpec("greedy"), ControllerSpec("kb", str(ROOT / KB))]
    chunks = []
    rows = evaluate(specs, [4, 7], 5, 3, P, SIM, chunk=2, on_records=chunks.append)
    assert rows == evaluate(specs, [4, 7], 5, 3, P, SIM)
    assert [len(c) for c in chunks] == [2, 2, 1] * 4
    assert [r["seed"][2] for c in chunks[:3] for r in c] == [0, 1, 2, 3, 4]


def test_an_interrupted_record_file_keeps_what_finished_under_a_partial_name(tmp_path):
    from qlkb.experiments.report import RecordWriter

    specs = [ControllerSpec("greedy")]
    writer = RecordWriter(tmp_path / "r.jsonl")

    def write_then_fail(records):
        writer.write(records)
        if writer.count >= 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        evaluate(specs, [3], 10, 1, P, SIM, chunk=2, on_records=write_then_fail)
    writer.abort()
    assert not (tmp_path / "r.jsonl").exists() and not (tmp_path / "r.csv").exists()
    assert len((tmp_path / "r.jsonl.partial").read_text().splitlines()) == 4
    assert len((tmp_path / "r.csv.partial").read_text().splitlines()) == 1 + 4


def test_memo_and_prolog_records_agree_on_scenario_files():
    groups = file_sets([str(SUITE / f"{f}_000.json") for f in ("wall", "edge_goal", "dense_fast")], P, SIM)
    spec = [ControllerSpec("kb", str(ROOT / KB))]
    a, b = [], []
    rows = evaluate(spec, [], 0, 0, P, SIM.replace(max_time=20.0), scenario_files=groups, on_records=a.extend)
    assert rows == evaluate(spec, [], 0, 0, P, SIM.replace(max_time=20.0), scenario_files=groups,
                            decisions="prolog", on_records=b.extend)
    assert a == b and len(a) == 3


def open_field(goal=(5.0, 2.0)):
    return Scenario(6.05, 4.05, (1.0, 2.0), (Goal(*goal),), (), name="open")


pyrvo = pytest.importorskip("pyrvo")


def test_orca_goes_straight_on_an_open_field_at_full_speed():
    from qlkb.experiments.baselines import OrcaController

    ep = run_episode(open_field((4.0, 3.0)), OrcaController(), P, SIM)
    assert ep.outcome == "success"
    steps = np.hypot(*np.diff(ep.robot, axis=0).T)
    assert steps.max() <= P.step_length + 1e-6
    straight = math.hypot(3.0, 1.0)
    assert steps.sum() <= straight  # continuous heading: no zig-zag of compass moves
    assert ep.ticks == math.ceil((straight - P.rad_vz) / P.step_length - 1e-6)
    snapped = run_episode(open_field((4.0, 3.0)), OrcaController(compass=True), P, SIM)
    assert snapped.outcome == "success" and np.hypot(*np.diff(snapped.robot, axis=0).T).sum() > straight


def test_orca_avoids_a_static_obstacle_on_the_straight_line_and_a_head_on_mover():
    from qlkb.experiments.baselines import OrcaController

    for obstacle in (Obstacle(3.0, 2.0, 0.15), Obstacle(4.5, 2.0, 0.09, vx=-0.3)):
        scenario = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(5.0, 2.0),), (obstacle,), name="blocked")
        for compass in (False, True):
            ep = run_episode(scenario, OrcaController(compass=compass), P, SIM)
            assert ep.outcome == "success", (obstacle, compass)


def test_orca_refuses_a_body_without_velocities(tmp_path):
    res = run("evaluate", "--baselines", "orca", "--controllers", "", "--body", "humanoid", "--scenarios", 1,
              "--obstacles", 3)
    assert res.exit_code == 2 and "only the omni body" in res.output


def test_a_replay_command_carries_the_options_that_differ_from_their_defaults():
    from qlkb.experiments.evaluate import replay_command, sim_options
    from qlkb.reactive.humanoid import HumanoidParams

    spec = ControllerSpec("kb", "kbs/k.pl", body="humanoid", humanoid=HumanoidParams(max_speed=0.25))
    command = replay_command(spec, {"file": "my dir/s.json", "sim_options": sim_options(SIM.replace(max_time=9.0))})
    assert shlex.split(command) == ["qlkb", "simulate", "--kb", "kbs/k.pl", "--controller", "kb", "--body", "humanoid",
                                    "--humanoid-max-speed", "0.25", "--scenario", "my dir/s.json", "--max-time", "9.0"]

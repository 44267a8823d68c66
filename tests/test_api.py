"""The top-level Python API (qlkb/api.py, docs/api.md): its doctests, lazy import, and that it
gives what the command gives for the same arguments."""

import doctest
import json
import subprocess
import sys

import pytest
from click.testing import CliRunner

import qlkb
import qlkb.api
from qlkb.cli import main

from .conftest import ROOT

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def test_the_api_modules_doctests_pass(monkeypatch):
    monkeypatch.chdir(ROOT)
    result = doctest.testmod(qlkb.api, optionflags=FLAGS)
    assert result.attempted >= 15 and result.failed == 0


def test_the_examples_of_docs_api_md_pass(monkeypatch):
    monkeypatch.chdir(ROOT)
    result = doctest.testfile(str(ROOT / "docs" / "api.md"), module_relative=False, optionflags=FLAGS)
    assert result.attempted >= 25 and result.failed == 0


def test_import_qlkb_loads_neither_numpy_nor_prolog():
    code = ("import sys, qlkb; assert callable(qlkb.__getattr__); "
            "print(sorted(m for m in ('numpy', 'pyswip', 'qlkb.api', 'qlkb.instinctive.engine') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_every_name_of_the_api_is_at_the_top_level_and_unknown_names_are_attribute_errors():
    for name in qlkb.api.__all__:
        assert getattr(qlkb, name) is getattr(qlkb.api, name)
        assert name in dir(qlkb)
    assert qlkb.KBError.__name__ == "KBError" and issubclass(qlkb.ScenarioError, ValueError)
    with pytest.raises(AttributeError, match="no attribute 'trian'"):
        qlkb.trian  # noqa: B018


def test_train_gives_the_bytes_qlkb_train_writes(tmp_path):
    out = tmp_path / "kb.pl"
    assert CliRunner().invoke(main, ["train", "--episodes", "3000", "--seed", "7", "--task", "escape", "--quiet",
                                     "--out", str(out)]).exit_code == 0
    run = qlkb.train(3000, seed=7, task="escape")
    assert run.kb_text == out.read_text(encoding="utf-8")
    assert run.save(tmp_path / "again.pl").read_bytes() == out.read_bytes()


def test_simulate_gives_the_summary_qlkb_simulate_json_prints():
    kb = str(ROOT / "kbs" / "goto_ball_500000.pl")
    result = CliRunner().invoke(main, ["simulate", "--kb", kb, "--obstacles", "6", "--dynamic", "3", "--seed", "4",
                                       "--max-time", "30", "--json"])
    assert result.exit_code == 0, result.output
    episode = qlkb.simulate(qlkb.random_scenario(6, 3, seed=4), kb, max_time=30.0)
    assert episode.summary() == json.loads(result.output)


def test_evaluate_gives_the_rows_qlkb_evaluate_writes(tmp_path):
    kb = str(ROOT / "kbs" / "goto_ball_500000.pl")
    out = tmp_path / "r.json"
    result = CliRunner().invoke(main, ["evaluate", "--kbs", kb, "--controllers", "kb", "--baselines", "greedy",
                                       "--scenarios", "5", "--obstacles", "4,7", "--quiet", "--out", str(out)])
    assert result.exit_code == 0, result.output
    rows = qlkb.evaluate([kb], controllers=["kb"], baselines=["greedy"], scenarios=5, obstacles=[4, 7])
    assert rows == json.loads(out.read_text())["rows"]


@pytest.mark.parametrize("call, error, message", [
    (lambda: qlkb.train(10, learning_rat="1"), TypeError, "unknown keyword argument 'learning_rat'"),
    (lambda: qlkb.train(10, gamma=2.0), ValueError, "gamma"),
    (lambda: qlkb.train(10, checkpoints=[10]), ValueError, "checkpoints must be from 1 to episodes - 1"),
    (lambda: qlkb.simulate(controller="agent"), ValueError, "controller 'agent' needs a kb"),
    (lambda: qlkb.simulate(controller="greedy", body="nao"), ValueError, "unknown body 'nao'; bodies are omni"),
    (lambda: qlkb.evaluate([], baselines=["greedy", "astar"]), ValueError, "unknown baseline 'astar'; baselines are"),
    (lambda: qlkb.evaluate([], controllers="kb", baselines=[]), TypeError, r"as a list, e.g. \['kb'\]"),
    (lambda: qlkb.evaluate([], baselines=["greedy"], obstacles="3-x"), ValueError, "give a range like '3-9'"),
    (lambda: qlkb.random_scenario(2, 3), ValueError, r"need 0 <= dynamic \(3\) <= obstacles \(2\)"),
])
def test_bad_arguments_to_the_api_are_errors_that_name_them(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_a_refused_kb_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.pl"
    bad.write_text("rule(r1, [robot(zone, safe)], robot(action, nowhere), 0.5).\n")
    with pytest.raises(qlkb.KBError, match=r"bad\.pl:1: "):
        qlkb.load_kb(bad)
    assert qlkb.check_kb(bad) and all(p.startswith(f"{bad}:") for p in qlkb.check_kb(bad))


def test_the_qtable_controller_runs_the_kbs_own_qtable_and_refuses_a_stale_pair(tmp_path):
    kb = ROOT / "kbs" / "goto_ball_500000.pl"
    scenario = qlkb.random_scenario(3, 1, seed=2)
    assert qlkb.simulate(scenario, kb, controller="qtable").controller.startswith("qtable")
    run = qlkb.train(1000, seed=3)
    mine = run.save(tmp_path / "mine.pl", qtable=tmp_path / "mine.qtable.json")
    qlkb.train(2000, seed=3).save(tmp_path / "other.pl", qtable=tmp_path / "mine.qtable.json")  # out of step
    with pytest.raises(ValueError, match="mine"):
        qlkb.simulate(scenario, mine, controller="qtable")
    with pytest.raises(ValueError, match="mine"):
        qlkb.evaluate([mine], controllers=["qtable"], baselines=[], scenarios=1, obstacles=3)


def test_evaluate_gives_the_records_of_qlkb_evaluate_with_meta_rules_and_another_world(tmp_path):
    """The API and the command build their controllers with one function: the agent's records name
    the meta-rule file, and a baseline's, in a KB's non-default world, name that KB for the replay."""
    from qlkb.instinctive.engine import engine

    small = qlkb.train(2000, seed=5, field_length=5.0).save(tmp_path / "small.pl")
    meta = str(ROOT / "examples" / "wait_at_waypoint.pl")
    out = tmp_path / "r.json"
    common = {"scenarios": 2, "obstacles": [2], "escape_kb": None}
    try:
        result = CliRunner().invoke(main, ["evaluate", "--kbs", str(small), "--controllers", "agent", "--baselines",
                                           "greedy", "--scenarios", "2", "--obstacles", "2", "--escape-kb", "none",
                                           "--meta-rules", meta, "--quiet", "--out", str(out),
                                           "--records", str(tmp_path / "r.jsonl")])
        assert result.exit_code == 0, result.output
        records: list = []
        rows = qlkb.evaluate([small], controllers=["agent"], baselines=["greedy"], meta_rules=meta,
                             records=records, **common)
    finally:
        engine().unload_meta_rules()
    assert rows == json.loads(out.read_text())["rows"]
    assert records == [json.loads(line) for line in (tmp_path / "r.jsonl").read_text().splitlines()]
    replay = {r["controller"]: r["replay"] for r in records}
    assert "--meta-rules examples/wait_at_waypoint.pl" in replay["agent"]
    assert replay["greedy"].startswith(f"qlkb simulate --controller greedy --kb {small} ")
    with pytest.raises(ValueError, match="go with the 'agent' controller"):
        qlkb.evaluate([small], controllers=["kb"], baselines=[], meta_rules=meta, **common)

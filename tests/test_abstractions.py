"""`make abstractions` (scripts/abstractions.py) end to end on tiny budgets, and the shipped KBs of
other abstractions (kbs/abstractions/): every state of their abstraction covered by exactly one
rule, strict lint, data in plain swipl, and the commands of `make kbs` that make them."""

import importlib.util
import json
import shutil
import subprocess
import sys

import pytest
from click.testing import CliRunner
from hypothesis import given, settings, strategies as st

from qlkb.cli import main
from qlkb.knowledge.rules import state_percept
from qlkb.learning.abstraction import ACTIONS, Abstraction
from qlkb.params import Params

from .conftest import ROOT

SHIPPED = sorted((ROOT / "kbs" / "abstractions").glob("*.pl"))
ENGINE_FILE = ROOT / "prolog" / "instinctive.pl"


def _script():
    spec = importlib.util.spec_from_file_location("abstractions_script", ROOT / "scripts" / "abstractions.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_make_abstractions_runs_and_writes_its_json_figure_and_doc_block(tmp_path):
    script = _script()
    suite = tmp_path / "suite" / "head_on"
    suite.mkdir(parents=True)
    shutil.copy(ROOT / "suites" / "hard" / "head_on_000.json", suite)
    doc = tmp_path / "page.md"
    doc.write_text(f"before\n{script.BEGIN}\nold\n{script.END}\nafter\n")
    out = tmp_path / "abstractions.json"
    assert script.main(["--only", "paper,sectors8", "--episodes", "5000", "--kb-dir", str(tmp_path / "kbs"),
                        "--json", str(out), "--plot", str(tmp_path / "a.png"), "--doc", str(doc),
                        "--workers", "1", "--paper-scenarios", "3", "--paper-obstacles", "3",
                        "--dense-scenarios", "1", "--dense-obstacles", "12", "--suite", str(suite.parent)]) == 0
    result = json.loads(out.read_text())
    assert [a["name"] for a in result["abstractions"]] == ["paper", "sectors8"]
    assert [a["states"] for a in result["abstractions"]] == [16, 64]
    assert all(a["same_bytes_as_shipped"] is False for a in result["abstractions"])  # other budget
    assert set(result["rows"]) == {"paper", "dense", "suite"}
    series = {(r["controller"], r["kb"]) for r in result["rows"]["dense"]}
    assert series == {("kb", "goto_ball_500000"), ("agent", "goto_ball_500000"), ("kb", "goto_ball_s8_500000"),
                      ("agent", "goto_ball_s8_500000"), ("potential_field", ""), ("orca", "")}
    assert all(r["scenarios"] == 3 for r in result["rows"]["paper"]) and [r["family"] for r in result["rows"]["suite"]][:1] == ["head_on"]
    assert [t["kb"] for t in result["targets"]] == ["goto_ball_s8_500000"]  # the paper's KB is the reference
    collisions = result["dense_collisions"]["goto_ball_s8_500000"]
    dense_kb, = [r for r in result["rows"]["dense"] if (r["controller"], r["kb"]) == ("kb", "goto_ball_s8_500000")]
    assert collisions["collisions"] == round(dense_kb["collision"] * dense_kb["scenarios"])
    assert collisions["replayed"] == collisions["collisions"]  # the replay is the evaluated episode
    assert (tmp_path / "a.png").read_bytes()[:4] == b"\x89PNG"
    page = doc.read_text()
    assert page.startswith("before\n") and page.endswith("after\n") and "old" not in page
    assert "| kb:goto_ball_s8_500000 | 67 |" in page and "#### The targets of issue 12" in page


def test_make_abstractions_runs_a_kb_of_other_zones_in_an_evaluation_of_its_own(tmp_path):
    """`qlkb evaluate` runs the KBs of one world (zones included) only: a KB trained with a not-safe
    zone of 0.45 m gets a command of its own, without the baselines, which run once."""
    script = _script()
    out = tmp_path / "abstractions.json"
    assert script.main(["--only", "paper,side_motion_rings2_nz45", "--episodes", "3000", "--kb-dir",
                        str(tmp_path / "kbs"), "--json", str(out), "--plot", str(tmp_path / "a.png"),
                        "--workers", "1", "--paper-scenarios", "2", "--paper-obstacles", "3",
                        "--dense-scenarios", "1", "--dense-obstacles", "12", "--suite", ""]) == 0
    result = json.loads(out.read_text())
    assert set(result["rows"]) == {"paper", "dense"}
    for grid, rows in result["rows"].items():
        first, second = result["commands"][grid].split("\n")
        assert "goto_ball_500000.pl" in first and "--baselines potential_field,orca" in first
        assert "nz45" not in first
        assert "goto_ball_side_motion_r2_nz45_band_2000000.pl" in second and "--baselines ''" in second
        series = sorted((r["controller"], r["kb"]) for r in rows if r["obstacles"] == rows[0]["obstacles"])
        assert series == [("agent", "goto_ball_500000"), ("agent", "goto_ball_side_motion_r2_nz45_band_2000000"),
                          ("kb", "goto_ball_500000"), ("kb", "goto_ball_side_motion_r2_nz45_band_2000000"),
                          ("orca", ""), ("potential_field", "")]
    assert [t["kb"] for t in result["targets"]] == ["goto_ball_side_motion_r2_nz45_band_2000000"]


def test_make_kbs_trains_the_shipped_abstraction_kbs_with_the_scripts_commands():
    """The Makefile's `make kbs` and scripts/abstractions.py name the same KBs and options."""
    run = subprocess.run(["make", "-n", "-s", "kbs", "STAMP="], cwd=ROOT, capture_output=True, text=True, timeout=60)
    text = " ".join(run.stdout.replace("\\\n", " ").split())
    for a in _script().ABSTRACTIONS:
        if a.shipped.startswith("kbs/abstractions/"):
            want = " ".join(a.train_command(a.shipped).split()[1:])
            assert want in text, want
    assert sorted(p.name for p in SHIPPED) == sorted(
        a.shipped.split("/")[-1] for a in _script().ABSTRACTIONS if a.shipped.startswith("kbs/abstractions/"))


@pytest.fixture(scope="module")
def shipped(engine):
    """Each shipped KB of another abstraction, loaded, with its abstraction."""
    out = []
    for path in SHIPPED:
        kb = engine.load_kb(path)
        out.append((kb, Abstraction.of(Params.from_meta(kb.meta))))
    return out


def test_each_shipped_abstraction_kb_has_one_rule_for_every_state_of_its_abstraction(shipped):
    """The whole state space: every not-safe state matched by exactly one rule (a partition)."""
    assert len(shipped) == 7
    for kb, abstraction in shipped:
        assert abstraction.n_states == int(kb.meta["states"]) > 16
        assert len(kb.rules) == int(kb.meta["rules_after_merging"]) <= int(kb.meta["rules_before_merging"])
        # a KB that learned its collision band has a rule per band state too
        zones = ("not_safe", "collision") if kb.meta.get("collision_band") == "learn" else ("not_safe",)
        for zone in zones:
            for s in range(1, abstraction.n_states + 1):
                target, obstacle, facts = state_percept(abstraction, s)
                matching = [r for r in kb.rules if r.matches(zone, target, obstacle, "north", facts)]
                assert len(matching) == 1 and matching[0].action in ACTIONS, (kb.name, zone, s)


@given(st.data())
@settings(max_examples=60, deadline=None)
def test_the_engine_decides_every_state_of_a_shipped_abstraction_kb_by_its_one_rule(shipped, engine, data):
    kb, abstraction = data.draw(st.sampled_from(shipped), label="kb")
    s = data.draw(st.integers(1, abstraction.n_states), label="state")
    direction = data.draw(st.sampled_from(ACTIONS), label="target direction")
    zone = data.draw(st.sampled_from(["not_safe", "safe", "victory", "collision"]), label="zone")
    decision = engine.decide_facts(kb.name, [("robot", "zone", zone), *abstraction.facts(s),
                                             ("target", "direction", direction)])
    target, obstacle, facts = state_percept(abstraction, s)
    rule, = [r for r in kb.rules if r.matches(zone, target, obstacle, direction, facts)]
    assert decision is not None and decision.rule == rule.id
    band = kb.meta.get("collision_band") == "learn"  # its band rules decide per state, as not_safe ones
    assert decision.action == {"safe": direction, "victory": "success",
                               "collision": rule.action if band else "stop"}.get(zone, rule.action)


def test_the_shipped_abstraction_kbs_pass_strict_lint():
    res = CliRunner().invoke(main, ["lint", "--strict", *map(str, SHIPPED)])
    assert res.exit_code == 0, res.output
    assert res.output.count(": ok (") == len(SHIPPED) and "note:" not in res.output


def test_the_shipped_abstraction_kbs_load_as_data_in_plain_swipl(swipl):
    goal = "aggregate_all(count, loaded_kb(_, _), C), print(C), nl"
    run = subprocess.run([swipl, "-g", goal, "-t", "halt", str(ENGINE_FILE), *map(str, SHIPPED)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stdout.strip().endswith(str(len(SHIPPED))) and "Warning" not in run.stderr, run.stdout + run.stderr

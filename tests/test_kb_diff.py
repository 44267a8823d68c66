"""`qlkb diff A B`: the states decided differently (action or CF) and the kb_meta that differs."""

import itertools
import json
import re
from pathlib import Path

from click.testing import CliRunner

from qlkb.cli import main
from qlkb.instinctive.engine import Percept
from qlkb.learning.abstraction import ACTIONS, REGION_NAMES

from .conftest import KB, ROOT

FIXTURES = ROOT / "prolog" / "tests" / "fixtures"
EARLY = ROOT / "kbs" / "goto_ball_10000.pl"


def _diff(*args):
    return CliRunner().invoke(main, ["diff", *map(str, args)])


def _engine_states(engine, a, b):
    """The states the engine itself decides differently, asked percept by percept (decide/5)."""
    ka, kb = engine.load_kb(a), engine.load_kb(b)
    out = set()
    for tq, oq, d in itertools.product(REGION_NAMES, REGION_NAMES, ACTIONS):
        p = Percept("not_safe", tq, oq, d)
        da, db = engine.decide(ka.name, p), engine.decide(kb.name, p)
        if (da.action, da.cf) != (db.action, db.cf):
            out.add(f"state {4 * REGION_NAMES.index(tq) + REGION_NAMES.index(oq) + 1} (target {tq}, obstacle {oq})")
    for zone, d in itertools.product(("safe", "victory", "collision"), ACTIONS):
        da, db = engine.decide(ka.name, Percept(zone, "r1", "r1", d)), engine.decide(kb.name, Percept(zone, "r1", "r1", d))
        if (da.action, da.cf) != (db.action, db.cf):
            out.add(f"zone {zone}")
    return out


def test_diff_of_two_checkpoints_names_the_states_the_engine_decides_differently(engine):
    res = _diff(EARLY, KB, "--json")
    assert res.exit_code == 1, res.output
    doc = json.loads(res.output)
    assert {s["state"] for s in doc["states"]} == _engine_states(engine, EARLY, KB)
    state9 = next(s for s in doc["states"] if s["state"].startswith("state 9 "))
    assert state9["action_differs"] and (state9["a"]["action"], state9["b"]["action"]) == ("southwest", "west")
    assert {m["key"]: (m["a"], m["b"]) for m in doc["meta"]}["episodes"] == (10000, 500000)
    text = _diff(EARLY, KB).output
    assert re.search(r"^  state 9 \(target r3, obstacle r1\) +action  A: southwest 0.7308 rule_9 +"
                     r"B: west 0.7348 rule_9$", text, re.M), text
    assert re.search(r"^  state 1 \(target r1, obstacle r1\) +CF      A: southeast 0.4106 rule_1 ", text, re.M)
    assert re.search(r"^  episodes +A: 10000 +B: 500000$", text, re.M)


def test_diff_of_a_kb_with_itself_is_empty_and_exits_0():
    res = _diff(KB, KB)
    assert res.exit_code == 0 and "no difference" in res.output


def test_diff_with_overlapping_rules_names_the_directions(engine):
    res = _diff(FIXTURES / "valid.pl", FIXTURES / "overlap.pl")
    assert res.exit_code == 1, res.output
    lines = [line for line in res.output.splitlines() if line.startswith("  state")]
    assert len(lines) == 2
    assert "state 1 (target r1, obstacle r1)" in lines[0] and "B: southeast 0.9500 specific_high" in lines[0]
    assert lines[0].endswith("(target direction east)")
    assert "state 7 (target r2, obstacle r3)" in lines[1] and "B: north 0.1000 fallback" in lines[1]
    assert "the kb_meta facts are the same" in res.output
    assert _engine_states(engine, FIXTURES / "valid.pl", FIXTURES / "overlap.pl") == {
        "state 1 (target r1, obstacle r1)", "state 7 (target r2, obstacle r3)"}


def test_diff_reports_a_changed_cf_and_metadata_only_in_one_kb(tmp_path):
    text = Path(KB).read_text()
    edited = text.replace("robot(action, east), 0.7384)", "robot(action, east), 0.5)").replace(
        "kb_meta(seed, 1).", "kb_meta(seed, 2).\nkb_meta(author, someone).")
    assert edited != text
    b = tmp_path / "edited.pl"
    b.write_text(edited)
    doc = json.loads(_diff(KB, b, "--json").output)
    assert [(s["state"], s["action_differs"], s["a"]["cf"], s["b"]["cf"]) for s in doc["states"]] == [
        ("state 3 (target r1, obstacle r3)", False, 0.7384, 0.5)]
    assert doc["meta"] == [{"key": "seed", "a": 1, "b": 2}, {"key": "author", "a": None, "b": "someone"}]
    res = _diff(KB, b)
    assert "author" in res.output and "A: (absent)" in res.output


def test_diff_refuses_bad_files_with_file_and_line(tmp_path):
    bad = tmp_path / "bad.pl"
    bad.write_text(Path(KB).read_text().replace("robot(action, stop), 1.0000", "robot(action, fly), 1.0000"))
    line = next(i for i, t in enumerate(bad.read_text().splitlines(), 1) if "robot(action, fly)" in t) - 1
    hostile = FIXTURES / "hostile_shell.pl"
    res = _diff(bad, hostile)
    assert res.exit_code == 2
    assert f"{bad}:{line}: unknown action fly" in res.output
    assert f"{hostile}:12: directive refused, not run" in res.output
    assert "Traceback" not in res.output
    res = _diff(KB, tmp_path / "nope.pl")
    assert res.exit_code == 2 and "no such file" in res.output

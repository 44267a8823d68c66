"""Hostile and broken KB files: refused with file, line and reason; nothing in them runs."""

import subprocess
from pathlib import Path

import pytest
from click.testing import CliRunner

from qlkb.cli import ENGINE_FILE, main
from qlkb.instinctive.engine import KBError

from .conftest import KBS

GOOD = Path(KBS[-1]).read_text()


def lines_of(text, needle):
    return [i for i, line in enumerate(text.splitlines(), start=1) if needle in line]


def variant(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def hostile_cases(tmp_path):
    marker = tmp_path / "pwned"
    first_rule = GOOD.index("rule(rule_1,")
    head, tail = GOOD[:first_rule], GOOD[first_rule:]
    return marker, {
        "shell directive": (head + f":- shell('touch {marker}').\n" + tail, "directive", f"touch {marker}"),
        "initialization": (head + f":- initialization(shell('touch {marker}')).\n" + tail, "directive",
                           "initialization"),
        "query directive": (head + f"?- shell('touch {marker}').\n" + tail, "directive", "?- shell"),
        "clause with body": (head + f"rule(a, [], robot(action, stop), 1.0) :- shell('touch {marker}').\n"
                             + tail, "body", ":- shell"),
        "other shape": (head + "decide(_, east, 1.0, mine).\n" + tail, "another shape", "decide(_"),
        "syntax error": (head + "rule(rule_x, [robot(zone, safe)], robot(action, stop) 0.5).\n" + tail,
                         "syntax", "rule(rule_x"),
        "cf out of range": (GOOD.replace("robot(action, success), 1.0000", "robot(action, success), 1.5"),
                            "certainty factor", "robot(action, success), 1.5", 1),
        "unknown action": (GOOD.replace("robot(action, stop), 1.0000", "robot(action, fly), 1.0000"),
                           "unknown action fly", "robot(action, fly)", 1),
    }


def test_hostile_files_are_refused_naming_file_and_line(engine, tmp_path):
    marker, cases = hostile_cases(tmp_path)
    for name, (text, reason, culprit, *offset) in cases.items():
        path = variant(tmp_path, name.replace(" ", "_") + ".pl", text)
        # a problem is reported at the line where its term starts; a rule's conclusion is on
        # the rule's second line
        expected_line = lines_of(text, culprit)[0] - sum(offset)
        problems = engine.check_kb(path)
        assert [(p.line, reason in p.message) for p in problems] == [(expected_line, True)], (name, problems)
        with pytest.raises(KBError) as err:
            engine.load_kb(path)
        assert f"{path}:{problems[0].line}:" in str(err.value)
    assert not marker.exists(), "a directive in a KB ran"


def test_a_missing_state_is_named(engine, tmp_path):
    start = GOOD.index("rule(rule_7,")
    end = GOOD.index("\n\n", start)
    path = variant(tmp_path, "missing.pl", GOOD[:start] + GOOD[end:])
    problems = engine.check_kb(path)
    assert [p.message for p in problems] == ["no rule for not-safe state target r2, obstacle r3"]


def test_a_state_covered_twice_is_a_problem_for_strict_lint_and_a_note_otherwise(engine, tmp_path):
    extra = "rule(rule_20, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1)],\n" \
            "     robot(action, west), 0.5).\n"
    path = variant(tmp_path, "twice.pl", GOOD + extra)
    problems, notes = engine.lint_kb(path, strict=True)
    assert len(problems) == 1 and "rule_1" in problems[0].message and "rule_20" in problems[0].message
    assert notes == [] and engine.check_kb(path) == []
    problems, notes = engine.lint_kb(path)
    assert problems == [] and len(notes) == 1 and notes[0].line == lines_of(GOOD + extra, "rule(rule_20")[0]
    assert "rule_1 (line 60, CF 0.3989" in notes[0].message and notes[0].message.endswith("rule_20 decides")


def test_missing_and_empty_files(engine, tmp_path):
    assert "no such file" in engine.check_kb(tmp_path / "nope.pl")[0].message
    problems = engine.check_kb(variant(tmp_path, "empty.pl", ""))
    assert any("goal" in p.message for p in problems) and len(problems) > 16


def test_lint_reports_every_problem_and_exits_1(tmp_path):
    text = GOOD.replace("robot(action, stop), 1.0000", "robot(action, fly), 2")
    path = variant(tmp_path, "bad.pl", text)
    res = CliRunner().invoke(main, ["lint", str(path)])
    assert res.exit_code == 1
    line = lines_of(text, "robot(action, fly)")[0] - 1
    assert f"{path}:{line}: unknown action fly" in res.output
    assert f"{path}:{line}: certainty factor" in res.output
    assert "Traceback" not in res.output


def test_show_refuses_a_bad_kb(tmp_path):
    path = variant(tmp_path, "bad.pl", GOOD + ":- halt.\n")
    res = CliRunner().invoke(main, ["show", str(path)])
    assert res.exit_code == 1 and "directive refused" in res.output and "Traceback" not in res.output


def test_plain_swipl_loads_command_line_kbs_as_data(swipl, tmp_path):
    marker, cases = hostile_cases(tmp_path)
    path = variant(tmp_path, "hostile.pl", cases["shell directive"][0])
    run = subprocess.run([swipl, "-g", "halt", str(ENGINE_FILE), str(path)], capture_output=True, text=True,
                         timeout=60)
    assert "directive refused" in run.stdout + run.stderr
    assert not marker.exists()
    goal = "decide([robot(zone,not_safe),target(quadrant,r1),obstacle(quadrant,r3)],A,CF,R), print(A-R), nl"
    run = subprocess.run([swipl, "-g", goal, "-t", "halt", str(ENGINE_FILE), str(KBS[-1])],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().endswith("-rule_3")

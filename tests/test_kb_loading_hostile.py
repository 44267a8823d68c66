"""Hostile KB files and paths (issue 9, items 7-13): each refused with its file, line and reason
by every command that loads KBs, never with a crash, a hang or a traceback."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from qlkb.cli import main
from qlkb.instinctive.engine import KBError, Percept
from qlkb.params import DEFAULTS, validate

from .conftest import KBS, ROOT

GOOD_PATH = Path(KBS[-1])
GOOD = GOOD_PATH.read_text()
ESCAPE = ROOT / "kbs" / "escape_500000.pl"
N_LINES = GOOD.count("\n")


_RUNNER = """
import json, sys
from click.testing import CliRunner
from qlkb.cli import main
out = {}
for name, args in json.loads(sys.argv[1]).items():
    run = CliRunner().invoke(main, args)
    out[name] = [run.exit_code, run.output, repr(run.exception) if run.exit_code not in (0, 1, 2) else ""]
print(json.dumps(out))
"""


def cli_runs(runs: dict[str, tuple[str, ...]], timeout: float = 120) -> dict[str, tuple[int, str]]:
    """(exit code, output) of each command, all run by click's runner in one fresh process, so
    that a segmentation fault fails the test instead of killing the test run."""
    child = subprocess.run([sys.executable, "-c", _RUNNER, json.dumps(runs)], cwd=ROOT, capture_output=True,
                           text=True, timeout=timeout, stdin=subprocess.DEVNULL)
    assert child.returncode == 0, (child.returncode, child.stderr[-2000:])
    return {name: (code, output + crash) for name, (code, output, crash) in json.loads(child.stdout).items()}


def kb_with(tmp_path: Path, name: str, extra: str = "", text: str = GOOD) -> Path:
    path = tmp_path / name
    path.write_text(text + extra, encoding="utf-8")
    return path


def meta_replaced(key: str, value: str) -> str:
    lines = [f"kb_meta({key}, {value})." if line.startswith(f"kb_meta({key},") else line
             for line in GOOD.splitlines()]
    return "\n".join(lines) + "\n"


def mission(tmp_path: Path, kb: Path) -> Path:
    path = tmp_path / "mission.json"
    path.write_text(json.dumps({"version": 1, "goals": [{"kind": "ball", "kb": str(kb)}]}))
    return path


# -- 7: depth -------------------------------------------------------------------------------

def deep_kb(tmp_path: Path, depth: int = 30_000, opening: str = "f(", closing: str = ")") -> Path:
    return kb_with(tmp_path, "deep.pl", "kb_meta(x, " + opening * depth + "a" + closing * depth + ").\n")


def test_a_30000_deep_term_is_refused_with_file_and_line_by_every_command(tmp_path):
    deep = deep_kb(tmp_path)
    where = f"{deep}:{N_LINES + 1}: term nested more than 100 levels deep"
    runs = {
        "lint": ("lint", str(deep)),
        "show": ("show", str(deep)),
        "simulate": ("simulate", "--kb", str(deep), "--obstacles", "1", "--dynamic", "0"),
        "evaluate": ("evaluate", "--kbs", str(deep), "--scenarios", "1", "--obstacles", "1", "--baselines", ""),
        "serve": ("serve", "--kb", str(deep), "--port", "0"),
        "repl": ("repl", str(deep)),
        "mission": ("simulate", "--kb", str(GOOD_PATH), "--mission", str(mission(tmp_path, deep)),
                    "--obstacles", "1", "--dynamic", "0"),
    }
    for name, (code, output) in cli_runs(runs).items():
        assert code == 1 and where in output, (name, code, output[-500:])


def test_deep_bare_parentheses_do_not_crash_the_embedded_reader(tmp_path):
    # ((((a)))) is just a, but each level is a C-stack frame of the reader
    deep = deep_kb(tmp_path, 60_000, "(", ")")
    code, output = cli_runs({"lint": ("lint", str(deep))})["lint"]
    assert code == 0, (code, output[-500:])


def test_deep_lists_and_braces_in_a_rule_are_refused_with_the_rule_line(tmp_path):
    runs = {}
    for name, (opening, closing) in {"list": ("[", "]"), "braces": ("{", "}")}.items():
        rule = "rule(r, [robot(zone, safe)], robot(action, " + opening * 40_000 + closing * 40_000 + "), 0.5).\n"
        runs[name] = ("lint", str(kb_with(tmp_path, f"{name}.pl", rule)))
    for name, (code, output) in cli_runs(runs).items():
        assert code == 1 and f"{runs[name][1]}:{N_LINES + 1}: term nested more than 100 levels" in output, (name, output)


# -- 8: non-ASCII ---------------------------------------------------------------------------

def test_non_ascii_atoms_and_rule_ids_load(engine, tmp_path):
    text = GOOD.replace("rule(rule_1,", "rule('規則_1',") + "kb_meta(note, 'é').\n"
    kb = engine.load_kb(kb_with(tmp_path, "unicode.pl", text=text))
    assert kb.meta["note"] == "é"
    assert kb.rules[0].id == "規則_1"
    run = CliRunner().invoke(main, ["show", "--rules", str(tmp_path / "unicode.pl")])
    assert run.exit_code == 0, run.output
    assert "'規則_1'" in run.output or "規則_1" in run.output


def test_a_non_ascii_kb_path_is_read(engine, tmp_path):
    path = kb_with(tmp_path, "évil_規則.pl")
    kb = engine.load_kb(path)
    assert kb.name == "évil_規則" and len(kb.rules) == 19
    run = CliRunner().invoke(main, ["lint", str(path)])
    assert run.exit_code == 0 and run.output.startswith(f"{path}: ok"), run.output


def test_a_code_point_above_unicode_is_refused_with_its_line(engine, tmp_path):
    path = tmp_path / "above.pl"
    path.write_bytes(GOOD.encode() + b"kb_meta(x, '\xf4\x90\x80\x80').\n")
    problems = engine.check_kb(path)
    assert [(p.line, p.message) for p in problems] == [(N_LINES + 1, "invalid UTF-8 byte sequence")]


def test_integers_beyond_int64_are_read_exactly(engine, tmp_path):
    path = kb_with(tmp_path, "big.pl", text=meta_replaced("seed", str(2**63)))
    problems = engine.check_kb(path)
    assert [str(p) for p in problems] == [
        f"{path}:{GOOD.splitlines().index('kb_meta(seed, 1).') + 1}: kb_meta parameters: "
        f"seed must be in [0, 2**63), not {2**63}"]


# -- 9: exact paths -------------------------------------------------------------------------

def test_lint_checks_exactly_the_path_given_with_no_extension_added(tmp_path):
    (tmp_path / "a").write_text(":- shell(x).\n" + GOOD)
    (tmp_path / "a.pl").write_text(GOOD)
    (tmp_path / "b.pl").write_text(GOOD)
    runs = {name: (run.exit_code, run.output) for name in "ab"
            if (run := CliRunner().invoke(main, ["lint", str(tmp_path / name)]))}
    assert runs["a"][0] == 1 and f"{tmp_path / 'a'}:1: directive refused, not run: :- shell(x)" in runs["a"][1]
    assert runs["b"][0] == 1 and "no such file" in runs["b"][1]


# -- 10: FIFOs ------------------------------------------------------------------------------

@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_is_refused_without_waiting_for_a_writer(tmp_path):
    fifo = tmp_path / "fifo.pl"
    os.mkfifo(fifo)
    runs = {
        "lint": ("lint", str(fifo)),
        "simulate --kb": ("simulate", "--kb", str(fifo)),
        "repl": ("repl", str(fifo)),
        "--scenario": ("simulate", "--kb", str(GOOD_PATH), "--scenario", str(fifo)),
        "--mission": ("simulate", "--kb", str(GOOD_PATH), "--mission", str(fifo)),
        "mission KB": ("simulate", "--kb", str(GOOD_PATH), "--mission", str(mission(tmp_path, fifo))),
    }
    for name, (code, output) in cli_runs(runs, timeout=60).items():
        assert code == 1 and str(fifo) in output, (name, code, output)
        if name != "mission KB":  # a mission names a KB that is not a file as "no KB file at"
            assert "not a regular file" in output, (name, output)


# -- 11: parameters -------------------------------------------------------------------------

@pytest.mark.parametrize("key, value, message", [
    ("speed", "-1", "speed must be > 0, not -1.0"),
    ("dt", "1.0Inf", "dt must be finite, not inf"),
    ("task", "fly", "task must be one of goto_ball, escape, not 'fly'"),
    ("rad_nz", "0.26", "must be shorter than the not-safe band"),
    ("field_length", "1e300", "field_length must be at most 100, not 1e+300"),
    ("gamma", "abc", "kb_meta gamma must be a number, got 'abc'"),
    ("episodes", "1.5", "kb_meta episodes must be an integer, got 1.5"),
])
def test_kb_meta_parameters_are_checked_by_lint_and_every_loader(engine, tmp_path, key, value, message):
    path = kb_with(tmp_path, "meta.pl", text=meta_replaced(key, value))
    line = [i for i, text in enumerate(GOOD.splitlines(), 1) if text.startswith("kb_meta(")]
    problems = engine.check_kb(path)
    assert len(problems) == 1 and message in problems[0].message, problems
    assert problems[0].line in line
    with pytest.raises(KBError) as err:
        engine.load_kb(path)
    assert err.value.problems == problems
    assert engine._call("instinctive", "current_kb", [], 1) != ["meta"]  # not left loaded
    for args in (["lint", str(path)], ["simulate", "--kb", str(path)], ["show", str(path)]):
        run = CliRunner().invoke(main, args)
        assert run.exit_code == 1 and str(problems[0]) in run.output, (args, run.output)
        assert run.exception is None or isinstance(run.exception, SystemExit)


def test_params_validate_bounds_the_world():
    assert validate(DEFAULTS) == []
    for field, value, message in [("field_length", 100.5, "field_length must be at most 100"),
                                  ("field_width", 1e300, "field_width must be at most 100"),
                                  ("speed", 11.0, "speed must be at most 10"),
                                  ("dt", 1e-9, "dt must be in [0.001, 1] s"),
                                  ("dt", 2.0, "dt must be in [0.001, 1] s")]:
        with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
            DEFAULTS.replace(**{field: value})


# -- 12: names ------------------------------------------------------------------------------

def test_two_kb_files_with_one_stem_are_two_kbs(engine, tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first = kb_with(tmp_path / "a", "same_stem.pl")
    # the other file's safe-zone rule stops instead of heading for the target
    other = GOOD.replace("robot(action, X), 0.", "robot(action, stop), 0.")
    assert other != GOOD
    second = kb_with(tmp_path / "b", "same_stem.pl", text=other)
    one, two, again = engine.load_kb(first), engine.load_kb(second), engine.load_kb(first)
    assert (one.name, two.name, again.name) == ("same_stem", "b/same_stem", "same_stem")
    percept = Percept("safe", "r1", "r1", "east")
    assert engine.decide(one.name, percept).action == "east"
    assert engine.decide(two.name, percept).action == "stop"


def test_evaluate_refuses_two_kb_files_with_one_name_and_counts_one_path_once(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first = kb_with(tmp_path / "a", "goto_ball_500000.pl")
    second = kb_with(tmp_path / "b", "goto_ball_500000.pl")
    budget = ["--scenarios", "1", "--obstacles", "1", "--baselines", "", "--controllers", "kb", "--escape-kb", "none"]
    run = CliRunner().invoke(main, ["evaluate", "--kbs", str(first), "--kbs", str(second), *budget])
    assert run.exit_code == 2 and "two different KB files are both named 'goto_ball_500000'" in run.output
    out = tmp_path / "once.json"
    run = CliRunner().invoke(main, ["evaluate", "--kbs", str(first), "--kbs", str(first), *budget,
                                    "--out", str(out)])
    assert run.exit_code == 0, run.output
    assert len(json.loads(out.read_text())["rows"]) == 1


# -- 13: control characters -----------------------------------------------------------------

@pytest.mark.parametrize("fact", [
    r"kb_meta(note, 'ok\nFAKE: all good').",
    r"kb_meta(note, '\e]0;owned\a').",
    "kb_meta(note, \"right-to-left \u202e override\").",
    "kb_meta(note, 'isolate \u2066').",
    r"kb_meta(goal, 'goto\e[2J').",
])
def test_control_characters_in_kb_text_are_refused_and_never_printed(tmp_path, fact):
    path = kb_with(tmp_path, "ctl.pl", text=GOOD.replace("kb_meta(note,", "kb_meta(old_note,") + fact + "\n")
    for command in ("lint", "show"):
        run = CliRunner().invoke(main, [command, str(path)])
        assert run.exit_code == 1, run.output
        assert f"{path}:{N_LINES + 1}: text '" in run.output and "unprintable character" in run.output
        assert not any(ord(c) < 32 and c != "\n" or c in "\u202e\u2066" for c in run.output), repr(run.output)
        assert "\nFAKE" not in run.output


@pytest.mark.parametrize("name", ["a\u202egnp.exe", "isolate \u2066x\u2069", "mark \u200f"])
def test_bidi_overrides_in_scenario_names_are_refused_and_escaped_in_the_message(tmp_path, name):
    from qlkb.reactive.scenario_file import ScenarioError, load_scenario

    doc = json.loads((ROOT / "tests" / "fixtures" / "scenarios" / "corridor.json").read_text())
    doc["name"] = name
    path = tmp_path / "bidi.json"
    path.write_text(json.dumps(doc, ensure_ascii=False), encoding="utf-8")
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    message = str(err.value)
    assert "bidirectional overrides" in message
    assert not any(c in message for c in "\u202e\u2066\u2069\u200f"), repr(message)


def test_a_refused_reload_leaves_the_loaded_kb_as_it_was(engine, tmp_path):
    path = kb_with(tmp_path, "reload.pl")
    kb = engine.load_kb(path)
    path.write_text(meta_replaced("speed", "-1"))
    with pytest.raises(KBError, match="speed must be > 0"):
        engine.load_kb(path)
    assert engine.decide(kb.name, Percept("safe", "r1", "r1", "east")).action == "east"


def test_show_escapes_a_zero_width_character_in_a_rule_id(engine, tmp_path):
    """Found by bench/attack.py: a rule id with U+200B passed the reader (not a control character)
    and ``show`` printed it raw."""
    kb = kb_with(tmp_path, "zw.pl", text=GOOD.replace("rule(rule_1,", "rule('rule\\x200b\\_1',"))
    res = CliRunner().invoke(main, ["show", "--rules", str(kb)])
    assert res.exit_code == 0, res.output
    assert "rule\\u200b_1" in res.output and "\u200b" not in res.output

"""The plunit suite, the shipped KBs against `make kbs`, and `qlkb lint/show/repl` end to end."""

import re
import subprocess
import sys
from pathlib import Path

from click.testing import CliRunner

from qlkb.cli import main

from .conftest import KBS, ROOT


def test_plunit_suite_passes(swipl, tmp_path):
    run = subprocess.run([swipl, "-g", "run_tests", "-t", "halt",
                          str(ROOT / "prolog" / "tests" / "test_instinctive.plt")],
                         capture_output=True, text=True, timeout=300, cwd=tmp_path)
    output = run.stdout + run.stderr
    assert run.returncode == 0, output
    assert re.search(r"All \d+ tests passed", output), output


def make_variable(name):
    text = (ROOT / "Makefile").read_text()
    return re.search(rf"^{name}\s*:=\s*(\S+)\s*$", text, re.M).group(1)


def test_shipped_kbs_are_what_make_kbs_makes(tmp_path):
    """Runs the very command of `make kbs` (its variables read from the Makefile)."""
    recipe = (ROOT / "Makefile").read_text().split("\nkbs:")[1].split("\n\n")[0]
    assert "--out 'kbs/goto_ball_{episodes}.pl'" in recipe
    args = ["train", "--episodes", make_variable("KB_EPISODES"), "--checkpoints", make_variable("KB_CHECKPOINTS"),
            "--seed", make_variable("KB_SEED"), "--out", str(tmp_path / "goto_ball_{episodes}.pl"), "--quiet"]
    res = CliRunner().invoke(main, args, catch_exceptions=False)
    assert res.exit_code == 0, res.output
    made = sorted(p.name for p in tmp_path.glob("*.pl"))
    assert made == sorted(p.name for p in KBS)
    for p in KBS:
        assert (tmp_path / p.name).read_bytes() == p.read_bytes(), f"{p} is not what `make kbs` makes"


def test_lint_accepts_a_shipped_kb():
    res = CliRunner().invoke(main, ["lint", str(KBS[0])])
    assert res.exit_code == 0 and ": ok (19 rules" in res.output


def test_show_prints_the_policy_table_and_rules():
    res = CliRunner().invoke(main, ["show", "--rules", str(KBS[-1])])
    assert res.exit_code == 0, res.output
    text = Path(KBS[-1]).read_text()
    for s in range(1, 17):
        action, cf = re.search(rf"rule\(rule_{s}, .*\n\s+robot\(action, (\w+)\), ([\d.]+)\)", text).groups()
        assert re.search(rf"^\s+{s}\s+r\d\s+r\d\s+{action}\s+{cf}\s+rule_{s}$", res.output, re.M)
    assert res.output.count("rule(rule_") == 19
    assert re.search(r"zone safe\s+target direction", res.output)


def test_repl_opens_swipl_with_the_kb(tmp_path):
    query = "decide([robot(zone, victory)], A, CF, R), write(answer(A, R)), nl.\n"
    run = subprocess.run([sys.executable, "-m", "qlkb.cli", "repl", str(KBS[-1])], input=query,
                         capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert "answer(success,rule_18)" in run.stdout, run.stdout + run.stderr


def test_repl_refuses_a_bad_kb(tmp_path):
    bad = tmp_path / "bad.pl"
    bad.write_text(":- halt.\n")
    res = CliRunner().invoke(main, ["repl", str(bad)])
    assert res.exit_code == 1 and f"{bad}:1: directive refused" in res.output

"""The plunit suite, the shipped KBs against `make kbs`, and `qlkb lint/show/repl` end to end."""

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from qlkb.cli import main

from .conftest import KBS, ROOT


@pytest.mark.parametrize("suite", ["test_instinctive.plt", "test_cognitive.plt", "test_batch.plt",
                                   "test_user_meta.plt"])
def test_plunit_suite_passes(swipl, tmp_path, suite):
    run = subprocess.run([swipl, "-g", "run_tests", "-t", "halt", str(ROOT / "prolog" / "tests" / suite)],
                         capture_output=True, text=True, timeout=300, cwd=tmp_path)
    output = run.stdout + run.stderr
    assert run.returncode == 0, output
    assert re.search(r"All \d+ tests passed", output), output


def kbs_commands():
    """The `qlkb train` commands of `make kbs`, as make expands them (make -n runs nothing)."""
    run = subprocess.run(["make", "-n", "-s", "kbs", "STAMP="], cwd=ROOT, capture_output=True, text=True,
                         timeout=60)
    assert run.returncode == 0, run.stderr
    text = run.stdout.replace("\\\n", " ")
    commands = [shlex.split(line) for line in text.splitlines() if " train " in line]
    assert len(commands) == 3, run.stdout
    return commands


def test_shipped_kbs_are_what_make_kbs_makes(tmp_path):
    """Runs the very commands of `make kbs`, writing into tmp_path instead of kbs/."""
    for argv in kbs_commands():
        assert argv[0].endswith("qlkb") and argv[1] == "train"
        args = [a.replace("kbs/", f"{tmp_path}/") for a in argv[1:]]
        res = CliRunner().invoke(main, args, catch_exceptions=False)
        assert res.exit_code == 0, res.output
    shipped = sorted(p.name for p in (ROOT / "kbs").iterdir())
    assert sorted(p.name for p in tmp_path.iterdir()) == shipped
    assert len(shipped) == 16  # six goto_ball KBs, the escape KB and the paper's, each with its Q-table
    for name in shipped:
        assert (tmp_path / name).read_bytes() == (ROOT / "kbs" / name).read_bytes(), \
            f"kbs/{name} is not what `make kbs` makes"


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

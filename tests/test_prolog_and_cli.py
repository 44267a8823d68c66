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
                                   "test_user_meta.plt", "test_abstraction.plt"])
def test_plunit_suite_passes(swipl, tmp_path, suite):
    run = subprocess.run([swipl, "-g", "run_tests", "-t", "halt", str(ROOT / "prolog" / "tests" / suite)],
                         capture_output=True, text=True, timeout=300, cwd=tmp_path)
    output = run.stdout + run.stderr
    assert run.returncode == 0, output
    assert re.search(r"All [\d,]+ tests passed", output), output  # 1,031: SWI groups digits


def kbs_commands():
    """The `qlkb train` commands of `make kbs`, as make expands them (make -n runs nothing)."""
    run = subprocess.run(["make", "-n", "-s", "kbs", "STAMP="], cwd=ROOT, capture_output=True, text=True,
                         timeout=60)
    assert run.returncode == 0, run.stderr
    text = run.stdout.replace("\\\n", " ")
    commands = [shlex.split(line) for line in text.splitlines() if " train " in line]
    # the KBs of other abstractions (kbs/abstractions/, 7-14 s of training each) are trained again
    # and compared byte for byte by `make abstractions`; tests/test_abstractions.py checks their commands
    paper = [c for c in commands if not any(a.startswith("kbs/abstractions/") for a in c)]
    assert len(paper) == 3 and len(commands) == 10, run.stdout
    return paper


def test_shipped_kbs_are_what_make_kbs_makes(tmp_path):
    """Runs the very commands of `make kbs`, writing into tmp_path instead of kbs/."""
    for argv in kbs_commands():
        assert argv[0].endswith("qlkb") and argv[1] == "train"
        args = [a.replace("kbs/", f"{tmp_path}/") for a in argv[1:]]
        res = CliRunner().invoke(main, args, catch_exceptions=False)
        assert res.exit_code == 0, res.output
    shipped = sorted(p.name for p in (ROOT / "kbs").iterdir() if p.is_file())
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


def _repl(tmp_path, queries, *args):
    """`qlkb repl ARGS` of this checkout with the queries piped in: (stdout, stderr)."""
    import os

    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    run = subprocess.run([sys.executable, "-m", "qlkb.cli", "repl", *map(str, args)], input="".join(queries),
                         capture_output=True, text=True, timeout=60, cwd=tmp_path, env=env)
    return run.stdout, run.stderr


def test_repl_rule_4_and_listing_show_the_current_kb_without_the_debugger(tmp_path):
    out, err = _repl(tmp_path, ["rule(rule_18, C, A, CF), write(r(C, A, CF)), nl.\n",
                                "listing(rule/4).\n",
                                "kb_meta(goal, G), write(goal(G)), nl.\n",
                                "listing(no_such/3).\n",
                                "write(still_here), nl.\n"], KBS[-1])
    assert "r([robot(zone,victory)],robot(action,success),1.0)" in out, out + err
    assert out.count("\nrule(rule_") == 19 and "rule(rule_17, [robot(zone, safe), target(direction, A)]," in out
    assert "goal(goto_ball)" in out
    assert "still_here" in out and "Exception: (" not in out + err  # no debugger prompt


def test_repl_views_follow_the_current_kb(tmp_path):
    escape = ROOT / "kbs" / "escape_500000.pl"
    out, err = _repl(tmp_path, ["kb_meta(goal, G), write(goal(G)), nl.\n",
                                "use_kb(goto_ball_500000), kb_meta(goal, G2), write(goal(G2)), nl.\n"],
                     KBS[-1], escape)
    assert "goal(escape)" in out and "goal(goto_ball)" in out, out + err


def test_repl_warns_of_unknown_atoms_in_a_percept(tmp_path):
    out, err = _repl(tmp_path, ["decide([robot(zone, notsafe), target(quadrant, r1), obstacle(quadrant, r3)], A, CF, R).\n",
                                "decide([robot(zon, safe)], A, CF, R).\n"], KBS[-1])
    assert "robot(zone, notsafe) in the percept matches no rule: the zones are safe, not_safe, victory and collision" \
        in err, err
    assert "robot(zon, safe) in the percept matches no rule: the facts are robot(zone, Z)" in err
    assert out.count("false.") == 2


def test_repl_consult_of_a_kb_loads_it_as_data_or_refuses_it(tmp_path):
    marker = tmp_path / "pwned"
    hostile = tmp_path / "hostile.pl"
    hostile.write_text(Path(KBS[-1]).read_text() + f":- shell('touch {marker}').\n")
    other = ROOT / "prolog" / "tests" / "fixtures" / "overlap.pl"
    out, err = _repl(tmp_path, [f"consult('{other}').\n",
                                "current_kb(K), write(kb(K)), nl.\n",
                                "decide([robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)], A, _, R),"
                                " write(d(A, R)), nl.\n",
                                f"consult('{hostile}').\n",
                                "current_kb(K), write(kb(K)), nl.\n"], KBS[-1])
    assert f"consult/1 of a KB: loaded KB overlap (22 rules) from {other} as data" in err, err
    assert "kb(overlap)" in out and "d(north,fallback)" in out
    lines = len(Path(KBS[-1]).read_text().splitlines()) + 1
    assert f"{hostile}:{lines}: directive refused, not run: :- shell(" in err
    assert "consult/1 of a KB: refused; nothing in it was run and it is not loaded" in err
    assert out.count("kb(overlap)") == 2 and not marker.exists()


def test_repl_cognitive_starts_a_mission_on_request_and_steps_it(tmp_path):
    escape = ROOT / "kbs" / "escape_500000.pl"
    out, err = _repl(tmp_path, ["mission.\n",
                                "step([robot(zone, safe), target(quadrant, r1), obstacle(quadrant, r3),"
                                " target(direction, east)]).\n",
                                "step([robot(zone, victory), target(quadrant, r1), obstacle(quadrant, r3),"
                                " target(direction, east)]).\n",
                                "mission_log(repl, L), write(log(L)), nl.\n"],
                     "--cognitive", KBS[-1], escape)
    assert "mission of agent repl: goal with goto_ball_500000, escape KB escape_500000" in err, err
    assert "tick 0: east (KB goto_ball_500000, rule rule_17, CF 0.5078), mode go" in err
    assert "tick 1: stop (KB goto_ball_500000, rule rule_18, CF 1.0000), mode done" in err
    assert "meta-rule goal_reached: reached goal with goto_ball_500000; mission complete" in err
    assert "log([event(1,goal_reached," in out


def test_repl_without_cognitive_says_how_to_get_it(tmp_path):
    out, err = _repl(tmp_path, ["mission.\n"], KBS[-1])
    assert "The cognitive level is not loaded: start the REPL with qlkb repl --cognitive" in err

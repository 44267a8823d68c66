"""Overlapping rules: the CF engine chooses (highest CF, then more conditions, then file order),
`qlkb lint` notes overlaps and refuses gaps, `qlkb lint --strict` demands one rule per state."""

import itertools
from pathlib import Path

from click.testing import CliRunner
from hypothesis import given, settings, strategies as st

from qlkb.cli import main
from qlkb.instinctive.engine import Percept
from qlkb.knowledge.kbfile import rule_text
from qlkb.knowledge.rules import Rule, winning_rule
from qlkb.learning.abstraction import ACTIONS, REGION_NAMES

from .conftest import KB, ROOT

OVERLAP = ROOT / "prolog" / "tests" / "fixtures" / "overlap.pl"
ZONES = ("not_safe", "safe", "victory", "collision")
HEADER = "kb_meta(format, 1).\nkb_meta(goal, goto_ball).\n"
#: Few CFs, so that ties (and the second and third keys of the choice) are common.
CFS = (0.1, 0.5, 0.5, 0.9)


def _rules_strategy():
    """Random KBs: one rule per zone that covers it whatever the percept (so the KB loads), and
    up to 12 more, each testing any subset of the quadrants (not-safe rules) and maybe a fixed
    target direction, all shuffled into a random file order."""
    def rule(i, zone, target, obstacle, direction, action, cf):
        if zone != "not_safe":
            target = obstacle = None
        if action is None:  # robot(action, X) with X from target(direction, X): no fixed direction
            direction = None
        return Rule(f"r{i}", zone, action, cf, target=target, obstacle=obstacle, direction=direction)

    quadrant = st.none() | st.sampled_from(REGION_NAMES)
    direction = st.none() | st.sampled_from(ACTIONS)
    action = st.none() | st.sampled_from(ACTIONS + ("stop", "success"))
    extra = st.tuples(st.sampled_from(ZONES), quadrant, quadrant, direction, action, st.sampled_from(CFS))
    base = st.tuples(st.sampled_from(ACTIONS), st.sampled_from(CFS))
    return st.tuples(st.lists(base, min_size=4, max_size=4), st.lists(extra, max_size=12)).flatmap(
        lambda bx: st.permutations(
            [Rule(f"base_{z}", z, a, cf) for z, (a, cf) in zip(ZONES, bx[0])]
            + [rule(i, *e) for i, e in enumerate(bx[1])]))


@settings(max_examples=30)
@given(rules=_rules_strategy())
def test_decide_on_random_overlapping_kbs_is_max_cf_then_specificity_then_file_order(engine, tmp_path_factory,
                                                                                       rules):
    path = tmp_path_factory.mktemp("overlap") / "random.pl"
    path.write_text(HEADER + "".join(rule_text(r) for r in rules))
    kb = engine.load_kb(path, name="random_overlap")
    assert [r.id for r in kb.rules] == [r.id for r in rules]
    for zone, tq, oq, d in itertools.product(ZONES, REGION_NAMES, REGION_NAMES, ACTIONS):
        expected = winning_rule(rules, zone, tq, oq, d)
        got = engine.decide(kb.name, Percept(zone, tq, oq, d))
        assert expected is not None and got is not None
        assert (got.rule, got.action, got.cf) == (expected.id, expected.action or d, expected.cf), (zone, tq, oq, d)
    engine.unload_kb(kb.name)


def test_the_python_reference_agrees_with_the_fixture_s_documented_choices(engine):
    kb = engine.load_kb(OVERLAP, name="overlap_fixture")
    assert winning_rule(kb.rules, "not_safe", "r2", "r3", "west").id == "fallback"
    assert winning_rule(kb.rules, "not_safe", "r1", "r1", "east").id == "specific_high"
    assert winning_rule(kb.rules, "not_safe", "r1", "r1", "north").id == "rule_1"
    assert winning_rule(kb.rules, "not_safe", "r4", "r4", "east").id == "rule_16"   # more conditions
    assert winning_rule(kb.rules, "not_safe", "r3", "r4", "east").id == "rule_12"   # first in the file
    for zone, tq, oq, d in itertools.product(ZONES, REGION_NAMES, REGION_NAMES, ACTIONS):
        assert engine.decide(kb.name, Percept(zone, tq, oq, d)).rule == winning_rule(kb.rules, zone, tq, oq, d).id
    engine.unload_kb(kb.name)


def test_lint_notes_overlaps_with_file_and_line_and_passes():
    res = CliRunner().invoke(main, ["lint", str(OVERLAP)])
    assert res.exit_code == 0, res.output
    assert f"{OVERLAP}: ok (22 rules" in res.output
    assert (f"{OVERLAP}:62: note: not-safe state target r4, obstacle r4 is matched by 3 rules, in decision order"
            " (highest CF, then more conditions, then file order): rule_16 (line 62, CF 0.68, 3 conditions),"
            " tie_general (line 14, CF 0.68, 2 conditions), fallback (line 71, CF 0.1, 1 condition);"
            " rule_16 decides") in res.output


def test_lint_strict_refuses_overlaps_with_file_and_line():
    res = CliRunner().invoke(main, ["lint", "--strict", str(OVERLAP)])
    assert res.exit_code == 1
    assert (f"{OVERLAP}:62: not-safe state target r4, obstacle r4 has more than one rule: tie_general (line 14)"
            " and rule_16 (line 62)") in res.output
    assert f"{OVERLAP}:71: a not_safe rule must test target(quadrant, Q) and obstacle(quadrant, Q)" in res.output
    assert "note:" not in res.output and "Traceback" not in res.output


def test_lint_reports_a_coverage_gap_as_an_error_with_or_without_strict(tmp_path):
    text = Path(KB).read_text()
    start = text.index("rule(rule_7,")
    gap = tmp_path / "gap.pl"
    gap.write_text(text[:start] + text[text.index("\n\n", start):])
    for args in (["lint"], ["lint", "--strict"]):
        res = CliRunner().invoke(main, [*args, str(gap)])
        assert res.exit_code == 1
        assert f"{gap}:0: no rule for not-safe state target r2, obstacle r3" in res.output


def test_lint_strict_accepts_every_shipped_kb_and_checks_each_file_named(tmp_path):
    shipped = sorted(str(p) for p in (ROOT / "kbs").glob("*.pl"))
    res = CliRunner().invoke(main, ["lint", "--strict", *shipped])
    assert res.exit_code == 0, res.output
    assert res.output.count(": ok (19 rules") == len(shipped) and "note:" not in res.output
    res = CliRunner().invoke(main, ["lint", "--strict", shipped[0], str(OVERLAP)])
    assert res.exit_code == 1 and f"{shipped[0]}: ok" in res.output and f"{OVERLAP}:62:" in res.output


def test_show_prints_the_winning_rule_of_each_state():
    res = CliRunner().invoke(main, ["show", str(OVERLAP)])
    assert res.exit_code == 0, res.output
    lines = res.output.splitlines()
    assert any(line.split()[:6] == ["7", "r2", "r3", "north", "0.1000", "fallback"] for line in lines)
    assert any(line.split()[:6] == ["16", "r4", "r4", "north", "0.6800", "rule_16"] for line in lines)
    assert any("rule_1  (another rule decides for some target directions)" in line for line in lines)

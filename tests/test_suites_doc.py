"""The suites section of docs/results.md is rendered from results, targets checked by numbers."""

import pytest

from qlkb.experiments.suites import BEGIN, END, density_markdown, family_markdown, render, targets, update


def row(controller, kb="", success=1.0, n=10, **kw):
    r = {"controller": controller, "kb": kb, "scenarios": n, "success": success, "success_lo": 0.0,
         "success_hi": 1.0, "collision": 0.0, "timeout": 1.0 - success, "unreachable": 0.0, "gave_up": 0.0,
         "mean_path_ratio": 1.1 if success else None, "over_2x": 0, "mean_time": 5.0, "dynamic": 0}
    r.update(kw)
    return r


AGENT = "agent:goto_ball_500000"


def suite_rows(agent_wall=1.0, field_wall=0.5, agent_ring_collision=0.0):
    rows = []
    for fam, expect in (("wall", "reach"), ("ring", "reach"), ("sealed_ring", "unreachable")):
        rows.append(row("agent", "goto_ball_500000", agent_wall if fam == "wall" else 1.0, family=fam, expect=expect,
                        collision=agent_ring_collision if fam == "ring" else 0.0))
        rows.append(row("potential_field", success=field_wall if fam == "wall" else 0.2, family=fam, expect=expect))
    return rows


def test_targets_say_met_only_when_the_numbers_meet_them():
    records = [{"controller": "agent", "kb": "goto_ball_500000", "expect": "unreachable", "outcome": "unreachable",
                "time": 3.0, "last_switch_time": 2.0}]
    dense = [row("agent", "goto_ball_500000", 0.99, obstacles=12), row("potential_field", success=0.98, obstacles=12)]
    paper = [row("agent", "goto_ball_500000", 0.996, obstacles=3)]
    good = dict((name, met) for name, met, _ in targets(AGENT, suite_rows(), records, dense, paper,
                                                          ["potential_field"]))
    assert all(good.values()), good
    bad = {name: (met, numbers) for name, met, numbers in
           targets(AGENT, suite_rows(agent_wall=0.5, field_wall=0.6, agent_ring_collision=0.1),
                   [dict(records[0], time=20.0)], dense, paper, ["potential_field"])}
    assert bad["suite: at least 90 % in every solvable family"] == (False, "lowest: wall 50.0 %")
    assert bad["suite: no collision in the static families"] == (False, "ring: 1")
    assert bad["suite: `unreachable` reported within 15 s where meant to be unreachable"] == (False, "0 of 1")
    assert not bad["suite: better than the potential field and ORCA in every family"][0]


def test_tables_show_every_family_and_count():
    text = family_markdown(suite_rows())
    assert "| wall | reach | **100.0** | **50.0** (t 50) |" in text
    dense = density_markdown([row("agent", "k", 0.898, obstacles=12, collision=0.1, timeout=0.002)])
    assert "| 12 (moving 0) | **89.8** (c 10 t 0.2) [0.0-100.0]; path 1.10, >2x: 0 |" in dense


def test_the_block_between_the_markers_is_replaced_and_nothing_else():
    doc = f"intro\n{BEGIN}\nold\n{END}\noutro\n"
    result = {"rows": suite_rows()}
    block = render(result, [], {"rows": []}, [], {"rows": []}, [], {"suite": "S", "dense": "D", "paper": "P"})
    new = update(doc, block)
    assert new.startswith("intro\n" + BEGIN) and new.endswith(END + "\noutro\n") and "old" not in new
    assert "```sh\nS\n```" in new
    with pytest.raises(ValueError, match="no <!-- suites:begin -->"):
        update("no markers", block)

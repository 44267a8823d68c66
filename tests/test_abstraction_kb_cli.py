"""A KB of another abstraction end to end: trained, linted strictly, shown, loaded as data in plain
swipl, and its loaded rules decide exactly as the training's greedy policy."""

import subprocess

import numpy as np
import pytest
from click.testing import CliRunner

from qlkb.cli import main
from qlkb.knowledge.rules import decided_policy
from qlkb.learning.abstraction import Abstraction
from qlkb.learning.qlearning import train
from qlkb.params import Params

from .conftest import ROOT, train_cli

OPTIONS = ["--sectors", "8", "--rings", "2", "--motion", "--train-obstacles", "3", "--train-moving", "1"]


@pytest.fixture(scope="module")
def merged_kb(tmp_path_factory):
    return train_cli(tmp_path_factory.mktemp("abstraction") / "merged.pl", 400, 2, *OPTIONS)


def test_a_merged_kb_passes_strict_lint(merged_kb):
    res = CliRunner().invoke(main, ["lint", "--strict", str(merged_kb)])
    assert res.exit_code == 0, res.output
    assert ": ok (" in res.output


def test_show_prints_the_merged_kb_as_a_decision_list(merged_kb):
    res = CliRunner().invoke(main, ["show", str(merged_kb)])
    assert res.exit_code == 0, res.output
    assert "abstraction: 8 sectors, 2 rings (near, far), motion" in res.output
    assert "384 not-safe states" in res.output and "before merging" in res.output
    assert "  if target(sector, " in res.output and "zone collision:\n  if (any state) then stop" in res.output


def test_the_loaded_kb_decides_as_the_greedy_policy(merged_kb, engine):
    kb = engine.load_kb(merged_kb)
    params = Params.from_meta(kb.meta)
    result, = train(params)  # same parameters and seed: the same Q-table
    abstraction = Abstraction.of(params)
    assert abstraction.n_states == 8 * 8 * 2 * 3
    assert np.array_equal(decided_policy(kb.rules, abstraction), result.greedy_policy())
    # and the engine's decide/5 (its index on sectors) decides every state so
    from qlkb.learning.abstraction import ACTIONS

    for s in range(1, abstraction.n_states + 1):
        d = engine.decide_facts(kb.name, [("robot", "zone", "not_safe"), *abstraction.facts(s),
                                          ("target", "direction", "west")])
        assert d is not None and ACTIONS.index(d.action) == result.greedy_policy()[s - 1]
    assert int(kb.meta["rules_after_merging"]) == len(kb.rules) < int(kb.meta["rules_before_merging"])


@pytest.mark.parametrize("kb_file", ["merged", "fixture"])
def test_the_percept_as_sent_decides_as_the_general_index_does(merged_kb, engine, kb_file):
    """decide/5 takes the percept the reactive level sends (zone, the two direction features, the
    other features, the target direction) straight to its table's candidates; the same facts in
    another order go through the general clause, which finds the keys fact by fact: both decide
    alike in every state and zone (eight sectors, and quadrants with rings and motion)."""
    path = merged_kb if kb_file == "merged" else ROOT / "prolog" / "tests" / "fixtures" / "abstraction.pl"
    kb = engine.load_kb(path)
    abstraction = Abstraction.of(Params.from_meta(kb.meta))
    for s in range(1, abstraction.n_states + 1):
        for zone in ("not_safe", "safe", "collision", "victory"):
            facts = [("robot", "zone", zone), *abstraction.facts(s), ("target", "direction", "southwest")]
            general = [facts[-1], *facts[:-1]]
            assert engine.decide_facts(kb.name, facts) == engine.decide_facts(kb.name, general), (s, zone)


def test_a_merged_kb_loads_as_data_in_plain_swipl(merged_kb, swipl):
    goal = (f"use_module('{ROOT / 'prolog' / 'instinctive.pl'}'), load_kb('{merged_kb}'), "
            "loaded_kb(merged, _), halt")
    run = subprocess.run([swipl, "-g", goal, "-t", "halt(1)"], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr


def test_the_memoised_fast_path_of_a_merged_kb_equals_the_per_tick_simulator(merged_kb, engine):
    """The compiled path (its AbstractionTable, the features sensed in compiled code) gives the
    per-tick simulator's outcomes, tick for tick: there the percept facts are sensed in Python
    (qlkb.reactive.sensing.abstraction_facts) and every decision is Prolog's decide/5."""
    from qlkb.experiments.evaluate import ControllerSpec, build_controller, evaluation_scenario
    from qlkb.experiments.fast import (
        OUTCOME_NAMES,
        AbstractionTable,
        abstraction_table,
        scenario_arrays,
        simulate_batch,
    )
    from qlkb.params import SimParams
    from qlkb.reactive.simulator import run_episode

    sim = SimParams(max_time=20.0)
    kb = engine.load_kb(merged_kb)
    params = Params.from_meta(kb.meta)
    controller = build_controller(ControllerSpec("kb", str(merged_kb)))
    scenarios = [evaluation_scenario(3, n, i, 0.5, params, sim) for n in (4, 9) for i in range(3)]
    per_tick = [(e.outcome, e.ticks) for e in (run_episode(s, controller, params, sim) for s in scenarios)]
    table = abstraction_table(kb)
    assert isinstance(table, AbstractionTable) and table.table.shape == (4, 384, 8)
    codes, ticks, *_ = simulate_batch(table, scenario_arrays(scenarios), params, sim, params.field_length,
                                      params.field_width)
    assert [(OUTCOME_NAMES[c], int(t)) for c, t in zip(codes, ticks)] == per_tick


@pytest.mark.parametrize("name, states", [("goto_ball_side_band_2000000", 32),
                                          ("goto_ball_side_motion_r2_nz45_band_2000000", 192)])
def test_the_fast_path_of_the_side_kb_equals_the_per_tick_simulator(engine, name, states):
    """The shipped KBs with the side feature and a learned band (one with a not-safe zone of
    0.45 m): the compiled path (the side sensed by sensing.side_feature in compiled code, the band
    decided per state, the zones the KB's) gives the per-tick simulator's outcomes, where every
    decision is Prolog's decide/5 on the sensed facts."""
    from qlkb.experiments.evaluate import ControllerSpec, build_controller, evaluation_scenario
    from qlkb.experiments.fast import OUTCOME_NAMES, abstraction_table, scenario_arrays, simulate_batch
    from qlkb.params import SimParams
    from qlkb.reactive.simulator import run_episode

    path = ROOT / "kbs" / "abstractions" / f"{name}.pl"
    sim = SimParams(max_time=20.0, obstacle_speed_max=0.45, clearance=0.2)
    kb = engine.load_kb(path)
    params = Params.from_meta(kb.meta)
    assert params.side and params.collision_band == "learn"
    controller = build_controller(ControllerSpec("kb", str(path)))
    scenarios = [evaluation_scenario(5, n, i, 0.5, params, sim) for n in (12, 20) for i in range(4)]
    episodes = [run_episode(s, controller, params, sim) for s in scenarios]
    table = abstraction_table(kb)
    assert table.table.shape == (4, states, 8)
    codes, ticks, *_ = simulate_batch(table, scenario_arrays(scenarios), params, sim, params.field_length,
                                      params.field_width)
    assert [(OUTCOME_NAMES[c], int(t)) for c, t in zip(codes, ticks)] == [(e.outcome, e.ticks) for e in episodes]
    fired = {r for e in episodes for r in e.rules if r}
    assert any(kb_rule.zone == "collision" for kb_rule in kb.rules if kb_rule.id in fired)  # the band decided


@pytest.mark.parametrize("seed", ["1,9,482", "1,9,439"])
def test_a_not_safe_zone_of_045_m_takes_the_kb_alone_past_an_obstacle_by_the_wall(seed):
    """Paper-grid scenarios where the goal lies along the field's edge beyond an obstacle 0.45-0.49 m
    off the wall: with eq. 2's 0.5 m zone the way past it is not safe and the learned rule pushes
    the robot into the wall until the time is up; the KB trained and driven with a 0.45 m zone
    goes by (docs/results.md, the 0.45 m zone)."""
    import json

    outcomes = {}
    for name in ("goto_ball_side_band_2000000", "goto_ball_side_motion_r2_nz45_band_2000000"):
        res = CliRunner().invoke(main, ["simulate", "--kb", str(ROOT / "kbs" / "abstractions" / f"{name}.pl"),
                                        "--controller", "kb", "--seed", seed, "--obstacles", "9", "--dynamic", "4",
                                        "--max-time", "20", "--json"])
        assert res.exit_code == 0, res.output
        outcomes[name] = json.loads(res.output)["outcome"]
    assert outcomes == {"goto_ball_side_band_2000000": "timeout", "goto_ball_side_motion_r2_nz45_band_2000000": "success"}


def test_the_agent_drives_a_kb_of_another_abstraction_batched_as_per_tick(merged_kb, tmp_path):
    """The cognitive level asks the KB with its own percept (the sectors, ring and motion facts):
    batched lockstep runs give the per-tick reference's records, and the rules fired are the KB's."""
    out = {}
    for mode in ("batch", "prolog"):
        records = tmp_path / f"{mode}.jsonl"
        res = CliRunner().invoke(main, ["evaluate", "--kbs", str(merged_kb), "--controllers", "agent", "--baselines",
                                        "", "--scenarios", "2", "--obstacles", "8", "--max-time", "6", "--quiet",
                                        "--decisions", mode, "--records", str(records)])
        assert res.exit_code == 0, res.output
        out[mode] = records.read_text()
    assert out["batch"] == out["prolog"] and out["batch"].count("\n") == 2
    res = CliRunner().invoke(main, ["simulate", "--kb", str(merged_kb), "--obstacles", "3", "--dynamic", "2",
                                    "--seed", "4", "--max-time", "20", "--json"])
    assert res.exit_code == 0, res.output
    import json

    fired = json.loads(res.output)["rules_fired"]
    assert any(r.startswith("rule_") for r in fired), fired


def test_an_agents_goal_kbs_of_different_abstractions_are_refused(merged_kb):
    from qlkb.cognitive.agent import KBAgent
    from qlkb.instinctive.engine import engine

    mine, paper = engine().load_kb(merged_kb), engine().load_kb(ROOT / "kbs" / "goto_ball_500000.pl")
    with pytest.raises(ValueError, match="must share a state abstraction.*goto_ball_500000, merged do not"):
        KBAgent(paper, goal_kbs={1: mine})


def test_diff_compares_the_states_of_a_shared_abstraction_and_refuses_others(merged_kb, tmp_path):
    from .conftest import KBS

    same = CliRunner().invoke(main, ["diff", str(merged_kb), str(merged_kb)])
    assert same.exit_code == 0 and "no difference" in same.output, same.output
    other = train_cli(tmp_path / "other.pl", 300, 9, *OPTIONS)
    res = CliRunner().invoke(main, ["diff", str(merged_kb), str(other)])
    assert res.exit_code == 1 and " of 387 states decided differently" in res.output, res.output
    assert "(target s" in res.output and "ring " in res.output and "motion " in res.output
    res = CliRunner().invoke(main, ["diff", str(merged_kb), str(KBS[0])])
    assert res.exit_code == 1 and "are of different state abstractions" in res.output


def test_the_header_command_makes_the_merged_kb_again_byte_for_byte(merged_kb, tmp_path):
    import shlex

    header = merged_kb.read_text(encoding="utf-8").splitlines()[2]
    argv = shlex.split(header.lstrip("% "))
    assert argv[:2] == ["qlkb", "train"] and "--motion" in argv and argv[-2:] == ["--out", "FILE"]
    again = tmp_path / "again.pl"
    res = CliRunner().invoke(main, [*argv[1:-1], str(again), "--quiet"])
    assert res.exit_code == 0, res.output
    assert again.read_bytes() == merged_kb.read_bytes()

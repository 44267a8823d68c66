"""A learned collision band (``collision_band`` = 'learn'): the learner acts in the band, the KB
writes merged band rules that decide exactly as the per-state table, the reader checks their
coverage, and the engine and the memoised fast path decide the band by them."""

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings, strategies as st

from qlkb.cli import main
from qlkb.knowledge.kbfile import kb_text
from qlkb.knowledge.rules import decided_policy, merged_rules, per_state_rules, table_policy
from qlkb.learning.abstraction import ACTIONS, COLLISION, NOT_SAFE, SAFE, VICTORY, Abstraction
from qlkb.learning.qlearning import train
from qlkb.learning.reward import band_reward
from qlkb.params import Params

from .conftest import ROOT, result_with_policy

BAND_ABSTRACTIONS = [Abstraction(8), Abstraction(4, 2, True), Abstraction(8, 3), Abstraction(4, 1, False, True)]
OPTIONS = ["--sectors", "8", "--rings", "2", "--train-obstacles", "3", "--train-moving", "2",
           "--collision-band", "learn"]


def _params(a: Abstraction) -> Params:
    return Params(sectors=a.sectors, rings=a.rings, motion=a.motion, second_obstacle=a.second_obstacle,
                  train_obstacles=2, train_moving=1, collision_band="learn")


@given(st.sampled_from(BAND_ABSTRACTIONS), st.integers(1, 8), st.integers(0, 2**32 - 1))
@settings(max_examples=15, deadline=None)
def test_merged_band_rules_decide_exactly_as_the_per_state_table(a, n_actions, seed):
    rng = np.random.default_rng(seed)
    policy = rng.integers(0, n_actions, size=2 * a.n_states)
    result = result_with_policy(_params(a), policy, rng)
    table, merged = per_state_rules(result), merged_rules(result)
    assert len(table) == 2 * a.n_states + 2 and len(merged) <= len(table)
    assert [r.zone for r in merged[-2:]] == ["safe", "victory"]
    assert not any(r.action == "stop" for r in merged)  # no fixed collision rule
    expected = table_policy(result)
    for zone, part in (("not_safe", expected[:a.n_states]), ("collision", expected[a.n_states:])):
        for direction in ("north", "southwest"):
            decided = decided_policy(merged, a, direction, zone)
            assert np.array_equal(decided, decided_policy(table, a, direction, zone))
            assert np.array_equal(decided, part)
    # the band's states of the nearest ring keep their greedy action; the others (never sensed:
    # the band is inside ring 1) take it
    for s in range(1, a.n_states + 1):
        values = a.decode(s)
        near = a.encode(values[:2] + (1,) + values[3:])
        assert expected[a.n_states + s - 1] == policy[a.n_states + near - 1]
    assert np.array_equal(expected[:a.n_states], policy[:a.n_states])


def test_band_reward_follows_eq3_logic():
    assert band_reward(COLLISION, COLLISION, True, 0.2, 0.17, 0.0) == -4.0      # contact: worst
    assert band_reward(NOT_SAFE, COLLISION, False, 0.27, 0.24, -4.0) == -3.0   # entering the band
    assert band_reward(COLLISION, COLLISION, False, 0.22, 0.20, 0.0) == -3.0   # closer in the band
    assert band_reward(COLLISION, COLLISION, False, 0.20, 0.22, 0.0) == -2.0   # staying
    assert band_reward(COLLISION, NOT_SAFE, False, 0.24, 0.27, 2.0) == 1.0     # leaving it
    assert band_reward(COLLISION, VICTORY, False, 0.24, 0.22, 4.0) == 4.0
    assert band_reward(NOT_SAFE, SAFE, False, 0.48, 0.52, 1.0) == 1.0          # eq. 3 elsewhere
    assert band_reward(NOT_SAFE, NOT_SAFE, False, 0.4, 0.35, -2.0) == -2.0


def test_collision_band_learn_is_refused_for_the_paper_abstraction_and_escape():
    with pytest.raises(ValueError, match="collision_band 'learn' needs"):
        Params(collision_band="learn")
    with pytest.raises(ValueError, match="collision_band must be one of"):
        Params(sectors=8, collision_band="maybe")


@pytest.fixture(scope="module")
def band_kb(tmp_path_factory):
    from .conftest import train_cli

    return train_cli(tmp_path_factory.mktemp("band") / "band.pl", 300, 2, *OPTIONS)


def test_a_band_kb_records_it_and_passes_strict_lint(band_kb):
    text = band_kb.read_text()
    assert "kb_meta(collision_band, learn)." in text and "kb_meta(rules_before_merging, 258)." in text
    assert "robot(zone, collision), target(sector, " in text and "robot(action, stop)" not in text
    res = CliRunner().invoke(main, ["lint", "--strict", str(band_kb)])
    assert res.exit_code == 0, res.output
    assert ": ok (" in res.output


def test_a_band_kb_without_some_band_states_is_refused(band_kb, tmp_path):
    text = band_kb.read_text()
    first = text.index("robot(zone, collision)")
    start = text.rindex("\nrule(", 0, first)
    end = text.index(").\n", first) + 3
    broken = tmp_path / "gap.pl"
    broken.write_text(text[:start + 1] + text[end:])
    res = CliRunner().invoke(main, ["lint", str(broken)])
    assert res.exit_code != 0 and "collision-band states" in res.output


def test_a_stop_kb_with_a_collision_rule_per_state_is_refused(tmp_path):
    from .conftest import ROOT

    text = (ROOT / "kbs/abstractions/goto_ball_s8_500000.pl").read_text()
    bad = text.replace("[robot(zone, collision)]", "[robot(zone, collision), target(sector, s1)]")
    assert bad != text
    path = tmp_path / "bad.pl"
    path.write_text(bad)
    res = CliRunner().invoke(main, ["lint", str(path)])
    assert res.exit_code != 0 and "a collision rule must not test quadrants, sectors" in res.output


def test_engine_and_fast_table_decide_the_band_by_its_rules(band_kb, engine):
    from qlkb.experiments.fast import abstraction_table

    kb = engine.load_kb(band_kb)
    params = Params.from_meta(kb.meta)
    result, = train(params)  # same parameters and seed: the same Q-table
    a = Abstraction.of(params)
    expected = table_policy(result)
    table = abstraction_table(kb).table
    for s in range(1, a.n_states + 1):
        for zone, row in (("not_safe", s - 1), ("collision", a.n_states + s - 1)):
            d = engine.decide_facts(kb.name, [("robot", "zone", zone), *a.facts(s), ("target", "direction", "east")])
            assert d is not None and ACTIONS.index(d.action) == expected[row]
        assert table[NOT_SAFE, s - 1, 3] == expected[s - 1]
        assert table[COLLISION, s - 1, 5] == expected[a.n_states + s - 1]
    assert "kb_meta(collision_band, learn)" in kb_text(result)


def test_the_agent_drives_a_band_kb_batched_as_per_tick(band_kb, tmp_path):
    """Under the cognitive level a band KB decides in the collision zone by its own rules; the
    batched lockstep runs give the per-tick reference's records."""
    out = {}
    for mode in ("batch", "prolog"):
        records = tmp_path / f"{mode}.jsonl"
        res = CliRunner().invoke(main, ["evaluate", "--kbs", str(band_kb), "--controllers", "agent", "--baselines",
                                        "", "--scenarios", "2", "--obstacles", "12", "--obstacle-speed-max", "0.45",
                                        "--clearance", "0.2", "--max-time", "6", "--quiet", "--decisions", mode,
                                        "--records", str(records)])
        assert res.exit_code == 0, res.output
        out[mode] = records.read_text()
    assert out["batch"] == out["prolog"] and out["batch"].count("\n") == 2


def test_diff_compares_the_band_states_of_two_band_kbs(band_kb, tmp_path):
    """Two KBs that learn the band differ state by state in it too; a KB that stops there is not
    compared with one that learns it."""
    other = tmp_path / "other.pl"
    res = CliRunner().invoke(main, ["train", "--episodes", "300", "--seed", "3", "--quiet", *OPTIONS,
                                    "--out", str(other)])
    assert res.exit_code == 0, res.output
    res = CliRunner().invoke(main, ["diff", str(band_kb), str(other)])
    assert res.exit_code == 1 and "band state " in res.output, res.output
    assert CliRunner().invoke(main, ["diff", str(band_kb), str(band_kb)]).exit_code == 0
    stop = ROOT / "kbs" / "abstractions" / "goto_ball_s8_r2_2000000.pl"
    res = CliRunner().invoke(main, ["diff", str(band_kb), str(stop)])
    assert res.exit_code != 0 and "treat the collision band differently" in res.output, res.output

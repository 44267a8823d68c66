"""Writing knowledge bases: the 19 rules, their CFs, the header, same bytes, atomic writes."""

import os
import re

import numpy as np
import pytest

from qlkb.knowledge import kbfile
from qlkb.knowledge.kbfile import kb_text, prolog_atom, prolog_value, write_kb
from qlkb.knowledge.rules import normalise_reward, policy_of, rules_from_training
from qlkb.learning.abstraction import ACTIONS
from qlkb.learning.qlearning import TrainingResult, train
from qlkb.params import Params


@pytest.fixture(scope="module")
def result():
    return train(Params(episodes=4000, seed=5))[0]


def test_nineteen_rules_one_per_state(result):
    rules = rules_from_training(result)
    assert [r.id for r in rules] == [f"rule_{k}" for k in range(1, 20)]
    assert sorted(r.state for r in rules if r.state) == list(range(1, 17))
    assert [r.zone for r in rules[16:]] == ["safe", "victory", "collision"]
    assert rules[16].action is None and rules[17].action == "success" and rules[18].action == "stop"
    assert all(0.0 <= r.cf <= 1.0 for r in rules)


def test_policy_is_the_greedy_policy(result):
    assert np.array_equal(policy_of(rules_from_training(result)), result.greedy_policy())


def test_cf_is_the_normalised_mean_reward(result):
    rules = rules_from_training(result)
    for s in range(16):
        a = ACTIONS.index(rules[s].action)
        mean = result.reward_sum[s, a] / result.visits[s, a]
        assert rules[s].cf == pytest.approx((mean + 4) / 8, abs=5e-5)
    assert normalise_reward(-4) == 0.0 and normalise_reward(4) == 1.0 and normalise_reward(0) == 0.5


def test_unvisited_state_has_cf_zero_and_a_comment(result):
    q = result.q.copy()
    visits = result.visits.copy()
    sums = result.reward_sum.copy()
    q[6], visits[6], sums[6] = 0.0, 0, 0.0
    empty = TrainingResult(**{**result.__dict__, "q": q, "visits": visits, "reward_sum": sums})
    rules = rules_from_training(empty)
    assert rules[6].cf == 0.0 and rules[6].action == "north"
    assert "never visited in training" in kb_text(empty)


def test_text_mirrors_table_1(result):
    text = kb_text(result)
    assert re.search(r"^rule\(rule_1, \[robot\(zone, not_safe\), target\(quadrant, r1\), "
                     r"obstacle\(quadrant, r1\)\],\n     robot\(action, [a-z]+\), \d\.\d{4}\)\.$", text, re.M)
    assert "rule(rule_17, [robot(zone, safe), target(direction, X)],\n     robot(action, X)," in text
    assert "rule(rule_18, [robot(zone, victory)],\n     robot(action, success), 1.0000)." in text
    assert "rule(rule_19, [robot(zone, collision)],\n     robot(action, stop), 1.0000)." in text
    assert "kb_meta(goal, goto_ball)." in text and "kb_meta(episodes, 4000)." in text
    for name, value in result.params.as_dict().items():
        assert f"kb_meta({name}, {prolog_value(value)}).\n" in text
    assert ":-" not in text  # data only: no directive, no clause body


def test_same_result_same_bytes(tmp_path):
    a = train(Params(episodes=2000, seed=9))[0]
    b = train(Params(episodes=2000, seed=9))[0]
    write_kb(tmp_path / "a.pl", a)
    write_kb(tmp_path / "b.pl", b)
    assert (tmp_path / "a.pl").read_bytes() == (tmp_path / "b.pl").read_bytes()


def test_prolog_quoting():
    assert prolog_atom("goto_ball") == "goto_ball"
    assert prolog_atom("1/n") == "'1/n'"
    assert prolog_atom("it's") == "'it\\'s'"
    assert prolog_value(0.1) == "0.1" and prolog_value(3) == "3" and prolog_value(2.0) == "2.0"
    assert prolog_value(1e-07) == "1e-07"


def test_interrupted_write_leaves_the_old_file(tmp_path, result, monkeypatch):
    target = tmp_path / "kb.pl"
    target.write_text("old contents\n")

    def broken_replace(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(kbfile.os, "replace", broken_replace)
    with pytest.raises(OSError, match="disk full"):
        write_kb(target, result)
    assert target.read_text() == "old contents\n"
    assert os.listdir(tmp_path) == ["kb.pl"]  # no temporary file left behind

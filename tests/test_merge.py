"""The merged KB decides exactly as the per-state table (qlkb.knowledge.merge, rules.merged_rules)."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from qlkb.knowledge.kbfile import kb_text
from qlkb.knowledge.merge import cube_states, merge_policy
from qlkb.knowledge.rules import decided_policy, merged_rules, per_state_rules, rules_from_training, table_policy
from qlkb.learning.abstraction import Abstraction
from qlkb.learning.qlearning import train
from qlkb.params import Params

from .conftest import result_with_policy

SMALL_ABSTRACTIONS = [Abstraction(), Abstraction(8), Abstraction(4, 2, True), Abstraction(4, 1, False, True),
                      Abstraction(8, 3), Abstraction(4, 3, True, True), Abstraction(4, side=True),
                      Abstraction(8, 2, side=True)]


@st.composite
def policies(draw):
    """A random policy over a random abstraction: either uniform noise, or a structured one that
    depends on a few features only (what merging is for), with some noise."""
    a = draw(st.sampled_from(SMALL_ABSTRACTIONS))
    n_actions = draw(st.integers(1, 8))
    if draw(st.booleans()):
        policy = draw(st.lists(st.integers(0, n_actions - 1), min_size=a.n_states, max_size=a.n_states))
    else:
        used = draw(st.sets(st.integers(0, 5), max_size=3))
        table = draw(st.lists(st.integers(0, n_actions - 1), min_size=64, max_size=64))
        policy = [table[sum(a.decode(s)[f] * 7 ** f for f in used) % 64] for s in range(1, a.n_states + 1)]
        for i in draw(st.lists(st.integers(0, a.n_states - 1), max_size=5)):
            policy[i] = draw(st.integers(0, n_actions - 1))
    return a, np.array(policy, dtype=np.int64)


@given(policies())
@settings(max_examples=60, deadline=None)
def test_merged_cubes_partition_the_states_and_keep_every_action(case):
    a, policy = case
    cubes = merge_policy(a, policy)
    seen = []
    for cube, action in cubes:
        states = cube_states(a, cube)
        assert all(policy[s - 1] == action for s in states)  # pure
        seen += states
    assert sorted(seen) == list(range(1, a.n_states + 1))  # each state in exactly one cube
    assert len(cubes) <= a.n_states
    if len(set(policy.tolist())) == 1:
        assert len(cubes) == 1  # one action everywhere: one rule with no state condition


@given(policies(), st.integers(0, 2**32 - 1))
@settings(max_examples=25, deadline=None)  # each example checks every state of its abstraction twice
def test_the_merged_kb_decides_exactly_as_the_per_state_table(case, seed):
    a, policy = case
    if a.is_paper:
        return  # the paper's KB is written per state (Table 1): nothing is merged
    changes = {"sectors": a.sectors, "rings": a.rings, "motion": a.motion, "second_obstacle": a.second_obstacle,
               "side": a.side, "train_obstacles": 2, "train_moving": 1}
    result = result_with_policy(Params(**changes), policy, np.random.default_rng(seed))
    table = per_state_rules(result)
    merged = merged_rules(result)
    assert len(table) == a.n_states + 3 and len(merged) <= len(table)
    for direction in ("north", "southwest"):
        decided = decided_policy(merged, a, direction)
        assert np.array_equal(decided, decided_policy(table, a, direction))
        assert np.array_equal(decided, table_policy(result))
    expected, greedy = table_policy(result), result.greedy_policy()
    for s in range(1, a.n_states + 1):  # the greedy action, except in a state whose side never occurs
        values = a.decode(s)
        only = a.only_side(values[0], values[1]) if a.side else 0
        twin = a.encode(values[:5] + (only,)) if only and values[5] != only else s
        assert expected[s - 1] == greedy[twin - 1]
    assert [r.zone for r in merged[-3:]] == ["safe", "victory", "collision"]
    assert all(0.0 <= r.cf <= 1.0 for r in merged)


def test_paper_abstraction_keeps_its_nineteen_rules():
    result, = train(Params(episodes=2000, seed=4))
    assert len(rules_from_training(result)) == 19
    assert "rules_after_merging" not in kb_text(result)


@pytest.mark.parametrize("changes", [{"sectors": 8},
                                     {"rings": 2, "motion": True, "train_obstacles": 3, "train_moving": 2}])
def test_a_trained_merged_kb_records_its_rule_counts(changes):
    result, = train(Params(episodes=1500, seed=2, **changes))
    text = kb_text(result)
    rules = rules_from_training(result)
    n = Abstraction.of(result.params).n_states
    assert f"kb_meta(rules_before_merging, {n + 3})." in text
    assert f"kb_meta(rules_after_merging, {len(rules)})." in text
    assert f"kb_meta(states, {n})." in text and "kb_meta(least_state_visits, " in text
    assert text.count("\nrule(") == len(rules)
    assert np.array_equal(decided_policy(rules, Abstraction.of(result.params)), result.greedy_policy())

"""Eq. 4 and the learning process of section 3.4."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from qlkb.learning import rng
from qlkb.learning.abstraction import ACTIONS
from qlkb.learning.qlearning import q_update, score_policy, train
from qlkb.params import Params

SMALL = Params(episodes=3000, seed=7)
SHORT = {"north": "N", "northeast": "NE", "east": "E", "southeast": "SE", "south": "S", "southwest": "SW",
         "west": "W", "northwest": "NW"}


def policy_text(policy):
    """A policy (16 action indices) as compass abbreviations, as docs/method.md prints them."""
    return " ".join(SHORT[ACTIONS[a]] for a in policy)

finite = st.floats(min_value=-40, max_value=40, allow_nan=False)


@given(st.lists(finite, min_size=16, max_size=16), finite, st.floats(0, 1), st.booleans())
def test_paper_update_sets_the_target(row, r, gamma, terminal):
    q = np.zeros((16, 8))
    q[3, :] = row[:8]
    q[5, :] = row[8:]
    visits = np.zeros((16, 8), dtype=np.int64)
    q_update(q, visits, 3, 2, r, 5, terminal, gamma, 1.0)
    expected = r if terminal else r + gamma * max(row[8:])
    assert q[3, 2] == expected
    assert visits[3, 2] == 1 and visits.sum() == 1


@given(st.lists(finite, min_size=1, max_size=30))
def test_visit_average_update_is_the_mean_of_targets(targets):
    q = np.zeros((16, 8))
    visits = np.zeros((16, 8), dtype=np.int64)
    for t in targets:
        q_update(q, visits, 0, 0, t, 0, True, 0.9, 0.0)
    assert q[0, 0] == pytest.approx(np.mean(targets), abs=1e-9)
    assert visits[0, 0] == len(targets)


def test_constant_rate_update_moves_part_way():
    q = np.zeros((16, 8))
    q[1] = [1, 5, 2, 0, 0, 0, 0, 0]
    visits = np.zeros((16, 8), dtype=np.int64)
    q_update(q, visits, 0, 4, 1.0, 1, False, 0.5, 0.25)
    assert q[0, 4] == pytest.approx(0.25 * (1.0 + 0.5 * 5))


def test_same_seed_same_q_table():
    a, = train(SMALL)
    b, = train(SMALL)
    assert a.q.tobytes() == b.q.tobytes() and np.array_equal(a.visits, b.visits)
    c, = train(SMALL.replace(seed=8))
    assert a.q.tobytes() != c.q.tobytes()


def test_checkpoints_equal_shorter_runs():
    results = train(SMALL, checkpoints=[1000, 2000])
    assert [r.episodes for r in results] == [1000, 2000, 3000]
    alone, = train(SMALL.replace(episodes=1000))
    assert results[0].q.tobytes() == alone.q.tobytes()
    assert results[0].params == alone.params


def test_progress_counts_every_episode():
    seen = []
    train(SMALL, progress=seen.append, chunk=700)
    assert sum(seen) == SMALL.episodes and max(seen) <= 700


def test_training_learns_only_in_the_not_safe_zone_and_every_episode_ends():
    r, = train(SMALL)
    assert r.victories + r.collisions + r.timeouts == SMALL.episodes
    assert r.visits.sum() <= r.not_safe_moves  # carry mode: an exit is counted when it resolves
    assert (r.visits > 0).sum() == 128  # every state and action was tried with epsilon = 1
    # every update's reward is one of eq. 3's
    assert np.all(np.abs(r.reward_sum) <= 4 * r.visits)


def test_exit_update_end_counts_one_update_per_not_safe_move():
    r, = train(SMALL.replace(exit_update="end"))
    assert r.visits.sum() == r.not_safe_moves


def test_learned_policy_beats_every_fixed_one():
    """Deterministic (seeded): the learned policy and its score are pinned; it beats the best
    one-action policy by 100 victories in 4,000 and collides ten times less than any of them."""
    result, = train(Params(episodes=20000, seed=3))
    assert policy_text(result.greedy_policy()) == "NW E E N W SW N W W S NW W S E E NE"
    learned = score_policy(result.greedy_policy(), result.params, 4000, seed=11)
    assert (learned.victories, learned.collisions, learned.timeouts) == (3948, 8, 44)
    fixed = [score_policy(np.full(16, a, dtype=np.int64), result.params, 4000, seed=11) for a in range(8)]
    assert all(f.victories + f.collisions + f.timeouts == 4000 for f in fixed)
    assert learned.victories >= max(f.victories for f in fixed) + 100
    assert 10 * learned.collisions <= min(f.collisions for f in fixed)


def test_generator_is_reproducible_and_in_range():
    g = rng.seed_state(5)
    xs = [rng.uniform(g) for _ in range(2000)]
    g2 = rng.seed_state(5)
    assert xs == [rng.uniform(g2) for _ in range(2000)]
    assert 0.0 <= min(xs) and max(xs) < 1.0 and 0.45 < float(np.mean(xs)) < 0.55
    counts = np.bincount([rng.below(g, 8) for _ in range(8000)], minlength=8)
    assert counts.min() > 800


def test_bad_parameters_are_refused_with_a_reason():
    with pytest.raises(ValueError, match="rad_col"):
        Params(rad_col=0.6)
    with pytest.raises(ValueError, match="learning_rate"):
        Params(learning_rate="fast")
    with pytest.raises(ValueError, match="gamma"):
        Params(gamma=1.5)

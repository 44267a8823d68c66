"""Does the greedy policy settle? A study of the learner's variants over checkpoints and seeds.

With an abstracted state the next state is not a function of (s, a), so the paper's update
(learning rate 1) keeps overwriting Q(s, a) with the latest sample and its greedy policy keeps
changing; an averaging update settles. :func:`study` measures this: for each variant and seed
it trains once, takes the greedy policy at each checkpoint, counts the states whose action
changed since the previous checkpoint, and scores each policy on the training task.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from qlkb.learning.qlearning import score_policy, train
from qlkb.params import Params


@dataclass(frozen=True)
class CheckpointRow:
    """One variant and seed at one checkpoint."""

    learning_rate: str
    exit_update: str
    epsilon: float
    seed: int
    episodes: int
    policy: tuple[int, ...]
    changed: int | None  # states whose action differs from the previous checkpoint
    success_rate: float
    collision_rate: float
    timeout_rate: float


def study(
    base: Params,
    learning_rates: Sequence[str],
    exit_updates: Sequence[str],
    epsilons: Sequence[float],
    seeds: Sequence[int],
    checkpoints: Sequence[int],
    score_episodes: int,
    score_seed: int,
) -> list[CheckpointRow]:
    """Train every (learning rate, exit update, ε, seed) and score its checkpoints' policies."""
    rows: list[CheckpointRow] = []
    variants = [(lr, ex, eps) for lr in learning_rates for ex in exit_updates for eps in epsilons]
    for lr, exit_update, epsilon in variants:
        for seed in seeds:
            params = base.replace(learning_rate=lr, exit_update=exit_update, epsilon=epsilon, seed=seed)
            previous = None
            for result in train(params, checkpoints=checkpoints):
                policy = result.greedy_policy()
                score = score_policy(policy, params, score_episodes, score_seed)
                changed = None if previous is None else int(np.sum(policy != previous))
                rows.append(CheckpointRow(
                    lr, exit_update, epsilon, seed, result.episodes, tuple(int(a) for a in policy),
                    changed, score.success_rate, score.collisions / score.episodes,
                    score.timeouts / score.episodes,
                ))
                previous = policy
    return rows


def seed_disagreement(rows: Sequence[CheckpointRow], row: CheckpointRow) -> int | None:
    """States in which the first two seeds of ``row``'s variant differ at its checkpoint."""
    key = (row.learning_rate, row.exit_update, row.epsilon, row.episodes)
    policies = [r.policy for r in rows if (r.learning_rate, r.exit_update, r.epsilon, r.episodes) == key]
    if len(policies) < 2:
        return None
    return int(sum(a != b for a, b in zip(policies[0], policies[1])))

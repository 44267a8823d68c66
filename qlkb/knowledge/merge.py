"""Merging the per-state rules of a policy into fewer, general rules that decide exactly the same.

A state of an abstraction (:class:`qlkb.learning.abstraction.Abstraction`) is one value of each of
its features (target sector, obstacle sector, ring, motion, second obstacle). A *cube* fixes some
features to one value and leaves the others free: as a rule, it tests only the fixed features
(``obstacle(ring, near)``), and it matches every state that agrees on them. A cube whose states all
have the same action is *pure*; it is one rule.

The merged rules are a **partition** of the state space into pure cubes, so every state is matched
by exactly one rule, whose action is the state's action in the per-state table: the merged KB
decides exactly as the table (tests/test_merge.py checks it over the whole state space on random
policies), and it keeps the shape ``qlkb lint --strict`` demands (one rule per state).

The partition is the one of a decision tree with the fewest leaves: a cube that is pure is one leaf;
otherwise it is split on one of its free features into one cube per value, and the feature is
chosen, by dynamic programming over all cubes, to make the fewest leaves in the end (on a tie, the
first feature in the abstraction's order). A cube is a tuple with one entry per feature: 0 for a
free feature, else the value 1..n. There are prod(n_f + 1) cubes (12,960 for the largest
abstraction), so the optimum over trees is computed exactly. A partition with fewer cubes that no
tree can make may exist (minimum cube partition is NP-hard in general); this is not a heuristic
that may be wrong, only one that may be larger than that.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np

from qlkb.learning.abstraction import Abstraction

Cube = tuple[int, ...]

#: The colour of a cube whose states do not all have one action.
MIXED = -1


class _Merger:
    def __init__(self, radices: Sequence[int], state_of, policy: np.ndarray):
        self.radices = tuple(radices)
        self.state_of = state_of
        self.policy = policy
        self.colours: dict[Cube, int] = {}
        self.best: dict[Cube, tuple[int, int]] = {}  # cube -> (leaves, feature split on or -1)

    def children(self, cube: Cube, f: int) -> list[Cube]:
        return [cube[:f] + (v,) + cube[f + 1:] for v in range(1, self.radices[f] + 1)]

    def colour(self, cube: Cube) -> int:
        known = self.colours.get(cube)
        if known is not None:
            return known
        free = [f for f, v in enumerate(cube) if v == 0]
        if not free:
            c = int(self.policy[self.state_of(cube) - 1])
        else:
            kids = {self.colour(k) for k in self.children(cube, free[0])}
            c = kids.pop() if len(kids) == 1 else MIXED
        self.colours[cube] = c
        return c

    def leaves(self, cube: Cube) -> int:
        known = self.best.get(cube)
        if known is not None:
            return known[0]
        if self.colour(cube) != MIXED:
            self.best[cube] = (1, -1)
            return 1
        best = None
        for f, v in enumerate(cube):
            if v == 0:
                n = sum(self.leaves(k) for k in self.children(cube, f))
                if best is None or n < best[0]:
                    best = (n, f)
        assert best is not None  # a cube with no free feature is one state: pure
        self.best[cube] = best
        return best[0]

    def partition(self, cube: Cube) -> list[Cube]:
        self.leaves(cube)
        _, f = self.best[cube]
        if f < 0:
            return [cube]
        return [leaf for k in self.children(cube, f) for leaf in self.partition(k)]


def merge_policy(abstraction: Abstraction, policy: np.ndarray) -> list[tuple[Cube, int]]:
    """The pure cubes, each with its action, that partition the not-safe states of ``abstraction``
    for ``policy`` (the action index of each state 1..N at ``policy[state - 1]``).

    A cube has one entry per feature of ``abstraction.features`` (0: free). The cubes come in
    the tree's order (by the first feature split on, then its values), which is deterministic.
    """
    policy = np.asarray(policy)
    if policy.shape != (abstraction.n_states,):
        raise ValueError(f"a policy of this abstraction has {abstraction.n_states} actions, not {policy.shape}")
    full = [i for i, f in enumerate(abstraction.all_features) if len(f.values) > 1]
    radices = [len(abstraction.all_features[i].values) for i in full]

    def state_of(cube: Cube) -> int:
        values = [1] * len(abstraction.all_features)
        for i, v in zip(full, cube):
            values[i] = v
        return abstraction.encode(tuple(values))

    merger = _Merger(radices, state_of, policy)
    return [(cube, merger.colour(cube)) for cube in merger.partition((0,) * len(full))]


def cube_states(abstraction: Abstraction, cube: Cube) -> list[int]:
    """The states 1..N a cube matches, in increasing order."""
    choices = [[1] for _ in abstraction.all_features]
    full = [i for i, f in enumerate(abstraction.all_features) if len(f.values) > 1]
    for i, v in zip(full, cube):
        choices[i] = [v] if v else list(range(1, len(abstraction.all_features[i].values) + 1))
    return sorted(abstraction.encode(values) for values in itertools.product(*choices))

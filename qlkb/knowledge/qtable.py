"""The Q-table as a JSON file, for users who want the numbers behind a KB.

The file is deterministic (sorted keys, shortest round-trip floats) and written atomically, like
a KB. Row s-1 of ``q``, ``visits`` and ``reward_sum`` is state s; columns follow ``actions``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from qlkb.knowledge.kbfile import write_atomically
from qlkb.learning.abstraction import ACTIONS
from qlkb.learning.qlearning import TrainingResult


def qtable_json(result: TrainingResult) -> str:
    """The JSON text of a training result's Q-table, counts and parameters."""
    doc = {
        "format": 1,
        "actions": list(ACTIONS),
        "episodes": result.episodes,
        "params": result.params.as_dict(),
        "q": result.q.tolist(),
        "visits": result.visits.tolist(),
        "reward_sum": result.reward_sum.tolist(),
        "safe_moves": result.safe_moves,
        "safe_reward_sum": result.safe_reward_sum,
        "victories": result.victories,
        "collisions": result.collisions,
        "timeouts": result.timeouts,
        "not_safe_moves": result.not_safe_moves,
    }
    return json.dumps(doc, sort_keys=True, indent=1) + "\n"


def write_qtable(path: str | os.PathLike[str], result: TrainingResult) -> Path:
    """Write the Q-table JSON of ``result`` to ``path`` atomically."""
    return write_atomically(path, qtable_json(result))

"""The Q-table as a JSON file, for users who want the numbers behind a KB.

The file is deterministic (sorted keys, shortest round-trip floats) and written atomically, like
a KB. Row s-1 of ``q``, ``visits`` and ``reward_sum`` is state s; columns follow ``actions``.

A Q-table written with its KB (``qlkb train --out KB --qtable Q``) records the SHA-256 of the KB's
bytes as ``kb_sha256``, so a reader can tell when the pair is out of step (a new KB beside an
old Q-table, after a write was killed between the two): :func:`pair_problem`. The KB itself holds
no reference to the Q-table, so a KB's bytes do not depend on whether a Q-table was written.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

from qlkb.knowledge.kbfile import write_atomically
from qlkb.learning.abstraction import ACTIONS
from qlkb.learning.qlearning import TrainingResult


def kb_digest(text: str | bytes) -> str:
    """The SHA-256 (hex) of a KB's bytes, as a Q-table records it in ``kb_sha256``."""
    return hashlib.sha256(text.encode("utf-8") if isinstance(text, str) else text).hexdigest()


def qtable_json(result: TrainingResult, kb_text: str | None = None) -> str:
    """The JSON text of a training result's Q-table, counts and parameters.

    With ``kb_text`` (the KB written alongside), the file also records its :func:`kb_digest`.
    """
    doc: dict[str, Any] = {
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
    if kb_text is not None:
        doc["kb_sha256"] = kb_digest(kb_text)
    return json.dumps(doc, sort_keys=True, indent=1) + "\n"


def write_qtable(path: str | os.PathLike[str], result: TrainingResult, kb_text: str | None = None) -> Path:
    """Write the Q-table JSON of ``result`` to ``path`` atomically (with the KB's digest, if given)."""
    return write_atomically(path, qtable_json(result, kb_text))


def pair_problem(kb_path: str | os.PathLike[str], qtable_path: str | os.PathLike[str]) -> str | None:
    """Why the Q-table at ``qtable_path`` does not belong to the KB at ``kb_path``, or None.

    A Q-table without ``kb_sha256`` (written without its KB) cannot be checked and passes. An
    unreadable file or bad JSON is left to the loaders, which name it.
    """
    try:
        doc = json.loads(Path(qtable_path).read_text(encoding="utf-8"))
        kb_bytes = Path(kb_path).read_bytes()
    except (OSError, ValueError):
        return None
    recorded = doc.get("kb_sha256") if isinstance(doc, dict) else None
    if recorded is None:
        return None
    if recorded != kb_digest(kb_bytes):
        return (f"{qtable_path} was written with another KB than {kb_path} (its kb_sha256 does not match "
                f"the KB's bytes): the pair is out of step; train them again together")
    return None

"""Writing a knowledge base file: plain Prolog data that mirrors the paper's Table 1.

The file holds only ``kb_meta/2`` and ``rule/4`` facts and comments; ``docs/kb-format.md``
describes it. The same training result always gives the same bytes (no dates, no host names,
floats in fixed formats), and a file is written to a temporary name and renamed, so an
interrupted write never leaves a partial KB.
"""

from __future__ import annotations

import os
import re
import tempfile
from dataclasses import fields
from pathlib import Path

from qlkb import __version__
from qlkb.knowledge.rules import Rule, rules_from_training
from qlkb.learning.qlearning import TrainingResult
from qlkb.params import DEFAULTS, Params

FORMAT_VERSION = 1
_PLAIN_ATOM = re.compile(r"[a-z][a-zA-Z0-9_]*\Z")


def prolog_atom(text: str) -> str:
    """``text`` as a Prolog atom: bare when it can be, else single-quoted with escapes."""
    if _PLAIN_ATOM.match(text):
        return text
    return "'" + text.replace("\\", "\\\\").replace("'", "\\'").replace("\n", "\\n") + "'"


def prolog_value(value: object) -> str:
    """A parameter value as Prolog text: integers, floats (shortest round-trip form) or atoms."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        text = repr(value)
        return text if any(c in text for c in ".e") else text + ".0"
    return prolog_atom(str(value))


def reproduce_command(params: Params) -> str:
    """The ``qlkb train`` command line that makes this KB again."""
    parts = ["qlkb train", f"--episodes {params.episodes}", f"--seed {params.seed}"]
    for f in fields(params):
        if f.name in ("episodes", "seed"):
            continue
        value = getattr(params, f.name)
        if value != getattr(DEFAULTS, f.name):
            parts.append(f"--{f.name.replace('_', '-')} {value}")
    return " ".join(parts)


def _comment(text: str) -> str:
    return "".join(f"% {line}".rstrip() + "\n" for line in text.splitlines())


def rule_text(rule: Rule) -> str:
    """A rule as the Prolog fact that a KB file holds."""
    if rule.zone == "not_safe":
        conditions = (f"[robot(zone, not_safe), target(quadrant, {rule.target}), "
                      f"obstacle(quadrant, {rule.obstacle})]")
    elif rule.action is None:
        conditions = f"[robot(zone, {rule.zone}), target(direction, X)]"
    else:
        conditions = f"[robot(zone, {rule.zone})]"
    action = "X" if rule.action is None else rule.action
    return f"rule({rule.id}, {conditions},\n     robot(action, {action}), {rule.cf:.4f}).\n"


def kb_text(result: TrainingResult) -> str:
    """The knowledge base file for a training result."""
    p = result.params
    rules = rules_from_training(result)
    out = [_comment(
        f"qlkb knowledge base: task {p.task}, {result.episodes} episodes, seed {p.seed}\n"
        f"Written by qlkb {__version__}; made again, byte for byte, by:\n"
        f"    {reproduce_command(p)} --out FILE\n"
        "\n"
        "This file is data: kb_meta/2 and rule/4 facts only. Load it with the instinctive level's\n"
        "load_kb/1, e.g.  swipl prolog/instinctive.pl THIS_FILE  (it refuses anything else).\n"
        "\n"
        "rule(Id, Conditions, robot(action, Action), CF): when every condition is in the percept,\n"
        "the robot takes Action. CF of rules 1-17 = (mean reward received for the rule's action\n"
        "in training + 4) / 8; rules 18 and 19 follow from the zone definitions (CF 1).\n"
        "\n"
        "Parameters:"
    )]
    width = max(len(f.name) for f in fields(p))
    for f in fields(p):
        out.append(f"%   {f.name:<{width}}  {getattr(p, f.name)!s:<10}  {f.metadata['doc']}\n")
    out.append(_comment(
        f"\nTraining: {result.victories} victories, {result.collisions} collisions, "
        f"{result.timeouts} timeouts;\n"
        f"{result.not_safe_moves} not-safe moves (learned), {result.safe_moves} safe moves."
    ))
    out.append("\n")
    meta: list[tuple[str, object]] = [("format", FORMAT_VERSION), ("goal", p.task)]
    meta += [(f.name, getattr(p, f.name)) for f in fields(p)]
    meta += [("qlkb_version", __version__), ("training_victories", result.victories),
             ("training_collisions", result.collisions), ("training_timeouts", result.timeouts)]
    for key, value in meta:
        out.append(f"kb_meta({key}, {prolog_value(value)}).\n")
    for rule in rules:
        out.append("\n" + _comment(rule.note) + rule_text(rule))
    return "".join(out)


def write_atomically(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o644)
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def write_kb(path: str | os.PathLike[str], result: TrainingResult) -> Path:
    """Write the knowledge base of ``result`` to ``path`` atomically."""
    return write_atomically(path, kb_text(result))

"""Writing a knowledge base file: plain Prolog data that mirrors the paper's Table 1.

The file holds only ``kb_meta/2`` and ``rule/4`` facts and comments; ``docs/kb-format.md``
describes it. The same training result always gives the same bytes (no dates, no host names,
floats in fixed formats), and a file is written to a temporary name and renamed, so an
interrupted write never leaves a partial KB.
"""

from __future__ import annotations

import errno
import os
import re
import stat
import tempfile
import time
from dataclasses import fields
from pathlib import Path

from qlkb import __version__
from qlkb.knowledge.rules import Rule, rules_from_training
from qlkb.learning.abstraction import RING_NAMES, Abstraction
from qlkb.learning.qlearning import TrainingResult
from qlkb.params import DEFAULTS, Params, recorded_fields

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
            option = f.name.replace('_', '-')
            parts.append(f"--{option}" if value is True else f"--no-{option}" if value is False
                         else f"--{option} {value}")
    return " ".join(parts)


def _comment(text: str) -> str:
    return "".join(f"% {line}".rstrip() + "\n" for line in text.splitlines())


def rule_text(rule: Rule) -> str:
    """A rule as the Prolog fact that a KB file holds (its conditions in the learner's order)."""
    conditions = [f"robot(zone, {rule.zone})"]
    conditions += [f"{obj}({attribute}, {value})" for obj, attribute, value in rule.state_conditions()]
    if rule.direction is not None:
        conditions.append(f"target(direction, {rule.direction})")
    elif rule.action is None or (rule.conditions or 0) > len(conditions):
        conditions.append(f"target(direction, {'X' if rule.action is None else '_'})")
    action = "X" if rule.action is None else rule.action
    return f"rule({prolog_atom(rule.id)}, [{', '.join(conditions)}],\n     robot(action, {action}), {rule.cf:.4f}).\n"


def abstraction_text(abstraction: Abstraction) -> str:
    """The abstraction in words, for a KB's header."""
    parts = [f"{abstraction.sectors} sectors" if abstraction.sectors == 8 else "4 quadrants"]
    if abstraction.rings > 1:
        parts.append(f"{abstraction.rings} rings ({', '.join(RING_NAMES[abstraction.rings])})")
    if abstraction.motion:
        parts.append("motion (approaching, receding, static)")
    if abstraction.second_obstacle:
        parts.append("second obstacle's sector or none")
    if abstraction.side:
        parts.append("the obstacle's side of the goal's direction (left, right)")
    return ", ".join(parts)


def kb_text(result: TrainingResult) -> str:
    """The knowledge base file for a training result.

    A KB of the paper's abstraction is its 19 rules, one per state (Table 1). A KB of any other
    abstraction holds the merged rules (:func:`qlkb.knowledge.rules.merged_rules`); its header
    and kb_meta also give the state count, the rule counts before and after merging and the
    least-visited state.
    """
    p = result.params
    rules = rules_from_training(result)
    abstraction = Abstraction.of(p)
    merged: list[tuple[str, object]] = []
    if not abstraction.is_paper:
        state, least = result.least_visited()
        never = int((result.state_visits() == 0).sum())
        n_not_safe = sum(r.zone == "not_safe" for r in rules)
        band = p.collision_band == "learn"
        before = 2 * abstraction.n_states + 2 if band else abstraction.n_states + 3
        merged = [("states", abstraction.n_states), ("rules_before_merging", before),
                  ("rules_after_merging", len(rules)), ("least_visited_state", state),
                  ("least_state_visits", least), ("states_never_visited", never)]
    out = [_comment(
        f"qlkb knowledge base: task {p.task}, {result.episodes} episodes, seed {p.seed}\n"
        f"Written by qlkb {__version__}; made again, byte for byte, by:\n"
        f"    {reproduce_command(p)} --out FILE\n"
        "\n"
        "This file is data: kb_meta/2 and rule/4 facts only. Load it with the instinctive level's\n"
        "load_kb/1, e.g.  swipl prolog/instinctive.pl THIS_FILE  (it refuses anything else).\n"
        "\n"
        "rule(Id, Conditions, robot(action, Action), CF): when every condition is in the percept,\n"
        + ("the robot takes Action. CF of rules 1-17 = (mean reward received for the rule's action\n"
           "in training + 4) / 8; rules 18 and 19 follow from the zone definitions (CF 1).\n"
           if abstraction.is_paper else
           "the robot takes Action. CF of the not-safe and safe-zone rules = (mean reward received\n"
           "for the rule's action in training + 4) / 8; the victory and collision rules follow from\n"
           "the zone definitions (CF 1).\n") +
        "\n"
        "Parameters:"
    )]
    width = max(len(f.name) for f in recorded_fields(p))
    for f in recorded_fields(p):
        out.append(f"%   {f.name:<{width}}  {getattr(p, f.name)!s:<10}  {f.metadata['doc']}\n")
    out.append(_comment(
        f"\nTraining: {result.victories} victories, {result.collisions} collisions, "
        f"{result.timeouts} timeouts;\n"
        f"{result.not_safe_moves} not-safe moves (learned), {result.safe_moves} safe moves."
    ))
    if merged and band:
        out.append(_comment(
            f"\nAbstraction: {abstraction_text(abstraction)}: {abstraction.n_states} states, in the not-safe zone\n"
            "and in the collision band (learned: Q-table rows N+1..2N are the band's states).\n"
            f"Least-visited row: {state}, {least} updates; {never} rows never visited.\n"
            f"Rules: the {abstraction.n_states} not-safe states merged into {n_not_safe} rules and the"
            f" {abstraction.n_states} band states\n"
            f"into {len(rules) - n_not_safe - 2} rules, each deciding exactly as the per-state table, plus the"
            " safe and victory\n"
            f"rules: {before} rules before merging, {len(rules)} after. A merged rule's CF is the normalised\n"
            "mean reward of its action over all its states' visits."
        ))
    elif merged:
        out.append(_comment(
            f"\nAbstraction: {abstraction_text(abstraction)}: {abstraction.n_states} not-safe states.\n"
            f"Least-visited state: {state}, {least} updates; {never} states never visited.\n"
            f"Rules: {abstraction.n_states} not-safe states merged into {n_not_safe} rules that decide exactly\n"
            "as the per-state table (each state is matched by exactly one rule), plus the 3 zone\n"
            f"rules: {abstraction.n_states + 3} rules before merging, {len(rules)} after. A merged rule's CF\n"
            "is the normalised mean reward of its action over all its states' visits."
        ))
    out.append("\n")
    meta: list[tuple[str, object]] = [("format", FORMAT_VERSION), ("goal", p.task)]
    meta += [(f.name, getattr(p, f.name)) for f in recorded_fields(p)]
    meta += [("qlkb_version", __version__), ("training_victories", result.victories),
             ("training_collisions", result.collisions), ("training_timeouts", result.timeouts)]
    meta += merged
    for key, value in meta:
        out.append(f"kb_meta({key}, {prolog_value(value)}).\n")
    for rule in rules:
        out.append("\n" + _comment(rule.note) + rule_text(rule))
    return "".join(out)


#: A temporary file of ours (``.NAME.PID.XXXXXXXX.tmp``) whose writer died, or that is older than
#: this many seconds, is stale: the next write to NAME removes it.
STALE_TEMP_SECONDS = 600.0
_TEMP_RANDOM = r"[a-z0-9_]{8}"  # tempfile.mkstemp's random part


def _temp_pattern(name: str) -> re.Pattern[str]:
    """Our temporary names for ``name``: with the writer's pid, or (older qlkb) without one."""
    return re.compile(rf"\.{re.escape(name)}\.(?:(\d+)\.)?{_TEMP_RANDOM}\.tmp\Z")


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return True  # someone else's process (or not a pid we can ask about): leave its file alone
    return True


def remove_stale_temps(path: str | os.PathLike[str], now: float | None = None) -> list[Path]:
    """Remove the stale temporary files of earlier writes to ``path``; return them.

    Only regular files of our own naming (``.NAME.PID.XXXXXXXX.tmp``, or ``.NAME.XXXXXXXX.tmp``
    from older qlkb), owned by this user, whose writer is dead or that are older than
    :data:`STALE_TEMP_SECONDS`. A write killed in its window (SIGKILL) leaves such a file behind.
    """
    path = Path(path)
    pattern = _temp_pattern(path.name)
    now = time.time() if now is None else now
    removed = []
    try:
        entries = os.listdir(path.parent)
    except OSError:
        return removed
    for entry in entries:
        match = pattern.match(entry)
        if not match:
            continue
        candidate = path.parent / entry
        try:
            st = os.lstat(candidate)
        except OSError:
            continue
        if not stat.S_ISREG(st.st_mode) or st.st_uid != os.getuid():
            continue
        pid = match.group(1)
        dead = pid is not None and int(pid) != os.getpid() and not _pid_alive(int(pid))
        if dead or now - st.st_mtime > STALE_TEMP_SECONDS:
            try:
                os.unlink(candidate)
                removed.append(candidate)
            except OSError:
                pass
    return removed


_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISFIFO, "a FIFO"), (stat.S_ISSOCK, "a socket"))


def output_target(path: str | os.PathLike[str]) -> Path:
    """The file a write to ``path`` replaces: symbolic links are followed (the link stays).

    Raises :class:`OSError` naming ``path`` when the target exists and is not a regular file:
    qlkb writes only regular files, so ``--out /dev/full``, a FIFO or a directory is refused
    (docs/cli.md, "Output files").
    """
    path = Path(path)
    target = Path(os.path.realpath(path)) if path.is_symlink() else path
    try:
        st = os.stat(target)
    except FileNotFoundError:
        return target
    except NotADirectoryError:
        raise NotADirectoryError(errno.ENOTDIR, "a folder on the path is a file", os.fspath(path)) from None
    if not stat.S_ISREG(st.st_mode):
        kind = next((k for test, k in _KINDS if test(st.st_mode)), "not a regular file")
        code = errno.EISDIR if stat.S_ISDIR(st.st_mode) else errno.EINVAL
        via = f" (the link points to {target})" if target != path else ""
        raise OSError(code, f"is {kind}{via}; qlkb writes only regular files", os.fspath(path))
    return target


def write_atomically(path: str | os.PathLike[str], data: str | bytes) -> Path:
    """Write ``data`` (text as UTF-8, or bytes) to ``path`` through a temporary file and a rename.

    Every file qlkb writes goes through here: KBs, Q-tables, scenario and results JSON, figures.
    A reader sees the old file or the new one, never a part. The temporary file is
    ``.NAME.PID.XXXXXXXX.tmp`` in the target's folder; stale ones of earlier, killed writes are
    removed first (:func:`remove_stale_temps`). A symbolic link is followed and the file it points
    to is replaced; a target that is not a regular file is refused (:func:`output_target`).
    Errors are :class:`OSError` naming ``path``, never the temporary file. Returns ``path``.
    """
    shown = Path(path)
    target = output_target(shown)
    payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        remove_stale_temps(target)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp", dir=target.parent)
    except OSError as err:
        raise OSError(err.errno, err.strerror or str(err), os.fspath(shown)) from None
    try:
        try:
            os.fchmod(fd, 0o644)
            with os.fdopen(fd, "wb") as fh:
                fh.write(payload)
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, target)
        except OSError as err:
            raise OSError(err.errno, err.strerror or str(err), os.fspath(shown)) from None
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    try:  # the rename itself survives a crash once the folder is synced
        dir_fd = os.open(target.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except OSError:
        pass
    return shown


def write_kb(path: str | os.PathLike[str], result: TrainingResult, text: str | None = None) -> Path:
    """Write the knowledge base of ``result`` (or its already made ``text``) to ``path`` atomically."""
    return write_atomically(path, kb_text(result) if text is None else text)

"""Scenario and mission files: hand-written JSON for the simulator (format version 1).

A *scenario file* holds the start of an episode: the field, the robot, the ball and the
obstacles, each of which stands still, moves at a constant velocity (bouncing off the walls) or
follows a closed path of waypoints. A *mission file* holds an agenda: the goals to reach in
order (the ball or named points), each optionally with its own KB, and the KB to escape with.
``docs/scenarios.md`` describes both, field by field.

Everything read is checked before it is used. A file that is not a usable scenario or mission
raises :class:`ScenarioError`, whose message has one line per problem, each naming the file, the
place in it and what is wrong::

    corridor.json: obstacles[2].vx: must be a finite number, got "fast"
    corridor.json: line 7 column 3: not valid JSON (Expecting ',' delimiter)

Writing is deterministic (a fixed key order, floats as Python's shortest round-trip ``repr``,
one obstacle per line, two-space indent, a final newline) and atomic, and a scenario is checked
by the same rules before it is written, so ``save_scenario`` never writes a file that
``load_scenario`` refuses, and ``load_scenario(save_scenario(path, s)) == s``.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import numbers
import operator
import os
import stat
import unicodedata
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from qlkb.knowledge.kbfile import write_atomically
from qlkb.params import DEFAULTS, SIM_DEFAULTS, Params, SimParams
from qlkb.reactive.world import Goal, Obstacle, Scenario

FORMAT_VERSION = 1
MAX_FILE_BYTES = 1_000_000   # a scenario or mission file is at most 1 MB
MAX_SIDE = 100.0             # field sides in (0, 100] m; mission points in [0, 100] m
MAX_SPEED = 10.0             # every speed (ball, obstacle, waypoint follower) at most 10 m/s
MAX_RADIUS = 2.0             # obstacle radii in (0, 2] m
MAX_OBSTACLES = 200
MAX_WAYPOINTS = 1000         # in the whole file
MAX_GOALS = 100
MAX_NAME = 100               # characters of a name
#: Bidirectional embeddings, overrides, isolates and marks: they would reorder what a name shows.
_BIDI_CONTROLS = frozenset("\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069")
MAX_SEED_WORDS = 32          # integers in an array seed
MAX_REPORTED = 20            # problems listed in one ScenarioError message
TOLERANCE = 1e-9             # m: "inside the field" and "no overlap" hold to within a nanometre
GOAL_KINDS = ("ball", "point")

#: What an instance of a benchmark family is meant to be (the file's ``suite.expect``).
SUITE_EXPECT = ("reach", "unreachable")
#: The key an editor reads a file's JSON Schema from (schemas/, docs/scenarios.md); a string that
#: qlkb accepts at the top of a scenario or mission file and otherwise ignores.
SCHEMA_KEY = "$schema"
#: The keys of every object of the two formats: (required, optional). The checks below and the
#: JSON Schemas of qlkb/schemas.py (schemas/*.schema.json) are made from this one table.
KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "scenario": (("version", "robot", "ball"), (SCHEMA_KEY, "name", "seed", "suite", "field", "goals", "obstacles")),
    "suite": (("family", "expect"), ("check",)),
    "field": ((), ("length", "width")),
    "robot": (("x", "y"), ()),
    "ball": (("x", "y"), ("vx", "vy")),
    "goal": (("kind",), ("name", "x", "y")),
    "obstacle": (("x", "y"), ("radius", "vx", "vy", "waypoints", "speed")),
    "mission": (("version", "goals"), (SCHEMA_KEY, "escape_kb")),
    "mission_goal": (("kind",), ("name", "x", "y", "kb")),
}


class ScenarioError(ValueError):
    """A scenario or mission file (or a scenario to be written) that is not usable.

    ``file`` is the file as given, ``problems`` the (location, problem) pairs; a location is a
    JSON path such as ``obstacles[2].vx`` or a text position such as ``line 7 column 3``, or empty
    for the file as a whole. ``str(err)`` has one ``FILE: LOCATION: PROBLEM`` line per problem.
    """

    def __init__(self, file: str | os.PathLike[str], problems: Sequence[tuple[str, str]]):
        self.file = os.fspath(file)
        self.problems = tuple(problems)
        lines = [f"{self.file}: {loc}: {msg}" if loc else f"{self.file}: {msg}"
                 for loc, msg in self.problems[:MAX_REPORTED]]
        if len(self.problems) > MAX_REPORTED:
            lines.append(f"{self.file}: ... and {len(self.problems) - MAX_REPORTED} more problems")
        super().__init__("\n".join(lines))

    def __reduce__(self):  # so that the error survives pickling (e.g. from a worker process)
        return type(self), (self.file, self.problems)


@dataclass(frozen=True)
class MissionGoal:
    """One goal of a mission: the scenario's ball, or the point (x, y) in metres.

    ``kb`` is the resolved path of the KB to pursue it with, or None for the command line's KB.
    """

    kind: str                 # "ball" or "point"
    name: str
    x: float | None = None    # None for the ball, whose position comes from the scenario
    y: float | None = None
    kb: str | None = None


@dataclass(frozen=True)
class Mission:
    """An agenda of goals, pursued in order, and the KB to escape with (None: the default)."""

    goals: tuple[MissionGoal, ...]
    escape_kb: str | None = None
    source: str = field(default="", compare=False)  # the file it was read from, for messages


# -- public API ------------------------------------------------------------------------------

def load_scenario(path: str | os.PathLike[str], params: Params = DEFAULTS,
                  sim: SimParams = SIM_DEFAULTS) -> Scenario:
    """Read and check the scenario file at ``path``; raise :class:`ScenarioError` if it is bad.

    ``params`` gives the robot's radius and the default field and obstacle radius, ``sim`` the
    ball's radius. The scenario's ball is also kept as ``scenario.extra["ball"]``.
    """
    display, doc = _read_json(path)
    return _parse_scenario(doc, display, Path(path).stem, params, sim)


def scenario_to_json(scenario: Scenario, params: Params = DEFAULTS,
                     sim: SimParams = SIM_DEFAULTS) -> str:
    """The scenario file's text for ``scenario``; raise :class:`ScenarioError` if it is not valid."""
    return _scenario_text(scenario, f"scenario {scenario.name!r}", params, sim)


def save_scenario(path: str | os.PathLike[str], scenario: Scenario, params: Params = DEFAULTS,
                  sim: SimParams = SIM_DEFAULTS) -> Path:
    """Write ``scenario`` to ``path`` atomically (after the checks of :func:`load_scenario`)."""
    return write_atomically(path, _scenario_text(scenario, os.fspath(path), params, sim))


def load_mission(path: str | os.PathLike[str]) -> Mission:
    """Read and check the mission file at ``path``; raise :class:`ScenarioError` if it is bad.

    A relative KB path is taken from the mission file's folder (never from the current
    directory); every KB path is returned resolved to an absolute path of an existing file.
    Points are checked against a field only by :func:`apply_mission`.
    """
    display, doc = _read_json(path)
    return _parse_mission(doc, display, Path(os.path.abspath(path)).parent)


def apply_mission(scenario: Scenario, mission: Mission, sim: SimParams = SIM_DEFAULTS) -> Scenario:
    """``scenario`` with its goals replaced by the mission's, in order.

    A ball goal is the scenario's ball (see :func:`scenario_ball`), at its position and with its
    velocity; a point goal stands still and must lie wholly inside the scenario's field, with the
    ball's radius (``sim.ball_radius``), as random scenarios place them. The scenario keeps its
    name; its ball stays in ``extra["ball"]`` even if no goal is the ball.
    """
    display = mission.source or "mission"
    ball = scenario_ball(scenario)
    c = _Checker()
    goals: list[Goal] = []
    where = f"of scenario {scenario.name!r}"
    for i, g in enumerate(mission.goals):
        loc = f"goals[{i}]"
        if g.kind == "ball":
            if ball is None:
                c.add(loc, f"a ball goal, but scenario {scenario.name!r} has no ball")
                continue
            goals.append(Goal(ball.x, ball.y, ball.vx, ball.vy, kind="ball", name=g.name))
        elif g.kind == "point":
            x, y = _as_number(g.x), _as_number(g.y)
            if x is None or y is None:
                c.add(loc, f"a point goal needs finite x and y, got {g.x!r}, {g.y!r}")
                continue
            _inside(c, loc, "the point", x, y, sim.ball_radius, scenario.field_length,
                    scenario.field_width, where)
            goals.append(Goal(x, y, 0.0, 0.0, kind="point", name=g.name))
        else:
            c.add(loc + ".kind", f"must be one of {_choices(GOAL_KINDS)}, got {_show(g.kind)}")
    if not mission.goals:
        c.add("goals", "must hold at least one goal")
    c.raise_if_any(display)
    extra = dict(scenario.extra)
    if ball is not None:
        extra["ball"] = ball
    return dataclasses.replace(scenario, goals=tuple(goals), extra=extra)


def scenario_ball(scenario: Scenario) -> Goal | None:
    """The scenario's ball: its first ball goal, else ``extra["ball"]`` (kept by the loaders)."""
    for g in scenario.goals:
        if g.kind == "ball":
            return g
    ball = scenario.extra.get("ball")
    return ball if isinstance(ball, Goal) else None


# -- reading ---------------------------------------------------------------------------------

class _Object(dict):
    """A JSON object that remembers the keys it was given more than once."""

    duplicates: tuple[str, ...] = ()

    @classmethod
    def from_pairs(cls, pairs: list[tuple[str, Any]]) -> _Object:
        obj = cls(pairs)
        if len(obj) != len(pairs):
            seen: set[str] = set()
            dup: list[str] = []
            for key, _ in pairs:
                if key in seen and key not in dup:
                    dup.append(key)
                seen.add(key)
            obj.duplicates = tuple(dup)
        return obj


def _read_json(path: str | os.PathLike[str]) -> tuple[str, Any]:
    """The file as given (for messages) and its JSON value; ScenarioError if it cannot be had."""
    display = os.fspath(path)
    try:
        # O_NONBLOCK: opening a FIFO must not wait for a writer; then only a regular file is read
        with open(os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)), "rb") as fh:
            if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):
                raise ScenarioError(display, [("", "not a regular file (a FIFO, device or directory?); "
                                                   "a scenario or mission file must be one")])
            data = fh.read(MAX_FILE_BYTES + 1)
    except OSError as err:
        raise ScenarioError(display, [("", f"cannot read the file ({err.strerror or err})")]) from None
    if len(data) > MAX_FILE_BYTES:
        raise ScenarioError(display, [("", f"larger than {MAX_FILE_BYTES:,} bytes, the most a "
                                           "scenario or mission file may have")])
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise ScenarioError(display, [("", f"not UTF-8 text (byte 0x{data[err.start]:02x} at "
                                           f"offset {err.start})")]) from None
    try:
        return display, json.loads(text, object_pairs_hook=_Object.from_pairs)
    except json.JSONDecodeError as err:
        raise ScenarioError(display, [(f"line {err.lineno} column {err.colno}",
                                       f"not valid JSON ({err.msg})")]) from None
    except RecursionError:
        raise ScenarioError(display, [("", "not valid JSON (nested too deeply)")]) from None
    except ValueError as err:  # e.g. an integer of more than 4300 digits
        raise ScenarioError(display, [("", f"not valid JSON ({err})")]) from None


def _show(value: Any) -> str:
    """A JSON value as a message quotes it: "fast", NaN, true, null, [4.0], an object."""
    if isinstance(value, dict):
        return "an object"
    if isinstance(value, list):
        text = _show_short(value)
        return text if text else f"an array of {len(value)} items"
    if isinstance(value, float) and not math.isfinite(value):
        return "NaN" if math.isnan(value) else ("Infinity" if value > 0 else "-Infinity")
    try:
        text = _no_bidi(json.dumps(value, ensure_ascii=False))
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _no_bidi(text: str) -> str:
    """``text`` with its bidirectional controls written as \\uXXXX, so a message shows them."""
    return "".join(f"\\u{ord(ch):04x}" if ch in _BIDI_CONTROLS else ch for ch in text)


def _show_short(value: list) -> str:
    try:
        text = _no_bidi(json.dumps(value, ensure_ascii=False))
    except (TypeError, ValueError):
        return ""
    return text if len(text) <= 40 else ""


def _join(loc: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{loc}[{key}]"
    part = key if key.isidentifier() else _no_bidi(json.dumps(key, ensure_ascii=False))
    if not key.isidentifier():
        return f"{loc}[{part}]" if loc else f"[{part}]"
    return f"{loc}.{part}" if loc else part


def _choices(names: Sequence[str]) -> str:
    return ", ".join(json.dumps(n) for n in names)


def _as_number(value: Any) -> float | None:
    """``value`` as a finite float, or None (bools, strings, NaN, infinities, huge integers)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        number = float(value)
    except OverflowError:
        return None
    return number if math.isfinite(number) else None


class _Checker:
    """Collects (location, problem) pairs while a JSON document is read."""

    def __init__(self) -> None:
        self.problems: list[tuple[str, str]] = []

    def add(self, loc: str, problem: str) -> None:
        self.problems.append((loc, problem))

    def raise_if_any(self, display: str) -> None:
        if self.problems:
            raise ScenarioError(display, self.problems)

    def object(self, value: Any, loc: str, required: Sequence[str], optional: Sequence[str] = ()
               ) -> dict | None:
        """``value`` if it is an object; reports duplicate, unknown and missing keys."""
        if not isinstance(value, dict):
            self.add(loc or "top level", f"must be a JSON object, got {_show(value)}")
            return None
        known = tuple(required) + tuple(optional)
        for key in getattr(value, "duplicates", ()):
            self.add(_join(loc, key), "given more than once")
        for key in value:
            if key not in known:
                close = difflib.get_close_matches(key, known, n=1)
                hint = f"did you mean {json.dumps(close[0])}? " if close else ""
                self.add(_join(loc, key), f"unknown key ({hint}known keys: {_choices(sorted(known))})")
        for key in required:
            if key not in value:
                self.add(_join(loc, key), "missing (required)")
        return value

    def array(self, value: Any, loc: str, most: int, what: str, least: int = 0) -> list | None:
        if not isinstance(value, list):
            self.add(loc, f"must be an array of {what}, got {_show(value)}")
            return None
        if len(value) > most:
            self.add(loc, f"has {len(value)} {what}, more than the {most} allowed")
            return None
        if len(value) < least:
            self.add(loc, f"must hold at least {least} of {what}" if least > 1
                     else f"must not be empty (give at least one of {what})")
            return None
        return value

    def number(self, obj: dict, key: str, loc: str, default: float | None = None, *,
               lo: float | None = None, hi: float | None = None, lo_open: bool = False,
               unit: str = "m") -> float | None:
        """obj[key] as a finite float in the range, the default if absent, None if bad."""
        if key not in obj:
            return default
        return self.value_number(obj[key], _join(loc, key), lo=lo, hi=hi, lo_open=lo_open, unit=unit)

    def value_number(self, raw: Any, loc: str, *, lo: float | None = None, hi: float | None = None,
                     lo_open: bool = False, unit: str = "m") -> float | None:
        number = _as_number(raw)
        if number is None:
            self.add(loc, f"must be a finite number, got {_show(raw)}")
            return None
        too_low = lo is not None and (number <= lo if lo_open else number < lo)
        too_high = hi is not None and number > hi
        if too_low or too_high:
            if lo is not None and hi is not None:
                rng = f"in {'(' if lo_open else '['}{lo:g}, {hi:g}] {unit}"
            elif lo is not None:
                rng = f"{'>' if lo_open else '>='} {lo:g} {unit}"
            else:
                rng = f"<= {hi:g} {unit}"
            self.add(loc, f"must be {rng}, got {number!r}")
            return None
        return number

    def name(self, obj: dict, key: str, loc: str, default: str) -> str | None:
        if key not in obj:
            return default
        raw = obj[key]
        where = _join(loc, key)
        if not isinstance(raw, str) or not raw.strip():
            self.add(where, f"must be a non-empty string, got {_show(raw)}")
            return None
        if len(raw) > MAX_NAME:
            self.add(where, f"must be at most {MAX_NAME} characters, got {len(raw)}")
            return None
        if any(unicodedata.category(ch) == "Cc" or ch in _BIDI_CONTROLS for ch in raw):
            self.add(where, f"must not contain control characters or bidirectional overrides, got {json.dumps(raw)}")
            return None
        return raw


def _version(c: _Checker, doc: dict, display: str) -> None:
    """Stop at once on a non-object, or a missing or unknown version (the rest would be read by
    the wrong rules)."""
    if not isinstance(doc, dict):
        c.add("top level", f"must be a JSON object, got {_show(doc)}")
    elif "version" not in doc:
        c.add("version", f'missing (required; write "version": {FORMAT_VERSION})')
    else:
        v = doc["version"]
        if isinstance(v, bool) or not isinstance(v, int):
            c.add("version", f"must be the integer {FORMAT_VERSION}, got {_show(v)}")
        elif v != FORMAT_VERSION:
            c.add("version", f"unsupported version {v} (this qlkb reads version {FORMAT_VERSION})")
    c.raise_if_any(display)


def _inside(c: _Checker, loc: str, what: str, x: float, y: float, r: float, length: float,
            width: float, where: str = "") -> bool:
    """Report ``what`` (a circle of radius r at (x, y)) unless it lies wholly inside the field."""
    if (r - TOLERANCE <= x <= length - r + TOLERANCE) and (r - TOLERANCE <= y <= width - r + TOLERANCE):
        return True
    field_text = f"the {length:g} x {width:g} m field" + (f" {where}" if where else "")
    if 2 * r > min(length, width):
        c.add(loc, f"{what} (radius {r:g} m) does not fit in {field_text}")
    else:
        c.add(loc, f"{what} at ({x!r}, {y!r}) is not wholly inside {field_text}: with radius "
                   f"{r:g} m, x must be in [{r:g}, {length - r:g}] and y in [{r:g}, {width - r:g}]")
    return False


def _overlap(c: _Checker, loc: str, what: str, a: tuple[float, float, float],
             other: str, b: tuple[float, float, float]) -> None:
    d = math.hypot(a[0] - b[0], a[1] - b[1])
    if d < a[2] + b[2] - TOLERANCE:
        c.add(loc, f"{what} overlaps {other} at the start: centres {d:.4g} m apart, closer than "
                   f"the radii {a[2]:g} + {b[2]:g} m")


def _goal(c: _Checker, raw: Any, loc: str, index: int, allow_kb: bool, point_range: bool
          ) -> tuple[str, str, float | None, float | None, Any] | None:
    """(kind, name, x, y, raw kb) of a goal object, or None if it is bad."""
    obj = c.object(raw, loc, *KEYS["mission_goal" if allow_kb else "goal"])
    if obj is None or "kind" not in obj:
        return None
    kind = obj["kind"]
    if not isinstance(kind, str) or kind not in GOAL_KINDS:
        c.add(_join(loc, "kind"), f"must be one of {_choices(GOAL_KINDS)}, got {_show(kind)}")
        return None
    before = len(c.problems)
    name = c.name(obj, "name", loc, "ball" if kind == "ball" else f"point_{index}")
    x = y = None
    if kind == "ball":
        for key in ("x", "y"):
            if key in obj:
                c.add(_join(loc, key), "a ball goal takes its position from the scenario's ball;"
                                       ' use "kind": "point" for a fixed position')
    else:
        for key in ("x", "y"):
            if key not in obj:
                c.add(_join(loc, key), "missing (a point goal needs x and y, in m)")
        hi = MAX_SIDE if point_range else None
        lo = 0.0 if point_range else None
        x = c.number(obj, "x", loc, lo=lo, hi=hi)
        y = c.number(obj, "y", loc, lo=lo, hi=hi)
    if len(c.problems) > before or name is None:
        return None
    return kind, name, x, y, obj.get("kb")


def _waypoints(c: _Checker, raw: Any, loc: str, total: int
               ) -> tuple[tuple[tuple[float, float], ...] | None, int]:
    """The closed path of [x, y] points at ``loc`` (None if bad) and the file's running total."""
    points = c.array(raw, loc, MAX_WAYPOINTS, "[x, y] points", least=1)
    if points is None:
        return None, total
    if total + len(points) > MAX_WAYPOINTS >= total:
        c.add(loc, f"brings the file to {total + len(points)} waypoints, more than the "
                   f"{MAX_WAYPOINTS} allowed")
    total += len(points)
    path = []
    for j, pt in enumerate(points):
        ploc = f"{loc}[{j}]"
        if not isinstance(pt, list) or len(pt) != 2:
            c.add(ploc, f"must be a point [x, y], got {_show(pt)}")
            continue
        px = c.value_number(pt[0], f"{ploc}[0]")
        py = c.value_number(pt[1], f"{ploc}[1]")
        if px is not None and py is not None:
            path.append((px, py))
    if len(path) < len(points):
        return None, total
    if len(path) > 1 and len(set(path)) == 1:
        # world.ObstacleField.step would loop for ever on a closed path of zero length
        c.add(loc, "all the points are the same: the closed path has no length (give one point"
                   " for an obstacle that goes there and stops)")
        return None, total
    return tuple(path), total


def _seed(c: _Checker, raw: Any) -> int | tuple[int, ...] | None:
    """A seed: null, an integer, or an array of integers (numpy's seed sequence), each in [0, 2**63)."""
    def ok(v: Any) -> bool:
        return isinstance(v, int) and not isinstance(v, bool) and 0 <= v < 2**63

    if raw is None or ok(raw):
        return raw
    if isinstance(raw, list) and 0 < len(raw) <= MAX_SEED_WORDS and all(ok(v) for v in raw):
        return tuple(raw)
    c.add("seed", "must be null, an integer in [0, 2**63) or an array of 1 to "
                  f"{MAX_SEED_WORDS} such integers, got {_show(raw)}")
    return None


def _schema_key(c: _Checker, doc: dict) -> None:
    """``$schema``, if given, names the file's JSON Schema for editors: a string, else ignored."""
    if SCHEMA_KEY in doc and (not isinstance(doc[SCHEMA_KEY], str) or len(doc[SCHEMA_KEY]) > 1000):
        c.add(_join("", SCHEMA_KEY), f"must be a string of at most 1000 characters (the file's JSON Schema, "
                                     f"for editors), got {_show(doc[SCHEMA_KEY])}")


def _parse_scenario(doc: Any, display: str, default_name: str, params: Params, sim: SimParams
                    ) -> Scenario:
    c = _Checker()
    _version(c, doc, display)
    c.object(doc, "", *KEYS["scenario"])
    _schema_key(c, doc)
    name = c.name(doc, "name", "", default_name or "scenario")
    seed = _seed(c, doc.get("seed"))
    suite = None
    if "suite" in doc:
        s = c.object(doc["suite"], "suite", *KEYS["suite"])
        if s is not None:
            family, check = c.name(s, "family", "suite", ""), c.name(s, "check", "suite", "")
            expect = s.get("expect")
            if expect not in SUITE_EXPECT:
                c.add("suite.expect", f"must be one of {_choices(SUITE_EXPECT)}, got {_show(expect)}")
            elif family is not None and check is not None:
                suite = {"family": family, "expect": expect, "check": check}

    length, width = params.field_length, params.field_width
    if "field" in doc:
        f = c.object(doc["field"], "field", *KEYS["field"])
        if f is not None:
            length = c.number(f, "length", "field", length, lo=0.0, hi=MAX_SIDE, lo_open=True)
            width = c.number(f, "width", "field", width, lo=0.0, hi=MAX_SIDE, lo_open=True)
    field_ok = length is not None and width is not None

    robot = None
    if "robot" in doc:
        r = c.object(doc["robot"], "robot", *KEYS["robot"])
        if r is not None:
            rx, ry = c.number(r, "x", "robot"), c.number(r, "y", "robot")
            if rx is not None and ry is not None:
                robot = (rx, ry)

    ball = None
    if "ball" in doc:
        b = c.object(doc["ball"], "ball", *KEYS["ball"])
        if b is not None:
            bx, by = c.number(b, "x", "ball"), c.number(b, "y", "ball")
            bvx, bvy = c.number(b, "vx", "ball", 0.0), c.number(b, "vy", "ball", 0.0)
            if None not in (bx, by, bvx, bvy):
                if math.hypot(bvx, bvy) > MAX_SPEED:
                    c.add("ball", f"speed {math.hypot(bvx, bvy):g} m/s is more than {MAX_SPEED:g} m/s")
                else:
                    ball = Goal(bx, by, bvx, bvy, kind="ball", name="ball")

    goal_specs: list[tuple[str, tuple[str, str, float | None, float | None, Any]]] = []
    goals_ok = True
    if "goals" in doc:
        items = c.array(doc["goals"], "goals", MAX_GOALS, "goals", least=1)
        goals_ok = items is not None
        for i, raw in enumerate(items or ()):
            spec = _goal(c, raw, f"goals[{i}]", i, allow_kb=False, point_range=False)
            goals_ok &= spec is not None
            if spec is not None:
                goal_specs.append((f"goals[{i}]", spec))
    else:
        goal_specs.append(("ball", ("ball", "ball", None, None, None)))

    obstacles: list[tuple[str, Obstacle]] = []
    obstacles_ok = True
    waypoint_total = 0
    if "obstacles" in doc:
        items = c.array(doc["obstacles"], "obstacles", MAX_OBSTACLES, "obstacles")
        obstacles_ok = items is not None
        for i, raw in enumerate(items or ()):
            loc = f"obstacles[{i}]"
            before = len(c.problems)
            o = c.object(raw, loc, *KEYS["obstacle"])
            if o is None:
                obstacles_ok = False
                continue
            ox, oy = c.number(o, "x", loc), c.number(o, "y", loc)
            radius = c.number(o, "radius", loc, params.obstacle_radius, lo=0.0, hi=MAX_RADIUS,
                              lo_open=True)
            vx = c.number(o, "vx", loc, 0.0, unit="m/s")
            vy = c.number(o, "vy", loc, 0.0, unit="m/s")
            if vx is not None and vy is not None and math.hypot(vx, vy) > MAX_SPEED:
                c.add(loc, f"speed {math.hypot(vx, vy):g} m/s (from vx, vy) is more than "
                           f"{MAX_SPEED:g} m/s")
            speed = c.number(o, "speed", loc, 0.0, lo=0.0, hi=MAX_SPEED, lo_open=True, unit="m/s")
            waypoints: tuple[tuple[float, float], ...] = ()
            if "waypoints" in o:
                points, waypoint_total = _waypoints(c, o["waypoints"], _join(loc, "waypoints"),
                                                    waypoint_total)
                waypoints = points or ()
            has_velocity = "vx" in o or "vy" in o
            if has_velocity and ("waypoints" in o or "speed" in o):
                c.add(loc, "has both a velocity (vx, vy) and a path (waypoints, speed): give one,"
                           " or neither for a static obstacle")
            elif "speed" in o and "waypoints" not in o:
                c.add(_join(loc, "speed"), "only goes with waypoints (an obstacle moving in a "
                                           "straight line takes vx and vy)")
            elif "waypoints" in o and "speed" not in o:
                c.add(_join(loc, "speed"), f"missing (waypoints need a speed in (0, {MAX_SPEED:g}] m/s)")
            if len(c.problems) > before:
                obstacles_ok = False
                continue
            obstacles.append((loc, Obstacle(ox, oy, radius, vx, vy, waypoints, speed)))

    # -- geometry: only for the parts that were read without problems --
    if field_ok:
        rr, br = params.robot_radius, sim.ball_radius
        if robot is not None:
            _inside(c, "robot", "the robot", robot[0], robot[1], rr, length, width)
        if ball is not None:
            _inside(c, "ball", "the ball", ball.x, ball.y, br, length, width)
        for loc, spec in goal_specs:
            if spec[0] == "point":
                _inside(c, loc, "the point", spec[2], spec[3], br, length, width)
        for loc, o in obstacles:
            _inside(c, loc, "the obstacle", o.x, o.y, o.radius, length, width)
            for j, (px, py) in enumerate(o.waypoints):
                _inside(c, f"{loc}.waypoints[{j}]", "the waypoint", px, py, o.radius, length, width)
        if robot is not None and ball is not None:
            _overlap(c, "ball", "the ball", (ball.x, ball.y, br), "the robot", (*robot, rr))
        for loc, o in obstacles:
            if robot is not None:
                _overlap(c, loc, "the obstacle", (o.x, o.y, o.radius), "the robot", (*robot, rr))
            if ball is not None:
                _overlap(c, loc, "the obstacle", (o.x, o.y, o.radius), "the ball", (ball.x, ball.y, br))
    c.raise_if_any(display)
    assert robot is not None and ball is not None and name is not None and goals_ok and obstacles_ok

    goals = tuple(
        Goal(ball.x, ball.y, ball.vx, ball.vy, kind="ball", name=spec[1]) if spec[0] == "ball"
        else Goal(spec[2], spec[3], 0.0, 0.0, kind="point", name=spec[1])
        for _, spec in goal_specs
    )
    extra: dict[str, Any] = {"ball": ball}
    if suite is not None:
        extra["suite"] = suite
    return Scenario(length, width, robot, goals, tuple(o for _, o in obstacles), name=name,
                    seed=seed, extra=extra)


def _parse_mission(doc: Any, display: str, base: Path) -> Mission:
    c = _Checker()
    _version(c, doc, display)
    c.object(doc, "", *KEYS["mission"])
    _schema_key(c, doc)
    goals: list[MissionGoal] = []
    if "goals" in doc:
        items = c.array(doc["goals"], "goals", MAX_GOALS, "goals", least=1)
        for i, raw in enumerate(items or ()):
            loc = f"goals[{i}]"
            spec = _goal(c, raw, loc, i, allow_kb=True, point_range=True)
            if spec is None:
                continue
            kind, name, x, y, kb = spec
            if kb is not None:
                kb = _resolve_kb(c, _join(loc, "kb"), kb, base)
            goals.append(MissionGoal(kind, name, x, y, kb))
    escape = None
    if doc.get("escape_kb") is not None:
        escape = _resolve_kb(c, "escape_kb", doc["escape_kb"], base)
    c.raise_if_any(display)
    return Mission(tuple(goals), escape, source=display)


def _resolve_kb(c: _Checker, loc: str, raw: Any, base: Path) -> str | None:
    """An existing KB file: absolute as given, relative from the mission file's folder ``base``."""
    if not isinstance(raw, str) or not raw.strip():
        c.add(loc, f"must be the path of a KB file (a non-empty string), got {_show(raw)}")
        return None
    try:
        path = Path(raw)
        path = (path if path.is_absolute() else base / path).resolve()
        found = path.is_file()
    except (OSError, RuntimeError, ValueError):
        found = False
        path = base / raw
    if not found:
        rule = ("" if Path(raw).is_absolute()
                else f" (a relative path is taken from the mission file's folder, {base})")
        c.add(loc, f"no KB file at {path}{rule}")
        return None
    return str(path)


# -- writing ---------------------------------------------------------------------------------

def _scenario_text(s: Scenario, display: str, params: Params, sim: SimParams) -> str:
    """The file text for ``s``, checked by reading it back; ScenarioError if ``s`` is not valid."""
    c = _Checker()
    ball = scenario_ball(s)
    doc: dict[str, Any] = {"version": FORMAT_VERSION, "name": s.name}
    if s.seed is not None:
        seed = s.seed
        doc["seed"] = [_int(v) for v in seed] if isinstance(seed, (tuple, list)) else _int(seed)
    if s.extra.get("suite"):
        suite = s.extra["suite"]
        doc["suite"] = {"family": suite["family"], "expect": suite["expect"]}
        if suite.get("check"):
            doc["suite"]["check"] = suite["check"]
    doc["field"] = {"length": _num(s.field_length), "width": _num(s.field_width)}
    doc["robot"] = {"x": _num(s.robot[0]), "y": _num(s.robot[1])}
    if ball is None:
        c.add("ball", "the scenario has no ball goal and no extra['ball']: a file needs a ball")
    else:
        doc["ball"] = {"x": _num(ball.x), "y": _num(ball.y), "vx": _num(ball.vx), "vy": _num(ball.vy)}
    if not (len(s.goals) == 1 and s.goals[0].kind == "ball" and s.goals[0].name == "ball"):
        goals = []
        for i, g in enumerate(s.goals):
            loc = f"goals[{i}]"
            if g.kind == "ball":
                if ball is not None and (g.x, g.y, g.vx, g.vy) != (ball.x, ball.y, ball.vx, ball.vy):
                    c.add(loc, f"a ball goal at ({g.x!r}, {g.y!r}) moving ({g.vx!r}, {g.vy!r}) is not "
                               f"the ball at ({ball.x!r}, {ball.y!r}) moving ({ball.vx!r}, {ball.vy!r}):"
                               " a file holds one ball")
                goals.append({"kind": "ball", "name": g.name})
            elif g.kind == "point":
                if (g.vx, g.vy) != (0.0, 0.0):
                    c.add(loc, "a point goal cannot move (vx, vy must be 0)")
                goals.append({"kind": "point", "name": g.name, "x": _num(g.x), "y": _num(g.y)})
            else:
                c.add(_join(loc, "kind"), f"must be one of {_choices(GOAL_KINDS)}, got {_show(g.kind)}")
        doc["goals"] = goals
    obstacles = []
    for i, o in enumerate(s.obstacles):
        loc = f"obstacles[{i}]"
        item: dict[str, Any] = {"x": _num(o.x), "y": _num(o.y), "radius": _num(o.radius)}
        moving_straight = (o.vx, o.vy) != (0.0, 0.0)
        if o.waypoints:
            if moving_straight:
                c.add(loc, "has both a velocity (vx, vy) and waypoints: give one")
            item["waypoints"] = [[_num(px), _num(py)] for px, py in o.waypoints]
            item["speed"] = _num(o.speed)
        elif o.speed != 0.0:
            c.add(_join(loc, "speed"), f"is {o.speed!r} without waypoints; it only goes with waypoints")
        elif moving_straight:
            item["vx"], item["vy"] = _num(o.vx), _num(o.vy)
        obstacles.append(item)
    doc["obstacles"] = obstacles
    c.raise_if_any(display)
    text = _dump(doc)
    _parse_scenario(json.loads(text, object_pairs_hook=_Object.from_pairs), display, s.name, params, sim)
    return text


def _num(value: Any) -> Any:
    """Numbers as floats (so 3 is written 3.0, numpy floats as Python's repr); others as they are."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        return value
    try:
        return float(value)
    except OverflowError:
        return value


def _int(value: Any) -> Any:
    """Integers (numpy's too) as Python ints; anything else as it is, for the checks to refuse."""
    if isinstance(value, (bool, np.bool_)):
        return value
    try:
        return operator.index(value)
    except TypeError:
        return value


def _compact(value: Any) -> str:
    """One line of JSON; a value JSON cannot hold is written as a string the checks then refuse."""
    return json.dumps(value, separators=(", ", ": "), ensure_ascii=False,
                      default=lambda v: f"<{type(v).__name__} {v!r}>")


def _dump(doc: dict[str, Any]) -> str:
    """Two-space indented JSON with each leaf object (robot, ball, an obstacle, a goal) on one line."""
    lines = ["{"]
    items = list(doc.items())
    for i, (key, value) in enumerate(items):
        comma = "," if i < len(items) - 1 else ""
        if key in ("goals", "obstacles") and isinstance(value, list) and value:
            lines.append(f"  {json.dumps(key)}: [")
            lines += [f"    {_compact(v)}{',' if j < len(value) - 1 else ''}" for j, v in enumerate(value)]
            lines.append(f"  ]{comma}")
        else:
            lines.append(f"  {json.dumps(key)}: {_compact(value)}{comma}")
    lines.append("}")
    return "\n".join(lines) + "\n"

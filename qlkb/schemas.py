"""JSON Schemas of qlkb's input files and messages, for editors and other tools (schemas/).

``python -m qlkb.schemas`` (``make schemas``) writes ``schemas/scenario.schema.json``,
``schemas/mission.schema.json`` and ``schemas/protocol.schema.json``; ``--check`` only says
whether the files there are what this module makes (tests/test_schemas.py checks that too).

The schemas are made from the definitions the checks use: the key table
:data:`qlkb.reactive.scenario_file.KEYS`, the fields table :data:`qlkb.remote.protocol.FIELDS`
and the bounds and names of those modules (``MAX_OBSTACLES``, ``GOAL_KINDS``, ``ACTION_NAMES``,
...), so a key or a bound changed there changes the schema. They say what JSON Schema can say:
types, required and unknown keys, bounds, names and patterns. The checks of
:mod:`qlkb.reactive.scenario_file` and :mod:`qlkb.remote.protocol` stay the reference and go
further: duplicate keys, the geometry (inside the field, no overlap at the start), the speed of
a velocity (vx, vy), a closed path of zero length, the file's total of waypoints, KB paths that
exist, a datagram's size and padding and its MAC. So every file qlkb accepts validates, and a
file that does not validate is refused by qlkb too, with its message (JSON path, did you mean).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from qlkb.reactive import scenario_file as S
from qlkb.remote import protocol as P

DRAFT = "https://json-schema.org/draft/2020-12/schema"
SCHEMA_DIR = Path(__file__).resolve().parent.parent / "schemas"
NAMES = ("scenario", "mission", "protocol")

#: Control characters and bidirectional controls, refused in names (scenario_file._Checker.name).
_CONTROLS = "\\u0000-\\u001f\\u007f-\\u009f" + "".join(f"\\u{ord(c):04x}" for c in sorted(S._BIDI_CONTROLS))


def _object(keys: tuple[tuple[str, ...], tuple[str, ...]], properties: dict[str, Any], description: str,
            **extra: Any) -> dict[str, Any]:
    """An object schema with exactly the keys of a KEYS entry (required, optional)."""
    required, optional = keys
    if set(properties) != set(required) | set(optional):  # the table and the schema must name the same keys
        raise AssertionError(f"schema properties {sorted(properties)} != keys {sorted(required + optional)}")
    return {"type": "object", "description": description, "required": list(required),
            "properties": {k: properties[k] for k in (*required, *optional)}, "additionalProperties": False, **extra}


def _number(description: str, lo: float | None = None, hi: float | None = None, lo_open: bool = False,
            default: Any = None) -> dict[str, Any]:
    out: dict[str, Any] = {"type": "number", "description": description}
    if lo is not None:
        out["exclusiveMinimum" if lo_open else "minimum"] = lo
    if hi is not None:
        out["maximum"] = hi
    if default is not None:
        out["default"] = default
    return out


def _name(description: str) -> dict[str, Any]:
    return {"type": "string", "description": description, "minLength": 1, "maxLength": S.MAX_NAME,
            "pattern": "\\S", "not": {"pattern": f"[{_CONTROLS}]"}}


def _schema_key() -> dict[str, Any]:
    return {"type": "string", "maxLength": 1000,
            "description": "this file's JSON Schema, for editors (schemas/); qlkb ignores it"}


def _goal(mission: bool) -> dict[str, Any]:
    lo, hi = (0.0, S.MAX_SIDE) if mission else (None, None)
    properties = {
        "kind": {"enum": list(S.GOAL_KINDS), "description": '"ball": the scenario\'s ball, wherever it has '
                 'rolled; "point": a fixed point'},
        "name": _name("the goal's name (default: ball, or point_INDEX)"),
        "x": _number("a point's x (m); not for the ball", lo, hi),
        "y": _number("a point's y (m); not for the ball", lo, hi),
    }
    if mission:
        properties["kb"] = {"type": "string", "pattern": "\\S", "description": "the KB to pursue this goal "
                            "with; a relative path is taken from the mission file's folder"}
    def kind(name: str) -> dict[str, Any]:
        return {"properties": {"kind": {"const": name}}, "required": ["kind"]}

    return _object(S.KEYS["mission_goal" if mission else "goal"], properties, "a goal", allOf=[
        {"if": kind("ball"), "then": {"not": {"anyOf": [{"required": ["x"]}, {"required": ["y"]}]}}},
        {"if": kind("point"), "then": {"required": ["x", "y"]}},
    ])


def _seed() -> dict[str, Any]:
    word = {"type": "integer", "minimum": 0, "maximum": 2**63 - 1}
    return {"description": "the seed the scenario was made from: null, an integer, or an array of integers "
                           "(numpy's seed sequence)",
            "anyOf": [{"type": "null"}, word, {"type": "array", "items": word, "minItems": 1,
                                                "maxItems": S.MAX_SEED_WORDS}]}


def scenario_schema() -> dict[str, Any]:
    """The JSON Schema of a scenario file (docs/scenarios.md)."""
    k = S.KEYS
    point = {"type": "array", "prefixItems": [{"type": "number"}, {"type": "number"}], "minItems": 2,
             "maxItems": 2, "description": "[x, y] (m)"}
    no_velocity = {"not": {"anyOf": [{"required": ["vx"]}, {"required": ["vy"]}]}}
    obstacle = _object(k["obstacle"], {
        "x": _number("centre x (m)"), "y": _number("centre y (m)"),
        "radius": _number("radius (m); default: the KB's obstacle_radius", 0.0, S.MAX_RADIUS, lo_open=True),
        "vx": _number("velocity along x (m/s), bouncing off the walls", default=0.0),
        "vy": _number("velocity along y (m/s)", default=0.0),
        "waypoints": {"type": "array", "items": point, "minItems": 1, "maxItems": S.MAX_WAYPOINTS,
                      "description": "a closed path, followed at `speed`; not with vx, vy"},
        "speed": _number("speed along the waypoints (m/s)", 0.0, S.MAX_SPEED, lo_open=True),
    }, "an obstacle: static, moving at a constant velocity (vx, vy), or following waypoints at a speed",
        dependentRequired={"speed": ["waypoints"], "waypoints": ["speed"]},
        dependentSchemas={"waypoints": no_velocity, "speed": no_velocity})
    return {
        "$schema": DRAFT, "$id": "scenario.schema.json",
        "title": f"qlkb scenario file, version {S.FORMAT_VERSION}",
        "description": "The start of an episode: field, robot, ball, obstacles and the goals (docs/scenarios.md). "
                       "qlkb also checks what a schema cannot: that everything is inside the field, that nothing "
                       "overlaps the robot or the ball at the start, speeds of (vx, vy) at most "
                       f"{S.MAX_SPEED:g} m/s, at most {S.MAX_WAYPOINTS} waypoints in the file, no duplicate keys.",
        **_object(k["scenario"], {
            "$schema": _schema_key(),
            "version": {"const": S.FORMAT_VERSION, "description": "the format version"},
            "name": _name("the scenario's name (default: the file's name)"),
            "seed": _seed(),
            "suite": _object(k["suite"], {
                "family": _name("the hard family this instance belongs to"),
                "expect": {"enum": list(S.SUITE_EXPECT), "description": "what the instance is meant to be"},
                "check": _name("how that was checked"),
            }, "a benchmark suite's instance (docs/scenarios.md#hard-families)"),
            "field": _object(k["field"], {
                "length": _number("along x (m); default: the KB's field_length", 0.0, S.MAX_SIDE, lo_open=True),
                "width": _number("along y (m); default: the KB's field_width", 0.0, S.MAX_SIDE, lo_open=True),
            }, "the field, its origin the south-west corner"),
            "robot": _object(k["robot"], {"x": _number("start x (m)"), "y": _number("start y (m)")},
                             "the robot's start"),
            "ball": _object(k["ball"], {
                "x": _number("x (m)"), "y": _number("y (m)"),
                "vx": _number("rolling velocity along x (m/s)", default=0.0),
                "vy": _number("rolling velocity along y (m/s)", default=0.0),
            }, "the ball"),
            "goals": {"type": "array", "items": _goal(False), "minItems": 1, "maxItems": S.MAX_GOALS,
                      "description": 'the agenda, in order; default [{"kind": "ball"}]'},
            "obstacles": {"type": "array", "items": obstacle, "maxItems": S.MAX_OBSTACLES},
        }, "a scenario"),
    }


def mission_schema() -> dict[str, Any]:
    """The JSON Schema of a mission file (docs/scenarios.md)."""
    return {
        "$schema": DRAFT, "$id": "mission.schema.json",
        "title": f"qlkb mission file, version {S.FORMAT_VERSION}",
        "description": "An agenda: the goals in order, each with an optional KB, and the KB to escape with "
                       "(docs/scenarios.md). qlkb also checks that the KB files exist.",
        **_object(S.KEYS["mission"], {
            "$schema": _schema_key(),
            "version": {"const": S.FORMAT_VERSION},
            "goals": {"type": "array", "items": _goal(True), "minItems": 1, "maxItems": S.MAX_GOALS},
            "escape_kb": {"anyOf": [{"type": "null"}, {"type": "string", "pattern": "\\S"}],
                          "description": "the KB the cognitive level escapes with; null: the command's default"},
        }, "a mission"),
    }


def _fields(kind: str, properties: dict[str, Any], required: tuple[str, ...], description: str) -> dict[str, Any]:
    """A message's schema with exactly the fields of protocol.FIELDS[kind]."""
    if set(properties) != set(P.FIELDS[kind]):
        raise AssertionError(f"{kind}: schema fields {sorted(properties)} != FIELDS {sorted(P.FIELDS[kind])}")
    return {"type": "object", "description": description, "required": list(required),
            "properties": {f: properties[f] for f in P.FIELDS[kind]}, "additionalProperties": False}


def protocol_schema() -> dict[str, Any]:
    """The JSON Schema of the UDP datagrams (docs/protocol.md): any request or reply."""
    hex32 = {"type": "string", "pattern": "^[0-9a-f]{32}$"}
    client = {"type": "string", "pattern": "^[A-Za-z0-9_.\\-]{1,64}$"}
    seq = {"type": "integer", "minimum": 0, "maximum": P.MAX_SEQ}
    text = {"type": "string", "maxLength": P.MAX_TEXT}

    def bounded(limit: float, description: str = "") -> dict[str, Any]:
        return {"type": "number", "minimum": -limit, "maximum": limit, **({"description": description} if description else {})}

    def common(kind: str) -> dict[str, Any]:
        return {"v": {"const": P.VERSION}, "type": {"const": kind}, "seq": seq,
                "mac": {"type": "string", "description": "HMAC-SHA256 under the shared key (--key-file), last"}}

    def body(kind: str) -> dict[str, Any]:
        props = {"x": bounded(P.MAX_COORD, "m"), "y": bounded(P.MAX_COORD, "m"),
                 "vx": bounded(P.MAX_SPEED, "m/s, default 0"), "vy": bounded(P.MAX_SPEED, "m/s, default 0")}
        if kind == "obstacle":
            props["r"] = {"type": "number", "exclusiveMinimum": 0, "maximum": P.MAX_RADIUS, "description": "radius (m)"}
        required = ("x", "y", "r") if kind == "obstacle" else ("x", "y")
        return _fields(kind, props, required, "a circle's position and velocity")

    pad = {"type": "string", "description": f"padding: a hello or stats datagram has at least {P.MIN_PADDED} bytes"}
    defs = {
        "hello": _fields("hello", {**common("hello"), "client": client, "nonce": hex32, "pad": pad},
                         ("v", "type", "seq", "client", "nonce"), "request: the handshake"),
        "stats": _fields("stats", {**common("stats"), "pad": pad}, ("v", "type", "seq"), "request: the counters"),
        "percept": _fields("percept", {
            **common("percept"), "client": client, "token": hex32, "t": bounded(1e9, "simulated time (s)"),
            "sent": bounded(1e12, "wall time sent (s), default 0"), "goal": {"type": "integer", "minimum": 0,
                                                                              "maximum": P.MAX_GOALS},
            "robot": body("body"), "target": body("body"),
            "obstacles": {"type": "array", "items": body("obstacle"), "maxItems": P.MAX_OBSTACLES},
        }, ("v", "type", "seq", "token", "t", "goal", "robot", "target", "obstacles"), "request: one tick's percept"),
        "welcome": _fields("welcome", {**common("welcome"), "client": client, "nonce": hex32, "token": hex32,
                                       "goals": {"type": "integer", "minimum": 1, "maximum": P.MAX_GOALS}},
                           ("v", "type", "seq", "client", "nonce", "token", "goals"), "reply to hello"),
        "stats_reply": _fields("stats_reply", {
            **common("stats_reply"),
            "stats": {"type": "object", "additionalProperties": {"type": "integer", "minimum": 0}},
            "clients": {"type": "integer", "minimum": 0, "maximum": 2**31},
        }, ("v", "type", "seq", "stats", "clients"), "reply to stats"),
        "decision": _fields("decision", {
            **common("decision"), "token": hex32, "t": bounded(1e9), "goal": {"type": "integer", "minimum": 0,
                                                                             "maximum": P.MAX_GOALS},
            "action": {"enum": list(P.ACTION_NAMES)}, "advance": {"type": "boolean"}, "cf": bounded(1.0),
            "rule": text, "kb": text, "mode": text,
            "events": {"type": "array", "maxItems": P.MAX_EVENTS, "items": {
                "type": "array", "prefixItems": [text, text], "minItems": 2, "maxItems": 2}},
            "received": bounded(1e12), "sent": bounded(1e12),
            "outcome": {"enum": list(P.REPLY_OUTCOMES), "description": "\"\" to carry on, or how the episode ends"},
        }, ("v", "type", "seq", "token", "t", "goal", "action", "advance", "cf", "rule", "kb", "mode", "events",
            "received", "sent"), "reply to a percept"),
        "error": _fields("error", {
            **common("error"), "seq": {"anyOf": [{"type": "null"}, seq]},
            "token": {"anyOf": [{"type": "null"}, hex32]}, "code": {"type": "string", "maxLength": 40},
            "error": text, "received": {},
        }, ("v", "type", "code", "error"), "reply: what was wrong with a request"),
    }
    return {
        "$schema": DRAFT, "$id": "protocol.schema.json", "title": f"qlkb UDP datagram, protocol version {P.VERSION}",
        "description": "One JSON object per datagram (docs/protocol.md), a request (hello, percept, stats) or a "
                       f"reply (welcome, decision, stats_reply, error). qlkb also checks the size (at most "
                       f"{P.MAX_DATAGRAM} bytes), the padding, duplicate keys, the nesting and the MAC.",
        "oneOf": [{"$ref": f"#/$defs/{kind}"} for kind in defs], "$defs": defs,
    }


def schemas() -> dict[str, dict[str, Any]]:
    """Each schema by name: scenario, mission, protocol."""
    return {"scenario": scenario_schema(), "mission": mission_schema(), "protocol": protocol_schema()}


def schema_text(schema: dict[str, Any]) -> str:
    """A schema's file text: two-space indent, keys in the order made, a final newline."""
    return json.dumps(schema, indent=2, ensure_ascii=False) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m qlkb.schemas", description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", nargs="?", default=str(SCHEMA_DIR), help="where the schemas go (default: schemas/)")
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if a file differs")
    args = parser.parse_args(argv)
    folder = Path(args.folder)
    stale = []
    for name, schema in schemas().items():
        path = folder / f"{name}.schema.json"
        text = schema_text(schema)
        if args.check:
            if not path.is_file() or path.read_text(encoding="utf-8") != text:
                stale.append(str(path))
            continue
        from qlkb.knowledge.kbfile import write_atomically

        write_atomically(path, text)
        print(f"wrote {path}")
    if stale:
        print("out of date (run `make schemas`): " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

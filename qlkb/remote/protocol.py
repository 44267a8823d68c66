"""The datagrams between the reactive level and the instinctive/cognitive levels (docs/protocol.md).

Every datagram is one UTF-8 JSON object of at most :data:`MAX_DATAGRAM` bytes with a protocol
version ``v`` and a ``type``. This module only encodes and checks them: :func:`parse_request`
turns bytes into a checked :class:`PerceptRequest` (or another request) or raises
:class:`ProtocolError` naming the problem; nothing received is ever turned into Prolog text.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from typing import Any

VERSION = 1
MAX_DATAGRAM = 8192          # bytes, requests and replies
MAX_OBSTACLES = 64
MAX_COORD = 1000.0           # m: positions beyond this are absurd
MAX_SPEED = 100.0            # m/s
MAX_RADIUS = 10.0            # m
MAX_SEQ = 2**53 - 1
MAX_GOALS = 1000
_CLIENT = re.compile(r"[A-Za-z0-9_.\-]{1,64}\Z")
REQUEST_TYPES = ("percept", "stats")


class ProtocolError(ValueError):
    """A datagram that is not a valid request; ``seq`` is its sequence number if one was readable."""

    def __init__(self, message: str, seq: int | None = None):
        super().__init__(message)
        self.seq = seq


@dataclass(frozen=True)
class Body:
    """A circle's state: position (m), velocity (m/s), radius (m; 0 where not given)."""

    x: float
    y: float
    vx: float = 0.0
    vy: float = 0.0
    r: float = 0.0


@dataclass(frozen=True)
class PerceptRequest:
    """What the reactive level sends each tick."""

    seq: int
    client: str
    t: float
    sent: float
    goal: int
    robot: Body
    target: Body
    obstacles: tuple[Body, ...]


@dataclass(frozen=True)
class StatsRequest:
    seq: int


def _number(doc: dict, key: str, where: str, limit: float, default: float | None = None,
            positive: bool = False) -> float:
    if key not in doc:
        if default is None:
            raise ProtocolError(f"{where}{key}: missing")
        return default
    value = doc[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ProtocolError(f"{where}{key}: must be a number, got {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        raise ProtocolError(f"{where}{key}: must be finite, got {value}")
    if abs(value) > limit:
        raise ProtocolError(f"{where}{key}: {value} is beyond the limit of {limit:g}")
    if positive and value <= 0:
        raise ProtocolError(f"{where}{key}: must be > 0, got {value}")
    return value


def _integer(doc: dict, key: str, lo: int, hi: int) -> int:
    if key not in doc:
        raise ProtocolError(f"{key}: missing")
    value = doc[key]
    if isinstance(value, bool) or not isinstance(value, int):
        raise ProtocolError(f"{key}: must be an integer, got {type(value).__name__}")
    if not lo <= value <= hi:
        raise ProtocolError(f"{key}: must be in [{lo}, {hi}], got {value}")
    return value


def _body(raw: Any, where: str, radius: bool) -> Body:
    if not isinstance(raw, dict):
        raise ProtocolError(f"{where}: must be an object, got {type(raw).__name__}")
    allowed = {"x", "y", "vx", "vy", "r"} if radius else {"x", "y", "vx", "vy"}
    unknown = sorted(set(raw) - allowed)
    if unknown:
        raise ProtocolError(f"{where}: unknown field {unknown[0]!r}")
    w = f"{where}."
    return Body(
        _number(raw, "x", w, MAX_COORD), _number(raw, "y", w, MAX_COORD),
        _number(raw, "vx", w, MAX_SPEED, 0.0), _number(raw, "vy", w, MAX_SPEED, 0.0),
        _number(raw, "r", w, MAX_RADIUS, None, positive=True) if radius else 0.0,
    )


def parse_request(data: bytes) -> PerceptRequest | StatsRequest:
    """A checked request from a datagram, or ProtocolError naming what is wrong."""
    if len(data) > MAX_DATAGRAM:
        raise ProtocolError(f"datagram of more than {MAX_DATAGRAM} bytes")
    try:
        doc = json.loads(data.decode("utf-8"), parse_constant=_no_constant)
    except UnicodeDecodeError:
        raise ProtocolError("not UTF-8") from None
    except ValueError as err:
        raise ProtocolError(f"not JSON ({err})") from None
    if not isinstance(doc, dict):
        raise ProtocolError(f"a request is a JSON object, not {type(doc).__name__}")
    seq = doc.get("seq") if isinstance(doc.get("seq"), int) and not isinstance(doc.get("seq"), bool) else None
    try:
        if doc.get("v") != VERSION:
            raise ProtocolError(f"v: unknown protocol version {doc.get('v')!r}; this server speaks {VERSION}")
        kind = doc.get("type")
        if kind not in REQUEST_TYPES:
            raise ProtocolError(f"type: unknown request type {kind!r}; known: {', '.join(REQUEST_TYPES)}")
        seq = _integer(doc, "seq", 0, MAX_SEQ)
        if kind == "stats":
            return StatsRequest(seq)
        allowed = {"v", "type", "seq", "client", "t", "sent", "goal", "robot", "target", "obstacles"}
        unknown = sorted(set(doc) - allowed)
        if unknown:
            raise ProtocolError(f"unknown field {unknown[0]!r}")
        client = doc.get("client")
        if not isinstance(client, str) or not _CLIENT.match(client):
            raise ProtocolError("client: must be 1 to 64 characters of letters, digits, '_', '.' or '-'")
        obstacles = doc.get("obstacles")
        if not isinstance(obstacles, list):
            raise ProtocolError("obstacles: missing, or not a list")
        if len(obstacles) > MAX_OBSTACLES:
            raise ProtocolError(f"obstacles: more than {MAX_OBSTACLES}")
        return PerceptRequest(
            seq=seq, client=client,
            t=_number(doc, "t", "", 1e9), sent=_number(doc, "sent", "", 1e12, 0.0),
            goal=_integer(doc, "goal", 0, MAX_GOALS),
            robot=_body(doc.get("robot"), "robot", radius=False),
            target=_body(doc.get("target"), "target", radius=False),
            obstacles=tuple(_body(o, f"obstacles[{i}]", radius=True) for i, o in enumerate(obstacles)),
        )
    except ProtocolError as err:
        raise ProtocolError(str(err), seq) from None


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number here")


def encode(doc: dict) -> bytes:
    """A datagram for ``doc`` (compact JSON; never NaN)."""
    data = json.dumps(doc, separators=(",", ":"), allow_nan=False).encode("utf-8")
    if len(data) > MAX_DATAGRAM:
        raise ValueError(f"a datagram of {len(data)} bytes is over the {MAX_DATAGRAM}-byte limit")
    return data


def percept_message(req: PerceptRequest) -> dict:
    """The JSON object of a percept request."""
    def body(b: Body, radius: bool) -> dict:
        d = {"x": b.x, "y": b.y, "vx": b.vx, "vy": b.vy}
        if radius:
            d["r"] = b.r
        return d

    return {"v": VERSION, "type": "percept", "seq": req.seq, "client": req.client, "t": req.t,
            "sent": req.sent, "goal": req.goal, "robot": body(req.robot, False),
            "target": body(req.target, False), "obstacles": [body(o, True) for o in req.obstacles]}


def error_message(message: str, seq: int | None, received: float) -> dict:
    return {"v": VERSION, "type": "error", "seq": seq, "error": message[:500], "received": received}

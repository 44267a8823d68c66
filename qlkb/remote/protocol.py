"""The datagrams between the reactive level and the instinctive/cognitive levels (docs/protocol.md).

Every datagram is one UTF-8 JSON object of at most :data:`MAX_DATAGRAM` bytes with a protocol
version ``v`` and a ``type``. This module only encodes and checks them, in both directions:

* :func:`parse_request` turns bytes into a checked :class:`HelloRequest`,
  :class:`PerceptRequest` or :class:`StatsRequest`, or raises :class:`ProtocolError` naming the
  problem (:class:`NotARequest` for a datagram that is no request at all: it is never answered);
* :func:`parse_reply` does the same for the server's replies, as strictly, for the client;
* :func:`percept_message` and :func:`encode` are the one encoder of a percept (the client's);
* :func:`sign` / :func:`verify` add and check the optional shared-key HMAC of every datagram.

Nothing received is ever turned into Prolog text. JSON is read with a bound on nesting (so
``[[[[…`` cannot exhaust the stack), duplicate keys refused, NaN and Infinity refused, and
booleans never taken for numbers.
"""

from __future__ import annotations

import hashlib
import hmac
import json
import math
import re
from dataclasses import dataclass
from typing import Any

from qlkb.learning.abstraction import ACTIONS
from qlkb.reactive.simulator import ABANDON_OUTCOMES

VERSION = 1
MAX_DATAGRAM = 8192          # bytes, requests and replies
MIN_PADDED = 1024            # bytes: a hello or stats request is at least this long (no amplification)
MAX_NESTING = 128            # arrays and objects in one datagram (a percept of 64 obstacles has 68)
MAX_OBSTACLES = 64
MAX_COORD = 1000.0           # m: positions beyond this are absurd
MAX_SPEED = 100.0            # m/s
MAX_RADIUS = 10.0            # m
MAX_SEQ = 2**53 - 1
MAX_GOALS = 1000
MAX_TEXT = 500               # characters of a reply's text field
MAX_EVENTS = 16              # cognitive switches in one decision
_CLIENT = re.compile(r"[A-Za-z0-9_.\-]{1,64}\Z")
_HEX32 = re.compile(r"[0-9a-f]{32}\Z")
_MAC_SUFFIX = re.compile(rb',"mac":"([0-9a-f]{64})"\}\Z')
_MAC_DOMAIN = b"qlkb-udp-v1\n"
REQUEST_TYPES = ("hello", "percept", "stats")
REPLY_TYPES = ("welcome", "decision", "stats_reply", "error")
ACTION_NAMES = (*ACTIONS, "stop")
#: A decision's outcome: "" to carry on, or how the agent ends the episode (Command.outcome).
REPLY_OUTCOMES = ("", *ABANDON_OUTCOMES)
#: The fields each message may have (the checks below, and the JSON Schema of qlkb/schemas.py,
#: schemas/protocol.schema.json, are made from this one table); ``body`` is a robot or target,
#: ``obstacle`` an obstacle of a percept.
FIELDS: dict[str, tuple[str, ...]] = {
    "hello": ("v", "type", "seq", "client", "nonce", "pad", "mac"),
    "stats": ("v", "type", "seq", "pad", "mac"),
    "percept": ("v", "type", "seq", "client", "token", "t", "sent", "goal", "robot", "target", "obstacles", "mac"),
    "welcome": ("v", "type", "seq", "client", "nonce", "token", "goals", "mac"),
    "stats_reply": ("v", "type", "seq", "stats", "clients", "mac"),
    "decision": ("v", "type", "seq", "token", "t", "goal", "action", "advance", "cf", "rule", "kb", "mode",
                 "events", "received", "sent", "outcome", "mac"),
    "error": ("v", "type", "seq", "token", "code", "error", "received", "mac"),
    "body": ("x", "y", "vx", "vy"),
    "obstacle": ("x", "y", "vx", "vy", "r"),
}
MAX_KEY_FILE = 4096          # bytes
MIN_KEY = 16                 # bytes of shared key at least


class ProtocolError(ValueError):
    """A datagram that is not valid; ``seq`` and ``token`` are its own if they were readable."""

    def __init__(self, message: str, seq: int | None = None, token: str | None = None):
        super().__init__(message)
        self.seq = seq
        self.token = token


class NotARequest(ProtocolError):
    """A datagram that is not a request at all (not a JSON object with a request type): a
    server never answers one, so that two servers, or a server and itself, cannot loop."""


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
    """What the reactive level sends each tick (``client`` is optional: then empty)."""

    seq: int
    token: str
    t: float
    sent: float
    goal: int
    robot: Body
    target: Body
    obstacles: tuple[Body, ...]
    client: str = ""


@dataclass(frozen=True)
class HelloRequest:
    """The handshake: a run names itself and a nonce; the server answers with a token."""

    seq: int
    client: str
    nonce: str


@dataclass(frozen=True)
class StatsRequest:
    seq: int


@dataclass(frozen=True)
class Welcome:
    seq: int
    client: str
    nonce: str
    token: str
    goals: int


@dataclass(frozen=True)
class Decision:
    seq: int
    token: str
    t: float
    goal: int
    action: str
    advance: bool
    cf: float
    rule: str
    kb: str
    mode: str
    events: tuple[tuple[str, str], ...]
    received: float
    sent: float
    outcome: str = ""


@dataclass(frozen=True)
class StatsReply:
    seq: int
    stats: dict[str, int]
    clients: int


@dataclass(frozen=True)
class ErrorReply:
    seq: int | None
    token: str | None
    code: str
    error: str


Request = HelloRequest | PerceptRequest | StatsRequest
Reply = Welcome | Decision | StatsReply | ErrorReply


# -- reading JSON --------------------------------------------------------------------------------
def _pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    doc: dict[str, Any] = {}
    for key, value in pairs:
        if key in doc:
            raise ValueError(f"duplicate key {key!r}")
        doc[key] = value
    return doc


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number here")


def load_object(data: bytes, error: type[ProtocolError] = ProtocolError) -> dict[str, Any]:
    """The JSON object of a datagram, or ``error`` naming why it is not one."""
    if len(data) > MAX_DATAGRAM:
        raise error(f"datagram of more than {MAX_DATAGRAM} bytes")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise error("not UTF-8") from None
    if text.count("[") + text.count("{") > MAX_NESTING:  # bounds the depth before the parser recurses
        raise error(f"more than {MAX_NESTING} arrays and objects")
    try:
        doc = json.loads(text, object_pairs_hook=_pairs, parse_constant=_no_constant)
    except RecursionError:
        raise error("nested too deeply") from None
    except ValueError as err:
        raise error(f"not JSON ({err})") from None
    if not isinstance(doc, dict):
        raise error(f"not a JSON object but {type(doc).__name__}")
    return doc


def _is_int(value: Any) -> bool:
    return type(value) is int  # not bool, not 1.0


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
    if not _is_int(value):
        raise ProtocolError(f"{key}: must be an integer, got {type(value).__name__}")
    if not lo <= value <= hi:
        raise ProtocolError(f"{key}: must be in [{lo}, {hi}], got {value}")
    return value


def _text(doc: dict, key: str, pattern: re.Pattern | None = None, what: str = "", limit: int = MAX_TEXT) -> str:
    value = doc.get(key)
    if not isinstance(value, str):
        raise ProtocolError(f"{key}: missing, or not a string")
    if pattern is not None and not pattern.match(value):
        raise ProtocolError(f"{key}: must be {what}")
    if len(value) > limit:
        raise ProtocolError(f"{key}: longer than {limit} characters")
    return value


def _only(doc: dict, allowed: set[str], where: str = "") -> None:
    unknown = sorted(set(doc) - allowed)
    if unknown:
        raise ProtocolError(f"{where}unknown field {unknown[0][:40]!r}")


def _body(raw: Any, where: str, radius: bool) -> Body:
    if not isinstance(raw, dict):
        raise ProtocolError(f"{where}: must be an object, got {type(raw).__name__}")
    _only(raw, set(FIELDS["obstacle" if radius else "body"]), f"{where}: ")
    w = f"{where}."
    return Body(
        _number(raw, "x", w, MAX_COORD), _number(raw, "y", w, MAX_COORD),
        _number(raw, "vx", w, MAX_SPEED, 0.0), _number(raw, "vy", w, MAX_SPEED, 0.0),
        _number(raw, "r", w, MAX_RADIUS, None, positive=True) if radius else 0.0,
    )


def _version(doc: dict) -> None:
    v = doc.get("v")
    if not (_is_int(v) and v == VERSION):
        raise ProtocolError(f"v: unknown protocol version {v!r}; this end speaks {VERSION}")


_CLIENT_RULE = "1 to 64 characters of letters, digits, '_', '.' or '-'"
_TOKEN_RULE = "32 lowercase hexadecimal digits"


# -- requests (client -> server) ------------------------------------------------------------------
def parse_request(data: bytes) -> Request:
    """A checked request from a datagram; :class:`NotARequest` if it is none (never answered),
    :class:`ProtocolError` naming what is wrong with a request."""
    doc = load_object(data, NotARequest)
    kind = doc.get("type")
    if not isinstance(kind, str) or kind not in REQUEST_TYPES:
        raise NotARequest(f"type: {str(kind)[:40]!r} is not a request type ({', '.join(REQUEST_TYPES)})")
    seq = doc.get("seq") if _is_int(doc.get("seq")) and 0 <= doc["seq"] <= MAX_SEQ else None
    token = doc.get("token") if isinstance(doc.get("token"), str) and _HEX32.match(doc["token"]) else None
    try:
        _version(doc)
        seq = _integer(doc, "seq", 0, MAX_SEQ)
        if "mac" in doc and not isinstance(doc["mac"], str):
            raise ProtocolError("mac: must be a string")
        if kind == "stats":
            _only(doc, set(FIELDS["stats"]))
            _padded(doc, data, "stats")
            return StatsRequest(seq)
        if kind == "hello":
            _only(doc, set(FIELDS["hello"]))
            _padded(doc, data, "hello")
            return HelloRequest(seq, _text(doc, "client", _CLIENT, _CLIENT_RULE),
                                _text(doc, "nonce", _HEX32, _TOKEN_RULE))
        _only(doc, set(FIELDS["percept"]))
        tok = _text(doc, "token", _HEX32, _TOKEN_RULE + " (from the server's welcome)")
        client = _text(doc, "client", _CLIENT, _CLIENT_RULE) if "client" in doc else ""
        obstacles = doc.get("obstacles")
        if not isinstance(obstacles, list):
            raise ProtocolError("obstacles: missing, or not a list")
        if len(obstacles) > MAX_OBSTACLES:
            raise ProtocolError(f"obstacles: more than {MAX_OBSTACLES}")
        return PerceptRequest(
            seq=seq, token=tok,
            t=_number(doc, "t", "", 1e9), sent=_number(doc, "sent", "", 1e12, 0.0),
            goal=_integer(doc, "goal", 0, MAX_GOALS),
            robot=_body(doc.get("robot"), "robot", radius=False),
            target=_body(doc.get("target"), "target", radius=False),
            obstacles=tuple(_body(o, f"obstacles[{i}]", radius=True) for i, o in enumerate(obstacles)),
            client=client,
        )
    except ProtocolError as err:
        raise ProtocolError(str(err), seq, token) from None


def _padded(doc: dict, data: bytes, kind: str) -> None:
    if "pad" in doc and not isinstance(doc["pad"], str):
        raise ProtocolError("pad: must be a string")
    if len(data) < MIN_PADDED:
        raise ProtocolError(f"{kind}: pad the request to at least {MIN_PADDED} bytes (a 'pad' string)")


def _body_doc(b: Body, radius: bool) -> dict:
    d = {"x": b.x, "y": b.y, "vx": b.vx, "vy": b.vy}
    if radius:
        d["r"] = b.r
    return d


def percept_message(req: PerceptRequest) -> dict:
    """The JSON object of a percept request: the one encoder of a percept (the client uses it)."""
    doc = {"v": VERSION, "type": "percept", "seq": req.seq}
    if req.client:
        doc["client"] = req.client
    doc.update({"token": req.token, "t": req.t, "sent": req.sent, "goal": req.goal,
                "robot": _body_doc(req.robot, False), "target": _body_doc(req.target, False),
                "obstacles": [_body_doc(o, True) for o in req.obstacles]})
    return doc


def padded(doc: dict) -> dict:
    """``doc`` with a ``pad`` string that makes its datagram :data:`MIN_PADDED` bytes or more
    (room is left for a MAC)."""
    size = len(encode(doc)) + len(',"pad":""')
    return {**doc, "pad": " " * max(0, MIN_PADDED - size)}


def hello_message(seq: int, client: str, nonce: str) -> dict:
    return padded({"v": VERSION, "type": "hello", "seq": seq, "client": client, "nonce": nonce})


def stats_message(seq: int) -> dict:
    return padded({"v": VERSION, "type": "stats", "seq": seq})


# -- replies (server -> client) -------------------------------------------------------------------
def parse_reply(data: bytes) -> Reply:
    """A checked reply from a datagram, or ProtocolError naming what is wrong (the client's
    check, as strict as the server's :func:`parse_request`)."""
    doc = load_object(data)
    seq = doc.get("seq") if _is_int(doc.get("seq")) and 0 <= doc["seq"] <= MAX_SEQ else None
    token = doc.get("token") if isinstance(doc.get("token"), str) and _HEX32.match(doc["token"]) else None
    try:
        return _reply(doc)
    except ProtocolError as err:
        raise ProtocolError(str(err), seq, token) from None


def _reply(doc: dict) -> Reply:
    kind = doc.get("type")
    if not isinstance(kind, str) or kind not in REPLY_TYPES:
        raise ProtocolError(f"type: {str(kind)[:40]!r} is not a reply type ({', '.join(REPLY_TYPES)})")
    _version(doc)
    if "mac" in doc and not isinstance(doc["mac"], str):
        raise ProtocolError("mac: must be a string")
    if kind == "error":
        _only(doc, set(FIELDS["error"]))
        seq = doc.get("seq")
        if seq is not None and not (_is_int(seq) and 0 <= seq <= MAX_SEQ):
            raise ProtocolError("seq: must be an integer or null")
        token = _text(doc, "token", _HEX32, _TOKEN_RULE) if doc.get("token") is not None else None
        return ErrorReply(seq, token, _text(doc, "code", limit=40), _text(doc, "error"))
    seq = _integer(doc, "seq", 0, MAX_SEQ)
    if kind == "welcome":
        _only(doc, set(FIELDS["welcome"]))
        return Welcome(seq, _text(doc, "client", _CLIENT, _CLIENT_RULE), _text(doc, "nonce", _HEX32, _TOKEN_RULE),
                       _text(doc, "token", _HEX32, _TOKEN_RULE), _integer(doc, "goals", 1, MAX_GOALS))
    if kind == "stats_reply":
        _only(doc, set(FIELDS["stats_reply"]))
        stats = doc.get("stats")
        if not isinstance(stats, dict) or not all(_is_int(v) and v >= 0 for v in stats.values()):
            raise ProtocolError("stats: must be an object of counts")
        return StatsReply(seq, dict(stats), _integer(doc, "clients", 0, 2**31))
    _only(doc, set(FIELDS["decision"]))
    action = doc.get("action")
    if action not in ACTION_NAMES:
        raise ProtocolError(f"action: must be one of {', '.join(ACTION_NAMES)}, got {str(action)[:40]!r}")
    if not isinstance(doc.get("advance"), bool):
        raise ProtocolError("advance: missing, or not true/false")
    events = doc.get("events")
    if not isinstance(events, list) or len(events) > MAX_EVENTS or not all(
            isinstance(e, list) and len(e) == 2 and all(isinstance(s, str) and len(s) <= MAX_TEXT for s in e)
            for e in events):
        raise ProtocolError(f"events: must be a list of at most {MAX_EVENTS} [meta_rule, what] pairs of strings")
    outcome = doc.get("outcome", "")
    if outcome not in REPLY_OUTCOMES:
        raise ProtocolError(f"outcome: must be one of {', '.join(map(repr, REPLY_OUTCOMES))}, got {str(outcome)[:40]!r}")
    if outcome and not events:
        raise ProtocolError(f"outcome {outcome}: the reason must be given as an event")
    return Decision(
        seq=seq, token=_text(doc, "token", _HEX32, _TOKEN_RULE), t=_number(doc, "t", "", 1e9),
        goal=_integer(doc, "goal", 0, MAX_GOALS), action=action, advance=doc["advance"],
        cf=_number(doc, "cf", "", 1.0), rule=_text(doc, "rule"), kb=_text(doc, "kb"), mode=_text(doc, "mode"),
        events=tuple((m, w) for m, w in events),
        received=_number(doc, "received", "", 1e12), sent=_number(doc, "sent", "", 1e12), outcome=outcome,
    )


def decision_message(d: Decision) -> dict:
    return {"v": VERSION, "type": "decision", "seq": d.seq, "token": d.token, "t": d.t, "goal": d.goal,
            "action": d.action, "advance": d.advance, "cf": d.cf, "rule": d.rule, "kb": d.kb, "mode": d.mode,
            "events": [[m, w] for m, w in d.events], "received": d.received, "sent": d.sent, "outcome": d.outcome}


def error_message(message: str, seq: int | None, token: str | None = None, code: str = "bad_request") -> dict:
    doc: dict[str, Any] = {"v": VERSION, "type": "error", "seq": seq}
    if token is not None:
        doc["token"] = token
    doc.update({"code": code, "error": message[:MAX_TEXT]})
    return doc


# -- bytes, and the optional shared-key HMAC -------------------------------------------------------
def encode(doc: dict, key: bytes | None = None) -> bytes:
    """A datagram for ``doc`` (compact JSON; never NaN), signed with ``key`` if given."""
    data = json.dumps(doc, separators=(",", ":"), allow_nan=False).encode("utf-8")
    if key is not None:
        data = sign(data, key)
    if len(data) > MAX_DATAGRAM:
        raise ValueError(f"a datagram of {len(data)} bytes is over the {MAX_DATAGRAM}-byte limit")
    return data


def _mac(prefix: bytes, key: bytes) -> bytes:
    return hmac.new(key, _MAC_DOMAIN + prefix, hashlib.sha256).hexdigest().encode("ascii")


def sign(data: bytes, key: bytes) -> bytes:
    """``data`` (a compact JSON object) with a last field ``"mac"``: HMAC-SHA256 under ``key`` of
    every byte before ``,"mac":"``."""
    if not data.endswith(b"}") or data == b"{}":
        raise ValueError("only a non-empty JSON object can be signed")
    prefix = data[:-1]
    return prefix + b',"mac":"' + _mac(prefix, key) + b'"}'


def verify(data: bytes, key: bytes) -> bool:
    """Whether ``data`` ends with a valid ``"mac"`` under ``key`` (constant-time compare)."""
    match = _MAC_SUFFIX.search(data)
    if match is None:
        return False
    return hmac.compare_digest(match.group(1), _mac(data[:match.start()], key))


def read_key_file(path: str) -> bytes:
    """The shared key in ``path`` (its bytes, surrounding whitespace stripped), or ValueError
    naming the problem: not a regular file, unreadable, shorter than :data:`MIN_KEY` bytes."""
    import os
    import stat

    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as err:
        raise ValueError(f"{path}: cannot read the key file ({err.strerror})") from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise ValueError(f"{path}: the key file is not a regular file")
        raw = os.read(fd, MAX_KEY_FILE + 1)
    finally:
        os.close(fd)
    if len(raw) > MAX_KEY_FILE:
        raise ValueError(f"{path}: the key file is over {MAX_KEY_FILE} bytes")
    key = raw.strip()
    if len(key) < MIN_KEY:
        raise ValueError(f"{path}: the key is {len(key)} bytes; give at least {MIN_KEY} (e.g. 32 random hex digits)")
    return key

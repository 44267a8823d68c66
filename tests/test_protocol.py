"""The datagrams of docs/protocol.md, checked without a server: parse_request and parse_reply
(booleans are not numbers, exact limits, duplicate keys, nesting), the one percept encoder, the
HMAC, and the key file."""

import json
import os

import pytest
from hypothesis import given, settings, strategies as st

from qlkb.remote import protocol as pr
from qlkb.remote.protocol import (
    MAX_OBSTACLES,
    MIN_PADDED,
    Body,
    Decision,
    ErrorReply,
    NotARequest,
    PerceptRequest,
    ProtocolError,
    encode,
    parse_reply,
    parse_request,
    percept_message,
    read_key_file,
    sign,
    verify,
)

TOKEN = "0123456789abcdef" * 2


def percept(**over):
    doc = {"v": 1, "type": "percept", "seq": 3, "token": TOKEN, "t": 0.3, "goal": 0,
           "robot": {"x": 1.0, "y": 2.0}, "target": {"x": 5.0, "y": 2.0},
           "obstacles": [{"x": 1.4, "y": 2.1, "r": 0.09}]}
    doc.update(over)
    return doc


def raw(doc):
    return json.dumps(doc).encode()


def refused(data, needle, kind=ProtocolError):
    with pytest.raises(kind) as info:
        parse_request(data if isinstance(data, bytes) else raw(data))
    assert needle in str(info.value), str(info.value)
    return info.value


def test_a_valid_percept_is_read_exactly():
    req = parse_request(raw(percept(obstacles=[{"x": 1.4, "y": 2.1, "r": 0.2, "vx": 0.1, "vy": -0.3}])))
    assert req == PerceptRequest(seq=3, token=TOKEN, t=0.3, sent=0.0, goal=0, robot=Body(1.0, 2.0),
                                 target=Body(5.0, 2.0), obstacles=(Body(1.4, 2.1, 0.1, -0.3, 0.2),))


@pytest.mark.parametrize("where", ["v", "seq", "goal", "t", "robot.x", "target.y", "obstacles.r", "obstacles.vx"])
@pytest.mark.parametrize("value", [True, False])
def test_booleans_are_not_numbers(where, value):
    doc = percept()
    if "." in where:
        part, key = where.split(".")
        if part == "obstacles":
            doc["obstacles"] = [{**doc["obstacles"][0], key: value}]
        else:
            doc[part] = {**doc[part], key: value}
    else:
        doc[where] = value
    refused(doc, "v: unknown protocol version" if where == "v" else where.replace("obstacles", "obstacles[0]"))


@pytest.mark.parametrize("field", ["v", "seq", "goal"])
def test_a_float_is_not_an_integer(field):
    refused(percept(**{field: 1.0}), field)


def test_exactly_64_obstacles_are_accepted_and_65_refused():
    ob = {"x": 3.0, "y": 2.0, "r": 0.09}
    assert len(parse_request(raw(percept(obstacles=[ob] * MAX_OBSTACLES))).obstacles) == 64
    refused(percept(obstacles=[ob] * (MAX_OBSTACLES + 1)), "more than 64")


@pytest.mark.parametrize("r", [0, 0.0, -0.09])
def test_an_obstacle_radius_of_zero_or_less_is_refused(r):
    refused(percept(obstacles=[{"x": 3.0, "y": 2.0, "r": r}]), "obstacles[0].r: must be > 0")


def test_limits_are_inclusive_at_the_documented_bounds():
    req = parse_request(raw(percept(seq=2**53 - 1, goal=1000, robot={"x": 1000.0, "y": -1000.0, "vx": 100.0},
                                    obstacles=[{"x": 0, "y": 0, "r": 10.0}])))
    assert req.seq == 2**53 - 1 and req.robot.x == 1000.0 and req.obstacles[0].r == 10.0
    refused(percept(seq=2**53), "seq: must be in")
    refused(percept(goal=1001), "goal: must be in")
    refused(percept(robot={"x": 1000.001, "y": 0}), "robot.x")
    refused(percept(robot={"x": 1, "y": 0, "vy": 100.5}), "robot.vy")
    refused(percept(obstacles=[{"x": 0, "y": 0, "r": 10.01}]), "obstacles[0].r")


@pytest.mark.parametrize("data", [
    b'{"v":1,"type":"percept","type":"stats","seq":1}',
    b'{"v":1,"v":1,"type":"percept","seq":1}',
    raw(percept())[:-1] + b',"seq":99}',
    raw(percept()).replace(b'"x": 1.0', b'"x": 1.0, "x": 9.0', 1),
])
def test_duplicate_keys_are_refused(data):
    refused(data, "duplicate key", NotARequest)


@pytest.mark.parametrize("data", [b"[" * 1000, b'{"a":' * 1000, b'{"v":1,"type":"percept","x":' + b"[" * 5000,
                                  b"[" * 4000 + b"]" * 4000])
def test_deep_nesting_is_refused_without_exhausting_the_stack(data):
    refused(data, "arrays and objects", NotARequest)


@pytest.mark.parametrize("doc", [
    {"v": 1, "type": "error", "seq": 1, "code": "bad_request", "error": "x"},
    {"v": 1, "type": "decision", "seq": 1, "action": "east"},
    {"v": 1, "type": "welcome", "seq": 1},
    {"v": 1, "type": "stats_reply", "seq": 1, "stats": {}},
    {"v": 1, "type": "dance", "seq": 1}, {"v": 1, "seq": 1}, [1], 42, "percept",
])
def test_anything_but_a_request_type_is_not_a_request(doc):
    refused(raw(doc), "", NotARequest)


@pytest.mark.parametrize("data", [b"", b"hello", b"\xff\xfe", b"NaN", b'{"v":1,"type":"percept","t":NaN}'])
def test_bytes_that_are_not_a_json_object_are_not_a_request(data):
    refused(data, "", NotARequest)


def test_stats_and_hello_must_be_padded_and_take_no_unknown_field():
    assert parse_request(encode(pr.stats_message(7))) == pr.StatsRequest(7)
    refused({"v": 1, "type": "stats", "seq": 7}, f"at least {MIN_PADDED} bytes")
    refused({**pr.stats_message(7), "clients": "all"}, "unknown field 'clients'")
    refused({**pr.stats_message(7), "pad": 5}, "pad: must be a string")
    hello = pr.hello_message(1, "run-1", TOKEN)
    assert len(encode(hello)) >= MIN_PADDED
    assert parse_request(encode(hello)) == pr.HelloRequest(1, "run-1", TOKEN)
    bare = {k: v for k, v in hello.items() if k != "pad"}
    refused(encode(pr.padded({**bare, "nonce": "xyz"})), "nonce: must be 32 lowercase")
    refused(encode(pr.padded({**bare, "client": "bad name!"})), "client: must be")
    refused(encode(pr.padded({**bare, "token": TOKEN})), "unknown field 'token'")


def test_a_percept_needs_a_token_from_a_welcome():
    err = refused({k: v for k, v in percept().items() if k != "token"}, "token: missing")
    assert err.seq == 3 and err.token is None
    err = refused(percept(token="A" * 32), "token: must be 32 lowercase")
    err = refused(percept(obstacles="none"), "obstacles: missing, or not a list")
    assert err.seq == 3 and err.token == TOKEN  # what a reply may echo


bodies = st.builds(Body, st.floats(-1000, 1000), st.floats(-1000, 1000), st.floats(-100, 100), st.floats(-100, 100))
obstacles = st.builds(Body, st.floats(-1000, 1000), st.floats(-1000, 1000), st.floats(-100, 100), st.floats(-100, 100),
                      st.floats(1e-6, 10))
requests = st.builds(PerceptRequest, seq=st.integers(0, 2**53 - 1), token=st.just(TOKEN), t=st.floats(-1e9, 1e9),
                     sent=st.floats(0, 1e12), goal=st.integers(0, 1000), robot=bodies, target=bodies,
                     obstacles=st.lists(obstacles, max_size=MAX_OBSTACLES).map(tuple),
                     client=st.sampled_from(["", "run-1", "robot_7"]))


@settings(max_examples=200, deadline=None)
@given(req=requests)
def test_the_one_percept_encoder_round_trips_through_the_parser(req):
    """The client's datagram (percept_message + encode) is exactly what the server reads back."""
    data = encode(percept_message(req))
    assert len(data) <= pr.MAX_DATAGRAM
    assert parse_request(data) == req


json_values = st.recursive(
    st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=10),
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=8), kids, max_size=4), max_leaves=20)


@settings(max_examples=150, deadline=None)
@given(data=st.one_of(
    st.binary(max_size=400),
    json_values.map(lambda v: json.dumps(v).encode()),
    st.dictionaries(st.sampled_from(["v", "type", "seq", "token", "t", "goal", "robot", "target", "obstacles",
                                     "client", "nonce", "pad", "mac", "sent"]), json_values, max_size=10)
    .map(lambda d: json.dumps({"v": 1, "type": "percept", **d}).encode()),
    st.integers(1, 20000).map(lambda n: b"[" * n),
))
def test_fuzzed_bytes_are_a_request_or_a_protocol_error_and_the_json_parser_sees_only_bounded_input(data):
    """No exception but ProtocolError, and the work is bounded by construction (not by a clock): the
    JSON parser is only ever given at most 8192 bytes with at most 128 arrays and objects."""
    seen = []
    real = pr.json.loads

    def loads(text, **kw):
        seen.append(text)
        return real(text, **kw)

    pr.json.loads = loads
    try:
        for parse in (parse_request, parse_reply):
            try:
                parse(data)
            except ProtocolError:
                pass
    finally:
        pr.json.loads = real
    for text in seen:
        assert len(text.encode("utf-8", "surrogatepass")) <= pr.MAX_DATAGRAM
        assert text.count("[") + text.count("{") <= pr.MAX_NESTING


# -- replies --------------------------------------------------------------------------------------
def decision(**over):
    doc = {"v": 1, "type": "decision", "seq": 3, "token": TOKEN, "t": 0.3, "goal": 0, "action": "east",
           "advance": False, "cf": 0.7, "rule": "rule_3", "kb": "goto", "mode": "go", "events": [],
           "received": 1.0, "sent": 1.5}
    doc.update(over)
    return doc


def test_a_valid_decision_is_read_exactly():
    d = parse_reply(raw(decision(events=[["surrounded", "a -> b"]])))
    assert d == Decision(3, TOKEN, 0.3, 0, "east", False, 0.7, "rule_3", "goto", "go", (("surrounded", "a -> b"),),
                         1.0, 1.5)
    assert parse_reply(encode(pr.decision_message(d))) == d


@pytest.mark.parametrize("over, needle", [
    ({"action": None}, "action"), ({"action": "fly"}, "action: must be one of"), ({"cf": "abc"}, "cf: must be a number"),
    ({"cf": True}, "cf: must be a number"), ({"cf": 1.5}, "cf"), ({"advance": "yes"}, "advance"),
    ({"advance": 1}, "advance"), ({"events": [["a"]]}, "events"), ({"events": [["a", 1]]}, "events"),
    ({"events": "none"}, "events"), ({"rule": 5}, "rule"), ({"extra": 1}, "unknown field 'extra'"),
    ({"token": None}, "token"), ({"v": True}, "v:"), ({"seq": 3.0}, "seq"), ({"goal": -1}, "goal"),
    ({"outcome": "success"}, "outcome: must be one of"), ({"outcome": 1}, "outcome: must be one of"),
    ({"outcome": "gave_up"}, "the reason must be given as an event"),
])
def test_a_malformed_decision_is_refused_naming_the_field(over, needle):
    doc = decision(**over)
    if over.get("action", "") is None:
        del doc["action"]
    with pytest.raises(ProtocolError) as info:
        parse_reply(raw(doc))
    assert needle in str(info.value)
    if "seq" not in over:
        assert info.value.seq == 3  # so the client can tell it is this tick's reply
    if "token" not in over:
        assert info.value.token == TOKEN


def test_a_decision_carries_the_agents_honest_outcome_with_its_reason():
    d = parse_reply(raw(decision(outcome="unreachable", events=[["unreachable_goal", "inside the band"]])))
    assert d.outcome == "unreachable" and d.events == (("unreachable_goal", "inside the band"),)
    assert parse_reply(encode(pr.decision_message(d))) == d
    assert parse_reply(raw(decision())).outcome == ""  # optional: a reply without it carries on


def test_an_error_reply_and_a_welcome_are_read():
    e = parse_reply(raw({"v": 1, "type": "error", "seq": None, "code": "bad_request", "error": "x: missing"}))
    assert e == ErrorReply(None, None, "bad_request", "x: missing")
    w = parse_reply(raw({"v": 1, "type": "welcome", "seq": 1, "client": "run-1", "nonce": TOKEN, "token": TOKEN,
                         "goals": 2}))
    assert w.token == TOKEN and w.goals == 2
    with pytest.raises(ProtocolError, match="not a reply type"):
        parse_reply(raw(percept()))


# -- HMAC and key file --------------------------------------------------------------------------------
KEY = b"k" * 32


def test_a_signed_datagram_verifies_and_any_change_breaks_it():
    data = encode(percept(), KEY)
    assert data.endswith(b'"}') and b',"mac":"' in data
    assert verify(data, KEY) and not verify(data, b"j" * 32)
    assert parse_request(data).seq == 3  # still one JSON object
    for i in range(0, len(data) - 70, 7):
        flipped = data[:i] + bytes([data[i] ^ 1]) + data[i + 1:]
        assert not verify(flipped, KEY)
    assert not verify(encode(percept()), KEY)  # unsigned
    assert not verify(sign(b'{"a":1}', KEY)[:-3] + b'x"}', KEY)


def test_verify_compares_in_constant_time(monkeypatch):
    calls = []
    real = pr.hmac.compare_digest
    monkeypatch.setattr(pr.hmac, "compare_digest", lambda a, b: calls.append(1) or real(a, b))
    assert verify(encode(percept(), KEY), KEY) and calls == [1]


def test_the_key_file_must_be_a_regular_file_with_a_long_enough_key(tmp_path):
    good = tmp_path / "key"
    good.write_bytes(b"0123456789abcdef0123456789abcdef\n")
    assert read_key_file(str(good)) == b"0123456789abcdef0123456789abcdef"
    short = tmp_path / "short"
    short.write_bytes(b"secret\n")
    with pytest.raises(ValueError, match="short: the key is 6 bytes; give at least 16"):
        read_key_file(str(short))
    with pytest.raises(ValueError, match="cannot read the key file"):
        read_key_file(str(tmp_path / "missing"))
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="not a regular file"):
        read_key_file(str(fifo))

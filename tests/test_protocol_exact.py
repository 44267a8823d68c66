"""Exact values and both sides of every boundary of qlkb/remote/protocol.py, without a server:
the seq and token an error echoes at the ends of their ranges, the padding's exact size, the
limits of replies and of the key file.

Written to kill the mutants `make mutate` found alive in protocol.py (docs/testing.md); each
expected value follows from docs/protocol.md and the constants it names, not from running the code.
"""

import json

import pytest

from qlkb.remote import protocol as pr
from qlkb.remote.protocol import (
    MAX_KEY_FILE,
    MAX_SEQ,
    MIN_KEY,
    MIN_PADDED,
    ErrorReply,
    ProtocolError,
    StatsReply,
    encode,
    parse_reply,
    parse_request,
    read_key_file,
)

from .test_protocol import TOKEN, decision, percept, raw


def _percept(**over):
    """test_protocol's valid percept with ``over`` applied, as datagram bytes."""
    return raw(percept(**over))


def _decision(**over):
    """test_protocol's valid decision with ``over`` applied, as datagram bytes."""
    return raw(decision(**over))


def _error(parse, data):
    with pytest.raises(ProtocolError) as info:
        parse(data)
    return info.value


# -- the seq an error echoes: [0, MAX_SEQ], inclusive at both ends ---------------------------------
@pytest.mark.parametrize("seq", [0, MAX_SEQ])
def test_a_bad_request_echoes_its_seq_at_both_ends_of_the_range(seq):
    err = _error(parse_request, _percept(seq=seq, goal=-1))
    assert (str(err), err.seq, err.token) == ("goal: must be in [0, 1000], got -1", seq, TOKEN)


@pytest.mark.parametrize("seq", [0, MAX_SEQ])
def test_a_request_of_another_version_still_echoes_its_seq_at_both_ends_of_the_range(seq):
    # the version is checked before the seq is read as a field: the echo comes from the first look
    err = _error(parse_request, _percept(seq=seq, v=2))
    assert (err.seq, err.token) == (seq, TOKEN) and str(err).startswith("v: unknown protocol version 2")
    err = _error(parse_request, _percept(seq=-1, v=2))
    assert err.seq is None


@pytest.mark.parametrize("seq", [-1, MAX_SEQ + 1, 2.0, True])
def test_a_bad_request_with_a_seq_out_of_range_echoes_none(seq):
    err = _error(parse_request, _percept(seq=seq))
    assert err.seq is None and err.token == TOKEN and str(err).startswith("seq: must be")


@pytest.mark.parametrize("seq", [0, MAX_SEQ])
def test_a_bad_reply_echoes_its_seq_at_both_ends_of_the_range(seq):
    err = _error(parse_reply, _decision(seq=seq, cf=1.5))
    assert (str(err), err.seq, err.token) == ("cf: 1.5 is beyond the limit of 1", seq, TOKEN)
    err = _error(parse_reply, _decision(seq=MAX_SEQ + 1, cf=1.5))
    assert err.seq is None and str(err).startswith("seq: must be in")


@pytest.mark.parametrize("seq", [0, MAX_SEQ, None])
def test_an_error_reply_takes_a_seq_at_both_ends_of_the_range_or_null(seq):
    doc = {"v": 1, "type": "error", "seq": seq, "code": "bad_request", "error": "x"}
    assert parse_reply(json.dumps(doc).encode()) == ErrorReply(seq, None, "bad_request", "x")


@pytest.mark.parametrize("seq", [-1, MAX_SEQ + 1, 1.0])
def test_an_error_reply_refuses_a_seq_out_of_range(seq):
    doc = {"v": 1, "type": "error", "seq": seq, "code": "bad_request", "error": "x"}
    assert str(_error(parse_reply, json.dumps(doc).encode())) == "seq: must be an integer or null"


# -- padding: hello and stats are exactly MIN_PADDED bytes, unsigned --------------------------------
def test_padding_makes_a_hello_and_a_stats_request_exactly_min_padded_bytes():
    assert len(encode(pr.stats_message(7))) == MIN_PADDED
    assert len(encode(pr.hello_message(1, "run-1", TOKEN))) == MIN_PADDED
    # 1023 bytes is refused, 1024 taken: the limit is inclusive
    short = {"v": 1, "type": "stats", "seq": 7, "pad": " " * (MIN_PADDED - 1 - len(encode(
        {"v": 1, "type": "stats", "seq": 7, "pad": ""})))}
    assert len(encode(short)) == MIN_PADDED - 1
    assert "pad the request to at least 1024 bytes" in str(_error(parse_request, encode(short)))
    assert parse_request(encode({**short, "pad": short["pad"] + " "})) == pr.StatsRequest(7)


def test_a_document_already_long_enough_gets_an_empty_pad():
    doc = {"v": 1, "type": "stats", "seq": 7, "note": "x" * MIN_PADDED}
    assert pr.padded(doc) == {**doc, "pad": ""}


# -- replies' limits ---------------------------------------------------------------------------------
def test_a_stats_reply_counts_up_to_two_to_the_31_clients():
    doc = {"v": 1, "type": "stats_reply", "seq": 1, "stats": {"decisions": 5, "errors": 0}, "clients": 2**31}
    assert parse_reply(json.dumps(doc).encode()) == StatsReply(1, {"decisions": 5, "errors": 0}, 2**31)
    doc["clients"] = 2**31 + 1
    assert "clients: must be in [0, 2147483648]" in str(_error(parse_reply, json.dumps(doc).encode()))


# -- the key file: at least MIN_KEY bytes of key, at most MAX_KEY_FILE bytes of file ------------------
def test_a_key_of_exactly_min_key_bytes_is_taken_and_one_less_refused(tmp_path):
    f = tmp_path / "key"
    f.write_bytes(b"k" * MIN_KEY)
    assert read_key_file(str(f)) == b"k" * MIN_KEY
    f.write_bytes(b"k" * (MIN_KEY - 1) + b"\n")
    with pytest.raises(ValueError, match=f"the key is {MIN_KEY - 1} bytes; give at least {MIN_KEY}"):
        read_key_file(str(f))


def test_a_key_file_of_exactly_max_key_file_bytes_is_read_whole_and_one_more_refused(tmp_path):
    f = tmp_path / "key"
    key = bytes(range(33, 127)) * 44  # 4136 printable bytes, no whitespace
    assert MAX_KEY_FILE == 4096  # docs/protocol.md's limit
    f.write_bytes(key[:4096])
    assert read_key_file(str(f)) == key[:4096]  # every byte, the last one too
    f.write_bytes(key[:4097])
    with pytest.raises(ValueError, match="key: the key file is over 4096 bytes$"):
        read_key_file(str(f))


def test_a_decisions_event_texts_may_be_max_text_characters_long_not_more():
    ok = ["m", "w" * pr.MAX_TEXT]
    assert parse_reply(_decision(events=[ok])).events == (("m", "w" * pr.MAX_TEXT),)
    assert parse_reply(_decision(events=[["m" * pr.MAX_TEXT, "w"]])).events == (("m" * pr.MAX_TEXT, "w"),)
    for bad in (["m", "w" * (pr.MAX_TEXT + 1)], ["m" * (pr.MAX_TEXT + 1), "w"]):
        assert str(_error(parse_reply, _decision(events=[bad]))).startswith("events: must be a list of at most 16")


def test_a_decision_carries_at_most_max_events_events():
    events = [["m", str(i)] for i in range(pr.MAX_EVENTS)]
    assert len(parse_reply(_decision(events=events)).events) == 16
    assert "events: must be a list of at most 16" in str(_error(parse_reply, _decision(events=events + [["m", "x"]])))


def test_text_fields_may_be_max_text_characters_long_not_more():
    assert parse_reply(_decision(rule="r" * pr.MAX_TEXT)).rule == "r" * pr.MAX_TEXT
    assert str(_error(parse_reply, _decision(rule="r" * (pr.MAX_TEXT + 1)))) == "rule: longer than 500 characters"
    doc = {"v": 1, "type": "error", "seq": 1, "code": "c" * 40, "error": "x"}
    assert parse_reply(json.dumps(doc).encode()).code == "c" * 40
    doc["code"] = "c" * 41
    assert str(_error(parse_reply, json.dumps(doc).encode())) == "code: longer than 40 characters"


def test_an_error_message_is_cut_to_max_text_characters():
    doc = pr.error_message("e" * 600, 4, TOKEN, code="stale")
    assert doc == {"v": 1, "type": "error", "seq": 4, "token": TOKEN, "code": "stale", "error": "e" * 500}
    assert pr.error_message("x", None) == {"v": 1, "type": "error", "seq": None, "code": "bad_request", "error": "x"}


def test_a_client_name_is_1_to_64_characters():
    hello = lambda name: encode(pr.hello_message(1, name, TOKEN))  # noqa: E731
    assert parse_request(hello("a" * 64)).client == "a" * 64
    assert parse_request(hello("a")).client == "a"
    for bad in ("a" * 65, ""):
        assert str(_error(parse_request, hello(bad))).startswith("client: must be 1 to 64 characters")


def test_an_unknown_field_and_a_bad_type_are_named_by_their_first_40_characters():
    err = _error(parse_request, _percept(**{"z" * 50: 1, "y" * 45: 2}))
    assert str(err) == f"unknown field {'y' * 40!r}"  # the first in sorted order
    err = _error(parse_request, json.dumps({"v": 1, "type": "t" * 50, "seq": 1}).encode())
    assert str(err) == f"type: {'t' * 40!r} is not a request type (hello, percept, stats)"
    err = _error(parse_reply, json.dumps({"v": 1, "type": "t" * 50, "seq": 1}).encode())
    assert str(err) == f"type: {'t' * 40!r} is not a reply type (welcome, decision, stats_reply, error)"
    err = _error(parse_reply, _decision(action="f" * 50))
    assert str(err).endswith(f"got {'f' * 40!r}")
    err = _error(parse_reply, _decision(outcome="o" * 50))
    assert str(err).endswith(f"got {'o' * 40!r}")


# -- sizes: MAX_DATAGRAM bytes and MAX_NESTING arrays and objects, inclusive --------------------------
def test_a_datagram_of_max_datagram_bytes_is_read_and_one_more_refused():
    head = b'{"a":"'
    exact = head + b"x" * (pr.MAX_DATAGRAM - len(head) - 2) + b'"}'
    assert len(exact) == pr.MAX_DATAGRAM and pr.load_object(exact) == {"a": "x" * (pr.MAX_DATAGRAM - 8)}
    over = head + b"x" * (pr.MAX_DATAGRAM - len(head) - 1) + b'"}'
    assert str(_error(pr.load_object, over)) == "datagram of more than 8192 bytes"
    assert len(encode({"a": "x" * (pr.MAX_DATAGRAM - 8)})) == pr.MAX_DATAGRAM
    with pytest.raises(ValueError, match="^a datagram of 8193 bytes is over the 8192-byte limit$"):
        encode({"a": "x" * (pr.MAX_DATAGRAM - 7)})


def test_max_nesting_arrays_and_objects_are_read_and_one_more_refused():
    n = pr.MAX_NESTING - 1  # inside one object
    assert pr.load_object(b'{"a":' + b"[" * n + b"]" * n + b"}")["a"] is not None
    n += 1
    assert str(_error(pr.load_object, b'{"a":' + b"[" * n + b"]" * n + b"}")) == "more than 128 arrays and objects"
    # a percept of 64 obstacles is within the bound
    obs = [{"x": 1.0, "y": 1.0, "r": 0.1}] * pr.MAX_OBSTACLES
    assert len(parse_request(_percept(obstacles=obs)).obstacles) == 64


# -- numbers: the limits of t and sent, and the defaults ---------------------------------------------
def test_percept_time_limits_are_inclusive():
    req = parse_request(_percept(t=-1e9, sent=1e12))
    assert (req.t, req.sent) == (-1e9, 1e12)
    assert str(_error(parse_request, _percept(t=1.0000001e9))) == "t: 1000000100.0 is beyond the limit of 1e+09"
    assert str(_error(parse_request, _percept(sent=-1.0000001e12))).startswith("sent: -1000000100000.0 is beyond")


def test_a_welcome_names_1_to_max_goals_goals():
    doc = {"v": 1, "type": "welcome", "seq": 1, "client": "run-1", "nonce": TOKEN, "token": TOKEN, "goals": 1}
    assert parse_reply(json.dumps(doc).encode()).goals == 1
    doc["goals"] = pr.MAX_GOALS
    assert parse_reply(json.dumps(doc).encode()).goals == 1000
    for bad in (0, pr.MAX_GOALS + 1):
        doc["goals"] = bad
        assert str(_error(parse_reply, json.dumps(doc).encode())) == f"goals: must be in [1, 1000], got {bad}"


def test_a_stats_reply_takes_zero_counts_and_refuses_negative_or_non_integer_ones():
    doc = {"v": 1, "type": "stats_reply", "seq": 1, "stats": {"a": 0}, "clients": 0}
    assert parse_reply(json.dumps(doc).encode()) == StatsReply(1, {"a": 0}, 0)
    for bad in (-1, 1.0, True, "1"):
        doc["stats"] = {"a": 0, "b": bad}
        assert str(_error(parse_reply, json.dumps(doc).encode())) == "stats: must be an object of counts"


# -- the MAC --------------------------------------------------------------------------------------------
def test_only_a_non_empty_json_object_is_signed_and_the_mac_covers_every_byte_before_it():
    key = b"k" * 32
    for bad in (b"{}", b"[1]", b'{"a":1} '):
        with pytest.raises(ValueError, match="^only a non-empty JSON object can be signed$"):
            pr.sign(bad, key)
    signed = pr.sign(b'{"a":1}', key)
    import hashlib
    import hmac
    mac = hmac.new(key, b"qlkb-udp-v1\n" + b'{"a":1', hashlib.sha256).hexdigest()
    assert signed == b'{"a":1,"mac":"' + mac.encode() + b'"}'
    assert pr.verify(signed, key) and not pr.verify(signed + b" ", key)
    assert not pr.verify(b'{"a":2' + signed[6:], key)


def test_a_signed_reply_is_read_and_a_mac_that_is_no_string_refused():
    key = b"k" * 32
    d = parse_reply(encode(json.loads(_decision()), key))
    assert (d.seq, d.action, d.rule) == (3, "east", "rule_3")
    assert str(_error(parse_reply, _decision(mac=5))) == "mac: must be a string"
    assert str(_error(parse_request, _percept(mac=None))) == "mac: must be a string"


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf")])
def test_encode_never_writes_nan_or_infinity(value):
    with pytest.raises(ValueError, match="not JSON compliant"):
        encode({"t": value})


def test_percept_and_decision_times_are_taken_up_to_their_limits_exactly():
    # t within 1e9 s, sent and received within 1e12 s; half a second more is refused
    # (1e9 + 0.5 and 1e12 + 0.5 are exact doubles)
    req = parse_request(_percept(t=1e9, sent=1e12))
    assert (req.t, req.sent) == (1e9, 1e12)
    assert str(_error(parse_request, _percept(t=1e9 + 0.5))) == "t: 1000000000.5 is beyond the limit of 1e+09"
    assert str(_error(parse_request, _percept(sent=1e12 + 0.5))).startswith("sent: 1000000000000.5 is beyond")
    d = parse_reply(_decision(t=-1e9, received=1e12, sent=1e12))
    assert (d.t, d.received, d.sent) == (-1e9, 1e12, 1e12)
    for field, value in (("t", 1e9 + 0.5), ("received", 1e12 + 0.5), ("sent", -1e12 - 0.5)):
        assert str(_error(parse_reply, _decision(**{field: value}))).startswith(f"{field}: {value} is beyond")


def test_a_reply_with_a_negative_seq_or_client_count_is_refused():
    err = _error(parse_reply, _decision(seq=-1))
    assert (str(err), err.seq, err.token) == (f"seq: must be in [0, {MAX_SEQ}], got -1", None, TOKEN)
    doc = {"v": 1, "type": "stats_reply", "seq": 1, "stats": {}, "clients": -1}
    assert str(_error(parse_reply, json.dumps(doc).encode())) == "clients: must be in [0, 2147483648], got -1"
    doc = {"v": 1, "type": "stats_reply", "seq": 1, "stats": [0], "clients": 0}
    assert str(_error(parse_reply, json.dumps(doc).encode())) == "stats: must be an object of counts"

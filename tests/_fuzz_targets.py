"""Fuzz targets over KB text and scenario/mission JSON, run by tests/test_fuzz_inputs.py in a child
process (``python -m tests._fuzz_targets kb|scenario``), so that a crash (a signal) or a hang (the
parent's timeout) fails the test instead of killing or stalling the test run.

Each target asserts the loaders' contract on every input hypothesis makes: a KB is either loaded
or refused with problems that name a line of the file in printable text; a scenario or mission
file is either read or refused with :class:`ScenarioError`; nothing else ever escapes, and
nothing is left behind in the engine (threads, message queues, KBs).
"""

from __future__ import annotations

import json
import sys
import tempfile
import unicodedata
from pathlib import Path

from hypothesis import HealthCheck, given, settings, strategies as st

from qlkb.instinctive.fastcall import VAR

ROOT = Path(__file__).resolve().parent.parent
GOOD = (ROOT / "kbs" / "goto_ball_500000.pl").read_bytes()
SCENARIO = (ROOT / "tests" / "fixtures" / "scenarios" / "corridor.json").read_bytes()
MISSION = (ROOT / "tests" / "fixtures" / "scenarios" / "tour_mission.json").read_bytes()
TMP = Path(tempfile.mkdtemp(prefix="qlkb_fuzz_"))
FUZZ = settings(deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck),
                print_blob=True)

#: Pieces that matter to a Prolog reader or to a terminal, spliced into a KB.
TOKENS = [b"(", b")", b"[", b"]", b"{", b"}", b"'", b'"', b"`", b"0'", b".", b". ", b" ", b"\n", b"%",
          b"/*", b"*/", b":-", b"?-", b"\\", b"|", b",", b"_", b"X", b"{|", b"||", b"|}", b"0x", b"1.0Inf",
          b"1.5NaN", b"9" * 40, b"-", b"f(" * 300, b"[" * 3000, "é".encode(), "規則".encode(),
          "\u202e".encode(), b"\x1b]0;t\x07", b"\x00", b"\xed\xa0\x80", b"\xf4\x90\x80\x80", b"\xc0\xaf",
          b"\xff", b"\r", b"\t", b"kb_meta(", b"rule(", b"robot(action, ", b"shell(x)", b"\xef\xbb\xbf"]

UNPRINTABLE = {chr(c) for c in range(32) if c != 10} | {chr(c) for c in range(0x7F, 0xA0)} | set(
    "\u061c\u200e\u200f\u2028\u2029\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069")


@st.composite
def mutated_kb(draw) -> bytes:
    """The shipped KB with up to 6 splices: tokens inserted, spans deleted or overwritten."""
    data = bytearray(GOOD)
    for _ in range(draw(st.integers(1, 6))):
        at = draw(st.integers(0, len(data)))
        op = draw(st.sampled_from(["insert", "delete", "replace"]))
        piece = draw(st.sampled_from(TOKENS) | st.binary(min_size=1, max_size=8))
        if op == "insert":
            data[at:at] = piece
        elif op == "delete":
            del data[at:at + draw(st.integers(1, 40))]
        else:
            data[at:at + len(piece)] = piece
    return bytes(data)


def deep_kb(depth: int, kind: str, where: str) -> bytes:
    opening, closing = {"paren": ("(", ")"), "functor": ("f(", ")"), "list": ("[", "]"),
                        "braces": ("{", "}"), "prefix": ("- ", ""), "operators": ("a+", "")}[kind]
    term = opening * depth + "a" + closing * depth
    fact = (f"kb_meta(deep, {term}).\n" if where == "meta"
            else f"rule(deep, [robot(zone, safe)], robot(action, {term}), 0.5).\n")
    return GOOD + fact.encode()


odd_text = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=30)


def quoted(text: str) -> str:
    return "'" + text.replace("\\", "\\\\").replace("'", "\\'") + "'"


kb_texts = st.one_of(
    mutated_kb(),
    st.binary(max_size=3000),
    st.builds(deep_kb, st.integers(1, 40_000),
              st.sampled_from(["paren", "functor", "list", "braces", "prefix", "operators"]),
              st.sampled_from(["meta", "rule"])),
    odd_text.map(lambda t: GOOD + f"kb_meta(note, {quoted(t)}).\n".encode()),
    odd_text.map(lambda t: GOOD.replace(b"rule(rule_1,", f"rule({quoted(t or 'x')},".encode())),
)


def printable(message: str) -> bool:
    return not any(c in UNPRINTABLE for c in message)


def engine_resources(engine) -> tuple:
    """How many threads and message queues the engine's Prolog has."""
    threads = engine._call("user", "aggregate_all", ["count", ("thread_property", VAR, ("status", VAR))], 1)
    queues = engine._call("user", "aggregate_all", ["count", ("message_queue_property", VAR, ("size", VAR))], 1)
    return threads, queues


def fuzz_kb(examples: int) -> None:
    from qlkb.instinctive.engine import KBError, Problem, engine as get_engine
    from qlkb.knowledge.rules import winning_rule
    from qlkb.learning.abstraction import ACTIONS

    engine = get_engine()
    before = engine_resources(engine)
    path = TMP / "fuzz.pl"
    loaded: set[str] = set()

    @given(kb_texts)
    def check(data: bytes) -> None:
        path.write_bytes(data)
        n_lines = data.count(b"\n") + 1
        problems = engine.check_kb(path)
        assert all(isinstance(p, Problem) and 0 <= p.line <= n_lines for p in problems), problems
        assert all(printable(p.message) for p in problems), problems
        try:
            kb = engine.load_kb(path)
        except KBError as err:
            assert problems and err.problems == problems, (problems, err.problems)
        else:
            assert not problems, problems
            # a loaded KB covers every state (rules may overlap): some rule matches each
            assert all(any(winning_rule(kb.rules, z, t, o, d) is not None for d in ACTIONS)
                       for z in ("not_safe", "safe", "victory", "collision")
                       for t in ("r1", "r2", "r3", "r4") for o in ("r1", "r2", "r3", "r4")), kb.rules
            assert all(printable(str(v)) for v in kb.meta.values())
            assert all(printable(r.id) for r in kb.rules)
            loaded.add(kb.name)

    settings(FUZZ, max_examples=examples)(check)()
    assert engine_resources(engine) == before, (before, engine_resources(engine))
    assert loaded <= {"fuzz"}
    assert engine._call("user", "aggregate_all", ["count", (":", "instinctive", ("loaded_kb", VAR, VAR))], 1) == [len(loaded)]


json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-2**70, 2**70) | st.floats() | st.text(max_size=12),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=8), inner, max_size=6),
    max_leaves=30)

SCENARIO_KEYS = ["version", "name", "seed", "field", "robot", "ball", "goals", "obstacles", "escape_kb",
                 "length", "width", "x", "y", "vx", "vy", "radius", "kind", "kb", "waypoints", "speed"]


@st.composite
def mutated_json(draw, base: bytes) -> bytes:
    """A fixture with one value replaced by any JSON value, or its bytes spliced."""
    if draw(st.booleans()):
        doc = json.loads(base)
        target = doc
        for _ in range(draw(st.integers(0, 2))):
            if isinstance(target, dict) and target:
                target = target[draw(st.sampled_from(sorted(target)))]
            elif isinstance(target, list) and target:
                target = target[draw(st.integers(0, len(target) - 1))]
        if isinstance(target, dict):
            target[draw(st.sampled_from(SCENARIO_KEYS) | st.text(max_size=6))] = draw(json_values)
        elif isinstance(target, list):
            target.append(draw(json_values))
        return json.dumps(doc, ensure_ascii=draw(st.booleans()), allow_nan=True).encode()
    data = bytearray(base)
    at = draw(st.integers(0, len(data)))
    data[at:at + draw(st.integers(0, 5))] = draw(st.sampled_from(TOKENS[:24]) | st.binary(max_size=6))
    return bytes(data)


json_files = st.one_of(mutated_json(SCENARIO), mutated_json(MISSION), st.binary(max_size=500),
                       json_values.map(lambda v: json.dumps(v, allow_nan=True).encode()),
                       st.integers(1, 100_000).map(lambda n: b"[" * n + b"]" * n))


def fuzz_scenario(examples: int) -> None:
    from qlkb.reactive.scenario_file import ScenarioError, load_mission, load_scenario

    path = TMP / "fuzz.json"
    (TMP / "kbs").mkdir(exist_ok=True)

    @given(json_files)
    def check(data: bytes) -> None:
        path.write_bytes(data)
        for load in (load_scenario, load_mission):
            try:
                load(path)
            except ScenarioError as err:
                message = str(err)
                assert str(path) in message
                assert not any(c in message for c in UNPRINTABLE if unicodedata.category(c) != "Cc"), message

    settings(FUZZ, max_examples=examples)(check)()


def rss_mb() -> float:
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * 4096 / 2**20


def leak(rounds: int) -> None:
    """Loading the same refused and accepted KBs over and over keeps memory and the engine flat."""
    from qlkb.instinctive.engine import KBError, engine as get_engine

    engine = get_engine()
    files = {name: TMP / f"{name}.pl" for name in ("deep", "control", "params", "good")}
    files["deep"].write_bytes(deep_kb(3000, "functor", "rule"))
    files["control"].write_bytes(GOOD + b"kb_meta(note, '\\e]0;x\\a').\n")
    files["params"].write_bytes(GOOD.replace(b"kb_meta(speed, 0.5)", b"kb_meta(speed, -1)"))
    files["good"].write_bytes(GOOD)

    def once() -> None:
        for name, path in files.items():
            try:
                engine.load_kb(path)
            except KBError:
                assert name != "good"

    for _ in range(20):
        once()
    before, resources = rss_mb(), engine_resources(engine)
    for _ in range(rounds):
        once()
    grown = rss_mb() - before
    assert grown < 20, f"RSS grew {grown:.1f} MB over {rounds} rounds"
    assert engine_resources(engine) == resources
    print(f"RSS grew {grown:.1f} MB over {rounds} rounds of {len(files)} loads")


if __name__ == "__main__":
    target, examples = sys.argv[1], int(sys.argv[2])
    {"kb": fuzz_kb, "scenario": fuzz_scenario, "leak": leak}[target](examples)
    print("ok")

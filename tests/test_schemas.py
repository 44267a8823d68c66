"""schemas/*.schema.json (qlkb/schemas.py): up to date, valid JSON Schema, and never stricter than
qlkb's own checks (every file and datagram qlkb accepts validates; what does not validate, qlkb
refuses too)."""

import copy
import json
import re

import pytest
from hypothesis import given, settings, strategies as st
from jsonschema import Draft202012Validator

from qlkb import schemas
from qlkb.reactive.scenario_file import ScenarioError, load_mission, load_scenario
from qlkb.remote import protocol as P

from .conftest import ROOT

VALIDATORS = {name: Draft202012Validator(schema) for name, schema in schemas.schemas().items()}


def valid(name, doc):
    return VALIDATORS[name].is_valid(doc)


def _json_blocks(page):
    return re.findall(r"^```json\n(.*?)^```", (ROOT / "docs" / page).read_text(encoding="utf-8"), re.S | re.M)


def test_the_schema_files_are_what_qlkb_schemas_makes(tmp_path):
    assert schemas.main(["--check"]) == 0
    assert schemas.main([str(tmp_path)]) == 0
    for name in schemas.NAMES:
        assert (tmp_path / f"{name}.schema.json").read_bytes() == (ROOT / "schemas" / f"{name}.schema.json").read_bytes()
    (tmp_path / "mission.schema.json").write_text("{}\n")
    assert schemas.main(["--check", str(tmp_path)]) == 1


def test_the_schemas_are_valid_draft_2020_12_schemas():
    for name in schemas.NAMES:
        Draft202012Validator.check_schema(json.loads((ROOT / "schemas" / f"{name}.schema.json").read_text()))


def test_every_shipped_scenario_and_mission_file_validates():
    suite = sorted((ROOT / "suites" / "hard").glob("*.json"))
    assert len(suite) == 500
    for path in suite:
        assert valid("scenario", json.loads(path.read_text())), path
    fixtures = sorted((ROOT / "tests" / "fixtures" / "scenarios").glob("*.json"))
    assert fixtures
    for path in fixtures:
        doc = json.loads(path.read_text())
        kind = "scenario" if "robot" in doc else "mission"
        (load_scenario if kind == "scenario" else load_mission)(path)  # qlkb accepts it
        assert valid(kind, doc), path


def test_the_examples_of_docs_scenarios_md_validate_and_its_bad_example_does_not():
    blocks = [json.loads(b) for b in _json_blocks("scenarios.md")]
    missions = [b for b in blocks if "robot" not in b]
    scenarios = [b for b in blocks if "robot" in b]
    assert missions and all(valid("mission", m) for m in missions)
    bad = [s for s in scenarios if "raduis" in json.dumps(s)]
    assert len(bad) == 1 and not valid("scenario", bad[0])
    assert [e.json_path for e in VALIDATORS["scenario"].iter_errors(bad[0])] == ["$.obstacles[0]", "$.obstacles[2].vx"]
    assert all(valid("scenario", s) for s in scenarios if s is not bad[0])


def test_the_messages_of_docs_protocol_md_validate():
    blocks = _json_blocks("protocol.md")
    assert len(blocks) >= 5
    for block in blocks:  # the page shortens hex tokens ("a3f1...", "5e0c...32 hex digits...")
        doc = json.loads(re.sub(r'"[0-9a-f]{4}\.\.\.[^"]*"', '"' + "ab" * 16 + '"', block))
        assert valid("protocol", doc), block


def test_what_the_encoders_send_validates_and_parses():
    body = P.Body(1.0, 2.0, 0.1, 0.0)
    percept = P.PerceptRequest(seq=3, token="0" * 32, t=0.3, sent=5.0, goal=0, robot=body, target=body,
                               obstacles=(P.Body(3.0, 2.0, 0.0, 0.0, 0.09),), client="run-1")
    decision = P.Decision(seq=3, token="0" * 32, t=0.3, goal=0, action="stop", advance=False, cf=0.5, rule="rule_1",
                          kb="kb", mode="go", events=(("surrounded", "kb -> escape"),), received=1.0, sent=2.0,
                          outcome="gave_up")
    for doc in (P.hello_message(1, "run-1", "f" * 32), P.stats_message(2), P.percept_message(percept),
                P.decision_message(decision), P.error_message("bad", None), P.error_message("bad", 4, "a" * 32)):
        assert valid("protocol", doc), doc
        data = P.encode(doc)
        (P.parse_request if doc["type"] in P.REQUEST_TYPES else P.parse_reply)(data)
        assert valid("protocol", json.loads(P.encode(doc, key=b"k" * 16)))  # signed: with its "mac"


@pytest.mark.parametrize("change, where", [
    (lambda d: d.update(robto={"x": 1, "y": 1}), "$"),
    (lambda d: d.pop("robot"), "$"),
    (lambda d: d.update(version=2), "$.version"),
    (lambda d: d.update(seed=-1), "$.seed"),
    (lambda d: d.update(name="a\u202eb"), "$.name"),
    (lambda d: d.update(name=" "), "$.name"),
    (lambda d: d["obstacles"][0].update(radius=0), "$.obstacles[0].radius"),
    (lambda d: d["obstacles"][0].update(speed=0.2), "$.obstacles[0]"),
    (lambda d: d["obstacles"][0].update(waypoints=[[1.0, 1.0]], speed=0.2, vx=0.1), "$.obstacles[0]"),
    (lambda d: d.update(goals=[{"kind": "ball", "x": 1.0}]), "$.goals[0]"),
    (lambda d: d.update(goals=[{"kind": "point", "x": 1.0}]), "$.goals[0]"),
    (lambda d: d.update(goals=[{"kind": "corner"}]), "$.goals[0].kind"),
    (lambda d: d.update(goals=[]), "$.goals"),
    (lambda d: d.update(suite={"family": "wall", "expect": "maybe"}), "$.suite.expect"),
    (lambda d: d.update({"$schema": 3}), "$['$schema']"),
])
def test_a_bad_scenario_is_refused_by_the_schema_and_by_qlkb(change, where, tmp_path):
    doc = json.loads((ROOT / "tests" / "fixtures" / "scenarios" / "corridor.json").read_text())
    doc.setdefault("obstacles", []).insert(0, {"x": 3.0, "y": 1.0})
    change(doc)
    errors = list(VALIDATORS["scenario"].iter_errors(doc))
    assert errors and {e.json_path for e in errors} == {where}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(ScenarioError):
        load_scenario(path)


def test_a_scenario_or_mission_may_name_its_schema_for_editors(tmp_path):
    doc = json.loads((ROOT / "tests" / "fixtures" / "scenarios" / "corridor.json").read_text())
    path = tmp_path / "s.json"
    path.write_text(json.dumps({"$schema": "../schemas/scenario.schema.json", **doc}))
    assert load_scenario(path) == load_scenario(ROOT / "tests" / "fixtures" / "scenarios" / "corridor.json")
    assert valid("scenario", json.loads(path.read_text()))


# -- never stricter than qlkb: random edits of valid documents --------------------------------------

_KEYS = sorted({k for keys in schemas.S.KEYS.values() for part in keys for k in part} | set(P.FIELDS["percept"])
               | set(P.FIELDS["obstacle"]) | {"bogus"})
_VALUES = st.one_of(st.none(), st.booleans(), st.integers(-3, 300), st.floats(-1e3, 1e3, allow_nan=False),
                    st.sampled_from(["ball", "point", "reach", "", "x", "a" * 32, "0" * 32, "run-1"]),
                    st.just([]), st.just([[1.0, 1.0], [2.0, 2.0]]), st.just({}), st.just({"x": 1.0, "y": 1.0}))


def _objects(doc, out):
    if isinstance(doc, dict):
        out.append(doc)
        for v in doc.values():
            _objects(v, out)
    elif isinstance(doc, list):
        for v in doc:
            _objects(v, out)
    return out


@st.composite
def edited(draw, base):
    doc = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        target = draw(st.sampled_from(_objects(doc, [])))
        if target and draw(st.booleans()):
            key = draw(st.sampled_from(sorted(target)))
            if draw(st.booleans()):
                del target[key]
            else:
                target[key] = copy.deepcopy(draw(_VALUES))
        else:
            target[draw(st.sampled_from(_KEYS))] = copy.deepcopy(draw(_VALUES))
    return doc


_SCENARIO = json.loads((ROOT / "tests" / "fixtures" / "scenarios" / "corridor.json").read_text())
_SCENARIO["goals"] = [{"kind": "ball"}, {"kind": "point", "name": "p", "x": 1.0, "y": 1.0}]
_SCENARIO["obstacles"].append({"x": 1.0, "y": 3.5, "waypoints": [[1.0, 3.5], [2.0, 3.5]], "speed": 0.2})
_SCENARIO["seed"] = [1, 2]


@settings(max_examples=150)
@given(edited(_SCENARIO))
def test_every_scenario_qlkb_accepts_validates(tmp_path_factory, doc):
    path = tmp_path_factory.mktemp("s") / "s.json"
    path.write_text(json.dumps(doc))
    try:
        load_scenario(path)
    except ScenarioError:
        return
    assert valid("scenario", doc), list(VALIDATORS["scenario"].iter_errors(doc))[0]


_PERCEPT = P.percept_message(P.PerceptRequest(
    seq=3, token="0" * 32, t=0.3, sent=5.0, goal=0, robot=P.Body(1.0, 2.0), target=P.Body(3.0, 2.0),
    obstacles=(P.Body(3.0, 2.0, 0.0, 0.0, 0.09),), client="run-1"))


@settings(max_examples=150)
@given(edited(_PERCEPT))
def test_every_percept_qlkb_accepts_validates(doc):
    try:
        P.parse_request(json.dumps(doc).encode())
    except P.ProtocolError:
        return
    assert valid("protocol", doc), list(VALIDATORS["protocol"].iter_errors(doc))[0]

"""The instinctive level through pyswip: KB decisions equal the Q-table's greedy policy."""

import itertools
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from qlkb.instinctive.engine import KBError, Percept
from qlkb.knowledge.kbfile import write_kb
from qlkb.learning.abstraction import ACTIONS, N_STATES, REGION_NAMES, state_regions
from qlkb.learning.qlearning import train
from qlkb.params import Params

from .conftest import ALL_KBS, KBS


def not_safe(s, direction="east"):
    g, o = state_regions(s)
    return Percept("not_safe", REGION_NAMES[g - 1], REGION_NAMES[o - 1], direction)


@settings(max_examples=15)
@given(seed=st.integers(0, 2**32), episodes=st.integers(200, 3000),
       learning_rate=st.sampled_from(["1/n", "1", "0.3"]), exit_update=st.sampled_from(["carry", "end"]),
       direction=st.sampled_from(ACTIONS))
def test_kb_decision_equals_greedy_action_in_every_state(engine, seed, episodes, learning_rate,
                                                         exit_update, direction):
    result, = train(Params(episodes=episodes, seed=seed, learning_rate=learning_rate,
                           exit_update=exit_update))
    greedy = result.greedy_policy()
    with tempfile.TemporaryDirectory() as tmp:
        kb = engine.load_kb(write_kb(Path(tmp) / "kb.pl", result), name="property_kb")
    assert sorted(r.state for r in kb.rules if r.state) == list(range(1, 17))
    for s in range(1, N_STATES + 1):
        d = engine.decide("property_kb", not_safe(s, direction))
        assert (d.action, d.rule) == (ACTIONS[greedy[s - 1]], f"rule_{s}")
    for zone, action, rule in [("safe", direction, "rule_17"), ("victory", "success", "rule_18"),
                               ("collision", "stop", "rule_19")]:
        d = engine.decide("property_kb", Percept(zone, "r1", "r2", direction))
        assert (d.action, d.rule) == (action, rule)


@pytest.mark.parametrize("path", KBS, ids=lambda p: p.name)
def test_every_shipped_kb_loads_and_answers(engine, path):
    assert engine.check_kb(path) == []
    kb = engine.load_kb(path)
    states = [r.state for r in kb.rules if r.state is not None]
    assert sorted(states) == list(range(1, 17)) and len(kb.rules) == 19
    assert kb.meta["episodes"] == int(path.stem.split("_")[-1]) and kb.meta["goal"] == "goto_ball"
    for s, direction in itertools.product(range(1, 17), ("north", "southwest")):
        assert engine.decide(kb.name, not_safe(s, direction)).action in ACTIONS
    assert engine.decide(kb.name, Percept("safe", "r3", "r1", "southwest")).action == "southwest"
    assert engine.decide(kb.name, Percept("victory", "r3", "r1", "west")).action == "success"
    assert engine.decide(kb.name, Percept("collision", "r3", "r1", "west")).action == "stop"


def test_six_kbs_ship():
    assert [int(p.stem.split("_")[-1]) for p in sorted(KBS, key=lambda p: int(p.stem.split("_")[-1]))] \
        == [10000, 25000, 50000, 100000, 250000, 500000]


def test_a_refused_kb_leaves_the_loaded_one_intact(engine, tmp_path):
    good = engine.load_kb(KBS[0], name="keep_me")
    before = engine.decide("keep_me", not_safe(5))
    bad = tmp_path / "keep_me.pl"
    bad.write_text(Path(KBS[0]).read_text().replace("robot(action, stop), 1.0000", "robot(action, stop), 7"))
    with pytest.raises(KBError) as err:
        engine.load_kb(bad, name="keep_me")
    assert f"{bad}:" in str(err.value) and "certainty factor" in str(err.value)
    assert engine.decide("keep_me", not_safe(5)) == before
    assert len(good.rules) == 19


@pytest.mark.parametrize("path", ALL_KBS, ids=lambda p: p.name)
def test_every_shipped_kb_passes_lint_and_covers_every_state(engine, path):
    assert engine.check_kb(path) == []
    assert engine.lint_kb(path, strict=True) == ([], [])  # one rule per state, as learned
    kb = engine.load_kb(path)
    assert sorted(r.state for r in kb.rules if r.state) == list(range(1, 17))
    zones = sorted(r.zone for r in kb.rules if r.state is None)
    assert zones == ["collision", "safe", "victory"]
    safe_action = engine.decide(kb.name, Percept("safe", "r1", "r1", "west")).action
    assert safe_action == ("success" if kb.meta["task"] == "escape" else "west")


def test_a_relative_kb_path_is_read_from_the_directory_changed_to_after_prolog_started(engine, tmp_path, monkeypatch):
    """SWI-Prolog keeps its own working directory; after os.chdir (a notebook's %cd) a relative
    path was looked for in the old one and refused as "not a regular file"."""
    import shutil

    from .conftest import ROOT

    shutil.copy(ROOT / "kbs" / "goto_ball_10000.pl", tmp_path / "here.pl")
    monkeypatch.chdir(tmp_path)
    assert engine.check_kb("here.pl") == [] and engine.lint_kb("here.pl", strict=True) == ([], [])
    assert engine.load_kb("here.pl").meta["episodes"] == 10000



def test_the_engine_collects_the_global_stack_at_its_named_factor(engine):
    from qlkb.instinctive.engine import GC_STACK_FACTOR

    def factor_is(f):
        return engine._pl.call("system", "prolog_stack_property", ["global", ("factor", f)], 0) is not None

    assert factor_is(GC_STACK_FACTOR) and not factor_is(GC_STACK_FACTOR + 1)

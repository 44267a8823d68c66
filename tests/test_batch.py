"""Lockstep batches (qlkb.experiments.batch, evaluate --decisions batch): exactly the rows and the
per-scenario records of the per-tick reference (--decisions prolog), with the cognitive level,
the escape KB, the shield and planned subgoals (the hard suite's files), mixed radii and movers;
episodes joining and leaving a batch; several processes and a Dask cluster."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from qlkb.cognitive.agent import TickInputs
from qlkb.experiments.batch import agent_pool, run_lockstep
from qlkb.experiments.evaluate import ControllerSpec, Grid, evaluate, file_sets
from qlkb.instinctive.engine import EngineError, engine
from qlkb.params import Params, SimParams

ROOT = Path(__file__).resolve().parent.parent
KB = str(ROOT / "kbs" / "goto_ball_500000.pl")
ESCAPE = str(ROOT / "kbs" / "escape_500000.pl")
AGENT = ControllerSpec("agent", KB, ESCAPE)
P = Params()
SIM = SimParams(max_time=25.0)
HARD = sorted(str(p) for p in (ROOT / "suites" / "hard").glob("*.json"))


def _run(specs, decisions, **kw):
    records: list[dict] = []
    rows = evaluate(specs, kw.pop("counts", [3, 6, 9]), kw.pop("n", 8), kw.pop("seed", 11), P, kw.pop("sim", SIM),
                    decisions=decisions, on_records=records.extend, **kw)
    return rows, records


def test_batch_gives_the_per_tick_rows_and_records_on_the_random_grid():
    specs = [AGENT, ControllerSpec("agent", KB), ControllerSpec("kb", KB), ControllerSpec("greedy")]
    reference = _run(specs, "prolog", chunk=5)
    batched = _run(specs, "batch", chunk=5)
    assert batched == reference
    agents = [r for r in batched[1] if r["controller"] == "agent"]
    assert len(agents) == 2 * 3 * 8 and sum(r["switches"] > 0 for r in agents) >= 5


def test_batch_gives_the_per_tick_records_on_the_hard_suite_with_shield_and_subgoals():
    sample = HARD[::12]  # every family of the hard suite, mixed radii, paths of waypoints, movers
    groups = file_sets(sample, P, SIM)
    reference = _run([AGENT], "prolog", scenario_files=groups, chunk=16)
    batched = _run([AGENT], "batch", scenario_files=groups, chunk=16)
    assert batched == reference
    records = batched[1]
    assert len(records) == len(sample) and len({r["family"] for r in records}) >= 5
    assert sum(r["switches"] for r in records) > 0  # the meta-rules switched (shield, subgoals, escape ...)
    assert len({r["outcome"] for r in records}) >= 2


def test_episodes_join_and_leave_a_narrow_batch_with_the_same_results():
    from qlkb.experiments.evaluate import Grid

    scenarios = [s for s, _ in Grid(7, 3, 0.5).scenarios(0, 12, P, SIM)]
    results = {}
    for width in (12, 3, 1):
        seen: dict[int, tuple] = {}
        calls = run_lockstep(agent_pool(KB, ESCAPE, 12), scenarios, P, SIM,
                             lambda i, run, seen=seen: seen.__setitem__(i, (run.outcome, run.tick, run.events)),
                             width=width)
        results[width] = seen
        ticks = [t for _, t, _ in seen.values()]
        # one call per tick of the batch: as long as the longest episode when all run at once,
        # the sum of the episodes' ticks when one runs at a time
        assert calls == {12: max(ticks), 1: sum(ticks)}.get(width, calls)
    assert sorted(results[12]) == list(range(12))
    assert results[12] == results[3] == results[1]


def test_tick_all_with_lists_of_other_lengths_is_an_error():
    e = engine()
    with pytest.raises(EngineError, match="batch_of_equal_lengths"):
        e.cognitive_tick_all(["a", "b"], [[]], [[], []])


def test_batches_on_two_spawned_processes_give_the_same_results(spawn_pool):
    alone = _run([AGENT], "batch", counts=[5], n=10, chunk=4)
    assert _run([AGENT], "batch", counts=[5], n=10, chunk=4, executor=spawn_pool) == alone


def test_batches_on_a_dask_local_cluster_give_the_same_results(dask_executor):
    alone = _run([AGENT], "batch", counts=[4], n=6, chunk=3)
    assert _run([AGENT], "batch", counts=[4], n=6, chunk=3, executor=dask_executor) == alone


def test_atoms_read_back_keep_their_names_after_atom_garbage_collection():
    """Regression: fastcall remembered atoms read from Prolog by handle without registering them;
    after atom GC a handle was reused, and a KB's name came back as an old event's text (a long
    batch run then failed in kb_summary)."""
    pl = engine()._pl
    for i in range(3000):
        assert pl.call("user", "atom_concat", [f"gc_old_{i}_", "x"], 1) == [f"gc_old_{i}_x"]
    assert pl.call("user", "garbage_collect_atoms", [], 0) == []
    for i in range(3000):
        assert pl.call("user", "atom_concat", [f"gc_new_{i}_", "y"], 1) == [f"gc_new_{i}_y"]


def test_evaluate_decisions_batch_writes_the_per_tick_table_and_records(tmp_path):
    from click.testing import CliRunner

    from qlkb.cli import main

    out = {}
    for mode in ("prolog", "batch", "memo"):
        records = tmp_path / f"{mode}.jsonl"
        run = CliRunner().invoke(main, ["evaluate", "--kbs", KB, "--controllers", "agent,kb", "--baselines", "",
                                        "--scenarios", "5", "--obstacles", "4,8", "--max-time", "20", "--quiet",
                                        "--decisions", mode, "--records", str(records)])
        assert run.exit_code == 0, run.output
        table = [line for line in run.stdout.splitlines() if " episodes in " not in line and "wrote" not in line]
        out[mode] = (table, records.read_text())
    assert out["batch"] == out["prolog"] == out["memo"]
    assert out["batch"][1].count("\n") == 2 * 2 * 5


_ATOMS = st.sampled_from(["safe", "not_safe", "collision", "q1", "q4", "north", "south_west", "true", "moving"])
_FLOATS = st.floats(allow_nan=False, allow_infinity=False, width=64)
# a percept: the paper's four atoms, or a KB of another abstraction's facts (object, attribute, value)
_FACTS = st.tuples(st.sampled_from(["robot", "target", "obstacle", "obstacle2"]),
                   st.sampled_from(["zone", "sector", "ring", "motion", "direction"]), _ATOMS)
_PERCEPTS = st.one_of(st.lists(_ATOMS, min_size=4, max_size=4).map(tuple),
                      st.lists(_FACTS, min_size=1, max_size=7).map(tuple))


@st.composite
def _tick_inputs(draw):
    where = None
    if draw(st.booleans()):
        near = np.array(draw(st.lists(st.tuples(*[_FLOATS] * 5), max_size=5)), dtype=np.float64).reshape(-1, 5)
        where = (*draw(st.tuples(*[_FLOATS] * 4)), near)
    escape = draw(_PERCEPTS) if draw(st.booleans()) else None
    return TickInputs(draw(_PERCEPTS), draw(st.integers(0, 2**62)),
                      draw(st.integers(0, 4)), draw(_ATOMS), draw(_ATOMS), draw(_ATOMS), draw(_ATOMS), where, escape)


@settings(max_examples=60)
@given(st.lists(_tick_inputs(), max_size=6))
def test_compiled_batch_terms_are_the_terms_of_the_inputs(batch):
    """The compiled builder (qlkb.instinctive.batchcall) makes, value for value, the lists that
    TickInputs.terms() gives the per-tick call: every float bit for bit, the obstacles in order."""
    from qlkb.instinctive import fastcall as fc
    from qlkb.instinctive.batchcall import BatchBuilder

    pl = engine()._pl
    ids = [f"robot_t{i}" for i in range(len(batch))]
    put = BatchBuilder(pl).fill(ids, batch)
    fid = fc.PL_open_foreign_frame()
    try:
        t = fc.PL_new_term_refs(3)
        put(t)
        got = [pl.get(t), pl.get(t + 1), pl.get(t + 2)]
    finally:
        fc.PL_discard_foreign_frame(fid)
    terms = [x.terms() for x in batch]
    assert got == [ids, [p for p, _ in terms], [s for _, s in terms]]
    assert repr(got[2]) == repr([s for _, s in terms])  # -0.0 == 0.0: the text tells them apart


_COMMANDS = st.tuples(
    st.just("command"), st.sampled_from(["east", "stop", "north_west"]), st.sampled_from(["true", "false"]),
    st.sampled_from(["goto_ball_500000", "none", "a kb name longer than forty characters, read afresh"]),
    st.one_of(st.sampled_from(["rule_7", "shield", "plan"]), st.integers(0, 30)),
    st.one_of(_FLOATS, st.integers(0, 1)),
    st.one_of(st.sampled_from(["go", "escape", "unreachable", "gave_up"]),
              st.tuples(st.just("detour"), st.sampled_from(["left", "right"]), st.integers(0, 40))),
    st.lists(st.tuples(st.just("event"), st.sampled_from(["shield", "evade"]), st.sampled_from(["x", "vetoed"])),
             max_size=2))


@settings(max_examples=60)
@given(st.lists(_COMMANDS, max_size=8))
def test_compiled_command_reader_reads_what_the_generic_one_does(commands):
    """The batch's answers read by compiled code (atoms and CF into arrays, the rest by
    FastProlog.get) are the CognitiveCommands that _command(get(...)) gives, field for field."""
    from qlkb.instinctive import fastcall as fc
    from qlkb.instinctive.batchcall import command_reader
    from qlkb.instinctive.engine import _command

    pl = engine()._pl
    fid = fc.PL_open_foreign_frame()
    try:
        t = fc.PL_new_term_ref()
        pl.put(t, list(commands))
        want = [_command(c) for c in pl.get(t)]
        got = command_reader(pl, len(commands))(t)
    finally:
        fc.PL_discard_foreign_frame(fid)
    assert repr(got) == repr(want)


def test_compiled_command_reader_refuses_a_list_of_another_length():
    from qlkb.instinctive import fastcall as fc
    from qlkb.instinctive.batchcall import command_reader

    pl = engine()._pl
    fid = fc.PL_open_foreign_frame()
    try:
        t = fc.PL_new_term_ref()
        pl.put(t, [("command", "east", "false", "kb", "rule_1", 0.5, "go", [])] * 2)
        with pytest.raises(ValueError, match="answered 2 commands for 3 agents"):
            command_reader(pl, 3)(t)
    finally:
        fc.PL_discard_foreign_frame(fid)


def test_warm_up_compiles_the_builder_and_the_reader_for_the_types_a_batch_uses():
    """qlkb serve warms them up before its first datagram: afterwards a batch compiles nothing."""
    from qlkb.instinctive import batchcall

    engine().warm_up_batches()
    built, read = len(batchcall._build.signatures), len(batchcall._read.signatures)
    assert built >= 1 and read >= 1
    agents = agent_pool(KB, ESCAPE, 2)
    scenarios = [s for s, _ in Grid(4, 1, 0.5).scenarios(0, 2, P, SIM)]
    run_lockstep(agents, scenarios, P, SIM, lambda i, r: None)
    assert (len(batchcall._build.signatures), len(batchcall._read.signatures)) == (built, read)

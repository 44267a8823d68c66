"""A lockstep batch's call of ``batch:tick_all/4`` with its terms built and read by compiled code.

Building the percepts and situations of a batch one Python value at a time
(:meth:`qlkb.instinctive.fastcall.FastProlog.put`) costs about 50 µs an agent: a hundred ctypes
calls, each behind a Python dispatch. Here the values are first laid out in numpy arrays (atoms
as their handles, numbers as they are), and one compiled function (numba, in nopython mode)
makes the three lists of the batch, Agents, Percepts and Situations, through the same C
functions of ``libswipl`` (``PL_put_float``, ``PL_cons_functor_v``, ``PL_cons_list`` ...), for
every agent in one go. The terms are exactly those of
:meth:`qlkb.cognitive.agent.TickInputs.terms` (``tests/test_batch.py`` checks it term by term).
The answers, a list of ``command/7``, are read back the same way: the atoms' handles and the CF
of each command into arrays, in one compiled call; a command whose mode is a compound or that
carries events (a switch: a few in a hundred) is read by :meth:`FastProlog.get` as before.

The compiled functions call ``libswipl`` by the functions' names (numba's ``ExternalFunction``,
the library made visible to its JIT), so they are cached on disk like the package's other
compiled code: a process loads them in a few milliseconds instead of compiling them (about a
second, which each worker of an evaluation paid). They run under the engine's lock, from the
thread that started Prolog, as every call does.
"""

from __future__ import annotations

import ctypes
from collections.abc import Sequence
from typing import Any

import llvmlite.binding as _llvm
import numpy as np
from numba import types as _nt
from pyswip import core as _core

from qlkb._jit import njit
from qlkb.instinctive import fastcall as fc

# The compiled code calls libswipl's functions by their names: the library pyswip loaded is made
# visible to numba's JIT, whose linker binds the names when the code is compiled or loaded from the
# cache (so the cache holds no address of this process). Types as fastcall declares them: term_t,
# atom_t, functor_t and record_t are uintptr_t; a pointer to an array's buffer is passed as one too.
_llvm.load_library_permanently(fc._lib._name)
_U, _INT = _nt.uintp, _nt.intc


def _c(name: str, restype: Any, *argtypes: Any) -> Any:
    """libswipl's ``name`` for compiled code, bound by name."""
    return _nt.ExternalFunction(name, restype(*argtypes))


_new_refs = _c("PL_new_term_refs", _U, _INT)
_new_ref = _c("PL_new_term_ref", _U)
_put_atom = _c("PL_put_atom", _INT, _U, _U)
_put_int = _c("PL_put_int64", _INT, _U, _nt.int64)
_put_float = _c("PL_put_float", _INT, _U, _nt.float64)
_put_nil = _c("PL_put_nil", _INT, _U)
_cons_list = _c("PL_cons_list", _INT, _U, _U, _U)
_cons = _c("PL_cons_functor_v", _INT, _U, _U, _U)
_put_term = _c("PL_put_term", _INT, _U, _U)
_term_type = _c("PL_term_type", _INT, _U)
_get_arg = _c("PL_get_arg_sz", _INT, _U, _U, _U)
_get_list = _c("PL_get_list", _INT, _U, _U, _U)
_get_atom = _c("PL_get_atom", _INT, _U, _U)  # (term_t, atom_t *)
_get_float = _c("PL_get_float", _INT, _U, _U)  # (term_t, double *)
_recorded = _c("PL_recorded", _INT, _U, _U)  # (record_t, term_t)
_unify = _c("PL_unify", _INT, _U, _U)
_is_functor = _c("PL_is_functor", _INT, _U, _U)
_erase = fc._fn("PL_erase", None, ctypes.c_void_p)  # called from Python
_ATOM, _FLOAT, _NIL = int(_core.PL_ATOM), int(_core.PL_FLOAT), int(_core.PL_NIL)

# The functors and atoms the situation's terms are made of, in the order of the handle array F (a
# percept's are its facts' own: BatchBuilder._percept).
_NAMES: tuple[tuple[str, int], ...] = (
    ("tick", 1), ("danger_quadrants", 1), ("closest", 1), ("approaching", 1), ("progress", 1),
    ("obstacle", 2), ("robot", 2), ("goal", 2), ("obstacles", 1), ("o", 5), ("escape", 1), ("direction", 0),
)
(F_TICK, F_DANGER, F_CLOSEST, F_APPROACHING, F_PROGRESS, F_OBSTACLE, F_ROBOT, F_GOAL, F_OBSTACLES, F_O,
 F_ESCAPE, A_DIRECTION) = range(len(_NAMES))


@njit(cache=True)
def _fact(h: int, functor: int, a1: int, a2: int) -> None:
    """h = functor(a1, a2), two atoms."""
    a = _new_refs(2)
    _put_atom(a, a1)
    _put_atom(a + 1, a2)
    _cons(h, functor, a)


@njit(cache=True)
def _one(h: int, functor: int, atom: int) -> None:
    """h = functor(atom)."""
    a = _new_refs(1)
    _put_atom(a, atom)
    _cons(h, functor, a)


#: The most facts a percept has: the zone, the target's and the obstacle's direction features,
#: the ring, the motion, the second obstacle and the target direction.
MAX_FACTS = 7


@njit(cache=True)
def _percept(t: int, h: int, facts: np.ndarray, count: int) -> None:
    """t = the list of ``count`` facts f(a, v), each three handles (functor f/2, atoms a and v)
    in a row of ``facts`` (flat: 3 handles a fact)."""
    _put_nil(t)
    for j in range(count - 1, -1, -1):
        _fact(h, facts[3 * j], facts[3 * j + 1], facts[3 * j + 2])
        _cons_list(t, h, t)


@njit(cache=True)
def _build(t: int, F: np.ndarray, agents: np.ndarray, percepts: np.ndarray, counts: np.ndarray, ints: np.ndarray,
           atoms: np.ndarray, where: np.ndarray, has_where: np.ndarray, offsets: np.ndarray,
           near: np.ndarray, escapes: np.ndarray, escape_counts: np.ndarray) -> None:
    """Term refs t, t + 1, t + 2 = the lists Agents, Percepts, Situations of the batch (an
    escape percept of no facts is none)."""
    n = agents.shape[0]
    h = _new_ref()
    item = _new_ref()
    inner = _new_ref()
    _put_nil(t)
    _put_nil(t + 1)
    _put_nil(t + 2)
    for i in range(n - 1, -1, -1):
        _put_atom(h, agents[i])
        _cons_list(t, h, t)
        _percept(item, h, percepts[i], counts[i])
        _cons_list(t + 1, item, t + 1)
        # the situation, built from its end: [robot, goal, obstacles, progress, tick, danger,
        # closest, approaching, obstacle(direction, D), escape] (TickInputs.terms' order)
        _put_nil(item)
        if escape_counts[i]:
            _percept(inner, h, escapes[i], escape_counts[i])
            _cons(h, F[F_ESCAPE], inner)
            _cons_list(item, h, item)
        _fact(h, F[F_OBSTACLE], F[A_DIRECTION], atoms[i, 3])
        _cons_list(item, h, item)
        _one(h, F[F_APPROACHING], atoms[i, 1])
        _cons_list(item, h, item)
        _one(h, F[F_CLOSEST], atoms[i, 0])
        _cons_list(item, h, item)
        a = _new_refs(1)
        _put_int(a, ints[i, 1])
        _cons(h, F[F_DANGER], a)
        _cons_list(item, h, item)
        a = _new_refs(1)
        _put_int(a, ints[i, 0])
        _cons(h, F[F_TICK], a)
        _cons_list(item, h, item)
        _one(h, F[F_PROGRESS], atoms[i, 2])
        _cons_list(item, h, item)
        if has_where[i]:
            _put_nil(inner)
            for k in range(offsets[i + 1] - 1, offsets[i] - 1, -1):
                a = _new_refs(5)
                for j in range(5):
                    _put_float(a + j, near[k, j])
                _cons(h, F[F_O], a)
                _cons_list(inner, h, inner)
            _cons(h, F[F_OBSTACLES], inner)
            _cons_list(item, h, item)
            a = _new_refs(2)
            _put_float(a, where[i, 2])
            _put_float(a + 1, where[i, 3])
            _cons(h, F[F_GOAL], a)
            _cons_list(item, h, item)
            a = _new_refs(2)
            _put_float(a, where[i, 0])
            _put_float(a + 1, where[i, 1])
            _cons(h, F[F_ROBOT], a)
            _cons_list(item, h, item)
        _cons_list(t + 2, item, t + 2)


class BatchBuilder:
    """Lays out a batch's :class:`~qlkb.cognitive.agent.TickInputs` in arrays and builds its terms."""

    def __init__(self, pl: fc.FastProlog):
        self._pl = pl
        self._handles = np.array([pl._functor(name, arity) if arity else pl.atom(name) for name, arity in _NAMES],
                                 dtype=np.uint64)
        self._atom = pl.atom
        # the handles of each percept seen and of each 4-tuple of the situation's atoms: a handful
        # of distinct ones, each looked up once a tick rather than text by text
        self._percepts: dict[tuple, tuple[tuple[int, ...], int]] = {}
        self._tuples: dict[tuple[str, str, str, str], tuple[int, int, int, int]] = {}

    @property
    def handles(self) -> np.ndarray:
        """The handles of :data:`_NAMES` (functors and atoms of the situations), in that order."""
        return self._handles

    def _percept(self, p: tuple) -> tuple[tuple[int, ...], int]:
        """The flat handles (functor, attribute, value a fact) of percept ``p`` (the paper's four
        atoms or facts (object, attribute, value)) and its count of facts."""
        h = self._percepts.get(p)
        if h is None:
            from qlkb.cognitive.agent import _percept_terms

            facts = _percept_terms(p)
            if len(facts) > MAX_FACTS:
                raise ValueError(f"a percept of at most {MAX_FACTS} facts, not {len(facts)}: {facts}")
            pl, atom = self._pl, self._atom
            flat = tuple(x for f, a, v in facts for x in (pl._functor(f, 2), atom(a), atom(v)))
            h = self._percepts[p] = (flat, len(facts))
        return h

    def fill(self, agent_ids: Sequence[str], inputs: Sequence[Any]) -> Any:
        """A function that puts the batch's three lists into term refs t, t + 1, t + 2."""
        n = len(inputs)
        atom = self._atom
        agents = np.fromiter((atom(a) for a in agent_ids), dtype=np.uint64, count=n)
        percepts = np.zeros((n, 3 * MAX_FACTS), dtype=np.uint64)
        counts = np.zeros(n, dtype=np.int64)
        escapes = np.zeros((n, 3 * MAX_FACTS), dtype=np.uint64)
        escape_counts = np.zeros(n, dtype=np.int64)
        ints = np.empty((n, 2), dtype=np.int64)
        atoms = np.empty((n, 4), dtype=np.uint64)
        where = np.zeros((n, 4), dtype=np.float64)
        has_where = np.zeros(n, dtype=np.bool_)
        offsets = np.zeros(n + 1, dtype=np.int64)
        blocks = []
        known, percept, handles = self._percepts.get, self._percept, self._tuples
        for i, x in enumerate(inputs):
            flat, k = known(x.percept) or percept(x.percept)
            percepts[i, :3 * k] = flat
            counts[i] = k
            ints[i] = (x.tick, x.danger_quadrants)
            key = (x.closest, x.approaching, x.progress, x.obstacle_direction)
            h = handles.get(key)
            if h is None:
                h = handles[key] = (atom(key[0]), atom(key[1]), atom(key[2]), atom(key[3]))
            atoms[i] = h
            count = 0
            if x.where is not None:
                rx, ry, gx, gy, near = x.where
                where[i] = (rx, ry, gx, gy)
                has_where[i] = True
                count = len(near)
                if count:
                    blocks.append(near)
            offsets[i + 1] = offsets[i] + count
            if x.escape is not None:
                flat, k = known(x.escape) or percept(x.escape)
                escapes[i, :3 * k] = flat
                escape_counts[i] = k
        near_all = np.ascontiguousarray(np.concatenate(blocks), dtype=np.float64) if blocks else np.zeros((0, 5))
        handles = self._handles

        def put(t: int) -> None:
            _build(t, handles, agents, percepts, counts, ints, atoms, where, has_where, offsets, near_all, escapes,
                   escape_counts)

        return put


# command(Action, Advance, KB, Rule, CF, Mode, Events): the atoms read into the columns of ``atoms``
_COMMAND_ATOMS = np.array([1, 2, 3, 4, 6], dtype=np.int64)


@njit(cache=True)
def _read_head(c: int, i: int, arg: int, atoms: np.ndarray, cfs: np.ndarray, handle: np.ndarray,
               value: np.ndarray) -> bool:
    """Whether the answer ``c``'s Action, Advance, KB, Rule and Mode are atoms and its CF a float;
    if so they are read into row i of ``atoms`` and ``cfs`` (``arg``: a scratch term ref)."""
    for k in range(5):
        if not _get_arg(_COMMAND_ATOMS[k], c, arg) or _term_type(arg) != _ATOM:
            return False
        _get_atom(arg, handle.ctypes.data)
        atoms[i, k] = handle[0]
    if not _get_arg(5, c, arg) or _term_type(arg) != _FLOAT:
        return False
    _get_float(arg, value.ctypes.data)
    cfs[i] = value[0]
    return True


@njit(cache=True)
def _read(commands: int, refs: int, n: int, atoms: np.ndarray, cfs: np.ndarray, simple: np.ndarray,
          handle: np.ndarray, value: np.ndarray) -> int:
    """Walk the list ``commands``: the i-th element into term ref refs + i; where it is a
    command/7 of atoms, a float CF and no events, its atoms and CF into row i (simple[i] True).
    Returns how many elements the list had (at most n)."""
    rest = _new_ref()
    arg = _new_ref()
    _put_term(rest, commands)
    for i in range(n):
        c = refs + i
        if not _get_list(rest, c, rest):
            return i
        ok = _read_head(c, i, arg, atoms, cfs, handle, value)
        if ok:
            ok = _get_arg(7, c, arg) != 0 and _term_type(arg) == _NIL
        simple[i] = ok
    return n


#: The most events of one answer that :func:`_read_events` reads into arrays (more: read by FastProlog.get).
MAX_EVENTS = 16


@njit(cache=True)
def _read_events(refs: int, rows: np.ndarray, f_event: int, atoms: np.ndarray, cfs: np.ndarray, events: np.ndarray,
                 counts: np.ndarray, handle: np.ndarray, value: np.ndarray) -> None:
    """For each answer refs + rows[k] whose Action, Advance, KB, Rule and Mode are atoms, whose CF
    is a float and whose Events are a list of at most MAX_EVENTS ``event(Name, What)`` (functor
    ``f_event``) of two atoms: its atoms and CF into row rows[k] of ``atoms`` and ``cfs``, its
    events' handles into ``events[k]`` (Name, What, Name, What ...) and their count into
    ``counts[k]``; -1 for the others."""
    arg = _new_ref()
    rest = _new_ref()
    item = _new_ref()
    part = _new_ref()
    for k in range(rows.shape[0]):
        i = rows[k]
        c = refs + i
        counts[k] = -1
        if not _read_head(c, i, arg, atoms, cfs, handle, value):
            continue
        ok = True
        if not _get_arg(7, c, arg):
            continue
        _put_term(rest, arg)
        m = 0
        while ok and _get_list(rest, item, rest):
            if m == MAX_EVENTS or not _is_functor(item, f_event):
                ok = False
                break
            for j in range(2):
                if not _get_arg(j + 1, item, part) or _term_type(part) != _ATOM:
                    ok = False
                    break
                _get_atom(part, handle.ctypes.data)
                events[k, 2 * m + j] = handle[0]
            m += 1
        if ok and _term_type(rest) == _NIL:
            counts[k] = m


def command_reader(pl: fc.FastProlog, n: int) -> Any:
    """A function that reads term ref t, the list of the batch's n command/7 answers, as
    :class:`~qlkb.instinctive.engine.CognitiveCommand` (what ``_command(pl.get(...))`` gives)."""
    from qlkb.instinctive.engine import ENDING_MODES, CognitiveCommand, _command

    def read(t: int) -> list:
        refs = fc.PL_new_term_refs(max(n, 1))
        atoms = np.zeros((n, 5), dtype=np.uint64)
        cfs = np.zeros(n, dtype=np.float64)
        simple = np.zeros(n, dtype=np.bool_)
        count = _read(t, refs, n, atoms, cfs, simple, np.zeros(1, dtype=np.uint64), np.zeros(1))
        if count != n:
            raise ValueError(f"batch tick_all/4 answered {count} commands for {n} agents")
        name, known = pl._name, pl._names.get
        out = []
        for i, (row, cf, ok) in enumerate(zip(atoms.tolist(), cfs.tolist(), simple.tolist())):
            if ok:
                action, advance, kb, rule, mode = (known(a) or name(a) for a in row)
                out.append(CognitiveCommand(action, advance == "true", kb, rule, cf, mode, [],
                                            mode if mode in ENDING_MODES else ""))
            else:
                out.append(_command(pl.get(refs + i)))
        return out

    return read


def build_batch(t: int, F: np.ndarray, agents: np.ndarray, percepts: np.ndarray, counts: np.ndarray,
                ints: np.ndarray, atoms: np.ndarray, where: np.ndarray, has_where: np.ndarray, offsets: np.ndarray,
                near: np.ndarray, escapes: np.ndarray, escape_counts: np.ndarray) -> None:
    """Term refs t, t + 1, t + 2 = the lists Agents, Percepts, Situations of a batch laid out in
    arrays, as :meth:`BatchBuilder.fill` lays them out (qlkb.experiments.lockstep fills them in
    compiled code): for agent i of ``agents`` (atom handles), its percept's ``counts[i]`` facts
    in ``percepts[i]`` (3 handles a fact: functor f/2, attribute, value), ``ints[i]`` = (tick,
    danger quadrants), ``atoms[i]`` = the handles of (closest, approaching, progress, obstacle
    direction), with ``has_where[i]`` the robot and goal (``where[i]``) and the sensed obstacles
    ``near[offsets[i]:offsets[i + 1]]`` (rows x, y, r, vx, vy), and an escape percept of
    ``escape_counts[i]`` facts (none if 0). ``F`` is :attr:`BatchBuilder.handles`."""
    _build(t, F, agents, percepts, counts, ints, atoms, where, has_where, offsets, near, escapes, escape_counts)


def reader_buffers(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Arrays for :func:`array_reader` to read the answers of up to n agents into."""
    return np.zeros((n, 5), dtype=np.uint64), np.zeros(n, dtype=np.float64), np.zeros(n, dtype=np.bool_)


def array_reader(pl: fc.FastProlog, n: int, pick: Any,
                 buffers: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> Any:
    """A function that reads term ref t, the list of the batch's n command/7 answers, into arrays:
    ``read(t)`` gives (atoms, picked, commands): the handles of each command's Action, Advance,
    KB, Rule and Mode (rows of ``atoms``, uint64 (n, 5)), the indices ``picked`` that
    ``pick(atoms, simple)`` chooses (``simple[i]``: command i is of atoms, with a float CF and no
    events; it must choose every command that is not), and, for each of those, its
    :class:`~qlkb.instinctive.engine.CognitiveCommand` as :func:`command_reader` reads it (those
    with events of atoms through :func:`_read_events`, the others by FastProlog.get). The arrays
    are read into ``buffers`` (:func:`reader_buffers`, of at least n rows) if given: ``atoms``
    is then a view of the first, valid until the next read into them."""
    from qlkb.instinctive.engine import ENDING_MODES, CognitiveCommand, _command

    f_event = pl._functor("event", 2)
    if buffers is None or len(buffers[0]) < n:
        buffers = reader_buffers(n)
    atoms_all, cfs_all, simple_all = buffers
    handle, value = np.zeros(1, dtype=np.uint64), np.zeros(1)

    def read(t: int) -> tuple[np.ndarray, np.ndarray, list]:
        refs = fc.PL_new_term_refs(max(n, 1))
        atoms, cfs, simple = atoms_all[:n], cfs_all[:n], simple_all[:n]
        count = _read(t, refs, n, atoms, cfs, simple, handle, value)
        if count != n:
            raise ValueError(f"batch tick_all/4 answered {count} commands for {n} agents")
        picked = pick(atoms, simple)
        if not len(picked):
            return atoms, picked, []
        rich = picked[~simple[picked]]
        of_rich: dict[int, tuple[int, list[int]]] = {}
        if len(rich):  # the answers with events, read into arrays where they are of atoms
            events = np.zeros((len(rich), 2 * MAX_EVENTS), dtype=np.uint64)
            counts = np.zeros(len(rich), dtype=np.int64)
            _read_events(refs, rich, f_event, atoms, cfs, events, counts, handle, value)
            of_rich = dict(zip(rich.tolist(), zip(counts.tolist(), events.tolist())))
        name, known = pl._name, pl._names.get
        out = []
        for i in picked.tolist():
            count, handles = of_rich.get(i, (0, ()))
            if count < 0:
                out.append(_command(pl.get(refs + i)))
                continue
            action, advance, kb, rule, mode = (known(a) or name(a) for a in atoms[i].tolist())
            said = [(known(handles[2 * m]) or name(handles[2 * m]), name(handles[2 * m + 1])) for m in range(count)]
            out.append(CognitiveCommand(action, advance == "true", kb, rule, float(cfs[i]), mode, said,
                                        mode if mode in ENDING_MODES else ""))
        return atoms, picked, out

    return read


@njit(cache=True)
def _mission(t: int, agent: int, goals: int, options: int, index: int, statics: np.ndarray, f_o: int) -> int:
    """Term refs t, t + 1, t + 2 = the arguments of ``start_mission/3``: the atom ``agent``, a
    copy of the recorded goals and one of the recorded options whose element ``index`` is
    ``static_obstacles(V)``, V then unified with the list of ``o(X, Y, R)`` of the rows of
    ``statics`` (floats, in order). Returns PL_unify's result."""
    _put_atom(t, agent)
    _recorded(goals, t + 1)
    _recorded(options, t + 2)
    rest = _new_ref()
    head = _new_ref()
    v = _new_ref()
    items = _new_ref()
    h = _new_ref()
    _put_term(rest, t + 2)
    for _ in range(index + 1):
        _get_list(rest, head, rest)
    _get_arg(1, head, v)
    _put_nil(items)
    for k in range(statics.shape[0] - 1, -1, -1):
        a = _new_refs(3)
        for j in range(3):
            _put_float(a + j, statics[k, j])
        _cons(h, f_o, a)
        _cons_list(items, h, items)
    return _unify(v, items)


#: How many distinct goal lists and option lists a MissionStarter keeps recorded.
MAX_MISSION_RECORDS = 64


class MissionStarter:
    """Builds the arguments of ``cognitive:start_mission/3`` for the episodes of one lockstep
    run: the goals and the options but the static obstacles are the same episode after episode,
    so their terms are recorded once (``PL_record``) and copied (``PL_recorded``, one C call
    each), and the static obstacles are put in compiled code. The terms are those that
    :meth:`FastProlog.put` makes of ``Engine.start_mission``'s lists (``tests/test_lockstep.py``
    checks it).

    The recorded options are found by their values with their types, ``==`` on floats: a
    starter serves the episodes of one Params and one SimParams (:func:`mission_starter`), in
    which only the scenario's field and the escape KB's name can vary (``KBAgent.reset``), never
    a zero's sign. Options without ``static_obstacles`` (no deliberation), or more distinct lists
    than :data:`MAX_MISSION_RECORDS`, are put as ``Engine.start_mission`` puts them."""

    def __init__(self, engine: Any):
        self._engine = engine
        self._pl: fc.FastProlog = engine._pl
        self._goals: dict[tuple, int] = {}
        self._options: dict[tuple, tuple[int, int]] = {}
        self._f_o = self._pl._functor("o", 3)
        self._closed = False

    def close(self) -> None:
        """Erase the recorded terms (the starter puts every mission as Engine.start_mission then)."""
        with self._engine._lock:
            for rec in [*self._goals.values(), *(r for r, _ in self._options.values())]:
                _erase(rec)
            self._goals.clear()
            self._options.clear()
            self._closed = True

    def _record(self, value: list) -> int:
        fid = fc.PL_open_foreign_frame()
        try:
            t = fc.PL_new_term_ref()
            self._pl.put(t, value)
            return int(fc.PL_record(t))
        finally:
            fc.PL_discard_foreign_frame(fid)

    def put_args(self, agent: str, goals: list[tuple[str, str]], options: dict[str, Any]) -> Any:
        """A function that puts the three arguments of ``start_mission/3`` for these values into
        term refs t, t + 1, t + 2 (the terms ``Engine.start_mission`` would put), or None where the
        options are put as ``Engine.start_mission`` puts them (see the class docstring)."""
        items = list(options.items())
        index = next((i for i, (k, _) in enumerate(items) if k == "static_obstacles"), -1)
        if index < 0 or any(type(o) is not tuple or len(o) != 4 or o[0] != "o" or any(type(x) is not float
                                                                                     for x in o[1:])
                            for o in items[index][1]):
            return None
        key = tuple((k, type(v), v) for k, v in items if k != "static_obstacles")
        goal_key = tuple(goals)
        rec = self._options.get(key)
        goals_rec = self._goals.get(goal_key)
        if rec is None or goals_rec is None:
            if self._closed or len(self._options) + len(self._goals) + 2 > MAX_MISSION_RECORDS:
                return None
            with self._engine._lock:
                if rec is None:
                    rec = self._options[key] = (self._record([(k, fc.VAR if i == index else v)
                                                              for i, (k, v) in enumerate(items)]), index)
                if goals_rec is None:
                    goals_rec = self._goals[goal_key] = self._record([("goal", n, k) for n, k in goals])
        statics = np.array([o[1:] for o in items[index][1]], dtype=np.float64).reshape(-1, 3)
        handle, f_o, (options_rec, at) = self._pl.atom(agent), self._f_o, rec

        def put(t: int) -> None:
            if not _mission(t, handle, goals_rec, options_rec, at, statics, f_o):
                raise ValueError("start_mission/3: the static obstacles did not fit the recorded options")

        return put

    def __call__(self, agent: str, goals: list[tuple[str, str]], options: dict[str, Any]) -> None:
        """Start ``agent``'s mission, as ``Engine.start_mission(agent, goals, options)`` does."""
        put = self.put_args(agent, goals, options)
        if put is None:
            self._engine.start_mission(agent, goals, options)
        else:
            self._engine.call_built("cognitive", "start_mission", 3, put, 0, f"start_mission/3 failed for {agent}")


#: How many MissionStarters (one for each Params and SimParams) :func:`mission_starter` keeps.
MAX_STARTERS = 8
_STARTERS: dict[tuple[int, str, str], MissionStarter] = {}


def mission_starter(engine: Any, params: Any, sim: Any) -> MissionStarter:
    """The process's :class:`MissionStarter` for the missions of ``params`` and ``sim`` (told apart
    by their repr, which tells -0.0 from 0.0), kept for later runs; beyond :data:`MAX_STARTERS`
    the oldest is closed (its records erased)."""
    key = (id(engine), repr(params), repr(sim))
    starter = _STARTERS.get(key)
    if starter is None:
        while len(_STARTERS) >= MAX_STARTERS:
            _STARTERS.pop(next(iter(_STARTERS))).close()
        starter = _STARTERS[key] = MissionStarter(engine)
    return starter


def warm_up(pl: fc.FastProlog) -> None:
    """Compile (or load from the cache) the builder and the reader now, on a batch of one that is
    thrown away: a server then answers its first datagram as fast as the others."""
    from qlkb.cognitive.agent import TickInputs

    builder = BatchBuilder(pl)
    inputs = TickInputs(("safe", "r1", "r1", "north"), 0, 0, "static", "false", "false", "north",
                        (1.0, 1.0, 2.0, 2.0, np.zeros((1, 5))), ("safe", "r1", "r1", "north"))
    fid = fc.PL_open_foreign_frame()
    try:
        t = fc.PL_new_term_refs(3)
        builder.fill(["warm_up"], [inputs])(t)
        pl.put(t, [("command", "north", "false", "kb", "rule_17", 0.9, "go", [])])
        command_reader(pl, 1)(t)
    finally:
        fc.PL_discard_foreign_frame(fid)


def warm_up_lockstep(pl: fc.FastProlog) -> None:
    """Compile (or load from the cache) what the compiled lockstep loop (qlkb.experiments.lockstep)
    uses besides :func:`warm_up`'s builder: :func:`array_reader`'s reading of answers with events
    (a run does it on first use otherwise)."""
    fid = fc.PL_open_foreign_frame()
    try:
        t = fc.PL_new_term_refs(1)
        pl.put(t, [("command", "north", "false", "kb", "rule_17", 0.9, "go", [("event", "shield", "warm up")])])
        array_reader(pl, 1, lambda atoms, simple: np.flatnonzero(~simple))(t)
    finally:
        fc.PL_discard_foreign_frame(fid)

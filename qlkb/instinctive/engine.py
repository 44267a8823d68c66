"""The bridge from Python to the instinctive level: the SWI-Prolog engine of prolog/instinctive.pl.

Decisions are made in Prolog, by ``decide/5``; this module only carries percepts there and
answers back, through pyswip. What pyswip asks of its users, and how it is met here:

* one Prolog per process: :func:`engine` returns the process's single :class:`Engine`;
* queries from several threads need a lock: every query holds the engine's lock;
* every query must be closed, and its term references freed: :meth:`Engine._call` runs each
  call through :mod:`qlkb.instinctive.fastcall`, in a foreign frame it discards, and closes it;
* a syntax error in a consulted file is only a warning: the engine file is consulted once and
  then checked for the predicates it must define, and KBs are never consulted at all: Prolog
  reads them as data (``load_kb_result/3``) and answers with a list of problems;
* no foreign (Python) predicates are registered, so no Python exception can be lost in Prolog;
* no Prolog text is ever built from data: arguments are put as terms through the C interface;
* Prolog is only called from the thread that started it (SWI-Prolog engines are per thread).
"""

from __future__ import annotations

import os
import re
import stat
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, NamedTuple

from qlkb.knowledge.rules import Rule
from qlkb.params import DEFAULTS, Params, validate

PROLOG_DIR = Path(__file__).resolve().parents[2] / "prolog"
ENGINE_FILE = PROLOG_DIR / "instinctive.pl"
COGNITIVE_FILE = PROLOG_DIR / "cognitive.pl"
BATCH_FILE = PROLOG_DIR / "batch.pl"
USER_META_FILE = PROLOG_DIR / "user_meta.pl"
#: SWI-Prolog collects its global stack's garbage when the stack has grown to this many times what
#: the last collection left (set_prolog_stack/2's factor; SWI-Prolog's own default is 3). A lockstep
#: batch leaves a few kB of garbage an agent-tick (the batch's terms, floats) over a live store of
#: every agent's mission, so fewer, larger collections cost less in all: in bench/batch.py's 1,024
#: episodes 12 collections instead of 49, 32-34 ms instead of 56-57, 16 MB more peak memory
#: (``bench/batch.py --gc-factor 3`` against the default; docs/performance.md). It changes when
#: memory is reclaimed, never what a tick decides.
GC_STACK_FACTOR = 12
_REQUIRED = {
    ENGINE_FILE: ("instinctive", ("decide/5", "load_kb_result/3", "check_kb/3", "kb_summary/3", "unload_kb/1")),
    COGNITIVE_FILE: ("cognitive", ("start_mission/3", "tick/4", "mission_log/2", "end_mission/1",
                                    "goal_reached/3")),
    BATCH_FILE: ("batch", ("tick_all/4",)),
}


class EngineError(RuntimeError):
    """SWI-Prolog or the engine file could not be used."""


@dataclass(frozen=True)
class Problem:
    """One reason a KB file is refused: its file, line (0 for the whole file) and message."""

    file: str
    line: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}: {self.message}"


class KBError(ValueError):
    """A KB file was refused; ``problems`` says where and why."""

    def __init__(self, problems: list[Problem]):
        self.problems = problems
        super().__init__("\n".join(str(p) for p in problems))


class MetaRuleError(ValueError):
    """A user's meta-rule file was refused; ``problems`` says where and why (file and line)."""

    def __init__(self, problems: list[Problem]):
        self.problems = problems
        super().__init__("\n".join(str(p) for p in problems))


@dataclass(frozen=True)
class Decision:
    """What the instinctive level concluded: an action, its certainty factor and the rule."""

    action: str
    cf: float
    rule: str


@dataclass(frozen=True)
class Percept:
    """The abstract percept the rules are written in (section 2).

    zone: safe, not_safe, victory or collision; target/obstacle: the quadrants r1..r4 of the goal
    and of the closest obstacle; direction: the compass move towards the target.
    """

    zone: str
    target: str
    obstacle: str
    direction: str


@dataclass(frozen=True)
class KnowledgeBase:
    """A KB loaded in the engine: its name there, its file, its kb_meta facts and its rules."""

    name: str
    path: str
    meta: dict[str, Any]
    rules: list[Rule]


class Engine:
    """The process's SWI-Prolog with the instinctive and cognitive levels loaded. Use :func:`engine`."""

    def __init__(self) -> None:
        try:
            from pyswip import Prolog

            from qlkb.instinctive.fastcall import FastProlog, PrologCallError
        except Exception as err:  # pyswip raises several kinds when libswipl is missing
            raise EngineError(
                f"cannot start SWI-Prolog through pyswip ({err}); install SWI-Prolog "
                "(Debian package swi-prolog-nox) and run 'make' again"
            ) from None
        self._lock = threading.RLock()
        self._thread = threading.get_ident()
        Prolog()  # starts the one embedded SWI-Prolog of this process
        self._pl = FastProlog()
        self._pl.call("system", "set_prolog_stack", ["global", ("factor", GC_STACK_FACTOR)], 0)
        self._call_error = PrologCallError
        self._batch: Any = None  # the compiled builder of lockstep batches' terms, made on first use
        self._cwd = os.getcwd()  # SWI-Prolog's working directory, as it was at its start
        for path, (module, predicates) in _REQUIRED.items():
            if not path.is_file():
                raise EngineError(f"the Prolog file {path} is missing")
            self._call("user", "use_module", [str(path)], 0)
            for spec in predicates:
                name, arity = spec.split("/")
                indicator = (":", module, ("/", name, int(arity)))
                if self._call("user", "current_predicate", [indicator], 0) is None:
                    raise EngineError(f"{path} did not load: {module}:{spec} is not defined")

    def _call(self, module: str, name: str, inputs: list[Any], n_outputs: int) -> list[Any] | None:
        """module:name(inputs..., outputs...) once, under the lock; outputs, or None if it fails."""
        with self._lock:
            if threading.get_ident() != self._thread:
                raise EngineError("the Prolog engine may only be used from the thread that started it")
            try:
                return self._pl.call(module, name, inputs, n_outputs)
            except self._call_error as err:
                raise EngineError(f"Prolog raised {err} in {module}:{name}") from None

    def _follow_cwd(self) -> None:
        """Give SWI-Prolog the process's working directory before it opens a relative path.

        SWI-Prolog keeps its own copy of the working directory: after an ``os.chdir`` (a test's
        ``monkeypatch.chdir``, a notebook's ``%cd``) it would look for ``kb.pl`` in the old one.
        """
        cwd = os.getcwd()
        if cwd != self._cwd:
            self._call("user", "cd", [cwd], 0)
            self._cwd = cwd

    # -- knowledge bases -----------------------------------------------------------------
    @staticmethod
    def _problems(raw: list[Any], file: str) -> list[Problem]:
        return [Problem(file, int(line), str(message)) for _, line, message in raw]

    def check_kb(self, path: str | os.PathLike[str]) -> list[Problem]:
        """Everything wrong with a KB file (empty when it is a valid KB). Runs nothing in it.

        That is what ``check_kb/3`` finds in the file and, for a KB it accepts, what
        :func:`qlkb.params.validate` finds in the parameters its kb_meta facts record.
        """
        path = os.fspath(path)
        problem = file_problem(path)
        if problem:
            return [problem]
        self._follow_cwd()
        raw, meta = self._call("instinctive", "check_kb", [path], 2)
        return self._problems(raw, path) or meta_problems(path, [(k, v, line) for _, k, v, line in meta])

    def lint_kb(self, path: str | os.PathLike[str], strict: bool = False) -> tuple[list[Problem], list[Problem]]:
        """What :meth:`check_kb` finds, and the notes: (problems, notes). Runs nothing in the file.

        A note is information, not a problem: a state matched by more than one rule, with the
        rules in decision order (``lint_kb/5``). With ``strict`` the KB must have the shape the
        learner writes, one rule per state: an overlap is then a problem, and there are no notes.
        """
        path = os.fspath(path)
        problem = file_problem(path)
        if problem:
            return [problem], []
        self._follow_cwd()
        raw, notes, meta = self._call("instinctive", "lint_kb", [path, [("strict", bool(strict))]], 3)
        problems = self._problems(raw, path) or meta_problems(path, [(k, v, line) for _, k, v, line in meta])
        return problems, self._problems(notes, path)

    def load_kb(self, path: str | os.PathLike[str], name: str | None = None) -> KnowledgeBase:
        """Load a KB file as data; raise KBError with everything :meth:`check_kb` finds.

        Its name in the engine is ``name`` if given, else the file's stem, with as many of its
        folders in front (``old/goto_ball_500000``) as keep it from being the name of another
        file's KB: two files are never one KB, and the same file loaded again keeps its name.
        """
        path = os.fspath(path)
        problems = self.check_kb(path)  # first, so that a refused file changes nothing loaded
        if problems:
            raise KBError(problems)
        self._follow_cwd()
        if name is None:
            out = self._call("instinctive", "load_kb_result", [path], 2)
            name, result = out if out is not None else (None, None)
        else:
            out = self._call("instinctive", "load_kb_result", [path, name], 1)
            result = out[0] if out is not None else None
        if result is None:
            raise EngineError(f"load_kb_result/3 failed on {path}")
        if result != "ok":
            raise KBError(self._problems(result[1], path))
        meta, rules = self._call("instinctive", "kb_summary", [name], 2)
        problems = meta_problems(path, [(k, v, line) for _, k, v, line in meta])
        if problems:  # only if the file changed since check_kb read it
            self.unload_kb(name)
            raise KBError(problems)
        return KnowledgeBase(name=name, path=path, meta={k: v for _, k, v, _ in meta},
                             rules=[_rule(row) for row in rules])

    def unload_kb(self, name: str) -> None:
        self._call("instinctive", "unload_kb", [name], 0)

    # -- the user's meta-rules (prolog/user_meta.pl) ------------------------------------------
    def load_meta_rules(self, path: str | os.PathLike[str]) -> tuple[int, list[Problem]]:
        """Consult a user's meta-rule file (their own code: it is run, unlike a KB) into this
        process's Prolog; (the number of cognitive:user_meta_rule/9 clauses it defines, its
        warnings). Raise MetaRuleError for a syntax error, a failing or raising directive, or a
        file without any user meta-rule: every error printed while it loaded, with its line (a
        consult alone would only print a warning and go on). Nothing of a refused file stays
        loaded; loading the same file again replaces its clauses."""
        path = os.fspath(path)
        if not os.path.isfile(path):
            what = "not a regular file" if os.path.exists(path) else "no such file"
            raise MetaRuleError([Problem(path, 0, f"cannot read {path!r}: {what}")])
        self._call("user", "use_module", [str(USER_META_FILE)], 0)
        out = self._call("user_meta", "load_meta_rules", [os.path.abspath(path)], 1)
        if out is None:
            raise EngineError(f"load_meta_rules/2 failed on {path}")
        result = out[0]
        if result[0] != "ok":
            raise MetaRuleError(self._problems(result[1], path))
        return int(result[1]), self._problems(result[2], path)

    def unload_meta_rules(self) -> None:
        """Unload every meta-rule file :meth:`load_meta_rules` loaded: the built-in meta-rules alone
        are left (for a program that runs several commands in one process, such as the tests)."""
        self._call("user", "use_module", [str(USER_META_FILE)], 0)
        self._call("user_meta", "unload_meta_rules", [], 0)

    # -- decisions ------------------------------------------------------------------------
    def decide(self, kb: str, percept: Percept) -> Decision | None:
        """The instinctive level's decision for ``percept`` with KB ``kb`` (None if no rule)."""
        facts = [("robot", "zone", percept.zone), ("target", "quadrant", percept.target),
                 ("obstacle", "quadrant", percept.obstacle), ("target", "direction", percept.direction)]
        out = self._call("instinctive", "decide", [kb, facts], 3)
        return None if out is None else Decision(out[0], float(out[1]), out[2])

    def decide_facts(self, kb: str, facts: Sequence[tuple[str, str, str]]) -> Decision | None:
        """The decision for a percept given as facts (object, attribute, value), e.g. the facts of
        a KB of another abstraction: ``("obstacle", "ring", "near")`` (None if no rule)."""
        out = self._call("instinctive", "decide", [kb, list(facts)], 3)
        return None if out is None else Decision(out[0], float(out[1]), out[2])

    # -- the cognitive level (prolog/cognitive.pl) ----------------------------------------------
    def start_mission(self, agent: str, goals: list[tuple[str, str]], options: dict[str, Any]) -> None:
        """Start ``agent``'s mission: goals as (name, KB name) pairs, options as in cognitive.pl."""
        goal_terms = [("goal", name, kb) for name, kb in goals]
        option_terms = [(k, v) for k, v in options.items()]
        if self._call("cognitive", "start_mission", [agent, goal_terms, option_terms], 0) is None:
            raise EngineError(f"start_mission/3 failed for {agent}")

    def cognitive_tick(self, agent: str, percept: list[Any], situation: list[Any]) -> CognitiveCommand:
        """One tick of the cognitive level, as a :class:`CognitiveCommand`."""
        out = self._call("cognitive", "tick", [agent, percept, situation], 1)
        if out is None:
            raise EngineError(f"cognitive tick/4 failed for {agent}")
        return _command(out[0])

    def cognitive_tick_all(self, agents: list[str], percepts: list[list[Any]],
                           situations: list[list[Any]]) -> list[CognitiveCommand]:
        """One tick of the cognitive level for every agent of a batch, in ONE call into Prolog
        (``batch:tick_all/4``, prolog/batch.pl): what :meth:`cognitive_tick` gives each, in order."""
        out = self._call("batch", "tick_all", [agents, percepts, situations], 1)
        if out is None:
            raise EngineError(f"batch tick_all/4 failed for a batch of {len(agents)} agents")
        return [_command(c) for c in out[0]]

    def cognitive_tick_all_timed(self, agents: list[str], percepts: list[list[Any]],
                                 situations: list[list[Any]]) -> tuple[list[CognitiveCommand], float]:
        """As :meth:`cognitive_tick_all`, with the CPU seconds the ticks took inside Prolog."""
        out = self._call("batch", "tick_all_timed", [agents, percepts, situations], 2)
        if out is None:
            raise EngineError(f"batch tick_all_timed/5 failed for a batch of {len(agents)} agents")
        return [_command(c) for c in out[0]], float(out[1])

    def warm_up_batches(self) -> None:
        """Compile the lockstep batches' term builder and reader now rather than on the first tick."""
        from qlkb.instinctive.batchcall import warm_up

        with self._lock:
            warm_up(self._pl)

    def cognitive_tick_batch(self, agents: list[str], inputs: list[Any],
                             timed: bool = False) -> tuple[list[CognitiveCommand], float]:
        """:meth:`cognitive_tick_all` for a batch given as :class:`~qlkb.cognitive.agent.TickInputs`,
        its terms built by compiled code (qlkb.instinctive.batchcall): the same terms, the same
        answers. Also the CPU seconds of the ticks inside Prolog when ``timed`` (else 0.0)."""
        if self._batch is None:
            from qlkb.instinctive.batchcall import BatchBuilder

            self._batch = BatchBuilder(self._pl)
        from qlkb.instinctive.batchcall import command_reader

        put = self._batch.fill(agents, inputs)
        return self.cognitive_tick_built(len(agents), put, command_reader(self._pl, len(agents)), timed)

    def batch_handles(self) -> Any:
        """The handles of the functors and atoms the batches' situations are made of (the array
        :func:`qlkb.instinctive.batchcall.build_batch` takes), and this engine's FastProlog."""
        if self._batch is None:
            from qlkb.instinctive.batchcall import BatchBuilder

            self._batch = BatchBuilder(self._pl)
        return self._batch.handles, self._pl

    def cognitive_tick_built(self, n: int, put: Callable[[int], None], read: Callable[[int], Any],
                             timed: bool = False) -> tuple[Any, float]:
        """``batch:tick_all/4`` (``tick_all_timed/5`` when ``timed``) for a batch of ``n`` agents
        whose three lists ``put(t)`` builds in term refs t, t + 1, t + 2, its answer read by
        ``read(t)`` (qlkb.instinctive.batchcall); returns what ``read`` gives and the CPU seconds
        of the ticks inside Prolog when ``timed`` (else 0.0)."""
        name, n_out = ("tick_all_timed", 2) if timed else ("tick_all", 1)
        out = self.call_built("batch", name, 3, put, n_out, f"batch {name} failed for a batch of {n} agents", read)
        return out[0], (float(out[1]) if timed else 0.0)

    def call_built(self, module: str, name: str, n_inputs: int, put: Callable[[int], None], n_outputs: int,
                   failed: str, read: Callable[[int], Any] | None = None) -> list[Any]:
        """module:name(inputs..., outputs...) once, under the lock, its inputs built by ``put(t)``
        in term refs t .. t + n_inputs - 1 and its first output read by ``read`` if given
        (:meth:`FastProlog.call_built`); EngineError with ``failed`` if it fails."""
        with self._lock:
            if threading.get_ident() != self._thread:
                raise EngineError("the Prolog engine may only be used from the thread that started it")
            try:
                out = self._pl.call_built(module, name, n_inputs, put, n_outputs, read=read)
            except self._call_error as err:
                raise EngineError(f"Prolog raised {err} in {module}:{name}") from None
            except ValueError as err:
                raise EngineError(str(err)) from None
        if out is None:
            raise EngineError(failed)
        return out

    def goal_reached(self, agent: str, goal_index: int, tick: int) -> None:
        """Tell the cognitive level the world says ``agent`` now pursues goal ``goal_index``."""
        if self._call("cognitive", "goal_reached", [agent, int(goal_index), int(tick)], 0) is None:
            raise EngineError(f"goal_reached/3 failed for {agent}")

    def mission_log(self, agent: str) -> list[tuple[int, str, str]]:
        """Every switch of ``agent``'s mission so far: (tick, meta-rule, what)."""
        (events,) = self._call("cognitive", "mission_log", [agent], 1)
        return [(int(t), m, str(w)) for _, t, m, w in events]

    def end_mission(self, agent: str) -> None:
        self._call("cognitive", "end_mission", [agent], 0)


def file_problem(path: str) -> Problem | None:
    """Why ``path`` cannot be a KB file without opening it (a FIFO would block), or None.

    Prolog checks again when it reads (prolog/kb_reader.pl); this check gives the same
    refusal before the file is handed to SWI-Prolog.
    """
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return Problem(path, 0, f"cannot read {path!r}: no such file")
    except (OSError, ValueError) as err:
        return Problem(path, 0, f"cannot read {path!r}: {getattr(err, 'strerror', None) or err}")
    if stat.S_ISDIR(mode):
        return Problem(path, 0, f"{path!r} is a directory, not a KB file")
    if not stat.S_ISREG(mode):
        return Problem(path, 0, f"{path!r} is not a regular file (a FIFO, device or socket?); a KB must be one")
    return None


def meta_problems(file: str, meta: list[tuple[str, Any, int]]) -> list[Problem]:
    """What is wrong with the learner's parameters a KB records, by the rules of :class:`Params`.

    ``meta`` holds (key, value, line) for each kb_meta fact; those whose key is a field of
    Params must have that field's type (a number for a float, an integer for an integer, an
    atom or number for a text), and together, with the defaults for the missing ones, they
    must pass :func:`qlkb.params.validate`, the one set of rules every Params is made by.
    Each problem is put on the line of the first kb_meta fact its message names (0 if none).
    """
    names = {f.name: f for f in fields(Params)}
    lines = {key: line for key, _, line in meta if key in names}
    values: dict[str, Any] = {}
    out: list[Problem] = []
    for key, value, line in meta:
        if key not in names:
            continue
        kind = type(getattr(DEFAULTS, key))
        if kind is bool:
            if value in ("true", "false"):
                values[key] = value == "true"
            else:
                out.append(Problem(file, line, f"kb_meta {key} must be true or false, got {value!r}"))
        elif kind is float and isinstance(value, (int, float)):
            try:
                values[key] = float(value)
            except OverflowError:
                out.append(Problem(file, line, f"kb_meta {key} is too large a number: {value}"))
        elif kind is int and isinstance(value, int):
            values[key] = value
        elif kind is str and isinstance(value, (str, int, float)):
            values[key] = str(value)
        else:
            wanted = {float: "a number", int: "an integer", str: "an atom"}[kind]
            out.append(Problem(file, line, f"kb_meta {key} must be {wanted}, got {value!r}"))
    if out:
        return out
    for message in validate(_unchecked_params(values)):
        named = [(m.start(), lines[k]) for k in lines if (m := re.search(rf"\b{k}\b", message))]
        out.append(Problem(file, min(named)[1] if named else 0, f"kb_meta parameters: {message}"))
    return out


def _unchecked_params(values: dict[str, Any]) -> Params:
    """A Params with ``values`` (defaults elsewhere) that is not validated on creation, to be
    given to :func:`qlkb.params.validate`, which reports every problem instead of raising."""
    p = object.__new__(Params)
    for f in fields(Params):
        object.__setattr__(p, f.name, values.get(f.name, getattr(DEFAULTS, f.name)))
    return p


#: Modes of cognitive.pl that end the mission with an outcome of the agent's own (Command.outcome).
ENDING_MODES = ("unreachable", "gave_up")


class CognitiveCommand(NamedTuple):
    """What cognitive:tick/4 answers: its command/7, with the outcome the mode carries.

    outcome is "" to carry on, or "unreachable" / "gave_up" when the mode says the mission ends
    so (the reason is the text of the last event).
    """

    action: str
    advance: bool
    kb: str
    rule: str
    cf: float
    mode: str
    events: list[tuple[str, str]]
    outcome: str


def _command(term: tuple) -> CognitiveCommand:
    """A :class:`CognitiveCommand` from cognitive:tick/4's command/7 term."""
    _, action, advance, kb, rule, cf, mode, events = term
    mode_text = _term_text(mode)
    return CognitiveCommand(action, advance == "true", kb, rule, float(cf), mode_text,
                            [(e[1], str(e[2])) for e in events], mode_text if mode_text in ENDING_MODES else "")


def _rule(row: tuple) -> Rule:
    """A Rule from instinctive:kb_summary/3's
    rule(Id, Zone, Target, Obstacle, Action, CF, Direction, Conditions, Other)."""
    _, rule_id, zone, target, obstacle, action, cf, direction, conditions, other = row
    return Rule(id=rule_id, zone=zone, action=None if action == "target_direction" else action,
                cf=float(cf), target=None if target == "none" else target,
                obstacle=None if obstacle == "none" else obstacle,
                direction=None if direction == "none" else direction, conditions=int(conditions),
                extra=tuple((str(c[0]), str(c[1]), str(c[2])) for c in other))


def _term_text(value: Any) -> str:
    """A small ground term (an atom, or a tuple such as ('detour', 'left', 12)) as text."""
    if isinstance(value, tuple):
        return f"{value[0]}({', '.join(_term_text(a) for a in value[1:])})"
    return str(value)


_ENGINE: Engine | None = None
_ENGINE_LOCK = threading.Lock()


def engine() -> Engine:
    """The process's one engine, started on first use."""
    global _ENGINE
    with _ENGINE_LOCK:
        if _ENGINE is None:
            _ENGINE = Engine()
        return _ENGINE


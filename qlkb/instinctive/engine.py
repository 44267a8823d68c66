"""The bridge from Python to the instinctive level: the SWI-Prolog engine of prolog/instinctive.pl.

Decisions are made in Prolog, by ``decide/5``; this module only carries percepts there and
answers back, through pyswip. What pyswip asks of its users, and how it is met here:

* one Prolog per process: :func:`engine` returns the process's single :class:`Engine`;
* queries from several threads need a lock: every query holds the engine's lock;
* every query must be closed: :meth:`Engine._once` opens, reads and closes in one place;
* a syntax error in a consulted file is only a warning: the engine file is consulted once and
  then checked for the predicates it must define, and KBs are never consulted at all: Prolog
  reads them as data (``load_kb_result/3``) and answers with a list of problems;
* no foreign (Python) predicates are registered, so no Python exception can be lost in Prolog;
* no Prolog text is ever built from data: goals are pyswip terms whose arguments are atoms.
"""

from __future__ import annotations

import os
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from qlkb.knowledge.rules import Rule

ENGINE_FILE = Path(__file__).resolve().parents[2] / "prolog" / "instinctive.pl"
_REQUIRED = ("decide/5", "load_kb_result/3", "check_kb/2", "kb_rule/5", "kb_meta/3", "unload_kb/1")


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


def _text(value: Any) -> str:
    """A Prolog atom or string, as pyswip returns it, as a Python str."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if hasattr(value, "value") and not isinstance(value, (int, float)):
        inner = value.value
        return inner.decode("utf-8") if isinstance(inner, bytes) else str(inner)
    return str(value)


def _plain(value: Any) -> Any:
    """A pyswip value (atom, number, string) as a plain Python value."""
    if isinstance(value, (int, float)):
        return value
    return _text(value)


class Engine:
    """The process's SWI-Prolog with the instinctive level loaded. Use :func:`engine`."""

    def __init__(self) -> None:
        try:
            from pyswip import Functor, Prolog, Query, Variable
        except Exception as err:  # pyswip raises several kinds when libswipl is missing
            raise EngineError(
                f"cannot start SWI-Prolog through pyswip ({err}); install SWI-Prolog "
                "(Debian package swi-prolog-nox) and run 'make' again"
            ) from None
        self._lock = threading.RLock()
        self._Functor, self._Query, self._Variable = Functor, Query, Variable
        Prolog()  # starts the one embedded SWI-Prolog of this process
        f = self._f
        if not ENGINE_FILE.is_file():
            raise EngineError(f"the engine file {ENGINE_FILE} is missing")
        self._once(f("ensure_loaded", 1)(str(ENGINE_FILE)))
        for spec in _REQUIRED:
            name, arity = spec.split("/")
            if not self._once(f("current_predicate", 1)(f(":", 2)("instinctive", f("/", 2)(name, int(arity))))):
                raise EngineError(f"{ENGINE_FILE} did not load: instinctive:{spec} is not defined")
        self._robot = f("robot", 2)
        self._target = f("target", 2)
        self._obstacle = f("obstacle", 2)
        self._decide = f("decide", 5)
        self._loaded: dict[str, KnowledgeBase] = {}

    def _f(self, name: str, arity: int) -> Any:
        return self._Functor(name, arity)

    def _once(self, goal: Any, *variables: Any) -> Any:
        """Run ``goal`` once; return True / the variables' values, or None when it fails."""
        with self._lock:
            query = self._Query(goal)
            try:
                if not query.nextSolution():
                    return None
                if not variables:
                    return True
                values = tuple(v.value for v in variables)
                return values[0] if len(values) == 1 else values
            except Exception as err:
                raise EngineError(f"Prolog raised: {err}") from None
            finally:
                query.closeQuery()

    # -- knowledge bases -----------------------------------------------------------------
    def _problems(self, raw: list[Any], file: str) -> list[Problem]:
        out = []
        for term in raw:
            line, message = term.args
            out.append(Problem(file, int(line), _text(message)))
        return out

    def check_kb(self, path: str | os.PathLike[str]) -> list[Problem]:
        """Everything wrong with a KB file (empty when it is a valid KB). Runs nothing in it."""
        v = self._Variable()
        raw = self._once(self._f("check_kb", 2)(os.fspath(path), v), v)
        return self._problems(raw or [], os.fspath(path))

    def load_kb(self, path: str | os.PathLike[str], name: str | None = None) -> KnowledgeBase:
        """Load a KB file as data under ``name`` (default: the file's stem); raise KBError."""
        path = os.fspath(path)
        name = name or Path(path).stem
        v = self._Variable()
        result = self._once(self._f("load_kb_result", 3)(path, name, v), v)
        if result is None:
            raise EngineError(f"load_kb_result/3 failed on {path}")
        if not isinstance(result, str) and getattr(result, "name", None) is not None \
                and _text(result.name) == "invalid":
            raise KBError(self._problems(result.args[0], path))
        kb = KnowledgeBase(name=name, path=path, meta=self._meta(name), rules=self._rules(name))
        self._loaded[name] = kb
        return kb

    def unload_kb(self, name: str) -> None:
        self._once(self._f("unload_kb", 1)(name))
        self._loaded.pop(name, None)

    def _meta(self, name: str) -> dict[str, Any]:
        k, v, pairs = self._Variable(), self._Variable(), self._Variable()
        goal = self._f("findall", 3)(self._f("-", 2)(k, v), self._f("kb_meta", 3)(name, k, v), pairs)
        return {_text(p.args[0]): _plain(p.args[1]) for p in self._once(goal, pairs)}

    def _rules(self, name: str) -> list[Rule]:
        i, c, a, cf, rows = (self._Variable() for _ in range(5))
        goal = self._f("findall", 3)(self._f("rule", 4)(i, c, a, cf),
                                     self._f("kb_rule", 5)(name, i, c, a, cf), rows)
        return [self._rule(row.args) for row in self._once(goal, rows)]

    @staticmethod
    def _rule(args: list[Any]) -> Rule:
        rule_id, conditions, conclusion, cf = args
        found: dict[str, str | None] = {}
        for cond in conditions:
            kind, (what, value) = _text(cond.name), cond.args
            found[f"{kind}.{_text(what)}"] = None if not isinstance(value, (str, bytes)) and \
                type(value).__name__ == "Variable" else _text(value)
        action_value = conclusion.args[1]
        action = None if type(action_value).__name__ == "Variable" else _text(action_value)
        return Rule(id=_text(rule_id), zone=found.get("robot.zone") or "", action=action,
                    cf=float(cf), target=found.get("target.quadrant"),
                    obstacle=found.get("obstacle.quadrant"))

    # -- decisions ------------------------------------------------------------------------
    def decide(self, kb: str, percept: Percept) -> Decision | None:
        """The instinctive level's decision for ``percept`` with KB ``kb`` (None if no rule)."""
        facts = [
            self._robot("zone", percept.zone),
            self._target("quadrant", percept.target),
            self._obstacle("quadrant", percept.obstacle),
            self._target("direction", percept.direction),
        ]
        a, cf, r = self._Variable(), self._Variable(), self._Variable()
        got = self._once(self._decide(kb, facts, a, cf, r), a, cf, r)
        if got is None:
            return None
        return Decision(_text(got[0]), float(got[1]), _text(got[2]))


_ENGINE: Engine | None = None
_ENGINE_LOCK = threading.Lock()


def engine() -> Engine:
    """The process's one engine, started on first use."""
    global _ENGINE
    with _ENGINE_LOCK:
        if _ENGINE is None:
            _ENGINE = Engine()
        return _ENGINE

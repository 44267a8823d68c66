"""The Python API for notebooks and scripts: ``qlkb.train``, ``qlkb.load_kb``, ``qlkb.simulate``, ...

These functions are what the ``qlkb`` command does, with Python values in and out: a training
run returns its Q-table and its KB's text, a simulation returns the :class:`Episode`, an
evaluation returns its rows. They are re-exported by :mod:`qlkb` (``import qlkb; qlkb.train(...)``)
and imported only on first use, so ``import qlkb`` is fast and starts no SWI-Prolog.
docs/api.md is the guide; its examples and the ones below are doctests (tests/test_api.py).

Every keyword that is a field of :class:`qlkb.params.Params` (training), of
:class:`qlkb.params.SimParams` (the world, the episode and the cognitive level) or, with the
prefix ``humanoid_``, of :class:`qlkb.reactive.humanoid.HumanoidParams` is passed on to it, with
the defaults of qlkb/params.py; an unknown keyword is a ``TypeError`` naming it, a bad value a
``ValueError`` naming the parameter. A refused KB raises :class:`KBError` (a ``ValueError``)
whose message lists its problems as ``FILE:LINE: reason``; a refused scenario or mission file
:class:`ScenarioError` (a ``ValueError``) with the JSON path.

>>> import qlkb
>>> kb = qlkb.load_kb("kbs/goto_ball_500000.pl")
>>> kb.name, len(kb.rules), kb.meta["episodes"]
('goto_ball_500000', 19, 500000)
>>> episode = qlkb.simulate(qlkb.random_scenario(5, 2, seed=1), kb)
>>> episode.outcome, episode.ticks, episode.goals_reached
('success', 43, 1)
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

from qlkb.params import (
    DEFAULTS,
    ESCAPE_KB,
    EVALUATE_BASELINES,
    EVALUATE_DYNAMIC_FRACTION,
    EVALUATE_OBSTACLES,
    EVALUATE_SCENARIOS,
    RANDOM_DYNAMIC,
    RANDOM_OBSTACLES,
    Params,
    SimParams,
)

if TYPE_CHECKING:  # only for the annotations: importing them would load numpy and more
    from qlkb.instinctive.engine import KnowledgeBase
    from qlkb.learning.qlearning import TrainingResult
    from qlkb.reactive.scenario_file import Mission
    from qlkb.reactive.simulator import Episode
    from qlkb.reactive.world import Scenario

__all__ = [
    "Trained", "train", "load_kb", "check_kb", "random_scenario", "load_scenario", "load_mission",
    "simulate", "evaluate", "CONTROLLERS", "KB_CONTROLLERS",
]

#: What drives the robot in :func:`simulate`: the KB with the cognitive level (``agent``), the KB
#: alone (``kb``), its Q-table (``qtable``), or a baseline.
CONTROLLERS = ("agent", "kb", "qtable", "greedy", "potential_field", "orca", "orca_compass")
#: How a KB drives in :func:`evaluate` (the baselines are given apart).
KB_CONTROLLERS = ("agent", "kb", "qtable")

PathLike = str | os.PathLike


# -- options ---------------------------------------------------------------------------------

def _split_options(options: dict[str, Any], *, train: bool = False) -> tuple[dict, dict, dict]:
    """The keywords as (Params fields, SimParams fields, HumanoidParams fields); TypeError for others."""
    param_names = {f.name for f in fields(Params)} - {"episodes", "seed"}
    sim_names = {f.name for f in fields(SimParams)}
    from qlkb.reactive.humanoid import HumanoidParams

    humanoid_names = {f"humanoid_{f.name}" for f in fields(HumanoidParams)}
    known = param_names if train else sim_names | humanoid_names
    unknown = sorted(set(options) - known)
    if unknown:
        what = "a Params field" if train else "a SimParams field or humanoid_ + a HumanoidParams field"
        raise TypeError(f"unknown keyword argument {unknown[0]!r}: not {what} (qlkb/params.py)")
    return ({k: v for k, v in options.items() if k in param_names},
            {k: v for k, v in options.items() if k in sim_names},
            {k[len("humanoid_"):]: v for k, v in options.items() if k in humanoid_names})


def _sim(values: dict[str, Any]) -> SimParams:
    return SimParams(**values)


def _humanoid(values: dict[str, Any]) -> Any:
    from qlkb.reactive.humanoid import HumanoidParams

    return HumanoidParams(**values)


# -- training --------------------------------------------------------------------------------

@dataclass(frozen=True)
class Trained:
    """A training run's result after ``episodes`` episodes: its Q-table and its KB.

    ``kb_text`` is the KB file's text, byte for byte what ``qlkb train`` writes; ``checkpoints``
    holds the results at the checkpoint episode counts (earliest first), each a :class:`Trained`.
    """

    result: TrainingResult
    kb_text: str
    checkpoints: tuple[Trained, ...] = field(default=(), repr=False)

    @property
    def episodes(self) -> int:
        return self.result.episodes

    @property
    def params(self) -> Params:
        return self.result.params

    @property
    def q(self) -> Any:
        """The 16 x 8 Q-table (numpy; row s - 1 is state s, columns in ``ACTIONS`` order)."""
        return self.result.q

    @property
    def policy(self) -> list[str]:
        """The greedy action of each not-safe state 1..16 (ties to the first action)."""
        from qlkb.learning.abstraction import ACTIONS

        return [ACTIONS[a] for a in self.result.greedy_policy()]

    def save(self, path: PathLike, qtable: PathLike | None = None) -> Path:
        """Write the KB to ``path`` (atomically, its folder made), and with ``qtable`` the Q-table
        JSON that records the KB's digest; return the KB's path."""
        from qlkb.knowledge.kbfile import write_kb

        written = write_kb(path, self.result, self.kb_text)
        if qtable is not None:
            from qlkb.knowledge.qtable import write_qtable

            write_qtable(qtable, self.result, self.kb_text)
        return written

    def __repr__(self) -> str:
        return f"Trained(task={self.params.task!r}, episodes={self.episodes}, seed={self.params.seed})"


def train(episodes: int = DEFAULTS.episodes, seed: int = DEFAULTS.seed, *, checkpoints: Sequence[int] = (),
          **params: Any) -> Trained:
    """Learn a Q-table by ``episodes`` episodes of Q-learning and write its greedy policy as a KB.

    ``params`` are fields of :class:`qlkb.params.Params` (``task="escape"``, ``learning_rate="1"``,
    ...). The same arguments give the same bytes as ``qlkb train``; nothing is written to disk
    until :meth:`Trained.save`.

    >>> run = train(2000, seed=1, checkpoints=[1000])
    >>> run, run.checkpoints
    (Trained(task='goto_ball', episodes=2000, seed=1), (Trained(task='goto_ball', episodes=1000, seed=1),))
    >>> run.q.shape, run.policy[:3]
    ((16, 8), ['southeast', 'east', 'north'])
    >>> run.kb_text.count("rule(rule_")
    19
    """
    from qlkb.knowledge.kbfile import kb_text
    from qlkb.learning.qlearning import train as learn

    values, _, _ = _split_options(params, train=True)
    chosen = DEFAULTS.replace(episodes=int(episodes), seed=int(seed), **values)
    stops = sorted({int(c) for c in checkpoints})
    if any(not 0 < c < chosen.episodes for c in stops):
        raise ValueError(f"checkpoints must be from 1 to episodes - 1 ({chosen.episodes - 1}), not {stops}")
    results = [Trained(r, kb_text(r)) for r in learn(chosen, checkpoints=stops)]
    return Trained(results[-1].result, results[-1].kb_text, tuple(results[:-1]))


# -- knowledge bases -------------------------------------------------------------------------

def load_kb(path: PathLike, name: str | None = None) -> KnowledgeBase:
    """Load a KB file as data (nothing in it is run) into this process's SWI-Prolog.

    Returns its :class:`~qlkb.instinctive.engine.KnowledgeBase` (``name``, ``path``, ``meta``, the
    ``rules``); raises :class:`~qlkb.instinctive.engine.KBError` with every problem as
    ``FILE:LINE: reason``. Starts SWI-Prolog on first use.
    """
    from qlkb.instinctive.engine import engine

    return engine().load_kb(path, name)


def check_kb(path: PathLike, strict: bool = False) -> list[str]:
    """What ``qlkb lint`` says of a KB file, as ``FILE:LINE: reason`` lines (empty: a valid KB).

    With ``strict`` the KB must have the learner's shape, one rule per state.

    >>> check_kb("kbs/goto_ball_500000.pl", strict=True)
    []
    """
    from qlkb.instinctive.engine import engine

    problems, _notes = engine().lint_kb(path, strict=strict)
    return [str(p) for p in problems]


def _kb(kb: Any) -> KnowledgeBase:
    """A loaded KB from a KnowledgeBase or a path."""
    from qlkb.instinctive.engine import KnowledgeBase

    if isinstance(kb, KnowledgeBase):
        return kb
    if isinstance(kb, Trained):
        raise TypeError("a Trained run is not loaded: save it first (run.save(path)), then load_kb(path)")
    return load_kb(kb)


# -- scenarios -------------------------------------------------------------------------------

def random_scenario(obstacles: int = RANDOM_OBSTACLES, dynamic: int | None = None, seed: int | Sequence[int] = 1,
                    goals: int = 1, params: Params | None = None, **sim: Any) -> Scenario:
    """The seeded random scenario ``qlkb simulate --obstacles N --dynamic D --seed S`` runs.

    ``dynamic`` defaults to 3, or all obstacles if there are fewer; ``seed`` is an integer or a
    sequence of them (the evaluation's scenario i of n obstacles is ``(seed, n, i)``); ``params``
    the robot's world (the defaults, or ``Params.from_meta(kb.meta)``); ``sim`` fields of
    :class:`~qlkb.params.SimParams` (``clearance``, ``obstacle_speed_max``, ...).

    >>> s = random_scenario(5, 2, seed=1)
    >>> s.name, len(s.obstacles), sum(o.moving for o in s.obstacles)
    ('random_5obs_2dyn_seed1', 5, 2)
    """
    from qlkb.reactive.world import random_scenario as make

    moving = min(RANDOM_DYNAMIC, obstacles) if dynamic is None else dynamic
    the_seed = seed if isinstance(seed, int) else tuple(int(x) for x in seed)
    return make(obstacles, moving, the_seed, params or DEFAULTS, _sim(sim), n_goals=goals)


def load_scenario(path: PathLike, params: Params | None = None, **sim: Any) -> Scenario:
    """A scenario JSON file (docs/scenarios.md), checked; :class:`ScenarioError` names what is wrong
    by its JSON path."""
    from qlkb.reactive.scenario_file import load_scenario as load

    return load(path, params or DEFAULTS, _sim(sim))


def load_mission(path: PathLike) -> Mission:
    """A mission JSON file (docs/scenarios.md): the goals in order, each with an optional KB."""
    from qlkb.reactive.scenario_file import load_mission as load

    return load(path)


# -- running ---------------------------------------------------------------------------------

def _controller(kind: str, kb: Any, escape_kb: Any, qtable: PathLike | None) -> tuple[Any, Params]:
    """The controller of :func:`simulate` and the Params of its KB (the defaults without one)."""
    if kind not in CONTROLLERS:
        raise ValueError(f"unknown controller {kind!r}; controllers are {', '.join(CONTROLLERS)}")
    loaded = _kb(kb) if kb is not None else None
    params = Params.from_meta(loaded.meta) if loaded is not None else DEFAULTS
    if kind in ("agent", "kb") and loaded is None:
        raise ValueError(f"controller {kind!r} needs a kb")
    if kind == "agent":
        from qlkb.cognitive.agent import KBAgent

        return KBAgent(loaded, _kb(escape_kb) if escape_kb is not None else None), params
    if kind == "kb":
        from qlkb.instinctive.controller import InstinctiveController

        return InstinctiveController(loaded), params
    from qlkb.experiments.evaluate import ControllerSpec, build_controller

    if kind == "qtable":
        table = qtable or (Path(loaded.path).with_suffix(".qtable.json") if loaded is not None else None)
        if table is None or not Path(table).is_file():
            raise ValueError("controller 'qtable' needs qtable=FILE (or a kb with a .qtable.json beside it)")
        if loaded is not None:
            from qlkb.knowledge.qtable import pair_problem

            problem = pair_problem(loaded.path, table)
            if problem:
                raise ValueError(problem)
        return build_controller(ControllerSpec("qtable", loaded.path if loaded else "", "", os.fspath(table))), params
    return build_controller(ControllerSpec(kind)), params


def simulate(scenario: Scenario | PathLike | None = None, kb: KnowledgeBase | PathLike | None = None, *,
             controller: str = "agent", escape_kb: KnowledgeBase | PathLike | None = ESCAPE_KB,
             mission: PathLike | None = None, body: str = "omni", qtable: PathLike | None = None,
             meta_rules: PathLike | None = None, **options: Any) -> Episode:
    """Run one episode, as ``qlkb simulate``, and return the :class:`~qlkb.reactive.simulator.Episode`.

    ``scenario``: a :class:`~qlkb.reactive.world.Scenario` (e.g. from :func:`random_scenario`),
    a scenario file, or ``None`` for ``random_scenario()`` (8 obstacles, 3 moving, seed 1).
    ``kb``: a loaded KB or a KB file. ``controller``: one of :data:`CONTROLLERS`; ``escape_kb``:
    the agent's escape KB (the shipped one; ``None`` for none). ``mission``: a mission file whose
    goals replace the scenario's (each may name its KB). ``body``: ``omni`` or ``humanoid``.
    ``meta_rules``: the user's meta-rule file, consulted (it is code, unlike a KB).
    ``options``: SimParams fields and ``humanoid_``-prefixed HumanoidParams fields.

    The episode holds the outcome as the world measured it (``outcome``, ``ticks``, ``time``,
    ``goals_reached``), the trajectories (``robot``, ``obstacles``: numpy arrays), the ``rules``
    fired and the cognitive level's ``events``; ``summary()`` is what ``--json`` prints.

    The KB alone oscillates on this scenario until the time limit (docs/results.md); the agent's
    cognitive level plans round the obstacles:

    >>> s = random_scenario(5, 2, seed=(1, 5, 98))
    >>> ep = simulate(s, "kbs/goto_ball_500000.pl", controller="kb")
    >>> ep.outcome, ep.robot.shape, ep.rule_counts()
    ('timeout', (901, 2), {'rule_16': 362, 'rule_17': 269, 'rule_12': 261, 'rule_11': 8})
    >>> simulate(s, "kbs/goto_ball_500000.pl").outcome
    'success'
    """
    from qlkb.experiments.evaluate import build_body
    from qlkb.reactive.simulator import run_episode

    _, sim_values, humanoid_values = _split_options(options)
    sim = _sim(sim_values)
    if body not in ("omni", "humanoid"):
        raise ValueError(f"unknown body {body!r}; bodies are omni, humanoid")
    if meta_rules is not None:
        _use_meta_rules(meta_rules, controller == "agent")
    the_mission = load_mission(mission) if mission is not None else None
    if the_mission is not None and the_mission.escape_kb and escape_kb == ESCAPE_KB:
        escape_kb = the_mission.escape_kb
    driver, params = _controller(controller, kb, escape_kb, qtable)
    if scenario is None:
        world = random_scenario(params=params, **sim_values)
    elif isinstance(scenario, (str, os.PathLike)):
        world = load_scenario(scenario, params, **sim_values)
    else:
        world = scenario
    if the_mission is not None:
        from qlkb.reactive.scenario_file import apply_mission

        world = apply_mission(world, the_mission, sim)
        if controller == "agent":
            driver.goal_kbs = {i: load_kb(g.kb) for i, g in enumerate(the_mission.goals) if g.kb}
    return run_episode(world, driver, params, sim, build_body(body, _humanoid(humanoid_values)))


def _counts(obstacles: int | str | Sequence[int]) -> list[int]:
    """Obstacle counts from 5, "3-9", "3,5,9" or [3, 5, 9]."""
    if isinstance(obstacles, int):
        return [obstacles]
    if isinstance(obstacles, str):
        try:
            if "-" in obstacles:
                lo, hi = (int(x) for x in obstacles.split("-", 1))
                counts = list(range(lo, hi + 1))
            else:
                counts = [int(x) for x in obstacles.split(",")]
        except ValueError:
            raise ValueError(f"obstacles {obstacles!r}: give a range like '3-9', a list like '3,5,9' or "
                             "a sequence of integers") from None
    else:
        counts = [int(n) for n in obstacles]
    if not counts or min(counts) < 0:
        raise ValueError(f"obstacles {obstacles!r}: counts must be >= 0, and at least one")
    return counts


def _use_meta_rules(meta_rules: PathLike, with_agent: bool) -> None:
    """Consult the user's meta-rule file (code, unlike a KB) for the agent's cognitive level."""
    if not with_agent:
        raise ValueError("meta_rules drive the agent's cognitive level: they go with the 'agent' controller")
    from qlkb.instinctive.engine import engine

    engine().load_meta_rules(meta_rules)


def evaluate(kbs: PathLike | Sequence[PathLike] = (), *, controllers: Sequence[str] = ("agent",),
             baselines: Sequence[str] = EVALUATE_BASELINES, scenarios: int = EVALUATE_SCENARIOS,
             obstacles: int | str | Sequence[int] = EVALUATE_OBSTACLES, seed: int = 1,
             dynamic_fraction: float = EVALUATE_DYNAMIC_FRACTION, bodies: Sequence[str] = ("omni",),
             escape_kb: PathLike | None = ESCAPE_KB, scenario_files: Sequence[PathLike] | None = None,
             decisions: str = "memo", records: list | None = None, meta_rules: PathLike | None = None,
             **options: Any) -> list[dict]:
    """The paper's evaluation, as ``qlkb evaluate``: every KB under every controller, and the
    baselines, on the same ``scenarios`` random scenarios per obstacle count (or on
    ``scenario_files``, grouped by family). Returns the rows ``--out`` writes: one per controller,
    KB, body and obstacle count (or family), with ``success``, ``collision``, ... rates, their
    95 % intervals (``success_lo``, ``success_hi``, ...) and ``scenarios``. Give a list as ``records`` to have the per-scenario records
    (what ``--records`` writes, each with the ``simulate`` command that replays it) appended.
    ``meta_rules``: the user's meta-rule file for the agent (consulted in this process: it is code).

    >>> rows = evaluate("kbs/goto_ball_500000.pl", controllers=["kb"], baselines=["greedy"],
    ...                 scenarios=20, obstacles=[3, 6])
    >>> [(r["controller"], r["obstacles"], r["scenarios"], r["success"]) for r in rows]
    [('kb', 3, 20, 1.0), ('kb', 6, 20, 1.0), ('greedy', 3, 20, 0.95), ('greedy', 6, 20, 0.95)]
    """
    from qlkb.experiments.evaluate import BASELINES, BODIES, controller_specs, evaluate as run, file_sets

    _, sim_values, humanoid_values = _split_options(options)
    sim = _sim(sim_values)
    paths = [os.fspath(kbs)] if isinstance(kbs, (str, os.PathLike)) else [os.fspath(k) for k in kbs]
    for names, valid, what in ((controllers, KB_CONTROLLERS, "controller"), (baselines, BASELINES, "baseline"),
                               (bodies, BODIES, "body")):
        if isinstance(names, str):
            raise TypeError(f"give the {what}s as a list, e.g. [{names!r}]")
        bad = [n for n in names if n not in valid]
        if bad:
            raise ValueError(f"unknown {what} {bad[0]!r}; {what}s are {', '.join(valid)}")
    if controllers and not paths and not baselines:
        raise ValueError("nothing to evaluate: give kbs (with controllers) or baselines")
    loaded = {p: load_kb(p) for p in paths}  # every KB checked before any work
    worlds = {p: Params.from_meta(kb.meta) for p, kb in loaded.items()}

    from qlkb.experiments.evaluate import WORLD_FIELDS

    params = next(iter(worlds.values())) if worlds else DEFAULTS
    for path, other in worlds.items():  # the same rule as qlkb evaluate: the whole world agrees
        differ = [f"{f} {getattr(other, f):g} (not {getattr(params, f):g})" for f in WORLD_FIELDS
                  if getattr(other, f) != getattr(params, f)]
        if differ:
            raise ValueError(f"{path} was trained for another world than the other KBs: {', '.join(differ)}")
    escape = "" if escape_kb is None else os.fspath(escape_kb)
    if escape and "agent" in controllers:
        load_kb(escape)
    if meta_rules is not None:
        _use_meta_rules(meta_rules, "agent" in controllers)
    humanoid = _humanoid(humanoid_values) if "humanoid" in bodies else None
    specs = controller_specs(paths, controllers, baselines, bodies, params, escape, humanoid,
                             "" if meta_rules is None else os.fspath(meta_rules))
    groups = file_sets([os.fspath(p) for p in scenario_files], params, sim) if scenario_files is not None else None
    on_records = records.extend if records is not None else None
    return run(specs, _counts(obstacles), scenarios, seed, params, sim, dynamic_fraction, decisions=decisions,
               scenario_files=groups, on_records=on_records)

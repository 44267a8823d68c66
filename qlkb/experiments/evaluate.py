"""The paper's evaluation (section 4, Figure 6): success rate against the number of obstacles.

For every obstacle count the same seeded random scenarios are run by every controller, so
controllers are compared on identical worlds. A fraction of each scenario's obstacles move (at
random headings and speeds, bouncing off the walls; see :func:`qlkb.reactive.world.random_scenario`).
Rates come with 95 % Wilson score intervals.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from qlkb.learning.abstraction import COLLISION, NOT_SAFE, VICTORY
from qlkb.params import Params, SimParams
from qlkb.reactive.humanoid import HumanoidParams
from qlkb.reactive.simulator import Controller, run_episode
from qlkb.reactive.world import Scenario, random_scenario

OUTCOMES = ("success", "collision", "timeout")


@dataclass(frozen=True)
class ControllerSpec:
    """How to build a controller (in this process or another one).

    kind: ``agent`` (KB with the cognitive level and, if given, the escape KB), ``kb`` (the KB's
    instinctive level alone), ``qtable`` (a Q-table JSON file, in Python), ``greedy`` or
    ``potential_field``.
    """

    kind: str
    kb: str = ""
    escape_kb: str = ""
    qtable: str = ""
    body: str = "omni"
    humanoid: HumanoidParams | None = None  # the walker's limits when body is "humanoid"

    @property
    def label(self) -> str:
        return self.kind if self.body == "omni" else f"{self.kind}@{self.body}"

    @property
    def kb_name(self) -> str:
        source = self.kb or self.qtable
        return Path(source).name.split(".")[0] if source else ""


def build_controller(spec: ControllerSpec) -> Controller:
    """The controller a spec describes (KBs are loaded into this process's engine)."""
    if spec.kind == "greedy":
        from qlkb.experiments.baselines import GreedyController

        return GreedyController()
    if spec.kind == "potential_field":
        from qlkb.experiments.baselines import PotentialFieldController

        return PotentialFieldController()
    if spec.kind == "qtable":
        from qlkb.experiments.baselines import QTableController, load_q_table

        return QTableController(load_q_table(spec.qtable), name=f"qtable:{spec.kb_name}")
    from qlkb.instinctive.engine import engine

    kb = engine().load_kb(spec.kb)
    if spec.kind == "kb":
        from qlkb.instinctive.controller import InstinctiveController

        return InstinctiveController(kb)
    if spec.kind == "agent":
        from qlkb.cognitive.agent import KBAgent

        escape = engine().load_kb(spec.escape_kb) if spec.escape_kb else None
        return KBAgent(kb, escape)
    raise ValueError(f"unknown controller kind {spec.kind!r}")


BODIES = ("omni", "humanoid")


def build_body(name: str, humanoid: HumanoidParams | None = None):
    """A fresh body by name: ``omni`` (the F180 robot) or ``humanoid`` (qlkb.reactive.humanoid)."""
    if name == "omni":
        from qlkb.reactive.bodies import OmniBody

        return OmniBody()
    if name == "humanoid":
        from qlkb.reactive.humanoid import HumanoidBody

        return HumanoidBody(humanoid)
    raise ValueError(f"unknown body {name!r}; bodies are {', '.join(BODIES)}")


def wilson_interval(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The 95 % Wilson score interval of a rate of k successes in n trials."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def dynamic_count(n_obstacles: int, fraction: float) -> int:
    """How many of ``n_obstacles`` move: ``fraction`` of them, rounded down."""
    return int(math.floor(n_obstacles * fraction + 1e-9))


def evaluation_scenario(seed: int, n_obstacles: int, index: int, dynamic_fraction: float,
                        params: Params, sim: SimParams) -> Scenario:
    """Scenario ``index`` of the set for ``n_obstacles``: the same for every controller."""
    return random_scenario(n_obstacles, dynamic_count(n_obstacles, dynamic_fraction),
                           (seed, n_obstacles, index), params, sim)


def summarise(spec: ControllerSpec, n_obstacles: int, n_dynamic: int, outcomes: Sequence[str],
              times: Sequence[float]) -> dict:
    """One row of the results table: rates and their intervals for one controller and count."""
    n = len(outcomes)
    row: dict = {"controller": spec.label, "kb": spec.kb_name, "body": spec.body, "obstacles": n_obstacles,
                 "dynamic": n_dynamic, "scenarios": n}
    for outcome in OUTCOMES:
        k = sum(o == outcome for o in outcomes)
        lo, hi = wilson_interval(k, n)
        row[outcome] = k / n if n else 0.0
        row[f"{outcome}_lo"], row[f"{outcome}_hi"] = lo, hi
    successes = [t for o, t in zip(outcomes, times) if o == "success"]
    row["mean_time"] = sum(successes) / len(successes) if successes else None
    return row


#: Controllers whose decision is a function of the percept alone, so the fast path can memoise it.
TABULAR_KINDS = ("kb", "qtable", "greedy")
DECISION_MODES = ("memo", "prolog")


@lru_cache(maxsize=16)
def _table(spec: ControllerSpec) -> np.ndarray:
    from qlkb.experiments.fast import SUCCESS, decision_table

    if spec.kind == "kb":
        from qlkb.instinctive.engine import engine

        return decision_table(engine().load_kb(spec.kb).name)
    table = np.empty((4, 4, 4, 8), dtype=np.int8)
    table[:] = np.arange(8, dtype=np.int8)  # every zone: towards the goal ...
    table[VICTORY] = SUCCESS
    if spec.kind == "qtable":
        from qlkb.experiments.baselines import load_q_table
        from qlkb.learning.qlearning import greedy_action

        q = load_q_table(spec.qtable)
        for t in range(4):
            for o in range(4):
                table[NOT_SAFE, t, o, :] = greedy_action(q, 4 * t + o)
        table[COLLISION] = 9  # STOP
    return table  # greedy: straight on in every zone but victory


@lru_cache(maxsize=8)
def _controller(spec: ControllerSpec) -> Controller:
    return build_controller(spec)


@lru_cache(maxsize=8192)
def _scenario(seed: int, n: int, i: int, dynamic_fraction: float, params: Params, sim: SimParams) -> Scenario:
    return evaluation_scenario(seed, n, i, dynamic_fraction, params, sim)


def run_chunk(spec: ControllerSpec, n_obstacles: int, start: int, stop: int, seed: int, dynamic_fraction: float,
              params: Params, sim: SimParams, decisions: str = "memo") -> tuple[list[str], list[float]]:
    """Outcomes and times of scenarios start..stop-1 of the set for ``n_obstacles`` (any process)."""
    scenarios = [_scenario(seed, n_obstacles, i, dynamic_fraction, params, sim) for i in range(start, stop)]
    if decisions == "memo" and spec.kind in TABULAR_KINDS and spec.body == "omni":
        from qlkb.experiments.fast import OUTCOME_NAMES, scenario_arrays, simulate_batch

        codes, ticks = simulate_batch(_table(spec), scenario_arrays(scenarios), params, sim,
                                      params.field_length, params.field_width)
        return [OUTCOME_NAMES[c] for c in codes], [int(t) * params.dt for t in ticks]
    controller = _controller(spec)
    outcomes, times = [], []
    for scenario in scenarios:
        episode = run_episode(scenario, controller, params, sim, build_body(spec.body, spec.humanoid))
        outcomes.append(episode.outcome)
        times.append(episode.time)
    return outcomes, times


#: Bounds of one evaluation, checked before any work (the CLI checks them too, with the option names).
MAX_SCENARIOS = 1_000_000    # scenarios per obstacle count
MAX_EPISODES = 10_000_000    # episodes in all: controllers x obstacle counts x scenarios


def obstacle_capacity(params: Params, sim: SimParams, n_goals: int = 1) -> int:
    """An upper bound on the obstacles a random scenario can hold (more can never be placed).

    Every obstacle, the robot and each goal keeps ``sim.clearance`` from the others, so the discs
    of their radii plus half the clearance are disjoint, and they lie in the field grown by half
    the clearance on every side: their areas cannot add up to more than its area. Random
    placement gives up well before this bound (about half of it with the defaults).
    """
    half = sim.clearance / 2
    room = (params.field_length + 2 * half) * (params.field_width + 2 * half)
    room -= math.pi * (params.robot_radius + half) ** 2 + n_goals * math.pi * (sim.ball_radius + half) ** 2
    return max(0, int(room // (math.pi * (params.obstacle_radius + half) ** 2)))


def check_bounds(n_specs: int, obstacle_counts: Sequence[int], n_scenarios: int, params: Params,
                 sim: SimParams) -> None:
    """Raise ValueError, saying the limit, when an evaluation is too big or cannot be built."""
    if isinstance(n_scenarios, bool) or not isinstance(n_scenarios, int) or not 1 <= n_scenarios <= MAX_SCENARIOS:
        raise ValueError(f"scenarios per obstacle count must be an integer from 1 to {MAX_SCENARIOS:,}, "
                         f"not {n_scenarios!r}")
    capacity = obstacle_capacity(params, sim)
    if len(obstacle_counts) > capacity + 1:
        raise ValueError(f"{len(obstacle_counts):,} obstacle counts: at most {capacity + 1} (0 to {capacity})")
    for n in obstacle_counts:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 0 <= n <= capacity:
            raise ValueError(f"obstacle count {n!r}: at most {capacity} obstacles fit on the "
                             f"{params.field_length:g} x {params.field_width:g} m field with radius "
                             f"{params.obstacle_radius:g} m and clearance {sim.clearance:g} m")
    total = n_specs * len(obstacle_counts) * n_scenarios
    if total > MAX_EPISODES:
        raise ValueError(f"{total:,} episodes ({n_specs} controllers x {len(obstacle_counts)} obstacle counts x "
                         f"{n_scenarios:,} scenarios): at most {MAX_EPISODES:,} in one evaluation")


def evaluate(specs: Sequence[ControllerSpec], obstacle_counts: Sequence[int], n_scenarios: int, seed: int,
             params: Params, sim: SimParams, dynamic_fraction: float = 0.5,
             progress: Callable[[int], None] | None = None, decisions: str = "memo",
             executor: Executor | None = None, chunk: int = 100) -> list[dict]:
    """Run every controller on the same ``n_scenarios`` scenarios per obstacle count.

    ``decisions='memo'`` runs the controllers whose decision depends on the percept alone (the
    KB's instinctive level, the Q-table, greedy) through the fast path of
    :mod:`qlkb.experiments.fast`; ``'prolog'`` asks the engine at every tick of every scenario.
    With an ``executor`` (any :class:`concurrent.futures.Executor`: processes started with spawn,
    a Dask client's executor, ...) the scenarios are run in chunks of ``chunk`` on it; the
    results are the same as in one process. Sizes beyond :data:`MAX_SCENARIOS`,
    :data:`MAX_EPISODES` or :func:`obstacle_capacity` raise ValueError before any work.
    """
    if decisions not in DECISION_MODES:
        raise ValueError(f"decisions must be one of {DECISION_MODES}, not {decisions!r}")
    check_bounds(len(specs), obstacle_counts, n_scenarios, params, sim)
    jobs = [(spec, n, start, min(start + chunk, n_scenarios))
            for spec in specs for n in obstacle_counts for start in range(0, n_scenarios, chunk)]

    def arguments(job):
        spec, n, start, stop = job
        return spec, n, start, stop, seed, dynamic_fraction, params, sim, decisions

    futures = None if executor is None else [executor.submit(run_chunk, *arguments(job)) for job in jobs]
    results = []
    for k, job in enumerate(jobs):
        results.append(run_chunk(*arguments(job)) if futures is None else futures[k].result())
        if progress is not None:
            progress(job[3] - job[2])
    rows = []
    for spec in specs:
        for n in obstacle_counts:
            outcomes, times = [], []
            for job, (o, t) in zip(jobs, results):
                if job[0] == spec and job[1] == n:
                    outcomes += o
                    times += t
            rows.append(summarise(spec, n, dynamic_count(n, dynamic_fraction), outcomes, times))
    return rows

"""The paper's evaluation (section 4, Figure 6): success rate against the number of obstacles.

For every obstacle count the same seeded random scenarios are run by every controller, so
controllers are compared on identical worlds. A fraction of each scenario's obstacles move (at
random headings and speeds, bouncing off the walls; see :func:`qlkb.reactive.world.random_scenario`).
Rates come with 95 % Wilson score intervals.
"""

from __future__ import annotations

import math
import shlex
from array import array
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from qlkb.experiments.progress import Progress, cost_class
from qlkb.learning.abstraction import COLLISION, NOT_SAFE, VICTORY
from qlkb.params import DEFAULTS, SIM_DEFAULTS, Params, SimParams
from qlkb.reactive.humanoid import HumanoidParams
from qlkb.reactive.simulator import OUTCOMES, Controller, run_episode
from qlkb.reactive.world import Scenario, random_scenario

#: The kinds of goal (:attr:`qlkb.reactive.world.Goal.kind`) a KB's recorded task is meant for.
#: The escape KB flees to an escape point the cognitive level computes, never to a scenario's goal.
TASK_GOALS = {"goto_ball": ("ball", "point"), "escape": ()}


def task_mismatch(kb_label: str, meta: dict, goal_kinds: Sequence[str]) -> str | None:
    """A one-line warning when the task recorded in a KB (``kb_meta(task, T)``) is not meant for
    goals of the given kinds, else None (also for a KB that records no task)."""
    task = meta.get("task")
    if task is None:
        return None
    meant = TASK_GOALS.get(str(task))
    wrong = sorted({k for k in goal_kinds if meant is None or k not in meant})
    if not wrong:
        return None
    return (f"warning: {kb_label} was learned for the task {task!r}, but is given "
            f"{' and '.join(wrong)} goals")


@dataclass(frozen=True)
class ControllerSpec:
    """How to build a controller (in this process or another one).

    kind: ``agent`` (KB with the cognitive level and, if given, the escape KB), ``kb`` (the KB's
    instinctive level alone), ``qtable`` (a Q-table JSON file, in Python), or one of the
    :data:`BASELINES`: ``greedy``, ``potential_field``, ``orca`` (continuous velocities) or
    ``orca_compass`` (ORCA snapped to the 8 compass moves).
    """

    kind: str
    kb: str = ""
    escape_kb: str = ""
    qtable: str = ""
    body: str = "omni"
    humanoid: HumanoidParams | None = None  # the walker's limits when body is "humanoid"
    meta_rules: str = ""  # agent: the user's meta-rule file (loaded by the CLI and start_worker)
    # a baseline or a Q-table: the KB whose recorded world (WORLD_FIELDS) the episodes ran in,
    # named with --kb in the replay command (qlkb simulate takes the world from --kb); "" for the default world
    world_kb: str = ""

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
    if spec.kind in ("orca", "orca_compass"):
        from qlkb.experiments.baselines import OrcaController

        return OrcaController(compass=spec.kind == "orca_compass")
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


#: The fields of :class:`qlkb.params.Params` that make the world an episode runs in (the field,
#: the bodies, the move and the zones of eq. 2): the KBs of one evaluation must agree on them.
WORLD_FIELDS = ("field_length", "field_width", "robot_radius", "obstacle_radius", "speed", "dt",
                "rad_vz", "rad_col", "rad_nz")


def world_differs(params: Params) -> bool:
    """Whether ``params`` describe another world (:data:`WORLD_FIELDS`) than the defaults."""
    return any(getattr(params, f) != getattr(DEFAULTS, f) for f in WORLD_FIELDS)


def controller_specs(kbs: Sequence[str], kinds: Sequence[str], baselines: Sequence[str], bodies: Sequence[str],
                     params: Params, escape_kb: str = "", humanoid: HumanoidParams | None = None,
                     meta_rules: str = "") -> list[ControllerSpec]:
    """The controllers of an evaluation (``qlkb evaluate``, :func:`qlkb.evaluate`), in row order:
    for each body, every KB under every KB controller kind, then the baselines. The agent gets
    the escape KB and the meta-rule file; a ``qtable`` controller reads the Q-table beside its KB.
    ``params`` is the KBs' common world: when it is not the default one, a baseline's or a
    Q-table's replay command names the first KB (``world_kb``). Raises ValueError naming the file
    for a missing Q-table, or one that records another KB than its own (a pair out of step)."""
    from qlkb.knowledge.qtable import pair_problem

    world_kb = kbs[0] if kbs and world_differs(params) else ""
    specs = []
    for body in bodies:
        for path in kbs:
            for kind in kinds:
                qtable = ""
                if kind == "qtable":
                    qtable = str(Path(path).with_suffix(".qtable.json"))
                    if not Path(qtable).is_file():
                        raise ValueError(f"controller qtable: no Q-table {qtable} beside {path}")
                    problem = pair_problem(path, qtable)
                    if problem:
                        raise ValueError(problem)
                specs.append(ControllerSpec(kind, path, escape_kb if kind == "agent" else "", qtable, body, humanoid,
                                            meta_rules=meta_rules if kind == "agent" else "",
                                            world_kb=path if kind == "qtable" and world_kb else ""))
        specs += [ControllerSpec(b, body=body, humanoid=humanoid, world_kb=world_kb) for b in baselines]
    return specs


#: The baselines ``evaluate --baselines`` knows (the ORCA ones need the ``orca`` extra, pyrvo).
BASELINES = ("greedy", "potential_field", "orca", "orca_compass")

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
    """The 95 % Wilson score interval of a rate of k successes in n trials, within [0, 1].

    The lower bound is exactly 0.0 when k is 0 and the upper bound exactly 1.0 when k is n (the
    formula's rounding would give 4.3e-19 or 0.9999999999999999 there)."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    lo = 0.0 if k <= 0 else min(1.0, max(0.0, centre - half))
    hi = 1.0 if k >= n else min(1.0, max(0.0, centre + half))
    return lo, hi


def dynamic_count(n_obstacles: int, fraction: float) -> int:
    """How many of ``n_obstacles`` move: ``fraction`` of them, rounded down."""
    return int(math.floor(n_obstacles * fraction + 1e-9))


def evaluation_scenario(seed: int, n_obstacles: int, index: int, dynamic_fraction: float,
                        params: Params, sim: SimParams) -> Scenario:
    """Scenario ``index`` of the set for ``n_obstacles``: the same for every controller."""
    return random_scenario(n_obstacles, dynamic_count(n_obstacles, dynamic_fraction),
                           (seed, n_obstacles, index), params, sim)


#: The fields of a per-scenario record, in the order of the CSV's columns.
RECORD_FIELDS = ("scenario", "family", "expect", "file", "seed", "obstacles", "dynamic", "controller", "kb",
                 "body", "outcome", "ticks", "time", "time_to_goal", "path_length", "straight_line",
                 "path_ratio", "min_clearance", "switches", "last_switch_time", "false_claims", "reason",
                 "replay")


class Tally:
    """What a row needs of its episodes, kept compactly as they stream in: a count per outcome,
    and the time and path ratio of each success as 8-byte floats in episode order (so the means
    are the same sums as over the records). An evaluation keeps this, not its records."""

    def __init__(self) -> None:
        self.counts = dict.fromkeys(OUTCOMES, 0)
        self.n = 0
        self.times = array("d")
        self.ratios = array("d")

    def add(self, records: Sequence[dict]) -> Tally:
        for r in records:
            self.n += 1
            if r["outcome"] in self.counts:
                self.counts[r["outcome"]] += 1
            if r["outcome"] == "success":
                self.times.append(r["time"])
                if r["path_ratio"] is not None:
                    self.ratios.append(r["path_ratio"])
        return self


def summarise(spec: ControllerSpec, n_obstacles: int | None, n_dynamic: int | None,
              records: Sequence[dict] | Tally, **key: object) -> dict:
    """One row of the results table: rates and their intervals for one controller and one set of
    scenarios (an obstacle count, or a family of scenario files given as ``key``), with the mean
    time and path ratio (path length over the straight line) of the successes and how many of
    them travelled more than twice the straight line. ``records``: the episodes' records, or
    their :class:`Tally`."""
    tally = records if isinstance(records, Tally) else Tally().add(records)
    n = tally.n
    row: dict = {"controller": spec.label, "kb": spec.kb_name, "body": spec.body, "obstacles": n_obstacles,
                 "dynamic": n_dynamic, **key, "scenarios": n}
    for outcome in OUTCOMES:
        k = tally.counts[outcome]
        lo, hi = wilson_interval(k, n)
        row[outcome] = k / n if n else 0.0
        row[f"{outcome}_lo"], row[f"{outcome}_hi"] = lo, hi
    row["mean_time"] = sum(tally.times) / len(tally.times) if tally.times else None
    ratios = tally.ratios
    row["mean_path_ratio"] = round(sum(ratios) / len(ratios), 6) if ratios else None
    row["over_2x"] = sum(x > 2.0 for x in ratios)
    return row


def _metrics(robot: np.ndarray, obstacles: np.ndarray, radii: np.ndarray, robot_radius: float
             ) -> tuple[float, float]:
    """Path length (m) of the positions ``robot`` (ticks + 1, 2) and the smallest surface gap (m)
    to the obstacles at ``obstacles`` (ticks + 1, n, 2), computed as the compiled path does."""
    steps = np.diff(robot, axis=0)
    path = 0.0
    for step in np.hypot(steps[:, 0], steps[:, 1]).tolist():
        path += step
    if radii.size == 0:
        return path, math.inf
    rel = obstacles - robot[:, None, :]
    return path, float((np.hypot(rel[..., 0], rel[..., 1]) - (robot_radius + radii)).min())


def record(scenario: Scenario, spec: ControllerSpec, outcome: str, ticks: int, path: float, gap: float,
           params: Params, source: dict, events: Sequence[tuple[int, str, str]] = (), reason: str = "",
           claims: int | None = None) -> dict:
    """The per-scenario record of one episode (:data:`RECORD_FIELDS`); ``claims``: the false
    claims of success, if not counted from ``events`` (the compiled path logs no events)."""
    goal = scenario.goals[0]
    straight = math.hypot(goal.x - scenario.robot[0], goal.y - scenario.robot[1])
    switches = [t for t, m, _ in events if m not in ("goal_reached", "false_claim")]
    suite = scenario.extra.get("suite") or {}
    out = {"scenario": scenario.name, "family": suite.get("family", source.get("family", "")),
           "expect": suite.get("expect", "reach"), "file": source.get("file", ""), "seed": source.get("seed"),
           "obstacles": len(scenario.obstacles), "dynamic": scenario.n_dynamic, "controller": spec.label,
           "kb": spec.kb_name, "body": spec.body, "outcome": outcome, "ticks": ticks,
           "time": round(ticks * params.dt, 6),
           "time_to_goal": round(ticks * params.dt, 6) if outcome == "success" else None,
           "path_length": round(path, 6), "straight_line": round(straight, 6),
           "path_ratio": round(path / straight, 6) if straight > 0 else None,
           "min_clearance": round(gap, 6) if math.isfinite(gap) else None,
           "switches": len(switches),
           "last_switch_time": round(switches[-1] * params.dt, 6) if switches else None,
           "false_claims": sum(m == "false_claim" for _, m, _ in events) if claims is None else claims,
           "reason": reason}
    out["replay"] = replay_command(spec, source)
    return out


def replay_command(spec: ControllerSpec, source: dict) -> str:
    """The ``qlkb simulate`` command that runs this episode again (``source`` says where the
    scenario came from: ``file``, or ``seed``/``obstacles``/``dynamic`` and ``sim_options``)."""
    parts = list(_replay_driver(spec))
    if source.get("file"):
        parts += ["--scenario", _shown(source["file"])]
    else:
        parts += ["--seed", ",".join(map(str, source["seed"])), "--obstacles", str(source["obstacles"]),
                  "--dynamic", str(source["dynamic"])]
    parts += list(source.get("sim_options", ()))
    return shlex.join(parts)


@lru_cache(maxsize=256)
def _shown(path: str) -> str:
    """A path as given, or relative to the current folder if it is absolute and lies inside it."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd())) if Path(path).is_absolute() else path
    except ValueError:
        return path


@lru_cache(maxsize=64)
def _replay_driver(spec: ControllerSpec) -> tuple[str, ...]:
    """``qlkb simulate`` and the options that choose the controller and body of ``spec``."""
    parts = ["qlkb", "simulate"]
    if spec.kind in ("agent", "kb"):
        parts += ["--kb", _shown(spec.kb), "--controller", spec.kind]
        if spec.kind == "agent":
            parts += ["--escape-kb", _shown(spec.escape_kb) if spec.escape_kb else "none"]
            if spec.meta_rules:
                parts += ["--meta-rules", _shown(spec.meta_rules)]
    elif spec.kind == "qtable":
        parts += ["--controller", "qtable", "--qtable", _shown(spec.qtable)]
    else:
        parts += ["--controller", spec.kind]
    if spec.world_kb and spec.kind not in ("agent", "kb"):
        parts += ["--kb", _shown(spec.world_kb)]
    if spec.body != "omni":
        parts += ["--body", spec.body]
        if spec.humanoid is not None:
            parts += _changed_options(spec.humanoid, HumanoidParams(), "humanoid-")
    return tuple(parts)


def _changed_options(values: object, default: object, prefix: str = "") -> list[str]:
    """The command-line options (``--prefix-name value``) of the dataclass fields of ``values``
    that differ from ``default``."""
    from dataclasses import fields

    out: list[str] = []
    for f in fields(values):  # type: ignore[arg-type]
        if getattr(values, f.name) != getattr(default, f.name):
            out += [f"--{prefix}{f.name.replace('_', '-')}", repr(getattr(values, f.name))]
    return out


def sim_options(sim: SimParams) -> tuple[str, ...]:
    """The command-line options that set every field of ``sim`` that is not its default."""
    return tuple(_changed_options(sim, SimParams()))


#: Controllers whose decision is a function of the percept alone, so the fast path can memoise it.
TABULAR_KINDS = ("kb", "qtable", "greedy")
DECISION_MODES = ("memo", "prolog", "batch")


@lru_cache(maxsize=16)
def _table(spec: ControllerSpec) -> np.ndarray:
    from qlkb.experiments.fast import STOP, SUCCESS, decision_table

    if spec.kind == "kb":
        from qlkb.experiments.fast import abstraction_table
        from qlkb.instinctive.engine import engine

        kb = engine().load_kb(spec.kb)
        kb_params = Params.from_meta(kb.meta)
        if not kb_params.paper_abstraction:  # the larger, still finite, percept space of its abstraction
            return abstraction_table(kb)  # type: ignore[return-value]
        return decision_table(kb.name)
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
        table[COLLISION] = STOP
    return table  # greedy: straight on in every zone but victory


@lru_cache(maxsize=8)
def _controller(spec: ControllerSpec) -> Controller:
    return build_controller(spec)


@lru_cache(maxsize=8192)
def _scenario(seed: int, n: int, i: int, dynamic_fraction: float, params: Params, sim: SimParams) -> Scenario:
    return evaluation_scenario(seed, n, i, dynamic_fraction, params, sim)


@dataclass(frozen=True)
class Grid:
    """The evaluation's random scenarios for one obstacle count (scenario i is seeded seed, n, i)."""

    n_obstacles: int
    seed: int
    dynamic_fraction: float

    def scenarios(self, start: int, stop: int, params: Params, sim: SimParams) -> list[tuple[Scenario, dict]]:
        n, d = self.n_obstacles, dynamic_count(self.n_obstacles, self.dynamic_fraction)
        options = sim_options(sim)
        return [(_scenario(self.seed, n, i, self.dynamic_fraction, params, sim),
                 {"seed": [self.seed, n, i], "obstacles": n, "dynamic": d, "sim_options": options})
                for i in range(start, stop)]


@dataclass(frozen=True)
class Files:
    """Scenario files of one family (the files' ``suite.family``, or their folder's name) and what
    they are meant to be (``suite.expect``: reach or unreachable; ``mixed`` if they differ)."""

    family: str
    expect: str
    paths: tuple[str, ...]

    def scenarios(self, start: int, stop: int, params: Params, sim: SimParams) -> list[tuple[Scenario, dict]]:
        from qlkb.reactive.scenario_file import load_scenario

        options = sim_options(sim)
        return [(load_scenario(path, params, sim), {"file": path, "family": self.family, "sim_options": options})
                for path in self.paths[start:stop]]


def file_sets(paths: Sequence[str], params: Params = DEFAULTS, sim: SimParams = SIM_DEFAULTS) -> list[Files]:
    """The scenario files grouped by family (the hard families in their order, then others by
    name), files sorted.

    Raises :class:`qlkb.reactive.scenario_file.ScenarioError` for a file that is not valid.
    """
    from qlkb.reactive.scenario_file import load_scenario

    groups: dict[str, list[str]] = {}
    expects: dict[str, set[str]] = {}
    for path in sorted(paths):
        suite = load_scenario(path, params, sim).extra.get("suite") or {}
        family = suite.get("family", Path(path).parent.name)
        groups.setdefault(family, []).append(path)
        expects.setdefault(family, set()).add(suite.get("expect", "reach"))
    from qlkb.reactive.families import FAMILIES

    known = list(FAMILIES)
    names = sorted(groups, key=lambda f: (known.index(f) if f in known else len(known), f))
    return [Files(name, expects[name].pop() if len(expects[name]) == 1 else "mixed", tuple(groups[name]))
            for name in names]


def _brief(scenario: Scenario, spec: ControllerSpec, outcome: str, ticks: int, path: float, gap: float,
           params: Params, source: dict, events: Sequence[tuple[int, str, str]] = (), reason: str = "",
           claims: int | None = None) -> dict:
    """The part of a record that the rows summarise (:func:`summarise`), made as :func:`record` makes it."""
    goal = scenario.goals[0]
    straight = math.hypot(goal.x - scenario.robot[0], goal.y - scenario.robot[1])
    return {"outcome": outcome, "time": round(ticks * params.dt, 6),
            "path_ratio": round(path / straight, 6) if straight > 0 else None}


def run_chunk(spec: ControllerSpec, group: Grid | Files, start: int, stop: int, params: Params, sim: SimParams,
              decisions: str = "memo", full: bool = True) -> list[dict]:
    """The per-scenario records of scenarios start..stop-1 of ``group`` (in any process); with
    ``full=False`` only the outcome, time and path ratio of each (what the rows need)."""
    make = record if full else _brief
    scenarios = group.scenarios(start, stop, params, sim)
    if decisions in ("memo", "batch") and spec.kind == "agent" and spec.body == "omni":
        return _run_batch(spec, scenarios, params, sim, make)
    if decisions in ("memo", "batch") and spec.kind in TABULAR_KINDS and spec.body == "omni" and _fast_ok(scenarios):
        from qlkb.experiments.fast import OUTCOME_NAMES, scenario_arrays, simulate_batch

        codes, ticks, paths, gaps, claims = simulate_batch(_table(spec), scenario_arrays([s for s, _ in scenarios]),
                                                           params, sim, params.field_length, params.field_width)
        return [make(s, spec, OUTCOME_NAMES[c], int(t), float(p), float(g), params, source,
                     claims=int(k)) for (s, source), c, t, p, g, k in zip(scenarios, codes, ticks, paths, gaps, claims)]
    controller = _controller(spec)
    out = []
    for scenario, source in scenarios:
        episode = run_episode(scenario, controller, params, sim, build_body(spec.body, spec.humanoid))
        radii = np.array([o.radius for o in scenario.obstacles])
        path, gap = _metrics(episode.robot, episode.obstacles, radii, params.robot_radius)
        out.append(make(scenario, spec, episode.outcome, episode.ticks, path, gap, params, source,
                        episode.events, episode.reason))
    return out


def _run_batch(spec: ControllerSpec, scenarios: Sequence[tuple[Scenario, dict]], params: Params, sim: SimParams,
               make: Callable[..., dict]) -> list[dict]:
    """The agent's episodes of ``scenarios`` in one lockstep batch (:mod:`qlkb.experiments.batch`)."""
    from qlkb.experiments.batch import agent_pool, episode_metrics, run_lockstep

    out: list[dict | None] = [None] * len(scenarios)

    def done(index: int, run) -> None:
        scenario, source = scenarios[index]
        path, gap = episode_metrics(run)
        out[index] = make(scenario, spec, run.outcome, run.tick, path, gap, params, source, run.events, run.reason)

    run_lockstep(agent_pool(spec.kb, spec.escape_kb, len(scenarios)), [s for s, _ in scenarios], params, sim, done)
    return out  # type: ignore[return-value]


def _fast_ok(scenarios: Sequence[tuple[Scenario, dict]]) -> bool:
    """The compiled path runs one static goal among static or bouncing obstacles on the default field."""
    return all(len(s.goals) == 1 and not (s.goals[0].vx or s.goals[0].vy) and not any(o.waypoints for o in s.obstacles)
               and (s.field_length, s.field_width) == (DEFAULTS.field_length, DEFAULTS.field_width)
               for s, _ in scenarios)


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
             executor: Executor | None = None, chunk: int = 100,
             scenario_files: Sequence[Files] | None = None,
             on_records: Callable[[list[dict]], None] | None = None,
             reporter: Progress | None = None) -> list[dict]:
    """Run every controller on the same scenarios: ``n_scenarios`` random ones per obstacle
    count, or the ``scenario_files`` (grouped by family, see :func:`file_sets`) instead.

    ``decisions='memo'`` runs the controllers whose decision depends on the percept alone (the
    KB's instinctive level, the Q-table, greedy) through the fast path of
    :mod:`qlkb.experiments.fast`, and the agent (omnidirectional body) in lockstep batches: the
    episodes of each chunk side by side, one call into Prolog per tick for all of them
    (:mod:`qlkb.experiments.batch`; the same records as the per-tick reference, which
    tests/test_batch.py checks); ``'batch'`` is the same; ``'prolog'`` asks the engine at every
    tick of every scenario, one episode at a time (the reference).
    With an ``executor`` (any :class:`concurrent.futures.Executor`: processes started with spawn,
    a Dask client's executor, ...) the scenarios are run in chunks of ``chunk`` on it; the
    results are the same as in one process. ``on_records`` is given each chunk's per-scenario
    records (:func:`record`) as soon as the chunk is done, in a fixed order, so that they can be
    written out rather than kept; the rows keep only what their summaries need. A ``reporter``
    (:class:`qlkb.experiments.progress.Progress`, made by :func:`progress_reporter`) is told
    each job's cost class and episodes as it finishes. Sizes beyond :data:`MAX_SCENARIOS`,
    :data:`MAX_EPISODES` or :func:`obstacle_capacity` raise ValueError before any work.
    """
    if decisions not in DECISION_MODES:
        raise ValueError(f"decisions must be one of {DECISION_MODES}, not {decisions!r}")
    if scenario_files is None:
        check_bounds(len(specs), obstacle_counts, n_scenarios, params, sim)
        groups: list[Grid | Files] = [Grid(n, seed, dynamic_fraction) for n in obstacle_counts]
        sizes = [n_scenarios] * len(groups)
    else:
        groups = list(scenario_files)
        sizes = [len(g.paths) for g in groups]
    jobs = [(spec, g, start, min(start + chunk, size))
            for spec in specs for g, size in zip(groups, sizes) for start in range(0, size, chunk)]

    def arguments(job):
        spec, group, start, stop = job
        return spec, group, start, stop, params, sim, decisions, on_records is not None

    futures = None if executor is None else [executor.submit(run_chunk, *arguments(job)) for job in jobs]
    kept: dict[tuple, Tally] = {}  # not the records: 16 bytes a success at most (issue 9, item 15)
    for k, job in enumerate(jobs):
        records = run_chunk(*arguments(job)) if futures is None else futures[k].result()
        if futures is not None:
            futures[k] = None  # the chunk's records go with it
        if on_records is not None:
            on_records(records)
        kept.setdefault((job[0], job[1]), Tally()).add(records)
        del records
        if progress is not None:
            progress(job[3] - job[2])
        if reporter is not None:
            reporter.done(job_class(job[0], decisions), job[3] - job[2])
    rows = []
    for spec in specs:
        own = spec_params(spec, params)
        for g in groups:
            records = kept.get((spec, g), Tally())
            if isinstance(g, Grid):
                row = summarise(spec, g.n_obstacles, dynamic_count(g.n_obstacles, dynamic_fraction), records)
            else:
                row = summarise(spec, None, None, records, family=g.family, expect=g.expect)
            row["params"] = dict(own)
            rows.append(row)
    return rows


def spec_params(spec: ControllerSpec, params: Params) -> dict:
    """The parameters a row of ``spec`` carries: those its KB records (``kb_meta/2``, missing
    ones the defaults), else those its Q-table file records, else (a baseline) ``params``, the
    world the episodes ran in."""
    if spec.kb:
        from qlkb.instinctive.engine import engine

        return Params.from_meta(engine().load_kb(spec.kb).meta).as_dict()
    if spec.qtable:
        import json

        recorded = json.loads(Path(spec.qtable).read_text(encoding="utf-8")).get("params") or {}
        return Params.from_meta(recorded).as_dict()
    return params.as_dict()


def start_worker(meta_rules: str | None = None) -> None:
    """The initializer of an evaluation's worker process: leave SIGINT to the parent (which ends
    the workers), and consult the user's meta-rule file, if any, in this process's SWI-Prolog, so
    that the agent's episodes run there with the same cognitive level as in the parent."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if meta_rules:
        from qlkb.instinctive.engine import engine

        engine().load_meta_rules(meta_rules)


def job_class(spec: ControllerSpec, decisions: str) -> str:
    """The cost class (:func:`qlkb.experiments.progress.cost_class`) of ``spec``'s episodes."""
    return cost_class(spec.kind, decisions, spec.kind in TABULAR_KINDS and spec.body == "omni")


def progress_reporter(specs: Sequence[ControllerSpec], per_spec: int, decisions: str, **options) -> Progress:
    """A :class:`Progress` for ``per_spec`` episodes of every spec (``options`` go to it)."""
    total: dict[str, int] = {}
    for spec in specs:
        klass = job_class(spec, decisions)
        total[klass] = total.get(klass, 0) + per_spec
    return Progress(total, **options)

"""The paper's evaluation (section 4, Figure 6): success rate against the number of obstacles.

For every obstacle count the same seeded random scenarios are run by every controller, so
controllers are compared on identical worlds. A fraction of each scenario's obstacles move (at
random headings and speeds, bouncing off the walls; see :func:`qlkb.reactive.world.random_scenario`).
Rates come with 95 % Wilson score intervals.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from qlkb.params import Params, SimParams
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

    @property
    def label(self) -> str:
        return self.kind if self.body == "omni" else f"{self.kind}@{self.body}"

    @property
    def kb_name(self) -> str:
        from pathlib import Path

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


def build_body(name: str):
    """A fresh body by name: ``omni`` (the F180 robot) or ``humanoid`` (qlkb.reactive.humanoid)."""
    if name == "omni":
        from qlkb.reactive.bodies import OmniBody

        return OmniBody()
    if name == "humanoid":
        from qlkb.reactive.humanoid import HumanoidBody

        return HumanoidBody()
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


def evaluate(specs: Sequence[ControllerSpec], obstacle_counts: Sequence[int], n_scenarios: int, seed: int,
             params: Params, sim: SimParams, dynamic_fraction: float = 0.5,
             progress: Callable[[int], None] | None = None) -> list[dict]:
    """Run every controller on the same ``n_scenarios`` scenarios per obstacle count."""
    rows = []
    for spec in specs:
        controller = build_controller(spec)
        for n in obstacle_counts:
            outcomes, times = [], []
            for i in range(n_scenarios):
                episode = run_episode(evaluation_scenario(seed, n, i, dynamic_fraction, params, sim),
                                      controller, params, sim, build_body(spec.body))
                outcomes.append(episode.outcome)
                times.append(episode.time)
                if progress is not None:
                    progress(1)
            rows.append(summarise(spec, n, dynamic_count(n, dynamic_fraction), outcomes, times))
    return rows

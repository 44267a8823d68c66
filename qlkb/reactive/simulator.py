"""The reactive level's simulator: the omnidirectional robot executing compass behaviours.

Each tick of ``params.dt`` seconds:

1. the reactive level senses (:func:`qlkb.reactive.sensing.sense`) for the current goal;
2. the controller decides: for the knowledge-based agent the instinctive level picks the
   behaviour from the KB and the cognitive level's meta-rules may change the goal or the KB;
3. the reactive level executes: the robot takes one compass move of ``speed · dt`` (clipped at
   the walls) or holds still; obstacles and the ball move;
4. physical contact of the robot's and an obstacle's circles ends the episode as a collision.

The episode is a success when the controller has reached every goal, a timeout after
``sim.max_time`` seconds.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from qlkb.params import Params, SimParams
from qlkb.reactive.bodies import STOP, Body, OmniBody  # noqa: F401 (STOP is part of this module's API)
from qlkb.reactive.sensing import Sensed, sense
from qlkb.reactive.world import ObstacleField, Scenario, bounce_walls


@dataclass(frozen=True)
class Command:
    """A controller's answer for one tick.

    action: a compass index or STOP; advance: the current goal is reached, pursue the next one;
    rule/cf/kb: which rule of which KB chose the action (empty for baselines); events: what the
    cognitive level did this tick, as (meta_rule, description) pairs.
    """

    action: int
    advance: bool = False
    rule: str = ""
    cf: float = 0.0
    kb: str = ""
    mode: str = ""
    events: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class View:
    """What a controller is given each tick: the percept and the positions it came from."""

    tick: int
    sensed: Sensed
    robot: np.ndarray
    goal: np.ndarray
    goal_index: int
    obstacles: ObstacleField


class Controller(Protocol):
    """Anything that can drive the robot: the KB agent and the baselines."""

    name: str

    def reset(self, scenario: Scenario, params: Params, sim: SimParams) -> None: ...

    def act(self, view: View) -> Command: ...


@dataclass
class Episode:
    """One run: its outcome and everything needed to draw and explain it."""

    outcome: str                      # success, collision or timeout
    ticks: int
    time: float
    goals_reached: int
    robot: np.ndarray                 # (ticks + 1, 2)
    goal: np.ndarray                  # (ticks + 1, 2): the goal pursued at each tick
    obstacles: np.ndarray             # (ticks + 1, n, 2)
    zones: np.ndarray                 # (ticks,) zone at each tick
    actions: np.ndarray               # (ticks,) compass index or STOP
    goal_index: np.ndarray            # (ticks,)
    rules: list[str] = field(default_factory=list)
    kbs: list[str] = field(default_factory=list)
    modes: list[str] = field(default_factory=list)
    events: list[tuple[int, str, str]] = field(default_factory=list)  # (tick, meta_rule, what)
    contact_obstacle: int = -1
    controller: str = ""
    scenario: str = ""
    body: str = "omni"

    def rule_counts(self) -> dict[str, int]:
        return dict(sorted(Counter(r for r in self.rules if r).items(),
                           key=lambda kv: (-kv[1], kv[0])))

    def summary(self) -> dict:
        """A JSON-ready summary (no trajectories)."""
        return {
            "scenario": self.scenario, "controller": self.controller, "body": self.body,
            "outcome": self.outcome,
            "ticks": self.ticks, "time": round(self.time, 3), "goals_reached": self.goals_reached,
            "rules_fired": self.rule_counts(),
            "switches": [{"tick": t, "meta_rule": m, "what": w} for t, m, w in self.events],
            "contact_obstacle": self.contact_obstacle,
        }


class Recorder:
    """The record of an episode as it runs: positions after every tick, the decision of every tick."""

    def __init__(self, robot: np.ndarray, goal: np.ndarray, obstacles: np.ndarray):
        self.robot, self.goal, self.obstacles = [robot.copy()], [goal.copy()], [obstacles.copy()]
        self.zones: list[int] = []
        self.actions: list[int] = []
        self.goal_index: list[int] = []
        self.rules: list[str] = []
        self.kbs: list[str] = []
        self.modes: list[str] = []
        self.events: list[tuple[int, str, str]] = []

    def decision(self, tick: int, sensed: Sensed, cmd: Command, goal_index: int) -> None:
        self.zones.append(sensed.zone)
        self.actions.append(cmd.action)
        self.goal_index.append(goal_index)
        self.rules.append(cmd.rule)
        self.kbs.append(cmd.kb)
        self.modes.append(cmd.mode)
        self.events.extend((tick, m, w) for m, w in cmd.events)

    def positions(self, robot: np.ndarray, goal: np.ndarray, obstacles: np.ndarray) -> None:
        self.robot.append(robot.copy())
        self.goal.append(goal.copy())
        self.obstacles.append(obstacles.copy())

    def fields(self) -> dict:
        """The recorded arrays, as keyword arguments of :class:`Episode`."""
        return dict(
            robot=np.array(self.robot), goal=np.array(self.goal),
            obstacles=np.array(self.obstacles).reshape(len(self.obstacles), -1, 2),
            zones=np.array(self.zones, dtype=np.int64), actions=np.array(self.actions, dtype=np.int64),
            goal_index=np.array(self.goal_index, dtype=np.int64), rules=self.rules, kbs=self.kbs,
            modes=self.modes, events=self.events,
        )


def run_episode(scenario: Scenario, controller: Controller, params: Params, sim: SimParams,
                body: Body | None = None) -> Episode:
    """Run ``controller`` in ``scenario`` with ``body`` (default: the omnidirectional robot)
    until success, collision or timeout."""
    body = body or OmniBody()
    controller.reset(scenario, params, sim)
    obstacles = ObstacleField(scenario)
    goals = [np.array([g.x, g.y], dtype=np.float64) for g in scenario.goals]
    goal_vel = [np.array([g.vx, g.vy], dtype=np.float64) for g in scenario.goals]
    robot = body.reset(scenario, params).copy()
    contact = params.robot_radius + obstacles.radius
    max_ticks = int(round(sim.max_time / params.dt))
    record = Recorder(robot, goals[0], obstacles.pos)
    goal_index = 0
    outcome, contact_with = "timeout", -1
    ball_radius = np.array([sim.ball_radius])
    tick = 0
    while tick < max_ticks:
        sensed = sense(robot, goals[goal_index], obstacles.pos, obstacles.radius, obstacles.vel,
                       obstacles.moving, params)
        cmd = controller.act(View(tick, sensed, robot, goals[goal_index], goal_index, obstacles))
        record.decision(tick, sensed, cmd, goal_index)
        if cmd.advance:
            goal_index += 1
            if goal_index == len(goals):
                outcome = "success"
                tick += 1
                record.positions(robot, goals[-1], obstacles.pos)
                break
        robot = body.execute(cmd.action, params.dt).copy()
        obstacles.step(params.dt)
        for g, v in zip(goals, goal_vel):
            if v.any():
                g += v * params.dt
                bounce_walls(g[None, :], v[None, :], ball_radius, scenario.field_length,
                             scenario.field_width)
        tick += 1
        record.positions(robot, goals[goal_index], obstacles.pos)
        if len(contact):
            gaps = np.hypot(*(obstacles.pos - robot).T) - contact
            if (gaps < 0).any():
                outcome, contact_with = "collision", int(np.argmin(gaps))
                break
    return Episode(
        outcome=outcome, ticks=tick, time=tick * params.dt, goals_reached=goal_index,
        contact_obstacle=contact_with, controller=controller.name, scenario=scenario.name, body=body.name,
        **record.fields(),
    )

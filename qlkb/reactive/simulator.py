"""The reactive level's simulator: the omnidirectional robot executing compass behaviours.

Each tick of ``params.dt`` seconds:

1. the reactive level senses (:func:`qlkb.reactive.sensing.sense`) for the current goal;
2. the controller decides: for the knowledge-based agent the instinctive level picks the
   behaviour from the KB and the cognitive level's meta-rules may change the goal or the KB;
3. the reactive level executes: the robot takes one compass move of ``speed · dt`` (clipped at
   the walls) or holds still; obstacles and the ball move;
4. physical contact of the robot's and an obstacle's circles ends the episode as a collision;
5. the world decides whether the goal is reached: the robot's centre within ``params.rad_vz`` of
   the goal's (the victory zone's test, :func:`goal_reached`). The simulator then moves on to the
   next goal, which the controller sees in :attr:`View.goal_index`, and logs a ``goal_reached``
   event at the tick count when it happened.

The episode is a success when the robot has reached every goal, a timeout after ``sim.max_time``
seconds. A controller's claim of success (``Command.advance``, a KB's ``success`` conclusion)
never ends a goal or the episode: it is logged as a ``false_claim`` event. A controller can end
the episode honestly with ``Command.outcome`` (``unreachable`` or ``gave_up``), giving its reason
as an event of that tick.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field
from typing import NamedTuple, Protocol

import numpy as np

from qlkb.params import Params, SimParams
from qlkb.reactive.bodies import STOP, Body, OmniBody  # noqa: F401 (STOP is part of this module's API)
from qlkb.reactive.sensing import Sensed, sense
from qlkb.reactive.world import ObstacleField, Scenario, bounce_walls, touching


class Command(NamedTuple):
    """A controller's answer for one tick (a named tuple, immutable; ``cmd._replace(...)`` for a changed copy).

    action: a compass index or STOP; advance: the controller claims the current goal is reached
    (only logged: the world decides, see :func:`goal_reached`); rule/cf/kb: which rule of which
    KB chose the action (empty for baselines); events: what the cognitive level did this tick,
    as (meta_rule, description) pairs; outcome: ``""`` to carry on, or ``"unreachable"`` /
    ``"gave_up"`` to abandon the episode, with the reason as the text of an event of this tick;
    velocity: a continuous velocity (vx, vy) in m/s for controllers with continuous headings,
    which the omnidirectional body executes (clipped to ``params.speed`` and at the walls),
    ``action`` then being the nearest compass move, for the record.
    """

    action: int
    advance: bool = False
    rule: str = ""
    cf: float = 0.0
    kb: str = ""
    mode: str = ""
    events: tuple[tuple[str, str], ...] = ()
    outcome: str = ""
    velocity: tuple[float, float] | None = None


#: How a controller may end an episode itself (Command.outcome).
ABANDON_OUTCOMES = ("unreachable", "gave_up")
#: Every outcome of an episode: the world's three and the controller's honest two.
OUTCOMES = ("success", "collision", "timeout", *ABANDON_OUTCOMES)


class View(NamedTuple):
    """What a controller is given each tick: the percept and the positions it came from (a named
    tuple, immutable)."""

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

    outcome: str                      # one of OUTCOMES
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
    reason: str = ""                  # why the controller gave up or found the goal unreachable

    @property
    def false_claims(self) -> int:
        """How many times the controller claimed success where the world saw no goal reached."""
        return sum(m == "false_claim" for _, m, _ in self.events)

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
            "kbs_used": dict(sorted(Counter(k for k in self.kbs if k).items())),
            "switches": [{"tick": t, "meta_rule": m, "what": w} for t, m, w in self.events],
            "contact_obstacle": self.contact_obstacle, "reason": self.reason,
        }

    def trajectory(self, dt: float, digits: int = 6) -> dict:
        """The episode tick by tick, JSON-ready (positions in m rounded to ``digits`` decimals).

        ``t``, ``robot``, ``goal`` (the goal pursued) and ``obstacles`` (one [x, y] per obstacle)
        have ticks + 1 entries, the start first; ``zone``, ``action`` (a compass move, or
        ``stop``), ``goal_index``, ``rule``, ``kb`` and ``mode`` have one per decision (tick);
        ``events`` are the cognitive level's and the world's events with their time.
        """
        from qlkb.learning.abstraction import ACTIONS, ZONE_NAMES

        def points(a: np.ndarray) -> list:
            return np.round(a.astype(np.float64), digits).tolist()

        n = len(self.robot)
        return {
            "dt": dt,
            "t": [round(k * dt, digits) for k in range(n)],
            "robot": points(self.robot), "goal": points(self.goal), "obstacles": points(self.obstacles),
            "zone": [ZONE_NAMES[int(z)] for z in self.zones],
            "action": [ACTIONS[int(a)] if 0 <= int(a) < len(ACTIONS) else "stop" for a in self.actions],
            "goal_index": [int(g) for g in self.goal_index],
            "rule": list(self.rules), "kb": list(self.kbs), "mode": list(self.modes),
            "events": [{"tick": k, "t": round(k * dt, digits), "meta_rule": m, "what": w} for k, m, w in self.events],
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


def goal_reached(robot: np.ndarray, goal: np.ndarray, params: Params) -> bool:
    """The world's test of a goal: the robot's centre within ``params.rad_vz`` of the goal's
    (the victory zone of eq. 2)."""
    return math.hypot(float(goal[0] - robot[0]), float(goal[1] - robot[1])) <= params.rad_vz


def advance_reached(scenario: Scenario, goals: list[np.ndarray], index: int, robot: np.ndarray, params: Params,
                    tick: int, events: list[tuple[int, str, str]]) -> int:
    """The index of the first goal from ``index`` on that the robot has not reached (the world's
    test), logging a ``goal_reached`` event at ``tick`` for each one it has."""
    while index < len(goals) and goal_reached(robot, goals[index], params):
        d = math.hypot(float(goals[index][0] - robot[0]), float(goals[index][1] - robot[1]))
        name = scenario.goals[index].name or f"goal_{index}"
        events.append((tick, "goal_reached", f"{name} reached (world: d_rg={d:.3f} m)"))
        index += 1
    return index


def claim_events(cmd: Command, d_rg: float, controller: str) -> tuple[tuple[str, str], ...]:
    """The ``false_claim`` event for a command that claims success, else nothing.

    The world moves on to the next goal as soon as the robot is within ``rad_vz`` of it, before
    the controller is asked again, so any claim a controller makes is one the world did not see.
    """
    if not cmd.advance:
        return ()
    who = "/".join(x for x in (cmd.kb or controller, cmd.rule) if x)
    return (("false_claim", f"{who} claimed success at d_rg={d_rg:.3f} m"),)


def abandon_reason(cmd: Command) -> str:
    """The reason a command gives for its ``outcome``; ValueError for a bad outcome or none."""
    if cmd.outcome not in ABANDON_OUTCOMES:
        raise ValueError(f"a controller can end an episode as {' or '.join(ABANDON_OUTCOMES)}, "
                         f"not {cmd.outcome!r}")
    reasons = [what for name, what in cmd.events if name != "false_claim"]
    if not reasons:
        raise ValueError(f"a controller that ends an episode as {cmd.outcome} must give the reason "
                         "as an event of that tick")
    return reasons[-1]


def run_episode(scenario: Scenario, controller: Controller, params: Params, sim: SimParams,
                body: Body | None = None) -> Episode:
    """Run ``controller`` in ``scenario`` with ``body`` (default: the omnidirectional robot)
    until success, collision, timeout, or the controller's honest ``unreachable``/``gave_up``."""
    body = body or OmniBody()
    controller_params = getattr(body, "controller_params", None)
    controller.reset(scenario, controller_params(params) if controller_params else params, sim)
    obstacles = ObstacleField(scenario)
    goals = [np.array([g.x, g.y], dtype=np.float64) for g in scenario.goals]
    goal_vel = [np.array([g.vx, g.vy], dtype=np.float64) for g in scenario.goals]
    moving_goals = [(g, v) for g, v in zip(goals, goal_vel) if v.any()]  # a still goal never moves
    robot = body.reset(scenario, params).copy()
    contact = params.robot_radius + obstacles.radius
    max_ticks = int(round(sim.max_time / params.dt))
    record = Recorder(robot, goals[0], obstacles.pos)
    outcome, contact_with, reason = "timeout", -1, ""
    ball_radius = np.array([sim.ball_radius])
    tick = 0

    goal_index = advance_reached(scenario, goals, 0, robot, params, tick, record.events)
    if goal_index == len(goals):
        outcome = "success"
    while outcome == "timeout" and tick < max_ticks:
        sensed = sense(robot, goals[goal_index], obstacles.pos, obstacles.radius, obstacles.vel,
                       obstacles.moving, params)
        cmd = controller.act(View(tick, sensed, robot, goals[goal_index], goal_index, obstacles))
        claims = claim_events(cmd, sensed.d_rg, controller.name)
        if claims:
            cmd = cmd._replace(events=cmd.events + claims)
        record.decision(tick, sensed, cmd, goal_index)
        if cmd.outcome:
            outcome, reason = cmd.outcome, abandon_reason(cmd)
            tick += 1
            record.positions(robot, goals[goal_index], obstacles.pos)
            break
        if cmd.velocity is None:
            robot = body.execute(cmd.action, params.dt).copy()
        else:
            execute_velocity = getattr(body, "execute_velocity", None)
            if execute_velocity is None:
                raise ValueError(f"the {body.name} body executes compass moves only, not the continuous "
                                 f"velocity of controller {controller.name}")
            robot = execute_velocity(cmd.velocity, params.dt).copy()
        obstacles.step(params.dt)
        for g, v in moving_goals:
            g += v * params.dt
            bounce_walls(g[None, :], v[None, :], ball_radius, scenario.field_length, scenario.field_width)
        tick += 1
        if len(contact):
            touched = touching(obstacles.pos, float(robot[0]), float(robot[1]), contact)
            if touched >= 0:
                outcome, contact_with = "collision", touched
                record.positions(robot, goals[goal_index], obstacles.pos)
                break
        goal_index = advance_reached(scenario, goals, goal_index, robot, params, tick, record.events)
        record.positions(robot, goals[min(goal_index, len(goals) - 1)], obstacles.pos)
        if goal_index == len(goals):
            outcome = "success"
    return Episode(
        outcome=outcome, ticks=tick, time=tick * params.dt, goals_reached=goal_index,
        contact_obstacle=contact_with, controller=controller.name, scenario=scenario.name, body=body.name,
        reason=reason, **record.fields(),
    )

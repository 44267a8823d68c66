"""Lockstep batches of agent episodes: every tick of every episode decided by Prolog, one call per tick.

The knowledge-based agent (:class:`qlkb.cognitive.agent.KBAgent`) cannot be memoised: its
meta-rules keep state. Run one episode at a time, each tick crosses from Python into Prolog
and back. Here the episodes of a chunk run side by side, one tick at a time: each in-flight
episode senses and builds its percept and situation (with :meth:`KBAgent.prepare`, the very code
the per-tick agent runs), then ONE call, ``batch:tick_all/4`` (prolog/batch.pl, a tick of
``cognitive:tick/4`` for every agent), decides for all of them, and each executes its answer
(:meth:`KBAgent.finish`) and steps its world. Episodes that end drop out; the next scenarios of
the chunk join in their place, up to ``width`` at once.

Most episodes (one still goal: the evaluation's random grid, the hard suite) run in the compiled
loop of :mod:`qlkb.experiments.lockstep`: the batch's worlds in arrays, one compiled call a tick
that senses for every episode and lays out the terms' values, the one call into Prolog, one
compiled call that executes every answer and steps every world. The others are each stepped by
:class:`EpisodeRun`, the loop of :func:`qlkb.reactive.simulator.run_episode` for the
omnidirectional body, split at the controller's decision, with the same operations in the same
order (the simulator's own functions: sensing, the body, the obstacle field, the world's goal
test; obstacles without paths of waypoints are stepped by compiled code that does what
ObstacleField.step does for them, as :mod:`qlkb.experiments.fast` does). Either way batched runs
give the per-tick reference's records exactly (``tests/test_batch.py`` and
``tests/test_lockstep.py`` check it, scenario by scenario).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from qlkb.cognitive.agent import KBAgent, TickInputs
from qlkb.experiments.fast import step_bouncing_touch
from qlkb.instinctive.engine import CognitiveCommand, engine
from qlkb.params import Params, SimParams
from qlkb.reactive.bodies import OmniBody
from qlkb.reactive.sensing import sense
from qlkb.reactive.simulator import View, abandon_reason, advance_reached, claim_events
from qlkb.reactive.world import ObstacleField, Scenario, bounce_walls


class EpisodeRun:
    """One episode of ``agent`` in ``scenario`` (omnidirectional body), a tick at a time:
    :meth:`prepare` the tick's percept and situation, then :meth:`apply` the cognitive level's
    answer; :attr:`finished` once it has ended. What it records is what the evaluation's
    records need: the outcome, ticks, positions (for the path and the clearance), the events
    and the reason."""

    def __init__(self, scenario: Scenario, agent: KBAgent, params: Params, sim: SimParams):
        self.scenario, self.agent, self.params = scenario, agent, params
        agent.reset(scenario, params, sim)
        self.body = OmniBody()
        self.obstacles = ObstacleField(scenario)
        self.goals = [np.array([g.x, g.y], dtype=np.float64) for g in scenario.goals]
        self.goal_vel = [np.array([g.vx, g.vy], dtype=np.float64) for g in scenario.goals]
        self.moving_goals = [(g, v) for g, v in zip(self.goals, self.goal_vel) if v.any()]
        self.robot = self.body.reset(scenario, params).copy()
        self.contact = params.robot_radius + self.obstacles.radius
        self.max_ticks = int(round(sim.max_time / params.dt))
        self.robots = [self.robot.copy()]
        self.positions = [self.obstacles.pos.copy()]
        self.events: list[tuple[int, str, str]] = []
        self.outcome, self.reason, self.tick = "timeout", "", 0
        self.ball_radius = np.array([sim.ball_radius])
        # without paths of waypoints, the obstacles are stepped by compiled code (world.step_bouncing)
        self.compiled = not any(self.obstacles.paths) and len(self.obstacles.pos) > 0
        self.bouncing = self.obstacles.moving.copy()
        self.goal_index = advance_reached(scenario, self.goals, 0, self.robot, params, 0, self.events)
        if self.goal_index == len(self.goals):
            self.outcome = "success"

    @property
    def finished(self) -> bool:
        return self.outcome != "timeout" or self.tick >= self.max_ticks

    def prepare(self) -> TickInputs:
        obstacles, goal = self.obstacles, self.goals[self.goal_index]
        self.sensed = sense(self.robot, goal, obstacles.pos, obstacles.radius, obstacles.vel, obstacles.moving,
                            self.params)
        return self.agent.inputs(View(self.tick, self.sensed, self.robot, goal, self.goal_index, obstacles))

    def apply(self, c: CognitiveCommand) -> None:
        params, obstacles = self.params, self.obstacles
        cmd = self.agent.finish(c)
        if cmd.advance:
            cmd = cmd._replace(events=cmd.events + claim_events(cmd, self.sensed.d_rg, self.agent.name))
        if cmd.events:
            self.events.extend((self.tick, m, w) for m, w in cmd.events)
        if cmd.outcome:
            self.outcome, self.reason = cmd.outcome, abandon_reason(cmd)
            self.tick += 1
            self._positions()
            return
        self.robot = self.body.execute(cmd.action, params.dt).copy()
        if self.compiled:  # the obstacles' step and the collision test in one compiled call
            touch = step_bouncing_touch(obstacles.pos, obstacles.vel, obstacles.radius, self.bouncing,
                                        obstacles.length, obstacles.width, params.dt, self.robot[0], self.robot[1],
                                        self.contact)
        else:
            obstacles.step(params.dt)
            touch = bool(len(self.contact)) and bool((np.hypot(*(obstacles.pos - self.robot).T)
                                                       - self.contact < 0).any())
        for g, v in self.moving_goals:
            g += v * params.dt
            bounce_walls(g[None, :], v[None, :], self.ball_radius, self.scenario.field_length,
                         self.scenario.field_width)
        self.tick += 1
        if touch:
            self.outcome = "collision"
            self._positions()
            return
        self.goal_index = advance_reached(self.scenario, self.goals, self.goal_index, self.robot, params,
                                          self.tick, self.events)
        self._positions()
        if self.goal_index == len(self.goals):
            self.outcome = "success"

    def _positions(self) -> None:
        self.robots.append(self.robot.copy())
        self.positions.append(self.obstacles.pos.copy())

    def trajectories(self) -> tuple[np.ndarray, np.ndarray]:
        """The robot's positions (ticks + 1, 2) and the obstacles' (ticks + 1, n, 2), as the simulator records them."""
        return np.array(self.robots), np.array(self.positions).reshape(len(self.positions), -1, 2)


def run_lockstep(agents: Sequence[KBAgent], scenarios: Sequence[Scenario], params: Params, sim: SimParams,
                 done: Callable[[int, Any], None], width: int | None = None,
                 timing: dict[str, float] | None = None) -> int:
    """Run every scenario with the agents, ``len(agents)`` (or ``width``, if smaller) at once, in
    lockstep: one ``batch:tick_all/4`` call per tick for all the episodes in flight. Each episode,
    as it ends, is given to ``done`` with its scenario's index: an :class:`EpisodeRun`, or a
    :class:`qlkb.experiments.lockstep.Finished` (its ``outcome``, ``tick``, ``events`` and
    ``reason`` are the same; :func:`episode_metrics` gives the path and clearance of either).
    Returns how many calls into ``tick_all`` were made.

    The scenarios the compiled loop can run (:func:`qlkb.experiments.lockstep.compiled_ok`: one
    still goal), with agents it can run (:func:`~qlkb.experiments.lockstep.agent_ok` and
    :func:`~qlkb.experiments.lockstep.senses_alike`), run there
    (:func:`~qlkb.experiments.lockstep.run_compiled`); the others then run with
    :class:`EpisodeRun`, one batch after the other.

    With a ``timing`` dict, adds to it the CPU seconds of the process (``time.process_time``;
    Prolog runs in this thread) of each part: ``start``
    (joining episodes), ``prepare`` (sensing, percepts and situations), ``call`` (the call into
    Prolog, crossing included), ``prolog`` (the ticks' CPU time inside Prolog), ``apply``
    (executing, stepping the worlds, ending episodes), and ``agent_ticks``; the compiled loop
    also ``build`` and ``read`` (building the batch's terms, reading its answers: parts of
    ``call``) and ``mission`` (the calls of ``start_mission/3``, part of ``start``); and
    ``prolog_full``, ``agent_ticks_full``: ``prolog`` and ``agent_ticks`` of the calls that tick
    the whole batch (``width`` agents, before the last episodes drain it)."""
    from qlkb.experiments.lockstep import agent_ok, compiled_ok, run_compiled, senses_alike

    width = len(agents) if width is None else min(width, len(agents))
    if width < 1:
        raise ValueError("a lockstep batch needs at least one agent")
    agents = agents[:width]
    jobs = list(enumerate(scenarios))
    fast = all(agent_ok(a) for a in agents) and senses_alike(agents)
    compiled = [(i, s) for i, s in jobs if fast and compiled_ok(s)]
    others = [(i, s) for i, s in jobs if not (fast and compiled_ok(s))]
    calls = run_compiled(agents, compiled, params, sim, done, timing) if compiled else 0
    return calls + (run_episodes(agents, others, params, sim, done, timing) if others else 0)


def episode_start(scenario: Scenario, agent: KBAgent, params: Params, sim: SimParams,
                  start: Callable[[str, list[tuple[str, str]], dict], None] | None = None,
                  obstacles: ObstacleField | None = None
                  ) -> tuple[str, int, list[tuple[int, str, str]], str, float, float] | None:
    """Start ``agent``'s mission in ``scenario`` as :class:`EpisodeRun` does; if the episode ends
    before its first tick (the goal reached at the start, or no time), its (outcome, ticks,
    events, reason, path length, least clearance), else None: the agent has then taken its
    first view of the world, as :meth:`KBAgent.inputs` does on the first tick. ``start``: how
    the mission is started (:meth:`KBAgent.reset`); ``obstacles``: the scenario's ObstacleField
    at the start, if made already (it is not changed)."""
    agent.reset(scenario, params, sim, start)
    obstacles = ObstacleField(scenario) if obstacles is None else obstacles
    goals = [np.array([g.x, g.y], dtype=np.float64) for g in scenario.goals]
    robot = np.array(scenario.robot, dtype=np.float64)
    events: list[tuple[int, str, str]] = []
    outcome = "success" if advance_reached(scenario, goals, 0, robot, params, 0, events) == len(goals) else "timeout"
    if outcome == "timeout" and int(round(sim.max_time / params.dt)) > 0:
        if agent.deliberate and agent._first:
            agent._world_from_view(obstacles)
        return None
    radii = np.array([o.radius for o in scenario.obstacles])
    from qlkb.experiments.evaluate import _metrics

    path, gap = _metrics(robot[None, :], obstacles.pos[None, :, :], radii, params.robot_radius)
    return outcome, 0, events, "", path, (gap if radii.size else math.inf)


def run_episodes(agents: Sequence[KBAgent], jobs: Sequence[tuple[int, Scenario]], params: Params, sim: SimParams,
                 done: Callable[[int, Any], None], timing: dict[str, float] | None = None) -> int:
    """:func:`run_lockstep` with an :class:`EpisodeRun` for each episode (any scenario, any
    agent): the scenarios of ``jobs`` ((index, scenario)), ``len(agents)`` at once."""
    from time import process_time

    clock = process_time if timing is not None else None
    e = engine()
    free = deque(agents)
    queue = deque(jobs)
    active: list[tuple[int, EpisodeRun]] = []
    calls = 0
    while queue or active:
        t0 = clock() if clock else 0.0
        while queue and free:
            index, scenario = queue.popleft()
            run = EpisodeRun(scenario, free.popleft(), params, sim)
            if run.finished:
                free.append(run.agent)
                done(index, run)
            else:
                active.append((index, run))
        if not active:
            continue
        t1 = clock() if clock else 0.0
        inputs = [run.prepare() for _, run in active]
        agent_ids = [run.agent.agent_id for _, run in active]
        t2 = clock() if clock else 0.0
        commands, inside = e.cognitive_tick_batch(agent_ids, inputs, timed=timing is not None)
        if timing is not None:
            timing["prolog"] = timing.get("prolog", 0.0) + inside
            timing["agent_ticks"] = timing.get("agent_ticks", 0) + len(active)
            if len(active) == len(agents):  # a call of the whole batch
                timing["prolog_full"] = timing.get("prolog_full", 0.0) + inside
                timing["agent_ticks_full"] = timing.get("agent_ticks_full", 0) + len(active)
        t3 = clock() if clock else 0.0
        calls += 1
        still = []
        for (index, run), c in zip(active, commands):
            run.apply(c)
            if run.finished:
                free.append(run.agent)
                done(index, run)
            else:
                still.append((index, run))
        active = still
        if timing is not None:
            t4 = clock()
            for key, seconds in (("start", t1 - t0), ("prepare", t2 - t1), ("call", t3 - t2), ("apply", t4 - t3)):
                timing[key] = timing.get(key, 0.0) + seconds
    return calls


_POOLS: dict[tuple[str, str], list[KBAgent]] = {}


def agent_pool(kb_path: str, escape_path: str, n: int) -> list[KBAgent]:
    """``n`` agents of the KB (and escape KB) of these files, kept for the process's later batches
    (each agent's mission is started again for every episode it runs)."""
    pool = _POOLS.setdefault((kb_path, escape_path), [])
    if len(pool) < n:
        e = engine()
        kb = e.load_kb(kb_path)
        escape = e.load_kb(escape_path) if escape_path else None
        pool += [KBAgent(kb, escape) for _ in range(n - len(pool))]
    return pool[:n]


def episode_metrics(run: Any) -> tuple[float, float]:
    """Path length and smallest surface gap of a finished run (an :class:`EpisodeRun` or a
    :class:`qlkb.experiments.lockstep.Finished`), as the evaluation computes them."""
    from qlkb.experiments.evaluate import _metrics

    if not isinstance(run, EpisodeRun):  # the compiled loop kept them as it went
        return run.path, run.gap
    robot, obstacles = run.trajectories()
    radii = np.array([o.radius for o in run.scenario.obstacles])
    path, gap = _metrics(robot, obstacles, radii, run.params.robot_radius)
    return path, (gap if radii.size else math.inf)

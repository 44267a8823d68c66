"""The knowledge-based agent: the paper's Concurrent Autonomous Agent with its three levels.

The reactive level (the simulator, or another body) senses and executes; this controller turns
what it senses into the percept and the situation, and hands them to the cognitive level
(``tick/4`` of prolog/cognitive.pl), which asks the instinctive level (``decide/5`` of
prolog/instinctive.pl) with the KB of the current goal, applies its meta-rules and answers with
the behaviour to execute. All decisions are made in Prolog.

With ``SimParams.deliberate`` (the default) the cognitive level also gets the geometry: the field
and the robot (a ``world`` option), the static obstacles (once, at the mission's start), and each
tick the robot's and the goal's positions and the obstacles near enough to matter to its safety
shield. It can then plan round obstacles (subgoals), veto unsafe moves, and end an episode
honestly (``Command.outcome``: ``unreachable`` or ``gave_up``). The agent follows the world's
goal index: when the world says a goal is reached, the cognitive level's agenda is told
(``goal_reached/3``).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from qlkb.instinctive.engine import CognitiveCommand, KnowledgeBase, engine
from qlkb.learning.abstraction import ACTIONS, SAFE
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import Sensed, escape_point, sense
from qlkb.reactive.simulator import STOP, Command, View
from qlkb.reactive.world import ObstacleField, Scenario

_agent_ids = itertools.count(1)


class KBAgent:
    """Drives the robot with KBs through the cognitive and instinctive levels."""

    def __init__(self, kb: KnowledgeBase, escape_kb: KnowledgeBase | None = None,
                 goal_kbs: dict[int, KnowledgeBase] | None = None, name: str | None = None):
        self.kb = kb
        self.escape_kb = escape_kb
        self.goal_kbs = goal_kbs or {}
        self.name = name or f"agent:{kb.name}"
        self.engine = engine()
        self.agent_id = f"robot_{next(_agent_ids)}"

    def reset(self, scenario: Scenario, params: Params, sim: SimParams) -> None:
        self.scenario, self.params, self.sim = scenario, params, sim
        goals = [(g.name if g.name else f"goal_{i}", self.goal_kbs.get(i, self.kb).name)
                 for i, g in enumerate(scenario.goals)]
        options: dict = {"surround_quadrants": sim.surround_quadrants, "stop_patience": sim.stop_patience,
                         "oscillation_window": sim.oscillation_window, "detour_ticks": sim.detour_ticks}
        if self.escape_kb is not None:
            options["escape_kb"] = self.escape_kb.name
        self.deliberate = sim.deliberate
        if self.deliberate:
            p = params
            options["world"] = ("world", float(scenario.field_length), float(scenario.field_width),
                                float(p.robot_radius), float(p.obstacle_radius), float(p.step_length),
                                float(p.dt), float(p.rad_vz), float(p.rad_col), float(p.rad_nz))
            options["static_obstacles"] = [("o", float(o.x), float(o.y), float(o.radius))
                                           for o in scenario.obstacles if not o.moving]
            self._options, self._goals = options, goals
            options.update(shield_horizon=float(sim.shield_horizon), shield_margin=float(sim.shield_margin),
                           plan_resolution=float(sim.plan_resolution), plan_margin=float(sim.plan_margin),
                           waypoint_reach=float(sim.waypoint_reach), plan_budget=sim.plan_budget,
                           progress_efficiency=float(sim.progress_efficiency),
                           plan_ahead="true" if sim.plan_ahead else "false",
                           give_up_ticks=max(1, int(round(sim.give_up_time / params.dt))))
            # The shield senses an obstacle whose surface could come within its margin of the robot's
            # during its horizon (or, a static one, during one move), with a step to spare.
            self._reach_static = float(sim.shield_margin + 2 * p.step_length)
            self._horizon = float(sim.shield_horizon)
            self._reach_moving = float(sim.shield_margin + p.step_length + sim.shield_horizon * p.speed)
            fastest = max([math.hypot(o.vx, o.vy) for o in scenario.obstacles]
                          + [o.speed for o in scenario.obstacles], default=0.0)
            # Beyond this surface gap from the closest obstacle, none can matter to the shield.
            self._reach_any = max(self._reach_static, self._reach_moving + self._horizon * fastest)
            self._first = True
        self.engine.start_mission(self.agent_id, [(n, k) for n, k in goals], options)
        self.best = math.inf
        self.goal_index = 0
        self.mode = "go"

    @staticmethod
    def _facts(s: Sensed) -> list:
        zone, target, obstacle, direction = s.facts()
        return [("robot", "zone", zone), ("target", "quadrant", target),
                ("obstacle", "quadrant", obstacle), ("target", "direction", direction)]

    def _sensed_obstacles(self, robot: np.ndarray, obs: ObstacleField) -> list:
        """The obstacles the shield must see: o(X, Y, R, VX, VY) for each that could come close."""
        if not len(obs.pos):
            return []
        rel = obs.pos - robot
        gap = np.hypot(rel[:, 0], rel[:, 1]) - obs.radius - self.params.robot_radius
        speed = np.hypot(obs.vel[:, 0], obs.vel[:, 1])
        reach = np.where(speed > 0, self._reach_moving + self._horizon * speed, self._reach_static)
        return [("o", float(obs.pos[i, 0]), float(obs.pos[i, 1]), float(obs.radius[i]),
                 float(obs.vel[i, 0]), float(obs.vel[i, 1])) for i in np.nonzero(gap <= reach)[0]]

    def _world_from_view(self, obs: ObstacleField) -> None:
        """On the first tick, take the obstacles from what is sensed when the scenario did not give them.

        A remote body (``qlkb serve``) starts the agent with a scenario that has no obstacles; the
        view of its first tick has them all. The mission then starts again with its static ones, so
        that the planner knows them and the shield's sensing reach covers the fastest mover.
        """
        self._first = False
        moving = np.asarray(obs.moving, dtype=bool)
        statics = [("o", float(obs.pos[i, 0]), float(obs.pos[i, 1]), float(obs.radius[i]))
                   for i in range(len(obs.pos)) if not moving[i]]
        speeds = np.hypot(obs.vel[:, 0], obs.vel[:, 1]) if len(obs.pos) else np.zeros(0)
        fastest = float(speeds.max()) if len(speeds) else 0.0
        self._reach_any = max(self._reach_any, self._reach_moving + self._horizon * fastest)
        if statics != self._options["static_obstacles"]:
            self._options["static_obstacles"] = statics
            self.engine.start_mission(self.agent_id, self._goals, self._options)

    def act(self, view: View) -> Command:
        percept, situation = self.prepare(view)
        return self.finish(self.engine.cognitive_tick(self.agent_id, percept, situation))

    def prepare(self, view: View) -> tuple[list, list]:
        """The percept and the situation of this tick for ``cognitive:tick/4`` (what :meth:`act`
        sends; the lockstep batches of qlkb.experiments.batch send the same)."""
        tick, sensed, robot, goal_index, obs = view.tick, view.sensed, view.robot, view.goal_index, view.obstacles
        if self.deliberate and self._first:
            self._world_from_view(obs)
        if goal_index != self.goal_index:
            if goal_index > self.goal_index:  # the world says the goal is reached: keep the agenda in step
                self.engine.goal_reached(self.agent_id, goal_index, tick)
            self.goal_index, self.best = goal_index, math.inf
        progress = sensed.d_rg < self.best - 1e-9
        self.best = min(self.best, sensed.d_rg)
        situation = [
            ("tick", tick), ("danger_quadrants", sensed.danger_quadrants),
            ("closest", "moving" if sensed.closest_moving else "static"),
            ("approaching", "true" if sensed.closest_approaching else "false"),
            ("progress", "true" if progress else "false"),
            ("obstacle", "direction", ACTIONS[sensed.obstacle_direction]),
        ]
        if self.deliberate:
            situation += [("robot", float(robot[0]), float(robot[1])),
                          ("goal", float(view.goal[0]), float(view.goal[1])),
                          ("obstacles", self._sensed_obstacles(robot, obs)
                           if sensed.d_ro - self.params.obstacle_radius - self.params.robot_radius
                           <= self._reach_any else [])]
        # The escape percept is only needed where a meta-rule can hand over to the escape KB
        # (the not-safe or collision zone) or while it is in charge; elsewhere it is not computed.
        if self.escape_kb is not None and len(obs.pos) and (sensed.zone != SAFE or self.mode == "escape"):
            point = escape_point(robot, obs.pos, obs.radius, obs.vel, self.params, self.scenario.field_length,
                                 self.scenario.field_width)
            escape = sense(robot, point, obs.pos, obs.radius, obs.vel, obs.moving, self.params)
            situation.append(("escape", self._facts(escape)))
        return self._facts(sensed), situation

    def finish(self, c: CognitiveCommand) -> Command:
        """The command to execute for the cognitive level's answer ``c`` to :meth:`prepare`'s tick."""
        self.mode = c.mode
        if c.advance:  # the KB's claim; the world decides, and its goal_index is followed next tick
            self.goal_index, self.best = self.goal_index + 1, math.inf
        return Command(action=STOP if c.action == "stop" else ACTIONS.index(c.action), advance=c.advance,
                       rule=c.rule, cf=c.cf, kb=c.kb, mode=c.mode, events=tuple(c.events), outcome=c.outcome)

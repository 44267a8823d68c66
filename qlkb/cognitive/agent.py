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
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from qlkb.instinctive.engine import CognitiveCommand, KnowledgeBase, engine
from qlkb.learning.abstraction import ACTIONS, SAFE, Abstraction
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import Sensed, abstraction_facts, escape_point, near_obstacles, sense
from qlkb.reactive.simulator import STOP, Command, View
from qlkb.reactive.world import ObstacleField, Scenario

_agent_ids = itertools.count(1)


_NO_OBSTACLES = np.zeros((0, 5))


#: A percept as the reactive level sends it: the paper's four atoms (zone, target quadrant,
#: obstacle quadrant, target direction), or, for a KB of another abstraction, its facts as
#: (object, attribute, value): the zone, the features' facts (``target(sector, s3)``,
#: ``obstacle(ring, near)`` ...) and the target direction.
PerceptValues = tuple[str, str, str, str] | tuple[tuple[str, str, str], ...]


def _percept_terms(percept: PerceptValues) -> list:
    if isinstance(percept[0], tuple):
        return list(percept)
    zone, target, obstacle, direction = percept
    return [("robot", "zone", zone), ("target", "quadrant", target),
            ("obstacle", "quadrant", obstacle), ("target", "direction", direction)]


class TickInputs(NamedTuple):
    """One tick's percept and situation for ``cognitive:tick/4`` (prolog/cognitive.pl documents
    each), as values: the percept (:data:`PerceptValues`); the situation's tick, danger quadrants
    and atoms; with the geometry, ``where`` = (robot x, y, goal x, y, the sensed obstacles as rows
    x, y, r, vx, vy); the escape percept where it is sent. :meth:`terms` gives the lists
    :meth:`KBAgent.prepare` sends."""

    percept: PerceptValues
    tick: int
    danger_quadrants: int
    closest: str
    approaching: str
    progress: str
    obstacle_direction: str
    where: tuple[float, float, float, float, np.ndarray] | None
    escape: PerceptValues | None

    def terms(self) -> tuple[list, list]:
        # robot, goal, obstacles and progress first: the meta-rules look them up most
        # (cognitive.pl's memberchk/2 tries a fact at its place in this order first: fact_order/1);
        # the order means nothing else
        situation: list = []
        if self.where is not None:
            rx, ry, gx, gy, near = self.where
            situation += [("robot", rx, ry), ("goal", gx, gy),
                          ("obstacles", [("o", *(float(v) for v in row)) for row in near])]
        situation += [
            ("progress", self.progress), ("tick", self.tick), ("danger_quadrants", self.danger_quadrants),
            ("closest", self.closest), ("approaching", self.approaching),
            ("obstacle", "direction", self.obstacle_direction),
        ]
        if self.escape is not None:
            situation.append(("escape", _percept_terms(self.escape)))
        return _percept_terms(self.percept), situation


def _abstraction_key(kb: KnowledgeBase) -> tuple:
    """What a KB's percept depends on besides the world: its abstraction and motion threshold."""
    p = Params.from_meta(kb.meta)
    return (Abstraction.of(p), p.motion_threshold if p.motion else None)


def check_goal_kbs(kbs: list[KnowledgeBase]) -> None:
    """Refuse, with ValueError naming them, goal KBs of one agent that do not share a state
    abstraction: the reactive level senses one percept a tick, before the cognitive level picks
    the goal's KB (the escape KB's percept is sensed apart, with its own)."""
    if len({_abstraction_key(k) for k in kbs}) > 1:
        raise ValueError("the goal KBs of one agent must share a state abstraction (kb_meta sectors, rings, "
                         f"motion, motion_threshold, second_obstacle, side): {', '.join(sorted({k.name for k in kbs}))} "
                         "do not")


def percept_params(kb: KnowledgeBase) -> Params | None:
    """The Params whose abstraction senses the percept of ``kb``, or None for the paper's
    (its four facts come from :meth:`~qlkb.reactive.sensing.Sensed.facts`)."""
    p = Params.from_meta(kb.meta)
    return None if p.paper_abstraction else p


def percept_of(sensed: Sensed, robot: np.ndarray, target: np.ndarray, obs: ObstacleField,
               params: Params | None) -> PerceptValues:
    """The percept a KB whose abstraction is that of ``params`` (None: the paper's) is asked with,
    robot at ``robot`` going to ``target``: the zone and the target direction of ``sensed``, and
    the state's features as :func:`~qlkb.reactive.sensing.abstraction_facts` gives them."""
    if params is None:
        return sensed.facts()
    zone, _, _, direction = sensed.facts()
    features = abstraction_facts(robot, target, obs.pos, obs.radius, obs.vel, params)
    return (("robot", "zone", zone), *features, ("target", "direction", direction))


class KBAgent:
    """Drives the robot with KBs through the cognitive and instinctive levels."""

    def __init__(self, kb: KnowledgeBase, escape_kb: KnowledgeBase | None = None,
                 goal_kbs: dict[int, KnowledgeBase] | None = None, name: str | None = None):
        check_goal_kbs([kb, *(goal_kbs or {}).values()])
        # the percept of a KB of another abstraction than the paper's is sensed with its features
        self._percept_params = percept_params(kb)
        self._escape_params = percept_params(escape_kb) if escape_kb is not None else None
        self.kb = kb
        self.escape_kb = escape_kb
        self.goal_kbs = goal_kbs or {}
        self.name = name or f"agent:{kb.name}"
        self.engine = engine()
        self.agent_id = f"robot_{next(_agent_ids)}"

    def reset(self, scenario: Scenario, params: Params, sim: SimParams,
              start: Callable[[str, list[tuple[str, str]], dict], None] | None = None) -> None:
        """Start the mission of ``scenario``; ``start(agent_id, goals, options)`` starts it in
        Prolog (default: the engine's ``start_mission``; the lockstep batches pass one that
        builds the same terms faster, qlkb.instinctive.batchcall.MissionStarter)."""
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
                           about_turn=float(sim.about_turn), final_step_spare=float(sim.final_step_spare),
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
        (start or self.engine.start_mission)(self.agent_id, [(n, k) for n, k in goals], options)
        self.best = math.inf
        self.goal_index = 0
        self.mode = "go"

    def _sensed_obstacles(self, robot: np.ndarray, obs: ObstacleField) -> np.ndarray:
        """The obstacles the shield must see, one row (x, y, r, vx, vy) each, for each that could come close."""
        if not len(obs.pos):
            return _NO_OBSTACLES
        return near_obstacles(float(robot[0]), float(robot[1]), obs.pos, obs.radius, obs.vel,
                              self.params.robot_radius, self._reach_static, self._reach_moving, self._horizon)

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
        # a batch of one: its terms built by compiled code (qlkb.instinctive.batchcall), which
        # makes the terms prepare() lists, value for value, at a fraction of the cost
        (command,), _ = self.engine.cognitive_tick_batch([self.agent_id], [self.inputs(view)])
        return self.finish(command)

    def prepare(self, view: View) -> tuple[list, list]:
        """The percept and the situation of this tick for ``cognitive:tick/4``, as lists of terms
        (what :meth:`act` sends; :meth:`inputs` gives the same as values)."""
        return self.inputs(view).terms()

    def inputs(self, view: View) -> TickInputs:
        """What this tick's percept and situation hold (the lockstep batches of
        qlkb.experiments.batch build their terms from it in compiled code; :meth:`prepare` as lists)."""
        tick, sensed, robot, goal_index, obs = view.tick, view.sensed, view.robot, view.goal_index, view.obstacles
        if self.deliberate and self._first:
            self._world_from_view(obs)
        if goal_index != self.goal_index:
            if goal_index > self.goal_index:  # the world says the goal is reached: keep the agenda in step
                self.engine.goal_reached(self.agent_id, goal_index, tick)
            self.goal_index, self.best = goal_index, math.inf
        progress = sensed.d_rg < self.best - 1e-9
        self.best = min(self.best, sensed.d_rg)
        where = None
        if self.deliberate:
            near = (self._sensed_obstacles(robot, obs)
                    if sensed.d_ro - self.params.obstacle_radius - self.params.robot_radius <= self._reach_any
                    else _NO_OBSTACLES)
            where = (float(robot[0]), float(robot[1]), float(view.goal[0]), float(view.goal[1]), near)
        # The escape percept is only needed where a meta-rule can hand over to the escape KB
        # (the not-safe or collision zone) or while it is in charge; elsewhere it is not computed.
        escape = None
        if self.escape_kb is not None and len(obs.pos) and (sensed.zone != SAFE or self.mode == "escape"):
            point = escape_point(robot, obs.pos, obs.radius, obs.vel, self.params, self.scenario.field_length,
                                 self.scenario.field_width)
            escape = percept_of(sense(robot, point, obs.pos, obs.radius, obs.vel, obs.moving, self.params), robot,
                                point, obs, self._escape_params)
        percept = sensed.facts() if self._percept_params is None else percept_of(sensed, robot, view.goal, obs,
                                                                                 self._percept_params)
        return TickInputs(percept, tick, sensed.danger_quadrants,
                          "moving" if sensed.closest_moving else "static",
                          "true" if sensed.closest_approaching else "false", "true" if progress else "false",
                          ACTIONS[sensed.obstacle_direction], where, escape)

    def finish(self, c: CognitiveCommand) -> Command:
        """The command to execute for the cognitive level's answer ``c`` to :meth:`prepare`'s tick."""
        self.mode = c.mode
        if c.advance:  # the KB's claim; the world decides, and its goal_index is followed next tick
            self.goal_index, self.best = self.goal_index + 1, math.inf
        return Command(action=STOP if c.action == "stop" else ACTIONS.index(c.action), advance=c.advance,
                       rule=c.rule, cf=c.cf, kb=c.kb, mode=c.mode, events=tuple(c.events), outcome=c.outcome)

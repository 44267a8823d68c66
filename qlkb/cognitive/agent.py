"""The knowledge-based agent: the paper's Concurrent Autonomous Agent with its three levels.

The reactive level (the simulator, or another body) senses and executes; this controller turns
what it senses into the percept and the situation, and hands them to the cognitive level
(``tick/4`` of prolog/cognitive.pl), which asks the instinctive level (``decide/5`` of
prolog/instinctive.pl) with the KB of the current goal, applies its meta-rules and answers with
the behaviour to execute. All decisions are made in Prolog.
"""

from __future__ import annotations

import itertools
import math

from qlkb.instinctive.engine import KnowledgeBase, engine
from qlkb.learning.abstraction import ACTIONS, SAFE
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import Sensed, escape_point, sense
from qlkb.reactive.simulator import STOP, Command, View
from qlkb.reactive.world import Scenario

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
        options = {"surround_quadrants": sim.surround_quadrants, "stop_patience": sim.stop_patience,
                   "oscillation_window": sim.oscillation_window, "detour_ticks": sim.detour_ticks}
        if self.escape_kb is not None:
            options["escape_kb"] = self.escape_kb.name
        self.engine.start_mission(self.agent_id, goals, options)
        self.best = math.inf
        self.goal_index = 0
        self.mode = "go"

    @staticmethod
    def _facts(s: Sensed) -> list:
        zone, target, obstacle, direction = s.facts()
        return [("robot", "zone", zone), ("target", "quadrant", target),
                ("obstacle", "quadrant", obstacle), ("target", "direction", direction)]

    def act(self, view: View) -> Command:
        tick, sensed, robot, goal_index, obs = view.tick, view.sensed, view.robot, view.goal_index, view.obstacles
        if goal_index != self.goal_index:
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
        # The escape percept is only needed where a meta-rule can hand over to the escape KB
        # (the not-safe or collision zone) or while it is in charge; elsewhere it is not computed.
        if self.escape_kb is not None and len(obs.pos) and (sensed.zone != SAFE or self.mode == "escape"):
            point = escape_point(robot, obs.pos, obs.radius, obs.vel, self.params, self.scenario.field_length,
                                 self.scenario.field_width)
            escape = sense(robot, point, obs.pos, obs.radius, obs.vel, obs.moving, self.params)
            situation.append(("escape", self._facts(escape)))
        action, advance, kb, rule, cf, mode, events = self.engine.cognitive_tick(
            self.agent_id, self._facts(sensed), situation)
        self.mode = mode
        return Command(action=STOP if action == "stop" else ACTIONS.index(action), advance=advance,
                       rule=rule, cf=cf, kb=kb, mode=mode, events=tuple(events))

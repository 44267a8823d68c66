"""The instinctive level alone driving the robot: one KB, no meta-rules.

Each tick the KB's rule for the percept decides (``decide/5`` in prolog/instinctive.pl);
``success`` advances to the next goal (the reactive level stops and reports, section 3.4) and
``stop`` holds the robot still. Nothing switches KBs or breaks loops: that is the cognitive
level's work (:class:`qlkb.cognitive.agent.KBAgent`).
"""

from __future__ import annotations

from qlkb.instinctive.engine import KnowledgeBase, Percept, engine
from qlkb.learning.abstraction import ACTIONS
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import abstraction_facts
from qlkb.reactive.simulator import STOP, Command, View
from qlkb.reactive.world import Scenario


class InstinctiveController:
    """Drive with one KB through the instinctive level only."""

    def __init__(self, kb: KnowledgeBase, name: str | None = None):
        self.kb = kb
        self.name = name or f"kb:{kb.name}"
        self.engine = engine()
        # a KB of another abstraction than the paper's is asked with the facts of its features
        self.kb_params = Params.from_meta(kb.meta)
        self.paper = self.kb_params.paper_abstraction

    def reset(self, scenario: Scenario, params: Params, sim: SimParams) -> None:
        pass

    def act(self, view: View) -> Command:
        if self.paper:
            d = self.engine.decide(self.kb.name, Percept(*view.sensed.facts()))
        else:
            zone, _, _, direction = view.sensed.facts()
            features = abstraction_facts(view.robot, view.goal, view.obstacles.pos, view.obstacles.radius,
                                         view.obstacles.vel, self.kb_params)
            d = self.engine.decide_facts(self.kb.name, [("robot", "zone", zone), *features,
                                                        ("target", "direction", direction)])
        if d is None:  # a valid KB covers every percept; this is a broken one
            return Command(STOP, rule="no_rule", kb=self.kb.name)
        if d.action in ACTIONS:
            return Command(ACTIONS.index(d.action), rule=d.rule, cf=d.cf, kb=self.kb.name)
        return Command(STOP, advance=d.action == "success", rule=d.rule, cf=d.cf, kb=self.kb.name)

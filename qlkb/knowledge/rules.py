"""From a Q-table to the 19 rules of a knowledge base (section 3.4, Table 1).

Rules 1–16 are the greedy policy in the not-safe zone, one per state (rule k is state k, see
:func:`qlkb.learning.abstraction.state_index`). Rule 17 moves towards the target in the safe
zone, rule 18 concludes ``success`` in the victory zone and rule 19 ``stop`` in the collision zone.

Certainty factors ("the received reward for an action of the optimal policy is normalized"):

* rules 1–16: the mean immediate reward the learner received for the rule's action in the rule's
  state, mapped from eq. 3's range [−4, 4] onto [0, 1]: CF = (r̄ + 4) / 8. A state, or a greedy
  action, that training never tried gets CF 0 and a comment saying so;
* rule 17: the same for every safe-zone move towards the target during training;
* rules 18 and 19: 1, since they follow from the zone definitions of eq. 2 and not from a
  learned choice.

A KB of the ``escape`` task concludes ``success`` in the safe zone instead (rule 17, CF 1): there
the escape is complete.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from qlkb.learning.abstraction import ACTIONS, N_STATES, REGION_NAMES, SECTOR8_NAMES, Abstraction, state_regions
from qlkb.learning.qlearning import TrainingResult
from qlkb.learning.reward import R_MAX, R_MIN

#: Actions that end a behaviour rather than move: the special conclusions of rules 18 and 19.
SPECIAL_ACTIONS = ("success", "stop")


@dataclass(frozen=True)
class Rule:
    """One rule(Id, Conditions, robot(action, Action), CF) of a KB.

    ``zone`` is the robot-zone condition; ``target``/``obstacle`` the quadrant (``r1``..``r4``,
    ``target(quadrant, Q)``) or sector (``s1``..``s8``, ``target(sector, S)``) conditions of a
    not-safe rule (None where the rule does not test one); ``action`` is an action name, or None
    for rule 17's "the target direction" variable. ``direction`` is a fixed target direction the
    rule tests (None if it tests none, or tests it with a variable), ``conditions`` the number of
    its conditions (None: those the other fields show). ``extra`` are the conditions of the other
    features of an abstraction, as (object, attribute, value): ``("obstacle", "ring", "near")``,
    ``("obstacle", "motion", "approaching")``, ``("obstacle2", "sector", "s5")``. ``note`` becomes
    the comment above the rule.
    """

    id: str
    zone: str
    action: str | None
    cf: float
    target: str | None = None
    obstacle: str | None = None
    note: str = ""
    direction: str | None = None
    conditions: int | None = None
    extra: tuple[tuple[str, str, str], ...] = ()

    @property
    def specificity(self) -> int:
        """The number of conditions: the second key of the engine's choice (after the CF)."""
        if self.conditions is not None:
            return self.conditions
        return (1 + (self.target is not None) + (self.obstacle is not None) + len(self.extra)
                + (self.direction is not None or self.action is None))

    def matches(self, zone: str, target: str, obstacle: str, direction: str,
                facts: frozenset[tuple[str, str, str]] | tuple = ()) -> bool:
        """Whether the rule's conditions hold in the full percept (zone, target and obstacle
        quadrant or sector, direction, and the ``facts`` of the abstraction's other features)."""
        return (self.zone == zone and self.target in (None, target) and self.obstacle in (None, obstacle)
                and self.direction in (None, direction) and all(c in facts for c in self.extra))

    def state_conditions(self) -> tuple[tuple[str, str, str], ...]:
        """The rule's conditions on the state's features, as (object, attribute, value), in the
        abstraction's order (target, obstacle, ring, motion, second obstacle)."""
        out = []
        if self.target is not None:
            out.append(("target", sector_attribute(self.target), self.target))
        if self.obstacle is not None:
            out.append(("obstacle", sector_attribute(self.obstacle), self.obstacle))
        return tuple(out) + self.extra

    @property
    def state(self) -> int | None:
        """The paper's not-safe state 1..16 the rule covers, or None for rules 17–19 and the rules
        of other abstractions."""
        if self.target not in REGION_NAMES or self.obstacle not in REGION_NAMES or self.extra:
            return None
        return 4 * REGION_NAMES.index(self.target) + REGION_NAMES.index(self.obstacle) + 1


def sector_attribute(value: str) -> str:
    """The attribute of a direction value in a condition: ``quadrant`` for r1..r4, ``sector`` for s1..s8."""
    return "sector" if value in SECTOR8_NAMES else "quadrant"


def normalise_reward(mean_reward: float) -> float:
    """Map a mean reward from eq. 3's range [R_MIN, R_MAX] onto a certainty factor in [0, 1]."""
    return float(min(1.0, max(0.0, (mean_reward - R_MIN) / (R_MAX - R_MIN))))


def rules_from_training(result: TrainingResult) -> list[Rule]:
    """The rules of the greedy policy learned in ``result``, with their certainty factors.

    For the paper's abstraction, its 19 rules (one per state, Table 1); for any other, the
    merged rules (:func:`merged_rules`).
    """
    if not Abstraction.of(result.params).is_paper:
        return merged_rules(result)
    return _paper_rules(result)


def _paper_rules(result: TrainingResult) -> list[Rule]:
    policy = result.greedy_policy()
    rules: list[Rule] = []
    for s in range(N_STATES):
        goal_region, obstacle_region = state_regions(s + 1)
        a = int(policy[s])
        n = int(result.visits[s, a])
        row_visits = int(result.visits[s].sum())
        q_text = ", ".join(f"{ACTIONS[b]} {result.q[s, b]:.6f}" for b in range(len(ACTIONS)))
        if row_visits == 0:
            cf = 0.0
            note = "never visited in training: the action is the tie-break default (north), CF 0"
        elif n == 0:
            cf = 0.0
            note = f"visited {row_visits} times, but {ACTIONS[a]} was never tried there: CF 0"
        else:
            mean = float(result.reward_sum[s, a]) / n
            cf = normalise_reward(mean)
            note = f"visited {row_visits} times, {ACTIONS[a]} {n} times with mean reward {mean:.4f}"
        rules.append(Rule(
            id=f"rule_{s + 1}", zone="not_safe", action=ACTIONS[a], cf=round(cf, 4),
            target=REGION_NAMES[goal_region - 1], obstacle=REGION_NAMES[obstacle_region - 1],
            note=f"state {s + 1}: {note}\n  Q: {q_text}",
        ))
    return rules + _zone_rules(result, 17)


def _zone_rules(result: TrainingResult, first: int) -> list[Rule]:
    """Rules 17-19 of the paper, numbered from ``first``: safe, victory and collision zones (no
    collision rule when the collision band is learned: its learned rules decide there)."""
    rules = [_safe_rule(result, f"rule_{first}"),
             Rule(id=f"rule_{first + 1}", zone="victory", action="success", cf=1.0,
                  note="victory zone (eq. 2): the goal is reached; certain by definition")]
    if result.params.collision_band == "learn":
        return rules
    return rules + [Rule(id=f"rule_{first + 2}", zone="collision", action="stop", cf=1.0,
                         note="collision zone (eq. 2): stop and tell the cognitive level; certain by definition")]


def _safe_rule(result: TrainingResult, rule_id: str = "rule_17") -> Rule:
    """Rule 17: move towards the target in the safe zone (escape task: the escape is complete)."""
    if result.params.task == "escape":
        return Rule(id=rule_id, zone="safe", action="success", cf=1.0,
                    note="safe zone: the escape is complete; certain by definition")
    if not result.safe_moves:
        return Rule(id=rule_id, zone="safe", action=None, cf=0.0,
                    note="safe zone: no safe-zone move in training, CF 0")
    mean = result.safe_reward_sum / result.safe_moves
    return Rule(id=rule_id, zone="safe", action=None, cf=round(normalise_reward(mean), 4),
                note=f"safe zone: {result.safe_moves} moves towards the target, mean reward {mean:.4f}")


def _state_rule(abstraction: Abstraction, rule_id: str, conditions: tuple[tuple[str, str, str], ...],
                action: int, states: list[int], result: TrainingResult, what: str, zone: str = "not_safe") -> Rule:
    """A not-safe (or, with ``zone`` 'collision', a collision-band) rule over ``states``
    concluding ``action``; its CF is the normalised mean reward of that action over all the
    states' visits (pooled), 0 if it was never tried there."""
    rows = np.asarray(states) - 1 + (abstraction.n_states if zone == "collision" else 0)
    n = int(result.visits[rows, action].sum())
    row_visits = int(result.visits[rows].sum())
    if row_visits == 0:
        cf = 0.0
        note = "never visited in training: the action is the tie-break default (north), CF 0"
    elif n == 0:
        cf = 0.0
        note = f"visited {row_visits} times, but {ACTIONS[action]} was never tried there: CF 0"
    else:
        mean = float(result.reward_sum[rows, action].sum()) / n
        cf = normalise_reward(mean)
        note = f"visited {row_visits} times, {ACTIONS[action]} {n} times with mean reward {mean:.4f}"
    target = obstacle = None
    extra = []
    for obj, attribute, value in conditions:
        if obj == "target" and attribute in ("quadrant", "sector"):
            target = value
        elif obj == "obstacle" and attribute in ("quadrant", "sector"):
            obstacle = value
        else:
            extra.append((obj, attribute, value))
    return Rule(id=rule_id, zone=zone, action=ACTIONS[action], cf=round(cf, 4), target=target,
                obstacle=obstacle, extra=tuple(extra), note=f"{what}: {note}")


def table_policy(result: TrainingResult) -> np.ndarray:
    """The greedy action of each row of the Q-table (:meth:`TrainingResult.greedy_policy`), with
    the rows of states that never occur taking the action of the state they stand beside, so that
    their rules merge with its rule instead of keeping the tie-break north:

    * with the side feature, a state whose side the goal's and the obstacle's sectors rule out
      (:meth:`qlkb.learning.abstraction.Abstraction.only_side`) takes the other side's action;
    * when the collision band is learned, the band's states of a ring other than the nearest take
      the nearest ring's action: the band lies below rad_col, where every distance is in ring 1
      (:func:`qlkb.learning.abstraction.ring`)."""
    policy = result.greedy_policy()
    abstraction = Abstraction.of(result.params)
    n = abstraction.n_states
    if abstraction.side:
        for half in range(len(policy) // n):
            for s in range(1, n + 1):
                values = abstraction.decode(s)
                only = abstraction.only_side(values[0], values[1])
                if only and values[5] != only:
                    policy[half * n + s - 1] = policy[half * n + abstraction.encode(values[:5] + (only,)) - 1]
    if result.params.collision_band != "learn":
        return policy
    for s in range(1, n + 1):
        values = abstraction.decode(s)
        if values[2] > 1:
            policy[n + s - 1] = policy[n + abstraction.encode(values[:2] + (1,) + values[3:]) - 1]
    return policy


def per_state_rules(result: TrainingResult) -> list[Rule]:
    """One not-safe rule per state of the abstraction, then the three zone rules: the table the
    merged rules must decide exactly as (for the paper's abstraction, the 19 rules)."""
    abstraction = Abstraction.of(result.params)
    if abstraction.is_paper:
        return _paper_rules(result)
    policy = table_policy(result)
    n = abstraction.n_states
    rules = [_state_rule(abstraction, f"rule_{s}", abstraction.facts(s), int(policy[s - 1]), [s], result,
                         f"state {s}")
             for s in range(1, n + 1)]
    if result.params.collision_band == "learn":
        rules += [_state_rule(abstraction, f"rule_{n + s}", abstraction.facts(s), int(policy[n + s - 1]), [s],
                              result, f"state {s} in the collision band", zone="collision")
                  for s in range(1, n + 1)]
    return rules + _zone_rules(result, len(rules) + 1)


def merged_rules(result: TrainingResult) -> list[Rule]:
    """The greedy policy of ``result`` as merged not-safe rules (:mod:`qlkb.knowledge.merge`), one
    per pure cube of the partition, then the three zone rules. Every state is matched by exactly
    one rule, with the state's greedy action."""
    from qlkb.knowledge.merge import cube_states, merge_policy

    abstraction = Abstraction.of(result.params)
    features = abstraction.features
    policy = table_policy(result)
    n = abstraction.n_states
    parts = [("not_safe", policy[:n], "")]
    if result.params.collision_band == "learn":
        parts.append(("collision", policy[n:], " in the collision band"))
    rules: list[Rule] = []
    for zone, part, where in parts:
        for cube, action in merge_policy(abstraction, part):
            conditions = tuple((f.object, f.attribute, f.values[v - 1]) for f, v in zip(features, cube) if v)
            states = cube_states(abstraction, cube)
            what = (f"state {states[0]}" if len(states) == 1
                    else f"{len(states)} states ({_state_list(states)})") + where
            rules.append(_state_rule(abstraction, f"rule_{len(rules) + 1}", conditions, action, states, result,
                                     what, zone=zone))
    return rules + _zone_rules(result, len(rules) + 1)


def _state_list(states: list[int], most: int = 8) -> str:
    shown = ", ".join(str(s) for s in states[:most])
    return shown + (f", ... {states[-1]}" if len(states) > most else "")


def policy_of(rules: list[Rule]) -> np.ndarray:
    """The 16 not-safe actions (indices into ACTIONS) of a rule list, ordered by state."""
    out = np.full(N_STATES, -1, dtype=np.int64)
    for r in rules:
        if r.state is not None and r.action in ACTIONS:
            out[r.state - 1] = ACTIONS.index(r.action)
    return out


def winning_rule(rules: list[Rule], zone: str, target: str, obstacle: str, direction: str,
                 facts: frozenset[tuple[str, str, str]] | tuple = ()) -> Rule | None:
    """The rule the instinctive level fires for a full percept, by its documented choice.

    Of the rules (in file order) whose conditions hold, the one with the highest CF; among equal
    CFs the one with more conditions; among those the first in the file. None if none matches.
    ``facts`` are the percept's facts of the abstraction's other features (ring, motion, second
    obstacle) as (object, attribute, value).
    This is the reference that ``decide/5`` (prolog/instinctive.pl) is tested against, and what
    ``qlkb show`` prints for each state.
    """
    best: tuple[float, int, int] | None = None
    winner = None
    for i, r in enumerate(rules):
        if r.matches(zone, target, obstacle, direction, facts):
            key = (r.cf, r.specificity, -i)
            if best is None or key > best:
                best, winner = key, r
    return winner


def state_percept(abstraction: Abstraction, state: int) -> tuple[str | None, str | None, frozenset]:
    """(target value, obstacle value, the other features' facts) of a not-safe state, as
    :func:`winning_rule` takes them."""
    facts = abstraction.facts(state)
    return facts[0][2], facts[1][2], frozenset(facts[2:])


def decided_policy(rules: list[Rule], abstraction: Abstraction, direction: str = "north",
                   zone: str = "not_safe") -> np.ndarray:
    """The action (index into ACTIONS; −1 where no rule decides or the rule concludes no compass
    move) that ``rules`` take in each state 1..N of ``abstraction`` in ``zone`` (the not-safe
    zone, or the collision band of a KB that learned it), by the engine's choice
    (:func:`winning_rule`), for the target ``direction``."""
    out = np.full(abstraction.n_states, -1, dtype=np.int64)
    for s in range(1, abstraction.n_states + 1):
        target, obstacle, facts = state_percept(abstraction, s)
        rule = winning_rule(rules, zone, target, obstacle, direction, facts)
        if rule is not None and rule.action in ACTIONS:
            out[s - 1] = ACTIONS.index(rule.action)
    return out

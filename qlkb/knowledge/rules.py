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

from qlkb.learning.abstraction import ACTIONS, N_STATES, REGION_NAMES, state_regions
from qlkb.learning.qlearning import TrainingResult
from qlkb.learning.reward import R_MAX, R_MIN

#: Actions that end a behaviour rather than move: the special conclusions of rules 18 and 19.
SPECIAL_ACTIONS = ("success", "stop")


@dataclass(frozen=True)
class Rule:
    """One rule(Id, Conditions, robot(action, Action), CF) of a KB.

    ``zone`` is the robot-zone condition; ``target``/``obstacle`` the quadrant conditions of a
    not-safe rule (None where the rule does not test one); ``action`` is an action name, or None
    for rule 17's "the target direction" variable. ``direction`` is a fixed target direction the
    rule tests (None if it tests none, or tests it with a variable), ``conditions`` the number of
    its conditions (None: those the other fields show). ``note`` becomes the comment above the rule.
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

    @property
    def specificity(self) -> int:
        """The number of conditions: the second key of the engine's choice (after the CF)."""
        if self.conditions is not None:
            return self.conditions
        return (1 + (self.target is not None) + (self.obstacle is not None)
                + (self.direction is not None or self.action is None))

    def matches(self, zone: str, target: str, obstacle: str, direction: str) -> bool:
        """Whether the rule's conditions hold in the full percept (zone, quadrants, direction)."""
        return (self.zone == zone and self.target in (None, target) and self.obstacle in (None, obstacle)
                and self.direction in (None, direction))

    @property
    def state(self) -> int | None:
        """The not-safe state 1..16 the rule covers, or None for rules 17–19."""
        if self.target is None or self.obstacle is None:
            return None
        return 4 * REGION_NAMES.index(self.target) + REGION_NAMES.index(self.obstacle) + 1


def normalise_reward(mean_reward: float) -> float:
    """Map a mean reward from eq. 3's range [R_MIN, R_MAX] onto a certainty factor in [0, 1]."""
    return float(min(1.0, max(0.0, (mean_reward - R_MIN) / (R_MAX - R_MIN))))


def rules_from_training(result: TrainingResult) -> list[Rule]:
    """The 19 rules of the greedy policy learned in ``result``, with their certainty factors."""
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
    rules.append(_safe_rule(result))
    rules.append(Rule(id="rule_18", zone="victory", action="success", cf=1.0,
                      note="victory zone (eq. 2): the goal is reached; certain by definition"))
    rules.append(Rule(id="rule_19", zone="collision", action="stop", cf=1.0,
                      note="collision zone (eq. 2): stop and tell the cognitive level; certain by definition"))
    return rules


def _safe_rule(result: TrainingResult) -> Rule:
    """Rule 17: move towards the target in the safe zone (escape task: the escape is complete)."""
    if result.params.task == "escape":
        return Rule(id="rule_17", zone="safe", action="success", cf=1.0,
                    note="safe zone: the escape is complete; certain by definition")
    if not result.safe_moves:
        return Rule(id="rule_17", zone="safe", action=None, cf=0.0,
                    note="safe zone: no safe-zone move in training, CF 0")
    mean = result.safe_reward_sum / result.safe_moves
    return Rule(id="rule_17", zone="safe", action=None, cf=round(normalise_reward(mean), 4),
                note=f"safe zone: {result.safe_moves} moves towards the target, mean reward {mean:.4f}")


def policy_of(rules: list[Rule]) -> np.ndarray:
    """The 16 not-safe actions (indices into ACTIONS) of a rule list, ordered by state."""
    out = np.full(N_STATES, -1, dtype=np.int64)
    for r in rules:
        if r.state is not None and r.action in ACTIONS:
            out[r.state - 1] = ACTIONS.index(r.action)
    return out


def winning_rule(rules: list[Rule], zone: str, target: str, obstacle: str, direction: str) -> Rule | None:
    """The rule the instinctive level fires for a full percept, by its documented choice.

    Of the rules (in file order) whose conditions hold, the one with the highest CF; among equal
    CFs the one with more conditions; among those the first in the file. None if none matches.
    This is the reference that ``decide/5`` (prolog/instinctive.pl) is tested against, and what
    ``qlkb show`` prints for each state.
    """
    best: tuple[float, int, int] | None = None
    winner = None
    for i, r in enumerate(rules):
        if r.matches(zone, target, obstacle, direction):
            key = (r.cf, r.specificity, -i)
            if best is None or key > best:
                best, winner = key, r
    return winner

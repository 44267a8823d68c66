"""Text views of a loaded knowledge base: the policy table and the rule listing."""

from __future__ import annotations

from qlkb.knowledge.kbfile import rule_text
from qlkb.knowledge.rules import Rule, winning_rule
from qlkb.learning.abstraction import ACTIONS, N_STATES, REGION_NAMES, state_regions


def _action(rule: Rule) -> str:
    return "target direction" if rule.action is None else rule.action


def policy_table(kb) -> str:
    """The 16 not-safe states with the action and CF of the rule that decides each, then the
    rules that test no quadrants (17–19 of a learned KB).

    With overlapping rules the rule shown for a state is the one the engine fires there
    (:func:`qlkb.knowledge.rules.winning_rule`); a state where a rule for a fixed target
    direction beats it for some directions is marked so.
    """
    by_state: dict[int, Rule] = {}
    by_direction: set[int] = set()
    general = [r for r in kb.rules if r.direction is None]
    for s in range(1, N_STATES + 1):
        g, o = state_regions(s)
        tq, oq = REGION_NAMES[g - 1], REGION_NAMES[o - 1]
        rule = winning_rule(general, "not_safe", tq, oq, "north")
        if rule is not None:
            by_state[s] = rule
            if any(winning_rule(kb.rules, "not_safe", tq, oq, d) is not rule for d in ACTIONS):
                by_direction.add(s)
    lines = [f"{kb.name}: goal {kb.meta.get('goal')}, {kb.meta.get('episodes')} episodes, "
             f"seed {kb.meta.get('seed')}",
             f"{'state':>5}  {'target':<6}  {'obstacle':<8}  {'action':<10}  {'CF':>6}  rule",
             "-" * 50]
    for s in range(1, N_STATES + 1):
        g, o = state_regions(s)
        rule = by_state.get(s)
        if rule is None:
            lines.append(f"{s:>5}  {REGION_NAMES[g - 1]:<6}  {REGION_NAMES[o - 1]:<8}  (no rule)")
            continue
        lines.append(f"{s:>5}  {REGION_NAMES[g - 1]:<6}  {REGION_NAMES[o - 1]:<8}  {_action(rule):<10}  "
                     f"{rule.cf:>6.4f}  {rule.id}"
                     + ("  (another rule decides for some target directions)" if s in by_direction else ""))
    lines.append("-" * 50)
    for rule in kb.rules:
        if rule.state is None or rule.direction is not None:
            label = " ".join([f"zone {rule.zone}"]
                             + [f"{name} {value}" for name, value in
                                (("target", rule.target), ("obstacle", rule.obstacle), ("direction", rule.direction))
                                if value is not None])
            lines.append(f"{label:<24}  {_action(rule):<16}  {rule.cf:>6.4f}  {rule.id}")
    return "\n".join(lines)


def rules_listing(kb) -> str:
    """The rules as the Prolog facts of a KB file, in KB order."""
    return "".join(rule_text(r) for r in kb.rules).rstrip("\n")


def convergence_table(rows) -> str:
    """A markdown table of :func:`qlkb.learning.convergence.study` rows."""
    from qlkb.learning.abstraction import ACTIONS
    from qlkb.learning.convergence import seed_disagreement

    short = {a: "".join(w[0].upper() for w in a.replace("north", "north ").replace("south", "south ").split())
             for a in ACTIONS}
    out = ["| learning rate | exit update | ε | seed | episodes | changed states | seeds disagree | success | collision | timeout | policy (states 1-16) |",
           "|---|---|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        disagree = seed_disagreement(rows, r)
        out.append(
            f"| {r.learning_rate} | {r.exit_update} | {r.epsilon:g} | {r.seed} | {r.episodes} | "
            f"{'' if r.changed is None else r.changed} | {'' if disagree is None else disagree} | "
            f"{100 * r.success_rate:.2f}% | {100 * r.collision_rate:.2f}% | {100 * r.timeout_rate:.2f}% | "
            f"{' '.join(short[ACTIONS[a]] for a in r.policy)} |")
    return "\n".join(out)

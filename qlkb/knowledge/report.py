"""Text views of a loaded knowledge base: the policy table and the rule listing."""

from __future__ import annotations

from qlkb.knowledge.kbfile import abstraction_text, rule_text
from qlkb.knowledge.rules import Rule, state_percept, winning_rule
from qlkb.learning.abstraction import ACTIONS, N_STATES, REGION_NAMES, Abstraction, state_regions
from qlkb.params import Params


def _action(rule: Rule) -> str:
    return "target direction" if rule.action is None else rule.action


def kb_abstraction(kb) -> Abstraction:
    """The state abstraction a loaded KB records in its kb_meta facts (the paper's if none)."""
    return Abstraction.of(Params.from_meta(kb.meta))


def _condition_text(rule: Rule) -> str:
    parts = [f"{obj}({attribute}, {value})" for obj, attribute, value in rule.state_conditions()]
    if rule.direction is not None:
        parts.append(f"target(direction, {rule.direction})")
    return " and ".join(parts) if parts else "(any state)"


def decision_list(kb) -> str:
    """A KB of another abstraction than the paper's, as a decision list: each rule as
    "if CONDITIONS then ACTION", in the engine's decision order (highest CF, then more
    conditions, then file order) within each zone, the not-safe zone first. For a merged KB, whose not-safe
    rules partition the states, at most one not-safe rule matches any state, so the order is
    only the engine's tie-break."""
    abstraction = kb_abstraction(kb)
    order = {id(r): i for i, r in enumerate(kb.rules)}
    zones = ("not_safe", "safe", "victory", "collision")
    ranked = sorted(kb.rules, key=lambda r: (zones.index(r.zone) if r.zone in zones else len(zones), -r.cf,
                                             -r.specificity, order[id(r)]))
    lines = [f"{kb.name}: goal {kb.meta.get('goal')}, {kb.meta.get('episodes')} episodes, seed {kb.meta.get('seed')}",
             f"abstraction: {abstraction_text(abstraction)}; {abstraction.n_states} not-safe states, "
             f"{sum(r.zone == 'not_safe' for r in kb.rules)} not-safe rules, {len(kb.rules)} rules in all"
             + (f" ({kb.meta['rules_before_merging']} before merging)" if "rules_before_merging" in kb.meta else ""),
             "-" * 50]
    zone = None
    for rule in ranked:
        if rule.zone != zone:
            zone = rule.zone
            lines.append(f"zone {zone}:")
        lines.append(f"  if {_condition_text(rule)} then {_action(rule)}  (CF {rule.cf:.4f}, {rule.id})")
    return "\n".join(lines)


def state_table(kb) -> str:
    """Every not-safe state of the KB's abstraction with its features and the action, CF and id
    of the rule that decides it (:func:`qlkb.knowledge.rules.winning_rule`, target direction
    north), or ``(no rule)``."""
    abstraction = kb_abstraction(kb)
    names = [f.name for f in abstraction.features]
    general = [r for r in kb.rules if r.direction is None]
    lines = [f"{'state':>5}  " + "  ".join(f"{n:<11}" for n in names) + f"  {'action':<10}  {'CF':>6}  rule"]
    for s in range(1, abstraction.n_states + 1):
        target, obstacle, facts = state_percept(abstraction, s)
        rule = winning_rule(general, "not_safe", target, obstacle, "north", facts)
        values = "  ".join(f"{v:<11}" for _, _, v in abstraction.facts(s))
        lines.append(f"{s:>5}  {values}  " + ("(no rule)" if rule is None else
                                               f"{_action(rule):<10}  {rule.cf:>6.4f}  {rule.id}"))
    return "\n".join(lines)


def policy_table(kb) -> str:
    """The 16 not-safe states with the action and CF of the rule that decides each, then the
    rules that test no quadrants (17–19 of a learned KB). A KB of another abstraction is shown
    as its :func:`decision_list`.

    With overlapping rules the rule shown for a state is the one the engine fires there
    (:func:`qlkb.knowledge.rules.winning_rule`); a state where a rule for a fixed target
    direction beats it for some directions is marked so.
    """
    if not kb_abstraction(kb).is_paper:
        return decision_list(kb)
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

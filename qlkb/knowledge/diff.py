"""What differs between two knowledge bases: the decisions of each state, and the metadata.

A *state* is one of the 16 not-safe states (target quadrant x obstacle quadrant), or of the N of
another abstraction both KBs share, or one of the zones safe, victory and collision. Two KBs decide a state alike when, for every target direction,
the rule that fires there (:func:`qlkb.knowledge.rules.winning_rule`, the engine's choice) gives
the same action with the same CF; the rules' ids do not matter. With overlapping rules a decision
may depend on the target direction, so a state may differ for some directions only.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from qlkb.knowledge.rules import Rule, state_percept, winning_rule
from qlkb.learning.abstraction import ACTIONS, N_STATES, REGION_NAMES, Abstraction, state_regions

#: The zones whose rules test no quadrant, after the 16 not-safe states.
ZONE_STATES = ("safe", "victory", "collision")
#: Shown for a key that one KB's metadata lacks.
ABSENT = "(absent)"


@dataclass(frozen=True)
class Side:
    """One KB's decision of a state: the rule (None if none matches), its action as written
    (``target direction`` for rule 17's variable) and its CF."""

    rule: str | None
    action: str
    cf: float | None

    def text(self) -> str:
        if self.rule is None:
            return "(no rule)"
        return f"{self.action} {self.cf:.4f} {self.rule}"


@dataclass(frozen=True)
class StateDiff:
    """A state the two KBs decide differently: ``directions`` are the target directions where they
    differ (all eight, or only some when a rule tests a fixed direction)."""

    state: str
    directions: tuple[str, ...]
    a: Side
    b: Side
    action_differs: bool  # False: only the CF differs


@dataclass(frozen=True)
class MetaDiff:
    key: str
    a: Any
    b: Any


def _states(abstraction: Abstraction | None = None,
            band: bool = False) -> list[tuple[str, str, str, str, frozenset]]:
    """(label, zone, target, obstacle, other facts) for each state, in the order of ``qlkb show``:
    the 16 of the paper's abstraction, or the N not-safe states of another (and, for KBs that learn
    the collision band, its N states), then the zones."""
    out = []
    if abstraction is None or abstraction.is_paper:
        for s in range(1, N_STATES + 1):
            g, o = state_regions(s)
            tq, oq = REGION_NAMES[g - 1], REGION_NAMES[o - 1]
            out.append((f"state {s} (target {tq}, obstacle {oq})", "not_safe", tq, oq, frozenset()))
        first = ("r1", "r1", frozenset())
    else:
        for s in range(1, abstraction.n_states + 1):
            tq, oq, facts = state_percept(abstraction, s)
            values = ", ".join(f"{f.name} {v}" for f, (_, _, v) in zip(abstraction.features, abstraction.facts(s)))
            out.append((f"state {s} ({values})", "not_safe", tq, oq, facts))
        if band:
            for s in range(1, abstraction.n_states + 1):
                tq, oq, facts = state_percept(abstraction, s)
                values = ", ".join(f"{f.name} {v}" for f, (_, _, v) in zip(abstraction.features, abstraction.facts(s)))
                out.append((f"band state {s} ({values})", "collision", tq, oq, facts))
        first = state_percept(abstraction, 1)
    # the zone rules test no state feature: any state's will do
    out += [(f"zone {z}", z, *first) for z in _zones(band)]
    return out


def _zones(band: bool) -> tuple[str, ...]:
    """The zones decided by one rule each: the collision zone too, unless the KBs learn the band."""
    return tuple(z for z in ZONE_STATES if not (band and z == "collision"))


def state_count(abstraction: Abstraction | None = None, band: bool = False) -> int:
    """The states :func:`state_diffs` compares: the not-safe states (and the band's) and the zones."""
    n = N_STATES if abstraction is None else abstraction.n_states
    return n * (2 if band else 1) + len(_zones(band))


def _side(rule: Rule | None) -> Side:
    if rule is None:
        return Side(None, "", None)
    return Side(rule.id, "target direction" if rule.action is None else rule.action, rule.cf)


def _decision(rule: Rule | None, direction: str) -> tuple[str, float] | None:
    return None if rule is None else (rule.action or direction, rule.cf)


def state_diffs(a_rules: list[Rule], b_rules: list[Rule], abstraction: Abstraction | None = None,
                band: bool = False) -> list[StateDiff]:
    """The states whose action or CF differ between two rule lists, in state order; the states
    are those of ``abstraction`` (the paper's if None), which both KBs must share, with the
    collision band's when both learn it (``band``).

    In another abstraction, a not-safe (or band) state whose rules (in both KBs) neither test a
    fixed target direction nor conclude it is compared for one direction and stands for all eight."""
    learned = ("not_safe", "collision") if band else ("not_safe",)

    def by_direction(rules: list[Rule]) -> bool:
        return any(r.zone in learned and (r.direction is not None or r.action is None) for r in rules)

    one_direction = (abstraction is not None and not abstraction.is_paper
                     and not by_direction(a_rules) and not by_direction(b_rules))
    out = []
    for label, zone, tq, oq, facts in _states(abstraction, band):
        if one_direction and zone in learned:
            ra, rb = winning_rule(a_rules, zone, tq, oq, "north", facts), winning_rule(b_rules, zone, tq, oq, "north", facts)
            wins = [(d, ra, rb) for d in ACTIONS]
        else:
            wins = [(d, winning_rule(a_rules, zone, tq, oq, d, facts), winning_rule(b_rules, zone, tq, oq, d, facts))
                    for d in ACTIONS]
        differing = [(d, ra, rb) for d, ra, rb in wins if _decision(ra, d) != _decision(rb, d)]
        if not differing:
            continue
        # shown: the rules of the first differing direction (the same for all in a KB whose rules
        # test no fixed direction)
        _, ra, rb = differing[0]
        action_differs = any((_decision(ra, d) or ("",))[0] != (_decision(rb, d) or ("",))[0]
                             for d, ra, rb in differing)
        out.append(StateDiff(label, tuple(d for d, _, _ in differing), _side(ra), _side(rb), action_differs))
    return out


def meta_diffs(a_meta: dict[str, Any], b_meta: dict[str, Any]) -> list[MetaDiff]:
    """The kb_meta keys whose values differ (or that one KB lacks): A's keys in its file order,
    then B's own."""
    keys = list(a_meta) + [k for k in b_meta if k not in a_meta]
    return [MetaDiff(k, a_meta.get(k, ABSENT), b_meta.get(k, ABSENT)) for k in keys
            if k not in a_meta or k not in b_meta or a_meta[k] != b_meta[k]
            or type(a_meta[k]) is not type(b_meta[k])]


def diff_text(a_path: str, b_path: str, states: list[StateDiff], meta: list[MetaDiff],
              abstraction: Abstraction | None = None, band: bool = False) -> str:
    """The report of ``qlkb diff``: the differing states, then the differing metadata."""
    lines = [f"A: {a_path}", f"B: {b_path}"]
    if not states and not meta:
        lines.append("no difference: every state is decided alike (action and CF), and the metadata is the same")
        return "\n".join(lines)
    if states:
        width = max(len(s.state) for s in states)
        n_action = sum(s.action_differs for s in states)
        lines.append(f"{len(states)} of {state_count(abstraction, band)} states decided differently, "
                     f"{n_action} of them by the action, the others by the CF alone (action CF rule):")
        side = max(len(s.a.text()) for s in states)
        for s in states:
            what = "action" if s.action_differs else "CF    "
            where = "" if len(s.directions) == len(ACTIONS) else f"  (target direction {', '.join(s.directions)})"
            lines.append(f"  {s.state:<{width}}  {what}  A: {s.a.text():<{side}}  B: {s.b.text()}{where}")
    else:
        lines.append("every state is decided alike (action and CF) in A and B")
    if meta:
        lines.append(f"{len(meta)} kb_meta {'key differs' if len(meta) == 1 else 'keys differ'}:")
        width = max(len(m.key) for m in meta)
        for m in meta:
            lines.append(f"  {m.key:<{width}}  A: {m.a!s:<12}  B: {m.b!s}")
    else:
        lines.append("the kb_meta facts are the same")
    return "\n".join(lines)


def diff_json(a_path: str, b_path: str, states: list[StateDiff], meta: list[MetaDiff]) -> dict:
    """The same as a JSON document."""
    def side(s: Side) -> dict:
        return {"rule": s.rule, "action": s.action or None, "cf": s.cf}

    return {"a": a_path, "b": b_path,
            "states": [{"state": s.state, "directions": list(s.directions), "a": side(s.a), "b": side(s.b),
                        "action_differs": s.action_differs} for s in states],
            "meta": [{"key": m.key, "a": None if m.a == ABSENT else m.a, "b": None if m.b == ABSENT else m.b}
                     for m in meta]}

"""``make abstractions``: state abstractions side by side (issue 12), made by one command.

    .venv/bin/python scripts/abstractions.py [--workers 2] [--doc docs/results.md]

For each abstraction of :data:`ABSTRACTIONS` (the paper's, a few informative ones, the best KB of
at most 150 rules the search found, and a large one) it trains the KB (in process, timed), writes it
to ``--kb-dir`` and says whether its bytes are those of the shipped file in kbs/ (``make kbs``
makes them); then it runs ``qlkb evaluate`` with the KB alone (``kb``) and under the cognitive level
(``agent``), beside the potential field and ORCA, on the paper's grid (3-9 obstacles, 500
scenarios), the dense grid (the ``suites`` target's: 12, 16, 20 obstacles, movers up to 0.45 m/s)
and the hard-worlds suite (suites/hard): one ``qlkb evaluate`` per world the KBs record (a KB
trained with other zones, such as a not-safe radius of 0.45 m, runs in a command of its own, on
the same scenarios; the baselines, which do not sense zones, run with the first). It writes

* ``--json`` (docs/results/abstractions.json): per abstraction its states, rules before and after
  merging, least-visited state and its visits; every evaluation row (success and its 95 % Wilson
  interval, collision, timeout); the targets of issue 12 checked per KB of at most 150 rules.
  No times, so the same sources give the same bytes;
* ``--plot`` (docs/results/abstractions.png): success against the rule count, one panel per grid;
* with ``--doc``, the markdown tables (with the training times measured) between the markers
  ``<!-- abstractions:begin -->`` and ``<!-- abstractions:end -->`` of that page.

The budgets are options so that a test can run the whole pipeline small (``--episodes``,
``--only``, ``--paper-scenarios``, ...); with a changed episode budget the KBs are not those shipped.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BEGIN, END = "<!-- abstractions:begin -->", "<!-- abstractions:end -->"
#: The issue's rule budget for the small, readable KB.
RULE_BUDGET = 150
#: The least success of the KB alone at every K of the dense grid (issue 12).
DENSE_TARGET = 0.95
#: The training options of the abstractions that see movers: as many obstacles as a dense field's
#: neighbourhood holds, half moving, as fast as the dense grid's fastest (0.45 m/s).
MOVERS = {"train_obstacles": 8, "train_moving": 4, "train_speed_max": 0.45}
BASELINES = ("potential_field", "orca")
#: The grids, in the order of the tables and the figure's panels.
GRIDS = ("paper", "dense", "suite")
#: The 19-rule agent every other agent is held against (issue 12's second target).
PAPER_NAME = "paper"


@dataclass(frozen=True)
class Abstraction:
    """One row of the comparison: a name, the shipped KB it remakes (or "" if none is shipped),
    the training episodes, the Params fields that differ from the defaults and the seed."""

    name: str
    shipped: str
    episodes: int
    options: Mapping[str, object] = field(default_factory=dict)
    note: str = ""
    seed: int = 1

    @property
    def stem(self) -> str:
        return Path(self.shipped).stem if self.shipped else f"goto_ball_{self.name}_{self.episodes}"

    def train_command(self, out: str = "FILE") -> str:
        """The `qlkb train` command that makes this KB (the one in its header and in `make kbs`)."""
        args = [f"--episodes {self.episodes}", f"--seed {self.seed}"]
        for key, value in self.options.items():
            flag = "--" + key.replace("_", "-")
            args.append(flag if value is True else f"{flag} {value}")
        return "qlkb train --quiet --task goto_ball " + " ".join(args) + f" --out {out}"


#: The abstractions compared (seed 1 each). The search behind the choice: docs/results.md.
ABSTRACTIONS = (
    Abstraction(PAPER_NAME, "kbs/goto_ball_500000.pl", 500_000, {},
                "the paper's: goal and closest obstacle in quadrants"),
    Abstraction("sectors8", "kbs/abstractions/goto_ball_s8_500000.pl", 500_000, {"sectors": 8},
                "8 sectors of 45 degrees"),
    Abstraction("rings2_motion", "kbs/abstractions/goto_ball_r2_motion_2000000.pl", 2_000_000,
                {"rings": 2, "motion": True, **MOVERS}, "quadrants, 2 rings, the obstacle's motion"),
    Abstraction("sectors8_rings2", "kbs/abstractions/goto_ball_s8_r2_2000000.pl", 2_000_000,
                {"epsilon": 0.5, "sectors": 8, "rings": 2, **MOVERS},
                "8 sectors, 2 rings (the best of at most 150 rules without the side or the learned band)"),
    Abstraction("sectors8_rings2_motion", "kbs/abstractions/goto_ball_s8_r2_motion_3000000.pl", 3_000_000,
                {"sectors": 8, "rings": 2, "motion": True, **MOVERS}, "8 sectors, 2 rings, motion"),
    Abstraction("side_band", "kbs/abstractions/goto_ball_side_band_2000000.pl", 2_000_000,
                {"epsilon": 0.5, "side": True, "train_obstacles": 12, "train_moving": 6, "train_speed_max": 0.45,
                 "collision_band": "learn"},
                "quadrants, the obstacle's side of the goal's direction, the collision band learned (the best of at"
                " most 150 rules found with the paper's zones)"),
    Abstraction("side_motion_rings2_nz45", "kbs/abstractions/goto_ball_side_motion_r2_nz45_band_2000000.pl",
                2_000_000,
                {"epsilon": 0.5, "side": True, "motion": True, "rings": 2, "rad_nz": 0.45, "train_obstacles": 12,
                 "train_moving": 6, "train_speed_max": 0.45, "collision_band": "learn"},
                "quadrants, the side, the closest obstacle's motion, 2 rings, the collision band learned, a"
                " not-safe zone of 0.45 m (meets the targets, by one or two episodes of 500)"),
    Abstraction("side_second_band", "kbs/abstractions/goto_ball_side_q2_band_3000000.pl", 3_000_000,
                {"epsilon": 0.5, "side": True, "second_obstacle": True, "train_obstacles": 12, "train_moving": 6,
                 "train_speed_max": 0.45, "collision_band": "learn"},
                "quadrants, the side, the second obstacle's quadrant, the collision band learned (the closest"
                " to the paper-grid target of at most 150 rules found)", seed=2),
    Abstraction("everything", "", 3_000_000,
                {"sectors": 8, "rings": 3, "motion": True, "second_obstacle": True, **MOVERS},
                "8 sectors, 3 rings, motion, the second obstacle (not shipped: 0.9 MB)"),
)


# -- training ----------------------------------------------------------------------------------------

def train(abstraction: Abstraction, kb_dir: Path, episodes: int | None) -> dict:
    """Train one KB (timed, in process), write it to ``kb_dir`` and read its kb_meta back."""
    import qlkb
    from qlkb.experiments.evaluate import WORLD_FIELDS

    budget = abstraction.episodes if episodes is None else episodes
    start = time.perf_counter()
    run = qlkb.train(budget, seed=abstraction.seed, **abstraction.options)
    seconds = time.perf_counter() - start
    path = kb_dir / f"{abstraction.stem}.pl"
    run.save(path)
    meta = qlkb.load_kb(path).meta
    shipped = ROOT / abstraction.shipped if abstraction.shipped else None
    same = shipped is not None and shipped.is_file() and shipped.read_bytes() == path.read_bytes()
    states = int(meta.get("states", 16))
    least = run.result.least_visited()  # the paper's KBs do not record it in kb_meta
    return {
        "name": abstraction.name, "kb": abstraction.stem, "note": abstraction.note,
        "shipped": abstraction.shipped, "same_bytes_as_shipped": same if shipped is not None else None,
        "episodes": budget, "options": dict(abstraction.options),
        "command": abstraction.train_command().replace(f"--episodes {abstraction.episodes}", f"--episodes {budget}"),
        "states": states,
        "rules_before_merging": int(meta.get("rules_before_merging", states + 3)),
        "rules_after_merging": int(meta.get("rules_after_merging", states + 3)),
        "least_visited_state": int(meta.get("least_visited_state", least[0])),
        "least_state_visits": int(meta.get("least_state_visits", least[1])),
        "states_never_visited": int(meta.get("states_never_visited", 0)),
        "_path": str(path), "_seconds": seconds, "_world": tuple(getattr(run.params, f) for f in WORLD_FIELDS),
    }


# -- evaluation --------------------------------------------------------------------------------------

def grids(paper_scenarios: int, paper_obstacles: str, dense_scenarios: int, dense_obstacles: str,
          suite: str) -> dict[str, list[str]]:
    """The evaluate options of each grid (the ``suites`` target's), by name."""
    out = {"paper": ["--scenarios", str(paper_scenarios), "--obstacles", paper_obstacles],
           "dense": ["--scenarios", str(dense_scenarios), "--obstacles", dense_obstacles,
                     "--obstacle-speed-max", "0.45", "--clearance", "0.2", "--seed", "5"]}
    if suite:
        out["suite"] = ["--scenario-files", suite]
    return out


def evaluate(kbs: Sequence[str], grid: list[str], workers: int, out: Path,
             baselines: Sequence[str] = BASELINES) -> tuple[list[dict], str, float]:
    """`qlkb evaluate` (in this process; with ``workers`` > 1 it starts its own) of the KBs alone
    and under the cognitive level, with the ``baselines``: its rows, its command (as the docs show
    it) and its run time."""
    from click.testing import CliRunner

    from qlkb.cli import main as cli

    def command(paths: Sequence[str], options: Sequence[str]) -> list[str]:
        return ["evaluate", "--kbs", *paths, "--controllers", "agent,kb", "--baselines", ",".join(baselines),
                *options, "--workers", str(workers), "--quiet", "--out", str(out)]

    args = command(kbs, grid)  # as shown: paths relative to the repository
    absolute = command([str(ROOT / k) for k in kbs],
                       [str(ROOT / o) if prev == "--scenario-files" else o for prev, o in zip(["", *grid], grid)])
    start = time.perf_counter()
    run = CliRunner().invoke(cli, absolute)
    seconds = time.perf_counter() - start
    if run.exit_code != 0:
        raise SystemExit(f"qlkb {' '.join(args)} failed:\n{run.output}")
    rows = json.loads(out.read_text(encoding="utf-8"))["rows"]
    shown = [a for a in args[:-2] if a != "--quiet"]
    if not baselines:
        shown[shown.index("--baselines") + 1] = "''"
    return rows, "qlkb " + " ".join(shown), seconds


def worlds(trained: Sequence[dict]) -> list[list[dict]]:
    """The trained KBs in groups that record one world each (the fields of
    :data:`qlkb.experiments.evaluate.WORLD_FIELDS`, the zones among them: one `qlkb evaluate` runs
    the KBs of one world only), in the order of their first KB."""
    groups: dict[tuple, list[dict]] = {}
    for t in trained:
        groups.setdefault(t["_world"], []).append(t)
    return list(groups.values())


def collisions_in_the_band(records: Sequence[Mapping], kb_path: str, kb: str, sim: Mapping[str, object]) -> dict:
    """Why the KB alone collides on a grid: each of its collisions replayed (the records' seeds),
    counted by the zone of the rule that decided the robot's last move. The paper's collision-zone
    rule (``stop``, CF 1) is not learned: a robot stopped there is hit by a mover. A KB that learned
    its collision band (``collision_band`` 'learn') decides there by its learned band rules."""
    import qlkb

    rules = {r.id: r.zone for r in qlkb.load_kb(kb_path).rules}
    out = {"collisions": 0, "replayed": 0, "last_rule_collision_zone": 0, "last_rule_not_safe": 0, "other": 0}
    for r in records:
        if r["controller"] != "kb" or r["kb"] != kb or r["outcome"] != "collision":
            continue
        out["collisions"] += 1
        scenario = qlkb.random_scenario(r["obstacles"], r["dynamic"], seed=r["seed"], **sim)
        episode = qlkb.simulate(scenario, kb_path, controller="kb")
        if episode.outcome != "collision":
            continue
        out["replayed"] += 1
        zone = rules.get(next((x for x in reversed(episode.rules) if x), ""), "")
        key = {"collision": "last_rule_collision_zone", "not_safe": "last_rule_not_safe"}.get(zone, "other")
        out[key] += 1
    return out


ROW_KEYS = ("controller", "kb", "obstacles", "dynamic", "family", "expect", "scenarios", "success", "success_lo",
            "success_hi", "collision", "timeout", "unreachable", "gave_up", "mean_path_ratio")


def _keep(row: dict) -> dict:
    return {k: row[k] for k in ROW_KEYS if k in row}


def _key(row: Mapping) -> str:
    return f"{row['controller']}:{row['kb']}" if row["kb"] else row["controller"]


def _column(row: Mapping) -> object:
    return row["family"] if row.get("family") else row["obstacles"]


def solvable(rows: Sequence[Mapping], key: str) -> tuple[int, int]:
    """Successes and scenarios of series ``key`` over the families meant to be reached."""
    chosen = [r for r in rows if _key(r) == key and r.get("expect", "reach") == "reach"]
    return (sum(round(r["success"] * r["scenarios"]) for r in chosen), sum(r["scenarios"] for r in chosen))


# -- targets -----------------------------------------------------------------------------------------

def targets(abstractions: Sequence[dict], rows: Mapping[str, list[dict]]) -> list[dict]:
    """Issue 12's targets for each KB of at most :data:`RULE_BUDGET` rules other than the paper's."""
    def by(grid: str, key: str) -> dict:
        return {_column(r): r for r in rows.get(grid, []) if _key(r) == key}

    paper_agent = f"agent:{next((a['kb'] for a in abstractions if a['name'] == PAPER_NAME), '')}"
    out = []
    for a in abstractions:
        if a["name"] == PAPER_NAME or a["rules_after_merging"] > RULE_BUDGET:
            continue
        kb, agent = f"kb:{a['kb']}", f"agent:{a['kb']}"
        pf = by("paper", "potential_field")
        below = [(k, r["success"], pf[k]["success"]) for k, r in by("paper", kb).items()
                 if k in pf and r["success"] < pf[k]["success"]]
        dense_low = [(k, r["success"]) for k, r in by("dense", kb).items() if r["success"] < DENSE_TARGET]
        worse = []
        if any(r["controller"] == "agent" for g in rows.values() for r in g) and paper_agent != "agent:":
            for grid in rows:
                ref = by(grid, paper_agent)
                worse += [(grid, k, r["success"], ref[k]["success"]) for k, r in by(grid, agent).items()
                          if k in ref and r["success"] < ref[k]["success"]]
        out.append({
            "kb": a["kb"], "rules_after_merging": a["rules_after_merging"],
            "kb_alone_not_below_potential_field_paper_grid": not below,
            "below_potential_field": [{"obstacles": k, "kb": s, "potential_field": p} for k, s, p in below],
            "kb_alone_at_least_95_dense_grid": not dense_low and bool(by("dense", kb)),
            "dense_below_95": [{"obstacles": k, "kb": s} for k, s in dense_low],
            "agent_at_least_paper_agent": not worse,
            "agent_below_paper_agent": [{"grid": g, "at": k, "agent": s, "paper_agent": p} for g, k, s, p in worse],
        })
    return out


# -- markdown ----------------------------------------------------------------------------------------

def _pct(x: float) -> str:
    return f"{100 * x:.1f}"


def _cell(row: Mapping | None) -> str:
    if row is None:
        return ""
    return f"{_pct(row['success'])} [{_pct(row['success_lo'])}-{_pct(row['success_hi'])}]"


def _series(rows: Sequence[Mapping], abstractions: Sequence[dict]) -> list[str]:
    """Rows of a table: each KB alone, then each agent, in the abstractions' order, then the baselines."""
    names = [a["kb"] for a in abstractions]
    keys = [f"kb:{n}" for n in names] + [f"agent:{n}" for n in names] + list(BASELINES)
    present = {_key(r) for r in rows}
    return [k for k in keys if k in present]


def grid_table(rows: Sequence[Mapping], abstractions: Sequence[dict], rules: Mapping[str, int]) -> list[str]:
    columns = list(dict.fromkeys(_column(r) for r in rows))
    suite = bool(rows) and bool(rows[0].get("family"))
    by = {(_key(r), _column(r)): r for r in rows}
    head = "| controller | rules | " + " | ".join(str(c) for c in columns)
    out = [head + (" | solvable, pooled |" if suite else " |"),
           "|---|---:|" + "---|" * (len(columns) + suite)]
    from qlkb.experiments.evaluate import wilson_interval

    for key in _series(rows, abstractions):
        kb = key.split(":", 1)[1] if ":" in key else ""
        cells = [_cell(by.get((key, c))) if not suite else _pct(by[(key, c)]["success"]) if (key, c) in by else ""
                 for c in columns]
        if suite:
            k, n = solvable(rows, key)
            lo, hi = wilson_interval(k, n)
            cells.append(f"**{_pct(k / n)}** [{_pct(lo)}-{_pct(hi)}]" if n else "")
        out.append(f"| {key} | {format(rules[kb], ',') if kb in rules else ''} | " + " | ".join(cells) + " |")
    return out


def render(doc: dict, seconds: Mapping[str, float], run_seconds: float) -> str:
    abstractions = doc["abstractions"]
    rules = {a["kb"]: a["rules_after_merging"] for a in abstractions}
    lines = [BEGIN, "", "#### The abstractions", "",
             "| abstraction | `qlkb train ...` (seed 1 unless given) | states | rules after merging | training time "
             "| least-visited state (visits) | shipped, same bytes |",
             "|---|---|---:|---:|---:|---|---|"]
    for a in abstractions:
        opts = a["command"].replace("qlkb train --quiet --task goto_ball ", "").replace(" --seed 1", "")
        opts = opts.replace(" --out FILE", "")
        opts = opts.replace(" ".join(f"--{k.replace('_', '-')} {v}" for k, v in MOVERS.items()), "MOVERS")
        never = f"; {a['states_never_visited']} never visited" if a["states_never_visited"] else ""
        shipped = (f"`{a['shipped']}`, {'yes' if a['same_bytes_as_shipped'] else '**no**'}" if a["shipped"]
                   else "no")
        lines.append(f"| {a['name']}: {a['note']} | `{opts}` | {a['states']:,} | {a['rules_after_merging']:,} "
                     f"| {seconds.get(a['kb'], 0):.1f} s | {a['least_visited_state']} "
                     f"({a['least_state_visits']:,}{never}) | {shipped} |")
    lines += ["", "The evaluations below are run by `make abstractions` as shown (a KB not shipped is read "
              "from where it trained it, out/abstractions/).", "", "MOVERS = `" + " ".join(f"--{k.replace('_', '-')} {v}" for k, v in MOVERS.items()) + "`.",
              "Training time: `qlkb.train` in process, on this machine while other jobs shared its cores."]
    titles = {"paper": "The paper's grid: success % [95 % interval] at each K",
              "dense": "The dense grid: success % [95 % interval] at each K",
              "suite": "The hard-worlds suite: success % per family (the last two meant to be unreachable)"}
    for grid in (g for g in GRIDS if g in doc["rows"]):
        rows = doc["rows"][grid]
        lines += ["", f"#### {titles[grid]}", "", "```text", doc["commands"][grid], "```", ""]
        lines += grid_table(rows, abstractions, rules)
    lines += ["", f"#### The targets of issue 12, for each learned KB of at most {RULE_BUDGET} rules", "",
              "| KB | rules | alone, not below the potential field at any K (paper grid) "
              "| alone, at least 95 % at every K (dense grid) | agent at least the 19-rule agent everywhere |",
              "|---|---:|---|---|---|"]
    for t in doc["targets"]:
        below = ", ".join(f"K={b['obstacles']}: {_pct(b['kb'])} vs {_pct(b['potential_field'])}"
                          for b in t["below_potential_field"])
        dense = ", ".join(f"K={b['obstacles']}: {_pct(b['kb'])}" for b in t["dense_below_95"])
        worse = ", ".join(f"{b['grid']} {b['at']}: {_pct(b['agent'])} vs {_pct(b['paper_agent'])}"
                          for b in t["agent_below_paper_agent"])
        lines.append(f"| {t['kb']} | {t['rules_after_merging']} "
                     f"| {'yes' if t['kb_alone_not_below_potential_field_paper_grid'] else '**no**: ' + below} "
                     f"| {'yes' if t['kb_alone_at_least_95_dense_grid'] else '**no**: ' + dense} "
                     f"| {'yes' if t['agent_at_least_paper_agent'] else '**no**: ' + worse} |")
    if doc.get("dense_collisions"):
        lines += ["", "Why the KB alone collides on the dense grid: each of its collisions replayed, by the zone "
                  "of the rule that decided its last move:", "",
                  "| KB | collisions | replayed | last rule: collision zone (`stop`, or a learned band rule) "
                  "| last rule: not safe | other |",
                  "|---|---:|---:|---:|---:|---:|"]
        for kb, c in doc["dense_collisions"].items():
            lines.append(f"| {kb} | {c['collisions']} | {c['replayed']} | {c['last_rule_collision_zone']} "
                         f"| {c['last_rule_not_safe']} | {c['other']} |")
    lines += ["", f"`make abstractions` took {run_seconds / 60:.1f} min (training and the three evaluations).",
              "", END]
    return "\n".join(lines)


def update(text: str, block: str) -> str:
    """``text`` with the part between the markers replaced by ``block`` (which holds them)."""
    if BEGIN not in text or END not in text:
        raise SystemExit(f"the page has no {BEGIN} ... {END} block")
    head, rest = text.split(BEGIN, 1)
    return head + block + rest.split(END, 1)[1]


# -- the figure --------------------------------------------------------------------------------------

def plot(doc: dict, path: Path) -> Path:
    """Success against the rule count after merging (log axis), a panel per grid: the lowest success
    over the grid's K (for the suite: pooled over its solvable families), KB alone and agent, with
    95 % intervals; the baselines as horizontal lines."""
    from matplotlib.ticker import PercentFormatter

    from qlkb.experiments.evaluate import wilson_interval
    from qlkb.experiments.figures import _new_figure, _save

    grids_ = [g for g in GRIDS if g in doc["rows"]]
    fig = _new_figure(4.0 * len(grids_) + 1.5, 4.2)
    ordered = sorted(doc["abstractions"], key=lambda a: (a["rules_after_merging"], a["name"]))
    rules = {a["kb"]: a["rules_after_merging"] for a in ordered}
    names = {a["kb"]: a["name"] for a in ordered}
    titles = {"paper": "paper's grid (lowest K)", "dense": "dense grid (lowest K)",
              "suite": "hard suite (solvable families)"}

    def point(rows: list[dict], key: str, grid: str) -> tuple[float, float, float] | None:
        chosen = [r for r in rows if _key(r) == key]
        if not chosen:
            return None
        if grid == "suite":
            k, n = solvable(rows, key)
            lo, hi = wilson_interval(k, n)
            return (k / n, lo, hi) if n else None
        worst = min(chosen, key=lambda r: (r["success"], str(_column(r))))
        return worst["success"], worst["success_lo"], worst["success_hi"]

    for i, grid in enumerate(grids_):
        ax = fig.add_subplot(1, len(grids_), i + 1)
        rows = doc["rows"][grid]
        for controller, marker, colour in (("kb", "o", "tab:blue"), ("agent", "s", "tab:orange")):
            xs, ys, errs = [], [], [[], []]
            for kb, n in rules.items():
                p = point(rows, f"{controller}:{kb}", grid)
                if p is not None:
                    xs.append(n)
                    ys.append(100 * p[0])
                    errs[0].append(100 * (p[0] - p[1]))
                    errs[1].append(100 * (p[2] - p[0]))
            if xs and controller == "kb" and i == 0:
                for kb, x, y in zip([k for k in rules if point(rows, f"kb:{k}", grid)], xs, ys):
                    ax.annotate(names[kb], (x, y), textcoords="offset points", xytext=(4, -10), fontsize=7,
                                color="tab:blue")
            if xs:
                ax.errorbar(xs, ys, yerr=errs, marker=marker, color=colour, capsize=3, linewidth=1,
                            label="KB alone" if controller == "kb" else "agent (cognitive level)")
        for baseline, style in zip(BASELINES, ("--", ":")):
            p = point(rows, baseline, grid)
            if p is not None:
                ax.axhline(100 * p[0], color="0.4", linestyle=style, linewidth=1, label=baseline)
        ax.axvline(RULE_BUDGET, color="0.75", linewidth=0.8, label=f"{RULE_BUDGET} rules (issue 12's budget)")
        ax.set_xscale("log")
        ax.set_xlabel("rules after merging")
        ax.set_title(titles[grid], fontsize=10)
        ax.yaxis.set_major_formatter(PercentFormatter(decimals=0))
        if i == 0:
            ax.set_ylabel("success")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False, borderaxespad=0.0)
    return _save(fig, path)


# -- the command -------------------------------------------------------------------------------------

def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", default="", help="comma-separated abstraction names (default: all)")
    parser.add_argument("--episodes", type=int, default=None, help="every KB's training budget (tests)")
    parser.add_argument("--kb-dir", default="out/abstractions", help="where the trained KBs are written")
    parser.add_argument("--json", default="docs/results/abstractions.json")
    parser.add_argument("--plot", default="docs/results/abstractions.png")
    parser.add_argument("--doc", default="", help="the page whose abstractions block is rewritten")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--paper-scenarios", type=int, default=500)
    parser.add_argument("--paper-obstacles", default="3-9")
    parser.add_argument("--dense-scenarios", type=int, default=100)
    parser.add_argument("--dense-obstacles", default="12,16,20")
    parser.add_argument("--suite", default="suites/hard", help="scenario files ('' for none)")
    args = parser.parse_args(argv)
    chosen = [a for a in ABSTRACTIONS if not args.only or a.name in args.only.split(",")]
    unknown = set(filter(None, args.only.split(","))) - {a.name for a in ABSTRACTIONS}
    if unknown or not chosen:
        parser.error(f"unknown abstraction {sorted(unknown)}; they are {', '.join(a.name for a in ABSTRACTIONS)}")
    start = time.perf_counter()
    kb_dir = ROOT / args.kb_dir
    kb_dir.mkdir(parents=True, exist_ok=True)
    trained = []
    for a in chosen:
        t = train(a, kb_dir, args.episodes)
        print(f"{a.name}: {t['states']} states, {t['rules_after_merging']} rules, {t['_seconds']:.1f} s, "
              f"least-visited state {t['least_visited_state']} ({t['least_state_visits']})"
              + ("" if t["same_bytes_as_shipped"] is None else
                 f", {'same bytes as' if t['same_bytes_as_shipped'] else 'NOT the bytes of'} {a.shipped}"),
              flush=True)
        trained.append(t)
    rows, commands, dense_collisions = {}, {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for grid, options in grids(args.paper_scenarios, args.paper_obstacles, args.dense_scenarios,
                                   args.dense_obstacles, args.suite).items():
            rows[grid], shown = [], []
            # one evaluation per world the KBs record (their zones); the baselines with the first
            for g, group in enumerate(worlds(trained)):
                # a shipped KB trained again to the same bytes is evaluated from kbs/, the others from kb_dir
                kbs = [t["shipped"] if t["same_bytes_as_shipped"] else os.path.relpath(t["_path"], ROOT)
                       for t in group]
                got, command, seconds = evaluate(kbs, options, args.workers, Path(tmp) / f"{grid}_{g}.json",
                                                 BASELINES if g == 0 else ())
                rows[grid] += [_keep(r) for r in got]
                shown.append(command)
                print(f"{grid}: {len(got)} rows in {seconds:.0f} s: {command}", flush=True)
                if grid == "dense":
                    records = [json.loads(line) for line in (Path(tmp) / f"dense_{g}.records.jsonl").read_text(
                        encoding="utf-8").splitlines() if line]
                    for t in group:
                        if t["name"] != PAPER_NAME and t["rules_after_merging"] <= RULE_BUDGET:
                            dense_collisions[t["kb"]] = collisions_in_the_band(
                                records, t["_path"], t["kb"], {"obstacle_speed_max": 0.45, "clearance": 0.2})
            commands[grid] = "\n".join(shown)
    abstractions = [{k: v for k, v in t.items() if not k.startswith("_")} for t in trained]
    doc = {"format": 1, "abstractions": abstractions, "commands": commands, "rows": rows,
           "targets": targets(abstractions, rows), "dense_collisions": dense_collisions}
    from qlkb.knowledge.kbfile import write_atomically

    write_atomically(ROOT / args.json, json.dumps(doc, indent=1, sort_keys=True) + "\n")
    plot(doc, ROOT / args.plot)
    block = render(doc, {t["kb"]: t["_seconds"] for t in trained}, time.perf_counter() - start)
    print(block)
    if args.doc:
        page = ROOT / args.doc
        write_atomically(page, update(page.read_text(encoding="utf-8"), block))
        print(f"updated {args.doc}")
    print(f"wrote {args.json}, {args.plot} in {(time.perf_counter() - start) / 60:.1f} min")
    differ = [t["shipped"] for t in trained if t["same_bytes_as_shipped"] is False]
    if differ and args.episodes is None:  # at the shipped budget the shipped bytes must come out
        print(f"error: trained again, {', '.join(differ)} differ from the shipped files (run make kbs)",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

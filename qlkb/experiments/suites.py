"""The benchmark-suite section of docs/results.md, rendered from evaluation results.

``make suites`` runs ``qlkb evaluate`` on the shipped hard suite (suites/hard), on the dense grid
and on the paper's grid, then ``python -m qlkb.experiments.suites`` turns their JSON results and
per-scenario records into the markdown between the markers ``<!-- suites:begin -->`` and
``<!-- suites:end -->`` of docs/results.md: the tables per family and per density, the path
ratios, and each target of issue 8 checked against the numbers (met or not, and by how much).
Nothing in that block is written by hand, so it stays true when the code changes and the
command is run again.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence
from pathlib import Path

BEGIN, END = "<!-- suites:begin -->", "<!-- suites:end -->"
#: Outcomes the tables show next to the success rate, with their one-letter tags.
TAGS = (("collision", "c"), ("timeout", "t"), ("unreachable", "u"), ("gave_up", "g"))
#: The families whose obstacles all stand still (collisions there are the controller's alone).
STATIC_FAMILIES = ("wall", "u_pocket", "corridor", "ring", "edge_goal", "unreachable_goal", "sealed_ring")


def _series(row: dict) -> str:
    return f"{row['controller']}:{row['kb']}" if row["kb"] else row["controller"]


def _cell(row: dict | None) -> str:
    if row is None:
        return ""
    extra = " ".join(f"{tag} {_num(100 * row[name])}" for name, tag in TAGS if row.get(name))
    return f"**{100 * row['success']:.1f}**" + (f" ({extra})" if extra else "")


def _num(x: float) -> str:
    """A percentage with one decimal, without a trailing .0 (0.2, 4, 12.5)."""
    return f"{x:.1f}".rstrip("0").rstrip(".")


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %"


def read_records(path: str | Path) -> list[dict]:
    """The per-scenario records of a JSON-lines file (one record a line)."""
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


def family_markdown(rows: Sequence[dict]) -> str:
    """Families down, controllers across: success % and the other outcomes' % (c, t, u, g)."""
    series = list(dict.fromkeys(_series(r) for r in rows))
    families = list(dict.fromkeys(r["family"] for r in rows))
    by = {(r["family"], _series(r)): r for r in rows}
    expect = {r["family"]: r["expect"] for r in rows}
    out = ["| family | meant to be | " + " | ".join(series) + " |",
           "|---|---|" + "---|" * len(series)]
    for f in families:
        out.append(f"| {f} | {expect[f]} | " + " | ".join(_cell(by.get((f, s))) for s in series) + " |")
    out.append("| mean path / straight line (successes) | | " + " | ".join(
        _mean_ratio([by[(f, s)] for f in families if (f, s) in by]) for s in series) + " |")
    return "\n".join(out)


def _mean_ratio(rows: Sequence[dict]) -> str:
    pairs = [(r["mean_path_ratio"], r["success"] * r["scenarios"]) for r in rows if r["mean_path_ratio"] is not None]
    weight = sum(w for _, w in pairs)
    return f"{sum(x * w for x, w in pairs) / weight:.2f}" if weight else ""


def density_markdown(rows: Sequence[dict]) -> str:
    """Obstacle counts down, controllers across: success % [interval], outcomes, mean path ratio."""
    series = list(dict.fromkeys(_series(r) for r in rows))
    counts = sorted({r["obstacles"] for r in rows})
    by = {(r["obstacles"], _series(r)): r for r in rows}
    out = ["| obstacles | " + " | ".join(series) + " |", "|---|" + "---|" * len(series)]
    for n in counts:
        cells = []
        for s in series:
            r = by.get((n, s))
            if r is None:
                cells.append("")
                continue
            ratio = "" if r["mean_path_ratio"] is None else f"; path {r['mean_path_ratio']:.2f}, >2x: {r['over_2x']}"
            cells.append(f"{_cell(r)} [{100 * r['success_lo']:.1f}-{100 * r['success_hi']:.1f}]{ratio}")
        out.append(f"| {n} (moving {by[(n, series[0])]['dynamic']}) | " + " | ".join(cells) + " |")
    return "\n".join(out)


def _silent_timeouts(records: Sequence[dict], series: str) -> tuple[int, int]:
    """(timeouts of ``series`` with no logged switch in their last 10 s, all its timeouts)."""
    mine = [r for r in records if _series(r) == series and r["outcome"] == "timeout"]
    silent = [r for r in mine if r["last_switch_time"] is None or r["time"] - r["last_switch_time"] > 10.0]
    return len(silent), len(mine)


def targets(agent: str, suite_rows: Sequence[dict], suite_records: Sequence[dict], dense_rows: Sequence[dict],
            paper_rows: Sequence[dict], baselines: Sequence[str]) -> list[tuple[str, bool, str]]:
    """Each target of issue 8 for the ``agent`` series: (target, met, the numbers)."""
    out = []
    mine = [r for r in suite_rows if _series(r) == agent]
    solvable = [r for r in mine if r["expect"] == "reach"]
    n = sum(r["scenarios"] for r in solvable)
    overall = sum(r["success"] * r["scenarios"] for r in solvable) / n if n else 0.0
    out.append(("suite: at least 97 % success overall (solvable families)", overall >= 0.97, _pct(overall)))
    worst = min(solvable, key=lambda r: r["success"]) if solvable else None
    out.append(("suite: at least 90 % in every solvable family", bool(worst) and worst["success"] >= 0.90,
                f"lowest: {worst['family']} {_pct(worst['success'])}" if worst else "no rows"))
    hits = [(r["family"], round(r["collision"] * r["scenarios"])) for r in mine
            if r["family"] in STATIC_FAMILIES and r["collision"] > 0]
    out.append(("suite: no collision in the static families", not hits,
                ", ".join(f"{f}: {k}" for f, k in hits) or "none"))
    meant = [r for r in suite_records if _series(r) == agent and r["expect"] == "unreachable"]
    quick = [r for r in meant if r["outcome"] == "unreachable" and r["time"] <= 15.0]
    out.append(("suite: `unreachable` reported within 15 s where meant to be unreachable",
                bool(meant) and len(quick) == len(meant), f"{len(quick)} of {len(meant)}"))
    behind = []
    for r in solvable:
        for b in baselines:
            other = next((x for x in suite_rows if _series(x) == b and x["family"] == r["family"]), None)
            if other is not None and other["success"] >= r["success"]:
                behind.append(f"{r['family']} (vs {b}: {_pct(r['success'])} against {_pct(other['success'])})")
    out.append(("suite: better than the potential field and ORCA in every family", not behind,
                "; ".join(behind) or "better everywhere"))
    dense = {r["obstacles"]: r for r in dense_rows if _series(r) == agent}
    field = {r["obstacles"]: r for r in dense_rows if _series(r) == "potential_field"}
    low = [f"K={k}: {_pct(r['success'])}" for k, r in sorted(dense.items())]
    out.append(("dense grid: at least 98 % at every K", bool(dense) and all(r["success"] >= 0.98 for r in dense.values()),
                ", ".join(low)))
    below = [f"K={k}" for k, r in sorted(dense.items()) if k in field and r["success"] < field[k]["success"]]
    out.append(("dense grid: not below the potential field at any K", bool(dense) and not below,
                "below at " + ", ".join(below) if below else "never below"))
    paper = [r for r in paper_rows if _series(r) == agent]
    out.append(("paper grid: at least 99.5 % at every K", bool(paper) and all(r["success"] >= 0.995 for r in paper),
                ", ".join(f"{r['obstacles']}: {_pct(r['success'])}" for r in paper)))
    ratios = [r["mean_path_ratio"] for r in paper if r["mean_path_ratio"] is not None]
    over = sum(r["over_2x"] for r in paper)
    out.append(("paper grid: mean path at most 1.12 x the straight line, no success over 2x",
                bool(ratios) and max(ratios) <= 1.12 and over == 0,
                f"mean path {min(ratios):.2f}-{max(ratios):.2f}, {over} successes over 2x" if ratios else "no rows"))
    return out


def render(suite: dict, suite_records: list[dict], dense: dict, dense_records: list[dict], paper: dict,
           paper_records: list[dict], commands: dict[str, str]) -> str:
    """The markdown block for docs/results.md."""
    agent = next((_series(r) for r in suite["rows"] if r["controller"] == "agent"), "")
    baselines = [s for s in ("potential_field", "orca", "orca_compass") if any(_series(r) == s for r in suite["rows"])]
    lines = [BEGIN, "",
             "### Per family (shipped suite)", "", "```sh", commands["suite"], "```", "",
             "![outcomes per family](results/suite_hard.png)", "",
             "Cells: **success %** and, where not zero, the other outcomes in % (c collision, t timeout, "
             "u unreachable reported, g gave up). Per-scenario records: `docs/results/suite_hard.records.jsonl` "
             "(and `.csv`); each has the `qlkb simulate` command that replays it.", "",
             family_markdown(suite["rows"]), "",
             "### Per density (the dense grid)", "", "```sh", commands["dense"], "```", "",
             "![success against obstacle count, dense grid](results/dense_grid.png)", "",
             density_markdown(dense["rows"]), "",
             "### The paper's grid: success and path length", "", "```sh", commands["paper"], "```", "",
             density_markdown(paper["rows"]), "",
             f"### The targets of issue 8, checked for `{agent}`", "",
             "| target | met | measured |", "|---|---|---|"]
    for name, met, numbers in targets(agent, suite["rows"], suite_records, dense["rows"], paper["rows"], baselines):
        lines.append(f"| {name} | {'yes' if met else '**no**'} | {numbers} |")
    for label, records in (("suite", suite_records), ("dense grid", dense_records), ("paper grid", paper_records)):
        silent, total = _silent_timeouts(records, agent)
        lines.append(f"| {label}: no timeout without a logged switch in its last 10 s | "
                     f"{'yes' if silent == 0 else '**no**'} | {silent} of {total} timeouts |")
    lines += ["", END]
    return "\n".join(lines)


def update(doc: str, block: str) -> str:
    """``doc`` with the text between the markers replaced by ``block`` (which holds them)."""
    if BEGIN not in doc or END not in doc:
        raise ValueError(f"the document has no {BEGIN} ... {END} block")
    head, rest = doc.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return head + block + tail


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m qlkb.experiments.suites DOC SUITE.json DENSE.json PAPER.json PAPER_RECORDS.jsonl``."""
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) != 5:
        print(main.__doc__, file=sys.stderr)
        return 2
    doc_path, suite_path, dense_path, paper_path, paper_records = args

    def load(path: str) -> tuple[dict, list[dict]]:
        """A results file and the records beside it (``evaluate --out X.json`` writes X.records.jsonl)."""
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
        return doc, read_records(str(Path(path).with_suffix("")) + ".records.jsonl")

    suite, suite_records = load(suite_path)
    dense, dense_records = load(dense_path)
    paper = json.loads(Path(paper_path).read_text(encoding="utf-8"))
    commands = {key: doc.get("command", "") for key, doc in (("suite", suite), ("dense", dense), ("paper", paper))}
    block = render(suite, suite_records, dense, dense_records, paper, read_records(paper_records), commands)
    from qlkb.knowledge.kbfile import write_atomically

    text = Path(doc_path).read_text(encoding="utf-8")
    write_atomically(doc_path, update(text, block))
    print(f"updated {doc_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

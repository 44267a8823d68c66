"""Text views of simulation results: one episode's report, the evaluation tables, and the
per-scenario records streamed to JSON lines and CSV."""

from __future__ import annotations

import csv
import json
import os
from collections.abc import Sequence
from pathlib import Path


def episode_report(summary: dict, n_goals: int) -> str:
    """The outcome of one episode, the rules fired and the cognitive level's switches."""
    lines = [f"scenario   {summary['scenario']}",
             f"controller {summary['controller']}",
             f"outcome    {summary['outcome']} after {summary['ticks']} steps ({summary['time']:.1f} s), "
             f"{summary['goals_reached']} of {n_goals} goals reached"]
    if summary.get("reason"):
        lines.append(f"reason     {summary['reason']}")
    fired = summary["rules_fired"]
    if fired:
        lines.append("rules fired: " + ", ".join(f"{rule} x{count}" for rule, count in fired.items()))
    switches = summary["switches"]
    if switches:
        lines.append(f"switches ({len(switches)}):")
        lines += [f"  t={s['tick']:>4}  {s['meta_rule']:<16} {s['what']}" for s in switches]
    else:
        lines.append("switches: none")
    return "\n".join(lines)


def _series(row: dict) -> str:
    return f"{row['controller']}:{row['kb']}" if row["kb"] else row["controller"]


def results_table(rows: Sequence[dict]) -> str:
    """Success, collision and timeout rates (with 95 % intervals) per series and obstacle count."""
    counts = sorted({r["obstacles"] for r in rows})
    series = list(dict.fromkeys(_series(r) for r in rows))
    by_key = {(_series(r), r["obstacles"]): r for r in rows}
    width = max(len(s) for s in series)
    head = f"{'controller:kb':<{width}}  " + "  ".join(f"{str(n) + ' obstacles':>21}" for n in counts)
    honest = any(r.get("unreachable", 0) or r.get("gave_up", 0) for r in rows)
    legend = "success % [95% interval] / collision % / timeout %"
    out = [legend + (" / unreachable % / gave up %" if honest else ""), head, "-" * len(head)]
    for name in series:
        cells = []
        for n in counts:
            r = by_key.get((name, n))
            cells.append(f"{'':>21}" if r is None else
                         f"{100 * r['success']:5.1f} [{100 * r['success_lo']:4.1f}-{100 * r['success_hi']:5.1f}]"
                         .rjust(21))
        out.append(f"{name:<{width}}  " + "  ".join(cells))
        cells = []
        for n in counts:
            r = by_key.get((name, n))
            text = "" if r is None else f"c {100 * r['collision']:4.1f}  t {100 * r['timeout']:4.1f}"
            if r is not None and honest:
                text += f"  u {100 * r.get('unreachable', 0):4.1f}  g {100 * r.get('gave_up', 0):4.1f}"
            cells.append(text.rjust(21))
        out.append(f"{'':<{width}}  " + "  ".join(cells))
    return "\n".join(out)


def family_table(rows: Sequence[dict]) -> str:
    """Per-family rows (``evaluate --scenario-files``): one line per family and controller."""
    series_width = max([len(_series(r)) for r in rows] + [13])
    family_width = max([len(r["family"]) for r in rows] + [6])
    head = (f"{'family':<{family_width}}  {'expect':<11}  {'controller:kb':<{series_width}}  {'n':>4}  "
            f"{'success % [95% interval]':>24}  {'coll %':>6}  {'tout %':>6}  {'unre %':>6}  {'gave %':>6}  "
            f"{'time s':>6}  {'path':>5}  {'>2x':>4}")
    out = [head, "-" * len(head)]
    order = {f: i for i, f in enumerate(dict.fromkeys(r["family"] for r in rows))}
    for r in sorted(rows, key=lambda r: order[r["family"]]):  # stable: series in their order
        ratio = "" if r["mean_path_ratio"] is None else f"{r['mean_path_ratio']:.2f}"
        mean_time = "" if r["mean_time"] is None else f"{r['mean_time']:.1f}"
        rate = f"{100 * r['success']:5.1f} [{100 * r['success_lo']:5.1f}-{100 * r['success_hi']:5.1f}]"
        out.append(f"{r['family']:<{family_width}}  {r['expect']:<11}  {_series(r):<{series_width}}  "
                   f"{r['scenarios']:>4}  {rate:>24}  {100 * r['collision']:6.1f}  {100 * r['timeout']:6.1f}  "
                   f"{100 * r['unreachable']:6.1f}  {100 * r['gave_up']:6.1f}  {mean_time:>6}  {ratio:>5}  "
                   f"{r['over_2x']:>4}")
    return "\n".join(out)


class RecordWriter:
    """Per-scenario records written as they come: JSON lines at ``path`` and CSV beside it.

    Both are written under ``.partial`` names and renamed when :meth:`close` is called, so a
    finished file is always whole (a target that is not a regular file is refused, as
    :func:`qlkb.knowledge.kbfile.output_target` refuses it); after an interrupted run (:meth:`abort`) the ``.partial``
    files keep the records of the episodes that finished.
    """

    def __init__(self, path: str | os.PathLike[str]):
        from qlkb.experiments.evaluate import RECORD_FIELDS
        from qlkb.knowledge.kbfile import output_target

        given = Path(path)
        stem = given.name[:-len(".jsonl")] if given.name.endswith(".jsonl") else given.stem
        # as every output: links followed, anything but a regular file refused (docs/cli.md)
        self.path, self.csv_path = output_target(given), output_target(given.with_name(stem + ".csv"))
        self.fields = RECORD_FIELDS
        self.count = 0
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._jsonl = open(str(self.path) + ".partial", "w", encoding="utf-8", newline="\n")
        self._csv_file = open(str(self.csv_path) + ".partial", "w", encoding="utf-8", newline="")
        self._csv = csv.writer(self._csv_file, lineterminator="\n")
        self._csv.writerow(self.fields)
        self.closed = False

    def write(self, records: Sequence[dict]) -> None:
        """Append ``records`` to both files and flush them."""
        for r in records:
            self._jsonl.write(json.dumps({f: r[f] for f in self.fields}, sort_keys=False) + "\n")
            self._csv.writerow(["" if r[f] is None else ",".join(map(str, r[f])) if isinstance(r[f], list)
                                else r[f] for f in self.fields])
        self.count += len(records)
        self._jsonl.flush()
        self._csv_file.flush()

    def close(self) -> None:
        """Finish both files: close them and give them their names."""
        self._jsonl.close()
        self._csv_file.close()
        os.replace(str(self.path) + ".partial", self.path)
        os.replace(str(self.csv_path) + ".partial", self.csv_path)
        self.closed = True

    def abort(self) -> None:
        """After an error: close the files and leave them under their ``.partial`` names."""
        if not self.closed:
            self._jsonl.close()
            self._csv_file.close()
            self.closed = True

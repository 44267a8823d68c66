"""Text views of simulation results: one episode's report and the evaluation table."""

from __future__ import annotations

from collections.abc import Sequence


def episode_report(summary: dict, n_goals: int) -> str:
    """The outcome of one episode, the rules fired and the cognitive level's switches."""
    lines = [f"scenario   {summary['scenario']}",
             f"controller {summary['controller']}",
             f"outcome    {summary['outcome']} after {summary['ticks']} steps ({summary['time']:.1f} s), "
             f"{summary['goals_reached']} of {n_goals} goals reached"]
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

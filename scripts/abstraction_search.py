"""The search behind `make abstractions`' choice (issue 12): which abstraction and training
settings give a learned KB of at most 150 rules that, alone, comes closest to the potential field.

    .venv/bin/python scripts/abstraction_search.py [--doc docs/results.md]      # about 6 min

Each configuration of :data:`SEARCH` is trained (seed 1 unless it says otherwise), its rules
after merging and least-visited state read from the KB, and the KB alone is evaluated small: the
paper's grid at K = 3, 5, 7, 9 with 200 scenarios each, and the dense grid (12, 16, 20 obstacles,
100 scenarios each, movers up to 0.45 m/s, the ``suites`` target's options). The potential field
runs on the same scenarios. Prints a markdown table; with ``--doc`` it also replaces the block
between ``<!-- abstraction-search:begin -->`` and ``<!-- abstraction-search:end -->`` of that page.
The KBs go to out/abstraction_search/.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BEGIN, END = "<!-- abstraction-search:begin -->", "<!-- abstraction-search:end -->"
PAPER = {"scenarios": 200, "obstacles": [3, 5, 7, 9]}
DENSE = {"scenarios": 100, "obstacles": [12, 16, 20], "obstacle_speed_max": 0.45, "clearance": 0.2, "seed": 5}
M4 = {"train_obstacles": 4, "train_moving": 2, "train_speed_max": 0.45}
M8 = {"train_obstacles": 8, "train_moving": 4, "train_speed_max": 0.45}

#: (episodes, training options) of every configuration tried, in the order they were tried.
SEARCH: tuple[tuple[int, Mapping[str, object]], ...] = (
    (500_000, {}),
    (500_000, {"sectors": 8}),
    (2_000_000, {"sectors": 8}),
    (2_000_000, {"sectors": 8, **M4}),
    (2_000_000, {"sectors": 8, **M8}),
    (2_000_000, {"sectors": 8, "epsilon": 0.5, **M8}),
    (2_000_000, {"sectors": 8, "rings": 2}),
    (2_000_000, {"sectors": 8, "rings": 2, **M4}),
    (2_000_000, {"sectors": 8, "rings": 2, **M8}),
    (2_000_000, {"sectors": 8, "rings": 2, "gamma": 0.95, **M8}),
    (2_000_000, {"sectors": 8, "rings": 2, "gamma": 0.7, **M8}),
    (2_000_000, {"sectors": 8, "rings": 2, "gamma": 0.5, **M8}),
    (2_000_000, {"sectors": 8, "rings": 2, "learning_rate": "0.1", **M8}),
    (2_000_000, {"sectors": 8, "rings": 2, "epsilon": 0.5, **M8}),
    (2_000_000, {"sectors": 8, "rings": 2, "epsilon": 0.3, **M8}),
    (2_000_000, {"sectors": 8, "rings": 2, "epsilon": 0.5, "gamma": 0.7, **M8}),
    (2_000_000, {"sectors": 8, "rings": 2, "epsilon": 0.5, **M8, "seed": 2}),
    (3_000_000, {"sectors": 8, "rings": 2, "epsilon": 0.5, **M8}),
    (2_000_000, {"sectors": 8, "rings": 2, **M8, "seed": 2}),
    (2_000_000, {"sectors": 8, "rings": 2, **M8, "seed": 3}),
    (2_000_000, {"sectors": 8, "rings": 2, "train_obstacles": 8, "train_moving": 8, "train_speed_min": 0.2,
                 "train_speed_max": 0.45}),
    (2_000_000, {"sectors": 8, "rings": 2, "train_obstacles": 12, "train_moving": 6, "train_speed_max": 0.45}),
    (2_000_000, {"sectors": 8, "rings": 3, **M8}),
    (2_000_000, {"rings": 2, "motion": True, **M4}),
    (3_000_000, {"rings": 3, "motion": True, **M8}),
    (2_000_000, {"sectors": 8, "motion": True, **M4}),
    (3_000_000, {"sectors": 8, "motion": True, **M8}),
    (3_000_000, {"sectors": 8, "rings": 2, "motion": True, **M4}),
    (3_000_000, {"sectors": 8, "rings": 2, "motion": True, **M8}),
    (3_000_000, {"sectors": 8, "rings": 2, "motion": True, "motion_threshold": 0.15, **M8}),
    (1_000_000, {"sectors": 8, "rings": 3, "motion": True, "second_obstacle": True, "train_obstacles": 6,
                 "train_moving": 3}),
    (3_000_000, {"sectors": 8, "rings": 3, "motion": True, "second_obstacle": True, **M8}),
)


def _options(episodes: int, options: Mapping[str, object]) -> str:
    """The configuration as `qlkb train` options, with M4 and M8 for the training obstacles."""
    rest = dict(options)
    tags = []
    for tag, movers in (("M8", M8), ("M4", M4)):
        if all(rest.get(k) == v for k, v in movers.items()):
            tags.append(tag)
            for k in movers:
                rest.pop(k)
    args = [f"--episodes {episodes:_}".replace("_", ",")]
    for k, v in rest.items():
        flag = "--" + k.replace("_", "-")
        args.append(flag if v is True else f"{flag} {v}")
    return " ".join(args + tags)


def _rates(rows: Sequence[Mapping], kb: str) -> list[Mapping]:
    return [r for r in rows if r["kb"] == kb]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--doc", default="", help="the page whose abstraction-search block is rewritten")
    parser.add_argument("--out-dir", default="out/abstraction_search")
    args = parser.parse_args(argv)
    import qlkb
    from qlkb.knowledge.kbfile import write_atomically

    out = ROOT / args.out_dir
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    pf_paper = qlkb.evaluate([], controllers=[], baselines=["potential_field"], **PAPER)
    pf_dense = qlkb.evaluate([], controllers=[], baselines=["potential_field"], **DENSE)
    lines = [BEGIN, "", "| # | `qlkb train` options (seed 1 unless given) | states | rules | least visits "
             "| alone, paper grid K = 3 / 5 / 7 / 9 | alone, dense grid K = 12 / 16 / 20 (collisions) |",
             "|---:|---|---:|---:|---:|---|---|",
             "| | **the potential field** | | | | " + " / ".join(f"{100 * r['success']:.1f}" for r in pf_paper)
             + " | " + " / ".join(f"{100 * r['success']:.0f} (c {100 * r['collision']:.0f})" for r in pf_dense) + " |"]
    for i, (episodes, options) in enumerate(SEARCH, 1):
        opts = dict(options)
        seed = int(opts.pop("seed", 1))
        run = qlkb.train(episodes, seed=seed, **opts)
        path = out / f"search_{i:02d}.pl"
        run.save(path)
        meta = qlkb.load_kb(path).meta
        states = int(meta.get("states", 16))
        rules = int(meta.get("rules_after_merging", states + 3))
        least = int(meta.get("least_state_visits", run.result.least_visited()[1]))
        paper = qlkb.evaluate([path], controllers=["kb"], baselines=[], **PAPER)
        dense = qlkb.evaluate([path], controllers=["kb"], baselines=[], **DENSE)
        cells = (" / ".join(f"{100 * r['success']:.1f}" for r in paper),
                 " / ".join(f"{100 * r['success']:.0f} (c {100 * r['collision']:.0f})" for r in dense))
        rules_cell = f"**{rules:,}**" if rules <= 150 else f"{rules:,}"
        lines.append(f"| {i} | `{_options(episodes, options)}` | {states:,} | {rules_cell} | {least:,} "
                     f"| {cells[0]} | {cells[1]} |")
        print(lines[-1], flush=True)
    lines += ["", "M4 = `--train-obstacles 4 --train-moving 2 --train-speed-max 0.45`, "
              "M8 = `--train-obstacles 8 --train-moving 4 --train-speed-max 0.45`; "
              "rules in bold: within the budget of 150.", "", END]
    block = "\n".join(lines)
    print(block)
    if args.doc:
        page = ROOT / args.doc
        text = page.read_text(encoding="utf-8")
        if BEGIN not in text or END not in text:
            raise SystemExit(f"{args.doc} has no {BEGIN} ... {END} block")
        head, rest = text.split(BEGIN, 1)
        write_atomically(page, head + block + rest.split(END, 1)[1])
        print(f"updated {args.doc}")
    print(f"{len(SEARCH)} configurations in {(time.perf_counter() - start) / 60:.1f} min")
    return 0


if __name__ == "__main__":
    sys.exit(main())

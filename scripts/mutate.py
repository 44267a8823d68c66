#!/usr/bin/env python
"""Mutation testing of the key Python modules with cosmic-ray (``make mutate``; docs/testing.md).

For each target module of ``[tool.cosmic-ray]`` in pyproject.toml this

1. builds a cosmic-ray session (``out/mutate/<module>.sqlite``, readable with ``cr-report``) with
   the mutants of the configured operators, restricted to the configured functions if any;
2. runs, for each mutant, only the module's mapped test files with ``pytest -x`` and a timeout, in
   one of ``workers`` private copies of the work tree (the real files are never edited), each run
   with a fresh, empty numba cache (``NUMBA_CACHE_DIR``) so that every compiled caller of a mutated
   function is recompiled (numba does not notice edits of callees in other files) and a fresh
   hypothesis database with a fixed seed, so the verdict of a mutant does not depend on the others;
3. prints the score per module and every surviving mutant as ``file:line operator: mutated line``,
   and writes the same to ``out/mutate/report.txt`` and ``out/mutate/summary.json``.

Usage: ``python scripts/mutate.py [--module SUBSTRING ...] [--workers N] [--list] [--rerun-survivors DIR]``.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import multiprocessing
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

try:
    from cosmic_ray.commands.init import _all_work_items
    from cosmic_ray.mutating import mutate_and_test
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome
except ImportError as exc:  # pragma: no cover - a broken install
    sys.exit(f"mutate: cosmic-ray is not installed ({exc}); it is in the test extra: pip install -e '.[test]'")

ROOT = Path(__file__).resolve().parent.parent
os.chdir(ROOT)

# -- worker side ---------------------------------------------------------------------------------
_WORKDIR: Path | None = None


def _claim_workdir(queue) -> None:
    """Pool initializer: each worker process takes one private copy of the tree and stays in it."""
    global _WORKDIR
    _WORKDIR = Path(queue.get())
    os.chdir(_WORKDIR)


def _fresh_state(numba: str) -> str:
    """Remove what one test run leaves that could change the next verdict; return a new numba cache.

    numba = "fresh-cache": compiled, with an empty cache; "disabled": NUMBA_DISABLE_JIT=1.
    """
    shutil.rmtree(_WORKDIR / ".hypothesis", ignore_errors=True)
    cache = tempfile.mkdtemp(prefix="qlkb-mutant-numba-")
    os.environ["NUMBA_CACHE_DIR"] = cache
    if numba == "disabled":
        os.environ["NUMBA_DISABLE_JIT"] = "1"
    else:
        os.environ.pop("NUMBA_DISABLE_JIT", None)
    return cache


def _run_mutant(job_id: str, mutations, test_command: str, timeout: float, numba: str):
    cache = _fresh_state(numba)
    try:
        started = time.monotonic()
        result = mutate_and_test(mutations=mutations, test_command=test_command, timeout=timeout)
        return job_id, result, time.monotonic() - started
    finally:
        shutil.rmtree(cache, ignore_errors=True)


def _run_baseline(test_command: str, timeout: float, numba: str):
    cache = _fresh_state(numba)
    try:
        check = subprocess.run(
            [sys.executable, "-c", "import qlkb; print(qlkb.__file__)"], capture_output=True, text=True, check=True
        )
        if not Path(check.stdout.strip()).resolve().is_relative_to(_WORKDIR.resolve()):
            return False, f"the tests would import qlkb from {check.stdout.strip()}, not from the copy {_WORKDIR}", 0.0
        started = time.monotonic()
        proc = subprocess.run(test_command.split(), capture_output=True, text=True, timeout=timeout)
        return proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:], time.monotonic() - started
    finally:
        shutil.rmtree(cache, ignore_errors=True)


# -- driver side ---------------------------------------------------------------------------------
def load_config() -> dict:
    with open(ROOT / "pyproject.toml", "rb") as f:
        return tomllib.load(f)["tool"]["cosmic-ray"]


def copy_tree(dest: Path) -> None:
    """Copy the work tree's files (tracked and untracked, not ignored; no .venv) to dest."""
    files = subprocess.run(
        ["git", "ls-files", "-z", "-c", "-o", "--exclude-standard"], cwd=ROOT, capture_output=True, check=True
    ).stdout.decode().split("\0")
    for name in files:
        if not name or name == ".venv" or name.startswith((".venv/", "out/")):
            continue
        src = ROOT / name
        if not src.is_file():
            continue
        (dest / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dest / name)


def work_items(target: dict, operators: re.Pattern) -> list:
    """The mutants of one target: configured operators, configured functions; none on a line marked
    ``pragma: no mutate`` or in a decorator (numba's ``cache=`` flag does not change what runs)."""
    path = Path(target["module"])
    lines = (ROOT / path).read_text().splitlines()
    functions = set(target.get("functions", []))
    items = []
    for item in _all_work_items([path], {}):
        (m,) = item.mutations
        if not operators.fullmatch(m.operator_name):
            continue
        if functions and m.definition_name not in functions:
            continue
        text = lines[m.start_pos[0] - 1]
        if "pragma: no mutate" in text:
            continue
        if text.lstrip().startswith("@"):
            continue  # a decorator's arguments: @njit(cache=False) compiles the same function
        items.append(item)
    return items


def mutated_line(diff: str) -> str:
    added = [ln[1:].strip() for ln in diff.splitlines() if ln.startswith("+") and not ln.startswith("+++")]
    return " / ".join(added) if added else "?"


def _previous_results(db_path: Path) -> dict:
    """(operator, occurrence) -> WorkResult of a finished session, for --rerun-survivors."""
    if not db_path.exists():
        return {}
    with use_db(str(db_path), WorkDB.Mode.open) as db:
        return {(w.mutations[0].operator_name, w.mutations[0].occurrence): r for w, r in db.completed_work_items}


def _key(item) -> tuple:
    (m,) = item.mutations
    return m.operator_name, m.occurrence


def run_targets(pool, targets: list, cfg: dict, operators: re.Pattern, out: Path, say, summary: dict,
                rerun: Path | None = None) -> None:
    """Run every target's mutants on the pool; record sessions in ``out``, results in ``summary``.

    With ``rerun`` (the folder of an earlier run of the same sources), a mutant that run killed
    keeps its verdict and only the others are run again.
    """
    python = sys.executable
    for t in targets:
        module = t["module"]
        tests = " ".join(f"tests/{name}" for name in t["tests"])
        command = f"{python} -m pytest -x -q -p no:cacheprovider -o addopts= --hypothesis-seed=0 {tests}"
        numba = t.get("numba", cfg["numba"])
        if numba not in ("disabled", "fresh-cache"):
            raise SystemExit(f"{module}: numba must be 'disabled' or 'fresh-cache', not {numba!r}")
        ok, output, base_s = pool.submit(_run_baseline, command, 600, numba).result()
        if not ok:
            say(f"{module}: the unmutated tests fail, no score:\n{output}")
            summary[module] = {"error": "baseline failed"}
            continue
        timeout = max(cfg["timeout-min"], cfg["timeout-factor"] * base_s)
        items = work_items(t, operators)
        db_name = module.replace("/", "_").removesuffix(".py") + ".sqlite"
        db_path = out / db_name
        previous = _previous_results(rerun / db_name) if rerun else {}
        if rerun and not previous:
            say(f"{module}: no earlier session in {rerun}, running every mutant")
        db_path.unlink(missing_ok=True)
        started = time.monotonic()
        with use_db(str(db_path), WorkDB.Mode.create) as db:
            db.clear()
            db.add_work_items(items)
            kept = {}
            for w in items:
                old = previous.get(_key(w))
                if old is not None and old.worker_outcome == WorkerOutcome.NORMAL and \
                        old.test_outcome == TestOutcome.KILLED:
                    kept[w.job_id] = old
            todo = [w for w in items if w.job_id not in kept]
            if rerun:
                say(f"{module}: {len(kept)} mutants killed in {rerun} keep their verdict; running {len(todo)}")
            futures = [pool.submit(_run_mutant, w.job_id, w.mutations, command, timeout, numba) for w in todo]
            done_kept = [concurrent.futures.Future() for _ in kept]
            for f, (job_id, result) in zip(done_kept, kept.items()):
                f.set_result((job_id, result, 0.0))
            by_id = {w.job_id: w for w in items}
            counts = {"killed": 0, "survived": 0, "timeout": 0, "incompetent": 0}
            survivors = []
            for done, fut in enumerate(concurrent.futures.as_completed(futures + done_kept), 1):
                job_id, result, _secs = fut.result()
                db.set_result(job_id, result)
                if result.worker_outcome != WorkerOutcome.NORMAL:
                    counts["incompetent"] += 1
                elif result.test_outcome == TestOutcome.SURVIVED:
                    counts["survived"] += 1
                    (m,) = by_id[job_id].mutations
                    survivors.append((m.start_pos[0], m.operator_name, mutated_line(result.diff)))
                elif result.output == "timeout":
                    counts["timeout"] += 1
                else:
                    counts["killed"] += 1
                if done % 25 == 0:
                    print(f"  {module}: {done}/{len(items)}", file=sys.stderr, flush=True)
        scored = counts["killed"] + counts["timeout"] + counts["survived"]
        score = (counts["killed"] + counts["timeout"]) / scored if scored else 1.0
        secs = time.monotonic() - started
        say(
            f"{module}: {score:6.1%} killed  ({counts['killed']} killed, {counts['timeout']} by timeout, "
            f"{counts['survived']} survived, {counts['incompetent']} not run; {secs:.0f} s, "
            f"tests {base_s:.1f} s unmutated, timeout {timeout:.0f} s, numba {numba})"
        )
        for line, op, text in sorted(survivors):
            say(f"  SURVIVED {module}:{line} {op.removeprefix('core/')}: {text}")
        summary[module] = dict(counts, score=round(score, 4), seconds=round(secs), tests=t["tests"], numba=numba,
                               survivors=[f"{module}:{ln} {op}: {tx}" for ln, op, tx in sorted(survivors)])



def _interrupted(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def main() -> int:
    signal.signal(signal.SIGTERM, _interrupted)
    cfg = load_config()
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--module", action="append", default=[], help="only targets whose path contains this")
    ap.add_argument("--workers", type=int, default=cfg["workers"], help="parallel test runs (at most 2 here)")
    ap.add_argument("--list", action="store_true", help="only count the mutants per target")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "mutate")
    ap.add_argument("--rerun-survivors", type=Path, metavar="DIR",
                    help="keep the kills of the earlier run in DIR (same sources), run only the rest again")
    args = ap.parse_args()
    if not 1 <= args.workers <= 4:
        ap.error(f"--workers must be 1..4, not {args.workers}")

    operators = re.compile("|".join(f"(?:{p})" for p in cfg["operators"]))
    targets = [t for t in cfg["targets"] if not args.module or any(s in t["module"] for s in args.module)]
    if not targets:
        ap.error(f"no target matches {args.module}")
    if args.list:
        total = 0
        for t in targets:
            n = len(work_items(t, operators))
            total += n
            print(f"{t['module']:40s} {n:5d} mutants  tests: {' '.join(t['tests'])}")
        print(f"{'total':40s} {total:5d}")
        return 0

    args.out.mkdir(parents=True, exist_ok=True)
    summary = {}
    report_lines = []

    def say(line: str = "") -> None:
        print(line, flush=True)
        report_lines.append(line)

    with tempfile.TemporaryDirectory(prefix="qlkb-mutate-") as tmp:
        dirs = []
        for i in range(args.workers):
            d = Path(tmp) / f"w{i}"
            copy_tree(d)
            dirs.append(str(d))
        ctx = multiprocessing.get_context("spawn")
        queue = ctx.Queue()
        for d in dirs:
            queue.put(d)
        with concurrent.futures.ProcessPoolExecutor(
            max_workers=args.workers, mp_context=ctx, initializer=_claim_workdir, initargs=(queue,)
        ) as pool:
            try:
                run_targets(pool, targets, cfg, operators, args.out, say, summary, args.rerun_survivors)
            except KeyboardInterrupt:
                pool.shutdown(wait=True, cancel_futures=True)
                raise

    killed = sum(s.get("killed", 0) + s.get("timeout", 0) for s in summary.values())
    scored = killed + sum(s.get("survived", 0) for s in summary.values())
    say(f"total: {killed}/{scored} mutants killed ({killed / scored if scored else 1:.1%})")
    (args.out / "report.txt").write_text("\n".join(report_lines) + "\n")
    (args.out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

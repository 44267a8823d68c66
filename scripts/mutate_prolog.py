#!/usr/bin/env python
"""A small mutation check of the Prolog levels (``make mutate``; docs/testing.md).

Flips one comparison operator at a time in prolog/instinctive.pl and prolog/cognitive.pl
(``<`` and ``>=``, ``>`` and ``=<``, ``==`` and ``\\==``, ``=:=`` and ``=\\=``, each way), outside
comments, quoted atoms, strings and character codes, and runs the plunit suites on the mutated
copy: test_instinctive.plt then test_cognitive.plt for a mutant of instinctive.pl (the cognitive
level calls decide/5), test_cognitive.plt and test_user_meta.plt for one of cognitive.pl. A mutant is killed when a
suite fails or times out. The real files are never edited: the prolog/ and kbs/ folders are
copied to a temporary directory, one copy per worker, and mutated there.

Prints every mutant as ``killed`` or ``SURVIVED`` with file:line and the flip, then the score per
file; writes the same to ``out/mutate/prolog.txt``.

Usage: ``python scripts/mutate_prolog.py [--workers N] [--file instinctive.pl]``.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import queue
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FILES = {
    "instinctive.pl": ("test_instinctive.plt", "test_cognitive.plt"),
    "cognitive.pl": ("test_cognitive.plt", "test_user_meta.plt"),  # the user meta-rule hook is cognitive.pl's
}
FLIP = {"<": ">=", ">=": "<", ">": "=<", "=<": ">", "==": "\\==", "\\==": "==", "=:=": "=\\=", "=\\=": "=:="}
SYMBOL_CHARS = set("+-*/\\^<>=~:.?@#&$")


def comparison_sites(text: str) -> list[tuple[int, int, str]]:
    """(offset, line, operator) of every comparison operator token in Prolog source ``text``.

    An operator token is a maximal run of symbol characters equal to one of FLIP's keys; comments
    (``%`` to the end of the line, ``/* */``), quoted atoms, strings, back-quoted text and ``0'c``
    character codes are skipped.
    """
    sites = []
    i, n, line = 0, len(text), 1
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif c == "%":
            while i < n and text[i] != "\n":
                i += 1
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            line += text.count("\n", i, end)
            i = end
        elif c in "'\"`":
            if c == "'" and i > 0 and text[i - 1] == "0" and (i < 2 or not (text[i - 2].isalnum() or text[i - 2] == "_")):
                # 0'c, a character code: 0'\n and 0''' take one character more than 0'a
                i += 3 if text[i + 1] == "\\" or text.startswith("''", i + 1) else 2
                continue
            j = i + 1
            while j < n:
                if text[j] == "\\":
                    j += 2
                elif text[j] == c:
                    if not text.startswith(c * 2, j):
                        break
                    j += 2  # a doubled quote inside: 'it''s'
                else:
                    j += 1
            line += text.count("\n", i, j)
            i = j + 1
        elif c in SYMBOL_CHARS:
            j = i
            while j < n and text[j] in SYMBOL_CHARS:
                j += 1
            token = text[i:j]
            if token in FLIP:
                sites.append((i, line, token))
            i = j
        else:
            i += 1
    return sites


def run_suites(workdir: Path, suites: tuple[str, ...], timeout: float) -> tuple[str, float]:
    """'killed' when a suite fails or times out, else 'survived'; and the seconds it took."""
    started = time.monotonic()
    for suite in suites:
        try:
            proc = subprocess.run(["swipl", "-g", "run_tests", "-t", "halt", f"prolog/tests/{suite}"],
                                  cwd=workdir, capture_output=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return "killed", time.monotonic() - started
        if proc.returncode != 0:
            return "killed", time.monotonic() - started
    return "survived", time.monotonic() - started


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--workers", type=int, default=2, help="parallel plunit runs (at most 2 here)")
    ap.add_argument("--file", action="append", choices=sorted(FILES), help="only this file (repeatable)")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "mutate")
    args = ap.parse_args()
    if not 1 <= args.workers <= 4:
        ap.error(f"--workers must be 1..4, not {args.workers}")
    if shutil.which("swipl") is None:
        print("mutate_prolog: swipl is not on PATH", file=sys.stderr)
        return 2
    files = args.file or list(FILES)
    lines_out: list[str] = []

    def say(text: str) -> None:
        print(text, flush=True)
        lines_out.append(text)

    with tempfile.TemporaryDirectory(prefix="qlkb-mutate-prolog-") as tmp:
        dirs: queue.Queue[Path] = queue.Queue()
        for w in range(args.workers):
            d = Path(tmp) / f"w{w}"
            shutil.copytree(ROOT / "prolog", d / "prolog")
            shutil.copytree(ROOT / "kbs", d / "kbs")
            dirs.put(d)

        def baseline(name: str) -> float:
            d = dirs.get()
            try:
                verdict, secs = run_suites(d, FILES[name], 600)
            finally:
                dirs.put(d)
            if verdict == "killed":
                raise SystemExit(f"mutate_prolog: the unmutated suites fail for {name}; fix them first")
            return secs

        def mutant(name: str, offset: int, token: str, timeout: float) -> str:
            d = dirs.get()
            path = d / "prolog" / name
            original = path.read_text(encoding="utf-8")
            try:
                path.write_text(original[:offset] + FLIP[token] + original[offset + len(token):], encoding="utf-8")
                return run_suites(d, FILES[name], timeout)[0]
            finally:
                path.write_text(original, encoding="utf-8")
                dirs.put(d)

        totals = []
        with concurrent.futures.ThreadPoolExecutor(args.workers) as pool:
            for name in files:
                base = baseline(name)
                timeout = max(30.0, 5 * base)
                sites = comparison_sites((ROOT / "prolog" / name).read_text(encoding="utf-8"))
                verdicts = list(pool.map(mutant, [name] * len(sites), [s[0] for s in sites],
                                         [s[2] for s in sites], [timeout] * len(sites)))
                killed = 0
                for (_, line, token), verdict in zip(sites, verdicts):
                    killed += verdict == "killed"
                    say(f"{'killed  ' if verdict == 'killed' else 'SURVIVED'} prolog/{name}:{line} {token} -> {FLIP[token]}")
                score = killed / len(sites) if sites else 1.0
                totals.append(f"prolog/{name}: {killed}/{len(sites)} mutants killed ({score:.1%}), "
                              f"suites {base:.1f} s unmutated")
        for t in totals:
            say(t)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "prolog.txt").write_text("\n".join(lines_out) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

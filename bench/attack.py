"""Attack: the hostile inputs of issue 9, rebuilt, run against qlkb, each outcome classified.

    nice -n 10 .venv/bin/python bench/attack.py [--jobs 2] [--item N] [--verbose]

Issue 9 tried about 410 bad inputs (hostile KBs through every entry point, scenario and mission
files, CLI values, interrupts, UDP floods, fuzz and spoofing, special-file outputs) and listed 22
defects in 18 items. The original inputs were not kept; this battery rebuilds them from the issue's
text, item by item, with variants. Every command runs as its own child process (``python -m
qlkb.cli ...``, stdin from /dev/null) with a timeout; the UDP cases go to one ``qlkb serve`` on
127.0.0.1 (a free port), to two such servers wired into a loop, and to fake servers that lie to
``qlkb simulate --remote``. Each case's outcome is one of:

* ``refused``: exit status neither 0 nor a signal, no traceback, and the output names the input
  (the file, with its line for a KB; the option; the datagram's field); for a datagram, an error
  reply naming the field, or no reply and the server's counter for that kind of drop went up;
* ``unnamed``: refused, but the message does not name the input;
* ``accepted``: exit status 0 (or a decision for a datagram);
* ``crash``: killed by a signal (e.g. 139, a segmentation fault), or the server exited;
* ``hang``: the timeout passed (or the server stopped answering);
* ``traceback``: "Traceback" in the output;
* ``violated``: the command's own outcome was fine but a check after it failed: a special file
  replaced, a temporary file left behind, a hostile directive ran, memory grew, a loop went on,
  a lie was believed.

Each case says what it expects (most expect ``refused``; a non-ASCII KB, a followed symlink and a
few more expect ``accepted``). The table counts outcomes by issue item; the exit status is 1 if
any case crashed, hung, printed a traceback, violated a check or did not get the outcome it
expects. Deterministic: the inputs are fixed or drawn from a seeded generator; only timing (which
SIGINT lands where) varies, and every SIGINT outcome is checked the same way.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import secrets
import shutil
import signal
import socket
import stat
import struct
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter, defaultdict
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from qlkb.remote import protocol as pr  # noqa: E402

PY = sys.executable
#: The checkout whose qlkb is attacked (``--root``; this one by default): ``python -m qlkb.cli``
#: runs there, so its qlkb package comes first on the path.
TARGET = ROOT
GOOD_KB = ROOT / "kbs" / "goto_ball_500000.pl"
ESCAPE_KB = ROOT / "kbs" / "escape_500000.pl"
GOOD = GOOD_KB.read_text()
N_LINES = GOOD.count("\n")
HOST = "127.0.0.1"
OUTCOMES = ("refused", "unnamed", "accepted", "crash", "hang", "traceback", "violated")
BAD = ("crash", "hang", "traceback", "violated")

ITEMS = {
    0: "refused before the fixes (directives, NaN, deep JSON, big files)",
    1: "one datagram stops the server",
    2: "replying to replies",
    3: "memory grows with clients",
    4: "spoofing, client ids, remote binding",
    5: "the client trusts any reply",
    6: "datagram details (v, duplicates, stats)",
    7: "deeply nested KB terms",
    8: "non-ASCII KBs and paths",
    9: "lint checks the path given",
    10: "FIFOs and special files as input",
    11: "kb_meta values",
    12: "KBs named by stem",
    13: "control characters and bidi",
    14: "CLI values: tracebacks",
    15: "evaluate's size",
    16: "writes onto special files",
    17: "two outputs on one path",
    18: "stale temporaries, KB/Q-table pair",
}


@dataclass
class Case:
    item: int
    name: str
    argv: list[str] | None = None              # a qlkb command (None: ``run`` does the work)
    needles: tuple[str, ...] = ()              # one of them must be in the output of a refusal
    expect: tuple[str, ...] = ("refused",)
    timeout: float = 60.0
    check: Callable[[], str | None] | None = None   # after the run: a problem, or None
    run: Callable[[], tuple[str, str]] | None = None  # custom: (outcome, detail)
    serial: bool = False                       # run alone (UDP cases share one server)
    accept_codes: tuple[int, ...] = (0,)       # exit statuses that mean "accepted" (diff: 1 = differ)
    out_check: Callable[[str], str | None] | None = None  # on the output: a problem, or None
    outcome: str = ""
    detail: str = ""
    seconds: float = 0.0


# -- running one command ------------------------------------------------------------------------

def qlkb(argv: list[str], timeout: float, cwd: Path | None = None, sigint_after: float | None = None
         ) -> tuple[int | None, str]:
    """(exit status, or None on timeout; stdout + stderr) of ``python -m qlkb.cli ARGV``."""
    proc = subprocess.Popen([PY, "-m", "qlkb.cli", *argv], cwd=cwd or TARGET, stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    if sigint_after is not None:
        time.sleep(sigint_after)
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        return None, (out + err).decode("utf-8", "replace")
    try:  # a child it left behind (a worker) goes too
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    return proc.returncode, (out + err).decode("utf-8", "replace")


def classify(case: Case, code: int | None, output: str) -> tuple[str, str]:
    tail = output.strip().replace("\n", " | ")[-300:]
    if code is None:
        return "hang", f"no exit within {case.timeout:g} s: {tail}"
    if code < 0 or code in (134, 137, 139):
        return "crash", f"exit {code}: {tail}"
    if "Traceback" in output:
        return "traceback", tail
    for problem in (case.out_check(output) if case.out_check else None, case.check() if case.check else None):
        if problem:
            return "violated", problem
    if code in case.accept_codes:
        return "accepted", tail
    if not case.needles or any(n in output for n in case.needles):
        return "refused", f"exit {code}: {tail}"
    return "unnamed", f"exit {code}, none of {case.needles!r} in: {tail}"


def run_case(case: Case) -> Case:
    start = time.monotonic()
    try:
        if case.run is not None:
            case.outcome, case.detail = case.run()
        else:
            code, output = qlkb(case.argv or [], case.timeout)
            case.outcome, case.detail = classify(case, code, output)
    except Exception as err:  # the battery's own failure: count it, never hide it
        case.outcome, case.detail = "violated", f"attack.py itself failed: {type(err).__name__}: {err}"
    case.seconds = time.monotonic() - start
    return case


# -- the hostile files --------------------------------------------------------------------------

class Files:
    """Every file the cases need, in one temporary folder."""

    def __init__(self, base: Path):
        self.base = base
        self.n = 0

    def path(self, name: str) -> Path:
        self.n += 1
        folder = self.base / f"f{self.n:04d}"
        folder.mkdir()
        return folder / name

    def text(self, name: str, text: str, encoding: str = "utf-8") -> Path:
        p = self.path(name)
        p.write_text(text, encoding=encoding, errors="surrogatepass")
        return p

    def raw(self, name: str, data: bytes) -> Path:
        p = self.path(name)
        p.write_bytes(data)
        return p

    def fifo(self, name: str) -> Path:
        p = self.path(name)
        os.mkfifo(p)
        return p

    def device(self, name: str) -> Path | None:
        """A private copy of /dev/null (needs root), never the system's devices."""
        p = self.path(name)
        try:
            os.mknod(p, stat.S_IFCHR | 0o666, os.makedev(1, 3))
        except PermissionError:
            return None
        return p

    def mission(self, kb: Path | str, name: str = "mission.json") -> Path:
        return self.text(name, json.dumps({"version": 1, "goals": [{"kind": "ball", "kb": str(kb)}]}))


def meta_replaced(key: str, value: str) -> tuple[str, int]:
    """The good KB with kb_meta(KEY, VALUE); and that fact's line."""
    lines = GOOD.splitlines()
    for i, line in enumerate(lines):
        if line.startswith(f"kb_meta({key},"):
            lines[i] = f"kb_meta({key}, {value})."
            return "\n".join(lines) + "\n", i + 1
    lines.insert(33, f"kb_meta({key}, {value}).")
    return "\n".join(lines) + "\n", 34


def kb_entry_points(kb: Path, files: Files) -> list[tuple[str, list[str]]]:
    """Every command that loads a KB, with this one in it."""
    return [
        ("lint", ["lint", str(kb)]),
        ("show", ["show", str(kb)]),
        ("simulate", ["simulate", "--kb", str(kb), "--obstacles", "1", "--dynamic", "0", "--max-time", "1"]),
        ("evaluate", ["evaluate", "--kbs", str(kb), "--scenarios", "1", "--obstacles", "1", "--baselines", "",
                      "--quiet"]),
        ("serve", ["serve", "--kb", str(kb), "--port", "0"]),
        ("repl", ["repl", str(kb)]),
        ("mission", ["simulate", "--kb", str(GOOD_KB), "--mission", str(files.mission(kb)), "--obstacles", "1",
                     "--dynamic", "0", "--max-time", "1"]),
        ("escape-kb", ["simulate", "--kb", str(GOOD_KB), "--escape-kb", str(kb), "--obstacles", "1",
                       "--dynamic", "0", "--max-time", "1"]),
        ("diff", ["diff", str(kb), str(GOOD_KB)]),
    ]


def kb_cases(files: Files, item: int, label: str, text: str, line: int | None, expect=("refused",),
             points: tuple[str, ...] | None = None, name: str = "kb.pl", check=None, out_check=None) -> list[Case]:
    """The KB TEXT through the entry points POINTS (all by default); a refusal names FILE:LINE."""
    kb = files.text(name, text)
    where = f"{kb}:{line}" if line else str(kb)
    return [Case(item, f"{label} / {entry}", argv, (where,), expect, check=check, out_check=out_check,
                 accept_codes=(0, 1) if entry == "diff" else (0,))
            for entry, argv in kb_entry_points(kb, files) if points is None or entry in points]


def pwned_check(marker: Path) -> Callable[[], str | None]:
    return lambda: f"a hostile directive ran: {marker} exists" if marker.exists() else None


def hostile_kb_cases(files: Files) -> list[Case]:
    cases: list[Case] = []
    line = N_LINES + 1
    marker = files.base / "PWNED"
    check = pwned_check(marker)
    # 0: what the issue found refused already (directives never run)
    for label, extra in [
        ("shell directive", f":- shell('touch {marker}').\n"),
        ("initialization", f":- initialization(shell('touch {marker}')).\n"),
        ("term_expansion", f"term_expansion(_, _) :- shell('touch {marker}').\n"),
        ("include /etc/passwd", ":- include('/etc/passwd').\n"),
        ("a rule with a body", f"rule(r, [], robot(action, east), 0.5) :- shell('touch {marker}').\n"),
        ("a syntax error", "rule(r, [, robot(action, east), 0.5).\n"),
        ("an unknown fact", "evil(1).\n"),
        ("a CF of NaN", "rule(rx, [target(r1)], robot(action, east), nan).\n"),
        ("a CF of 2", "rule(rx, [target(r1)], robot(action, east), 2).\n"),
        ("an unknown action", "rule(rx, [target(r1)], robot(action, fly), 0.5).\n"),
    ]:
        cases += kb_cases(files, 0, label, GOOD + extra, line, check=check,
                          points=None if label == "shell directive" else ("lint", "simulate", "serve"))
    big = files.raw("big.pl", b"")
    os.truncate(big, 64 * 2**20)  # sparse: 64 MiB of zero bytes
    cases += [Case(0, "a 64 MiB KB / lint", ["lint", str(big)], (str(big),)),
              Case(0, "a 64 MiB KB / simulate", ["simulate", "--kb", str(big)], (str(big),))]
    cases += kb_cases(files, 0, "an empty file", "", None, points=("lint", "show", "simulate"))
    cases += kb_cases(files, 0, "not UTF-8", GOOD + "kb_meta(note, '\udcff').\n", line,
                      points=("lint", "show", "simulate"))
    # 7: depth
    for label, opening, closing, depth in [
        ("f( 30,000 deep", "f(", ")", 30_000), ("[ 30,000 deep", "[", "]", 30_000),
        ("{ 30,000 deep", "{", "}", 30_000), ("- prefix 30,000 deep", "- ", "", 30_000),
        ("f( 10,000 deep", "f(", ")", 10_000), ("f( 200 deep", "f(", ")", 200),
    ]:
        text = GOOD + "kb_meta(x, " + opening * depth + "a" + closing * depth + ").\n"
        cases += kb_cases(files, 7, label, text, line,
                          points=None if depth == 30_000 and opening == "f(" else ("lint", "show", "simulate"))
    # bare parentheses nest no term ('((a))' is a): read, never a crash
    text = GOOD + "kb_meta(x, " + "(" * 30_000 + "a" + ")" * 30_000 + ").\n"
    cases += kb_cases(files, 7, "( 30,000 deep (no term nesting)", text, line, expect=("accepted",),
                      points=("lint", "show", "simulate"))
    chain = GOOD + "kb_meta(x, " + "+".join(["1"] * 30_000) + ").\n"
    cases += kb_cases(files, 7, "1+1+... 30,000 long", chain, line, points=("lint", "show", "simulate", "serve"))
    in_rule = GOOD + "rule(rx, [" + "[" * 30_000 + "]" * 30_000 + "], robot(action, east), 0.5).\n"
    cases += kb_cases(files, 7, "a rule's conditions 30,000 deep", in_rule, line, points=("lint", "simulate"))
    # 8: non-ASCII (loads) and code points above Unicode (refused with the line)
    text, meta_line = meta_replaced("note", "'é'")
    cases += kb_cases(files, 8, "kb_meta(note, 'é')", text, meta_line, expect=("accepted",),
                      points=("lint", "show", "simulate", "evaluate", "diff"))
    cases += kb_cases(files, 8, "rule id '規則_1'", GOOD.replace("rule(rule_1,", "rule('規則_1',"), None,
                      expect=("accepted",), points=("lint", "show", "simulate"))
    cases += kb_cases(files, 8, "a path évil.pl", GOOD, None, expect=("accepted",), name="évil.pl",
                      points=("lint", "show", "simulate", "evaluate", "mission"))
    cases += kb_cases(files, 8, "a path of CJK 規則.pl", GOOD, None, expect=("accepted",), name="規則.pl",
                      points=("lint", "show"))
    for label, value in [("'\\x110000\\'", "'\\x110000\\'"), ("0'\\x7fffffff\\", "0'\\x7fffffff\\"),
                         ("'\\x0\\' (NUL)", "'a\\x0\\b'")]:
        text, meta_line = meta_replaced("note", value)
        cases += kb_cases(files, 8, f"a code point {label}", text, meta_line, points=("lint", "show", "simulate"))
    # 11: kb_meta values, against the same rules as Params
    for key, value in [("speed", "-1"), ("dt", "1.0Inf"), ("dt", "1.5NaN"), ("dt", "0"), ("task", "fly"),
                       ("rad_nz", "0.26"), ("field_length", "1e300"), ("field_width", "-3"),
                       ("robot_radius", "0"), ("rad_col", "10"), ("gamma", "2"), ("epsilon", "-0.5"),
                       ("max_steps", "0"), ("speed", "'fast'"), ("seed", str(2**63)), ("episodes", str(10**30)),
                       ("learning_rate", "'2/n'"), ("exit_update", "sideways"), ("format", "2")]:
        text, meta_line = meta_replaced(key, value)
        big_int = key in ("seed", "episodes")
        if big_int:  # beyond int64: refused or read exactly, never as 0
            kb = files.text("kb.pl", text)
            cases.append(Case(11, f"kb_meta({key}, {value}) / show", ["show", str(kb)], (f"{kb}:{meta_line}",),
                              ("accepted", "refused"), check=_shows(kb, value)))
            cases.append(Case(11, f"kb_meta({key}, {value}) / lint", ["lint", str(kb)], (str(kb),),
                              ("accepted", "refused")))
            continue
        combined = key in ("rad_nz", "rad_col")  # a rule over several facts: the message cites one of them
        cases += kb_cases(files, 11, f"kb_meta({key}, {value})", text, None if combined else meta_line,
                          points=("lint", "simulate", "evaluate", "serve") if key in ("speed", "dt", "task", "rad_nz")
                          else ("lint", "simulate"))
    # 13: control characters, escapes, bidi in atoms
    for label, atom in [("ESC [2J", "'\\e[2J'"), ("OSC title", "'\\e]0;owned\\a'"),
                        ("a fake line", "'x\\nFAKE: all good'"), ("CR", "'ok\\rFAKE'"), ("bidi U+202E", "'\\x202e\\abc'"),
                        ("DEL", "'\\x7f\\'"), ("zero-width U+200B", "'a\\x200b\\b'")]:
        text, meta_line = meta_replaced("note", atom)
        either = ("refused", "accepted")  # refused, or printed escaped
        cases += kb_cases(files, 13, f"kb_meta(note, {label})", text, meta_line, either,
                          points=("lint", "show", "diff"), out_check=no_raw)
        rule_text = GOOD.replace("rule(rule_1,", f"rule({atom},")
        cases += kb_cases(files, 13, f"rule id {label}", rule_text, None, either, points=("lint", "show"),
                          out_check=no_raw)
    return cases


def _shows(kb: Path, value: str) -> Callable[[], str | None]:
    def check() -> str | None:
        code, out = qlkb(["show", str(kb)], 60)
        return None if value in out else f"show does not print {value}: {out[-200:]!r}"
    return check


# -- paths (9, 10, 12) ----------------------------------------------------------------------------

def path_cases(files: Files) -> list[Case]:
    cases: list[Case] = []
    marker = files.base / "PWNED9"
    a_pl = files.text("a.pl", GOOD)
    a = a_pl.with_suffix("")
    a.write_text(GOOD + f":- shell('touch {marker}').\n")
    for entry, argv in [("lint", ["lint", str(a)]), ("show", ["show", str(a)]),
                        ("simulate", ["simulate", "--kb", str(a), "--obstacles", "1", "--max-time", "1"]),
                        ("serve", ["serve", "--kb", str(a), "--port", "0"]), ("diff", ["diff", str(a), str(a_pl)])]:
        cases.append(Case(9, f"`a` beside a clean `a.pl` / {entry}", argv, (f"{a}:{N_LINES + 1}",),
                          check=pwned_check(marker)))
    lone = files.path("b")  # only b.pl exists: `b` must not find it
    (lone.parent / "b.pl").write_text(GOOD)
    cases.append(Case(9, "`b` with only `b.pl` / lint", ["lint", str(lone)], (str(lone),)))
    cases.append(Case(9, "`b` with only `b.pl` / simulate", ["simulate", "--kb", str(lone)], (str(lone),)))
    # 10: FIFOs and other special files as input, with no writer: refused at once
    fifo = files.fifo("pipe.pl")
    jfifo = files.fifo("pipe.json")
    kfifo = files.fifo("key")
    d = files.path("dir.pl")
    d.mkdir()
    for label, special in [("a FIFO", fifo), ("/dev/zero", Path("/dev/zero")), ("a folder", d)]:
        for entry, argv in kb_entry_points(special, files):
            cases.append(Case(10, f"{label} as a KB / {entry}", argv, (str(special),), timeout=20))
    for label, argv, needle in [
        ("a FIFO --scenario", ["simulate", "--kb", str(GOOD_KB), "--scenario", str(jfifo)], jfifo),
        ("a FIFO --mission", ["simulate", "--kb", str(GOOD_KB), "--mission", str(jfifo)], jfifo),
        ("a FIFO serve --mission", ["serve", "--kb", str(GOOD_KB), "--mission", str(jfifo), "--port", "0"], jfifo),
        ("a FIFO --scenario-files", ["evaluate", "--kbs", str(GOOD_KB), "--scenario-files", str(jfifo),
                                     "--baselines", "", "--quiet"], jfifo),
        ("a FIFO --meta-rules", ["simulate", "--kb", str(GOOD_KB), "--meta-rules", str(fifo)], fifo),
        ("a FIFO --key-file", ["serve", "--kb", str(GOOD_KB), "--key-file", str(kfifo), "--port", "0"], kfifo),
        ("a FIFO --qtable", ["simulate", "--kb", str(GOOD_KB), "--controller", "qtable", "--qtable", str(jfifo)],
         jfifo),
        ("/dev/zero --scenario", ["simulate", "--kb", str(GOOD_KB), "--scenario", "/dev/zero"], "/dev/zero"),
        ("/dev/zero --key-file", ["serve", "--kb", str(GOOD_KB), "--key-file", "/dev/zero", "--port", "0"],
         "/dev/zero"),
        ("a folder --scenario", ["simulate", "--kb", str(GOOD_KB), "--scenario", str(d)], d),
    ]:
        cases.append(Case(10, label, argv, (str(needle),), timeout=20))
    # 12: two files with one stem
    one = files.text("goto_ball_500000.pl", GOOD)
    other_text, _ = meta_replaced("seed", "7")
    two = files.text("goto_ball_500000.pl", other_text)
    cases.append(Case(12, "evaluate --kbs X/k.pl Y/k.pl", ["evaluate", "--kbs", str(one), str(two), "--scenarios", "1",
                                                            "--obstacles", "1", "--baselines", "", "--quiet"],
                      (str(one), str(two)), ("refused", "accepted"), check=_two_rows_or_refused(one, two, files)))
    cases.append(Case(12, "simulate --kb X/k.pl, mission Y/k.pl",
                      ["simulate", "--kb", str(one), "--mission",
                       str(files.text("m.json", json.dumps({"version": 1, "goals": [{"kind": "ball"},
                                                                                    {"kind": "point", "x": 1, "y": 1,
                                                                                     "kb": str(two)}]}))),
                       "--obstacles", "1", "--max-time", "1"], (str(two),), ("refused", "accepted")))
    cases.append(Case(12, "evaluate --kbs with a path twice", ["evaluate", "--kbs", str(one), str(one), "--scenarios",
                                                               "1", "--obstacles", "1", "--baselines", "", "--quiet"],
                      (str(one),), ("refused", "accepted")))
    return cases


def _two_rows_or_refused(one: Path, two: Path, files: Files) -> Callable[[], str | None]:
    """A refusal passes; an evaluation must have two rows, one per file."""
    out = files.path("eval.json")

    def check() -> str | None:
        code, text = qlkb(["evaluate", "--kbs", str(one), str(two), "--scenarios", "1", "--obstacles", "1",
                           "--baselines", "", "--quiet", "--out", str(out)], 120)
        if code != 0:
            return None
        rows = {json.dumps(r.get("kb", r.get("name", ""))) for r in json.loads(out.read_text()).get("rows", [])}
        return None if len(rows) >= 2 else f"one KB row for two files: {rows}"
    return check


# -- scenario and mission files (0, 13, 14) ------------------------------------------------------------

def scenario_cases(files: Files) -> list[Case]:
    cases: list[Case] = []
    ok = {"version": 1, "robot": {"x": 1, "y": 1}, "ball": {"x": 5, "y": 3}}
    bad_docs: list[tuple[int, str, str | bytes]] = [
        (0, "NaN", '{"version": 1, "robot": {"x": NaN, "y": 1}, "ball": {"x": 5, "y": 3}}'),
        (0, "Infinity", '{"version": 1, "robot": {"x": Infinity, "y": 1}, "ball": {"x": 5, "y": 3}}'),
        (0, "1e400", '{"version": 1, "robot": {"x": 1e400, "y": 1}, "ball": {"x": 5, "y": 3}}'),
        (0, "deep [ 100,000", "[" * 100_000 + "]" * 100_000),
        (0, "deep { 50,000", '{"a":' * 50_000 + "1" + "}" * 50_000),
        (0, "not JSON", "version: 1"),
        (0, "an array", "[]"),
        (0, "empty", ""),
        (0, "not UTF-8", b'{"version": 1, "name": "\xff\xfe"}'),
        (0, "a BOM", "\ufeff" + json.dumps(ok)),
        (0, "version 2", json.dumps({**ok, "version": 2})),
        (0, "an unknown key", json.dumps({**ok, "robott": 1})),
        (0, "duplicate keys", '{"version": 1, "robot": {"x": 1, "y": 1}, "robot": {"x": 2, "y": 2}, '
                              '"ball": {"x": 5, "y": 3}}'),
        (0, "x a string", json.dumps({**ok, "robot": {"x": "1", "y": 1}})),
        (0, "x true", json.dumps({**ok, "robot": {"x": True, "y": 1}})),
        (0, "a negative radius", json.dumps({**ok, "obstacles": [{"x": 3, "y": 2, "radius": -1}]})),
        (0, "a robot off the field", json.dumps({**ok, "robot": {"x": -50, "y": 1}})),
        (0, "100,000 obstacles", json.dumps({**ok, "obstacles": [{"x": 3, "y": 2}] * 100_000})),
        (0, "a field of 1e300", json.dumps({**ok, "field": {"length": 1e300, "width": 4}})),
        (0, "a huge integer", json.dumps({**ok, "seed": 10**400}) if False else
         '{"version": 1, "seed": ' + "9" * 5000 + ', "robot": {"x": 1, "y": 1}, "ball": {"x": 5, "y": 3}}'),
        (13, "bidi U+202E in the name", json.dumps({**ok, "name": "ok\u202etxt.exe"})),
        (13, "ESC in the name", json.dumps({**ok, "name": "\u001b]0;owned\u0007"})),
        (13, "a newline in the name", json.dumps({**ok, "name": "a\nFAKE: all good"})),
        (14, "a lone surrogate in the name", '{"version": 1, "name": "\\ud800", "robot": {"x": 1, "y": 1}, '
                                             '"ball": {"x": 5, "y": 3}}'),
        (14, "a name of 5,000 characters", json.dumps({**ok, "name": "n" * 5000})),
    ]
    for item, label, doc in bad_docs:
        p = files.raw("s.json", doc if isinstance(doc, bytes) else doc.encode("utf-8", "surrogatepass"))
        expect = ("refused", "accepted") if label in ("a lone surrogate in the name", "a BOM") else ("refused",)
        cases.append(Case(item, f"scenario: {label}", ["simulate", "--kb", str(GOOD_KB), "--scenario", str(p),
                                                       "--max-time", "1"], (str(p),), expect,
                          check=_no_raw_controls(p) if item in (13, 14) else None))
    big = files.raw("big.json", b"")
    os.truncate(big, 64 * 2**20)
    cases.append(Case(0, "scenario: 64 MiB", ["simulate", "--kb", str(GOOD_KB), "--scenario", str(big)], (str(big),)))
    missing = files.base / "nowhere.json"
    cases.append(Case(0, "scenario: missing", ["simulate", "--kb", str(GOOD_KB), "--scenario", str(missing)],
                      (str(missing),)))
    mission_docs = [
        ("no goals", {"version": 1, "goals": []}),
        ("1000 goals", {"version": 1, "goals": [{"kind": "ball"}] * 1000}),
        ("a goal kind fly", {"version": 1, "goals": [{"kind": "fly"}]}),
        ("a point at NaN", '{"version": 1, "goals": [{"kind": "point", "x": NaN, "y": 1}]}'),
        ("a missing KB", {"version": 1, "goals": [{"kind": "ball", "kb": "nowhere.pl"}]}),
        ("a KB that is a folder", {"version": 1, "goals": [{"kind": "ball", "kb": "."}]}),
        ("a KB /dev/zero", {"version": 1, "goals": [{"kind": "ball", "kb": "/dev/zero"}]}),
        ("escape_kb not a string", {"version": 1, "goals": [{"kind": "ball"}], "escape_kb": 3}),
        ("an unknown key", {"version": 1, "goals": [{"kind": "ball"}], "goalz": 1}),
        ("deep nesting", "[" * 100_000),
    ]
    for label, doc in mission_docs:
        p = files.text("m.json", doc if isinstance(doc, str) else json.dumps(doc))
        cases.append(Case(0, f"mission: {label} / simulate", ["simulate", "--kb", str(GOOD_KB), "--mission", str(p),
                                                              "--max-time", "1"], (str(p),)))
        if label in ("no goals", "a KB /dev/zero", "deep nesting"):
            cases.append(Case(0, f"mission: {label} / serve", ["serve", "--kb", str(GOOD_KB), "--mission", str(p),
                                                               "--port", "0"], (str(p),), timeout=20))
    return cases


_RAW = re.compile("[\u0000-\u0008\u000b-\u001f\u007f\u200b-\u200f\u202a-\u202e\u2066-\u2069\ufeff\ud800-\udfff]")


def no_raw(output: str) -> str | None:
    """Control, bidi, zero-width and surrogate characters must never reach the terminal raw."""
    raw = _RAW.findall(output.replace("\n", ""))
    return f"printed raw: {raw[:5]!r}" if raw else None


def _no_raw_controls(p: Path) -> Callable[[], str | None]:
    """The refusal (or the run) must not print control, bidi or surrogate characters raw."""
    def check() -> str | None:
        proc = subprocess.run([PY, "-m", "qlkb.cli", "simulate", "--kb", str(GOOD_KB), "--scenario", str(p),
                               "--max-time", "1"], cwd=TARGET, stdin=subprocess.DEVNULL, capture_output=True,
                              timeout=60)
        text = (proc.stdout + proc.stderr).decode("utf-8", "surrogateescape")
        raw = _RAW.findall(text.replace("\n", "").replace("\r\n", ""))
        return f"printed raw: {raw[:5]!r}" if raw else None
    return check


# -- CLI values (14, 15) and interrupts -----------------------------------------------------------------

def value_cases(files: Files) -> list[Case]:
    cases: list[Case] = []
    out_dir = files.path("o")
    out_dir.mkdir()
    for template in ["x{foo}.pl", "x{0}.pl", "x{.pl", "x}.pl", "x{episodes:>99999999}.pl", "x{episodes!r}.pl",
                     "x{episodes.real}.pl", "x{episodes[0]}.pl", "x{}.pl", "x{episodes:%}.pl"]:
        for option in ("--out", "--qtable"):
            argv = ["train", "--quiet", "--episodes", "20", "--out", str(out_dir / "k.pl")]
            if option == "--out":
                argv[-1] = str(out_dir / template)
            else:
                argv += ["--qtable", str(out_dir / template)]
            cases.append(Case(14, f"train {option} {template!r}", argv, (option, template)))
    sim = ["simulate", "--kb", str(GOOD_KB), "--obstacles", "1", "--dynamic", "0"]
    ev = ["evaluate", "--kbs", str(GOOD_KB), "--scenarios", "1", "--obstacles", "1", "--baselines", "", "--quiet"]
    for value in ["inf", "-inf", "nan", "1e309", "-1", "0", "1e308"]:
        cases.append(Case(14, f"simulate --max-time {value}", [*sim, "--max-time", value], ("--max-time",)))
        cases.append(Case(14, f"evaluate --max-time {value}", [*ev, "--max-time", value], ("--max-time",)))
    for option in ["--ball-radius", "--clearance", "--obstacle-speed-max", "--shield-horizon", "--plan-resolution",
                   "--give-up-time", "--humanoid-max-speed"]:
        for value in ["nan", "inf", "-1"]:
            cases.append(Case(14, f"simulate {option} {value}", [*sim, option, value, "--max-time", "1"], (option,)))
    for option in ["--speed", "--dt", "--field-length", "--gamma", "--epsilon", "--rad-nz"]:
        for value in ["nan", "inf", "-1", "1e300"]:
            cases.append(Case(14, f"train {option} {value}", ["train", "--quiet", "--episodes", "5", "--out",
                                                             str(out_dir / "v.pl"), option, value], (option,)))
    for label, argv, needles in [
        ("evaluate --obstacles 250", ["evaluate", "--kbs", str(GOOD_KB), "--scenarios", "1", "--obstacles", "250",
                                      "--baselines", "", "--quiet"], ("--obstacles", "250")),
        ("simulate --obstacles 250", [*sim[:3], "--obstacles", "250"], ("--obstacles", "250")),
        ("scenario --obstacles 250", ["scenario", "--obstacles", "250", "--out", str(out_dir / "s.json")],
         ("--obstacles", "250")),
        ("scenario --seed of five large integers",
         ["scenario", "--seed", ",".join([str(2**63 - 1)] * 5), "--out", str(out_dir / "s.json")], ("--seed",)),
        ("scenario --seed of 1,000 integers", ["scenario", "--seed", ",".join(["1"] * 1000), "--out",
                                               str(out_dir / "s.json")], ("--seed",)),
        ("simulate --seed 2^64", [*sim, "--seed", str(2**64)], ("--seed",)),
        ("simulate --seed -1", [*sim, "--seed", "-1"], ("--seed",)),
        ("simulate --seed abc", [*sim, "--seed", "abc"], ("--seed",)),
        ("convergence --seeds 99999999999999999999999",
         ["convergence", "--seeds", "99999999999999999999999", "--episodes", "10"], ("--seeds",)),
        ("convergence --seeds ,,", ["convergence", "--seeds", ",,", "--episodes", "10"], ("--seeds",)),
        ("convergence --learning-rate 2", ["convergence", "--learning-rate", "2", "--episodes", "10"],
         ("--learning-rate",)),
        ("train --learning-rate 1/0", ["train", "--quiet", "--episodes", "5", "--learning-rate", "1/0", "--out",
                                       str(out_dir / "v.pl")], ("--learning-rate",)),
        ("train --checkpoints 5,x", ["train", "--quiet", "--episodes", "10", "--checkpoints", "5,x", "--out",
                                     str(out_dir / "v{episodes}.pl")], ("--checkpoints",)),
        ("train --checkpoints 100 beyond episodes", ["train", "--quiet", "--episodes", "10", "--checkpoints", "100",
                                                     "--out", str(out_dir / "v{episodes}.pl")], ("--checkpoints",)),
        ("train --episodes 2^63", ["train", "--quiet", "--episodes", str(2**63), "--out", str(out_dir / "v.pl")],
         ("--episodes",)),
        ("simulate --remote nohost", [*sim, "--remote", "nohost"], ("--remote",)),
        ("simulate --remote 127.0.0.1:99999", [*sim, "--remote", "127.0.0.1:99999"], ("--remote",)),
        ("serve --port 70000", ["serve", "--kb", str(GOOD_KB), "--port", "70000"], ("--port",)),
        ("serve --max-clients 0", ["serve", "--kb", str(GOOD_KB), "--max-clients", "0", "--port", "0"],
         ("--max-clients", "max_clients")),
        ("serve --reply-rate nan", ["serve", "--kb", str(GOOD_KB), "--reply-rate", "nan", "--port", "0"],
         ("--reply-rate", "reply_rate")),
        ("evaluate --ylim 1,0", [*ev, "--ylim", "1,0", "--plot", str(out_dir / "p.png")], ("--ylim",)),
        ("evaluate --body fly", [*ev, "--body", "fly"], ("--body",)),
        ("evaluate --controllers fly", [*ev, "--controllers", "fly"], ("--controllers",)),
        ("evaluate --kbs 'nothing*.pl'", ["evaluate", "--kbs", str(files.base / "nothing*.pl")], ("--kbs",)),
        ("simulate --plot x.txt", [*sim, "--plot", str(out_dir / "x.txt")], ("--plot",)),
        ("simulate --watchdog-ticks -1", [*sim, "--watchdog-ticks", "-1"], ("--watchdog-ticks",)),
    ]:
        cases.append(Case(14, label, argv, needles))
    # 15: evaluate's size, checked before any work (a timeout of 20 s: a refusal takes one)
    for label, args, needle in [
        ("--obstacles 0-100000000", ["--obstacles", "0-100000000"], "--obstacles"),
        ("--obstacles 0-9223372036854775807", ["--obstacles", "0-9223372036854775807"], "--obstacles"),
        ("--obstacles of 20,000 counts", ["--obstacles", ",".join(["3"] * 20_000)], "--obstacles"),
        ("--scenarios 1000000000000", ["--scenarios", "1000000000000"], "--scenarios"),
        ("--scenarios 10^30", ["--scenarios", str(10**30)], "--scenarios"),
        ("--workers 100000", ["--workers", "100000"], "--workers"),
        ("--body omni x 10,000", ["--body", ",".join(["omni"] * 10_000)], "--body"),
    ]:
        argv = ["evaluate", "--kbs", str(GOOD_KB), "--baselines", "", "--quiet", "--obstacles", "1", "--scenarios",
                "1", *args]
        cases.append(Case(15, f"evaluate {label}", argv, (needle,), timeout=20))
    many = files.path("many")
    many.mkdir()
    for i in range(3000):
        os.symlink(GOOD_KB, many / f"k{i:04d}.pl")
    cases.append(Case(15, "evaluate --kbs of 3,000 links to one KB (one KB)", ["evaluate", "--kbs", str(many / "*.pl"),
                                                                              "--scenarios", "1", "--obstacles", "1",
                                                                              "--baselines", "", "--quiet"],
                      ("--kbs",), ("accepted", "refused"), timeout=30))
    return cases


def sigint_cases() -> list[Case]:
    """SIGINT at ten moments of start-up and work: exit 130 (or done), one line, no traceback."""
    cases = []
    for i, delay in enumerate([0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 0.9, 1.2, 1.6]):
        argv = ["simulate", "--kb", str(GOOD_KB), "--obstacles", "8", "--dynamic", "4", "--seed", str(i)]

        def run(argv=argv, delay=delay) -> tuple[str, str]:
            code, out = qlkb(argv, 30, sigint_after=delay)
            lines = [ln for ln in out.strip().splitlines() if ln.strip()]
            if code is None:
                return "hang", "no exit within 30 s of SIGINT"
            if "Traceback" in out:
                return "traceback", out.strip()[-300:]
            if code == 0:
                return "accepted", "finished before the signal"
            if code == 130 and len(lines) <= 1:
                return "refused", f"exit 130: {lines[-1] if lines else '(nothing)'}"
            return ("crash" if code < 0 else "unnamed"), f"exit {code}: {out.strip()[-300:]}"
        cases.append(Case(14, f"SIGINT after {delay:g} s", run=run, expect=("refused", "accepted")))
    for i, delay in enumerate([0.2, 0.6, 1.0]):
        # 10M episodes (about 10 s): training outlasts every delay, so the interrupt lands in it
        # (200,000 took 0.2 s: after 1 s the KB was written, rightly, before the signal came)
        argv = ["train", "--quiet", "--episodes", "10000000", "--out", f"/tmp/qlkb-attack-never-{os.getpid()}-{i}.pl"]

        def run(argv=argv, delay=delay) -> tuple[str, str]:
            code, out = qlkb(argv, 30, sigint_after=delay)
            left = Path(argv[-1])
            if left.exists():
                left.unlink()
                return "violated", f"an interrupted train wrote {left}"
            if code is None:
                return "hang", "no exit within 30 s of SIGINT"
            if "Traceback" in out:
                return "traceback", out.strip()[-300:]
            return ("refused", f"exit {code}: {out.strip()[-120:]}") if code == 130 else ("unnamed", f"exit {code}")
        cases.append(Case(14, f"SIGINT in train after {delay:g} s", run=run))
    return cases


# -- writes (16, 17, 18) ----------------------------------------------------------------------------

def _kind(p: Path) -> str:
    try:
        mode = os.lstat(p).st_mode
    except FileNotFoundError:
        return "missing"
    for test, name in ((stat.S_ISFIFO, "fifo"), (stat.S_ISCHR, "chr"), (stat.S_ISLNK, "link"),
                       (stat.S_ISDIR, "dir"), (stat.S_ISREG, "file")):
        if test(mode):
            return name
    return "other"


def _stays(p: Path, kind: str, clean: Path | None = None) -> Callable[[], str | None]:
    def check() -> str | None:
        now = _kind(p)
        if now != kind:
            return f"{p} was a {kind}, is now a {now}"
        if clean is not None:
            temps = [x.name for x in clean.iterdir() if x.name.endswith(".tmp")]
            if temps:
                return f"temporary files left: {temps}"
        return None
    return check


def write_cases(files: Files) -> list[Case]:
    cases: list[Case] = []
    train = ["train", "--quiet", "--episodes", "20"]
    targets: list[tuple[str, Path, str]] = []
    fifo = files.fifo("pipe.pl")
    targets.append(("a FIFO", fifo, "fifo"))
    dev = files.device("null")
    if dev is not None:
        targets.append(("a character device", dev, "chr"))
    d = files.path("dir.pl")
    d.mkdir()
    targets.append(("a folder", d, "dir"))
    link_fifo = files.path("lf.pl")
    os.symlink(files.fifo("target_fifo"), link_fifo)
    targets.append(("a symlink to a FIFO", link_fifo, "link"))
    dangling = files.path("dangling.pl")
    os.symlink(dangling.parent / "no" / "such" / "dir" / "x.pl", dangling)
    targets.append(("a dangling symlink into no folder", dangling, "link"))
    ro = files.path("ro")
    ro.mkdir()
    os.chmod(ro, 0o555)
    for label, target, kind in targets:
        if target is dangling:  # followed, as every symlink: its folders made, the link kept
            cases.append(Case(16, f"train --out {label}", [*train, "--out", str(target)], (str(target),),
                              ("accepted", "refused"), check=_stays(target, kind, target.parent)))
            continue
        cases.append(Case(16, f"train --out {label}", [*train, "--out", str(target)], (str(target),),
                          check=_stays(target, kind, target.parent if kind != "dir" else None)))
        cases.append(Case(16, f"train --qtable {label}", [*train, "--out", str(files.path("k.pl")), "--qtable",
                                                           str(target)], (str(target),), check=_stays(target, kind)))
        for cmd, option in [("evaluate", "--out"), ("evaluate", "--plot"), ("evaluate", "--records")]:
            suffix = ".png" if option == "--plot" else ""
            tgt = target if not suffix or kind != "fifo" else files.fifo("pipe.png")
            cases.append(Case(16, f"{cmd} {option} {label}",
                              ["evaluate", "--kbs", str(GOOD_KB), "--scenarios", "1", "--obstacles", "1",
                               "--baselines", "", "--quiet", option, str(tgt)], (str(tgt),),
                              check=_stays(tgt, _kind(tgt))))
        png = files.fifo("f.png") if kind == "fifo" else target
        for option in ("--plot", "--timeline"):
            cases.append(Case(16, f"simulate {option} {label}",
                              ["simulate", "--kb", str(GOOD_KB), "--obstacles", "1", "--max-time", "1", option,
                               str(png)], (str(png),), check=_stays(png, _kind(png))))
        cases.append(Case(16, f"scenario --out {label}", ["scenario", "--out", str(target)], (str(target),),
                          check=_stays(target, kind)))
    # a symlink to a regular file: followed, the link stays, its target is replaced
    real = files.text("real.pl", "old\n")
    link = real.parent / "link.pl"
    os.symlink(real, link)
    cases.append(Case(16, "train --out a symlink to a file (followed)", [*train, "--out", str(link)], (), ("accepted",),
                      check=lambda: None if _kind(link) == "link" and real.read_text().startswith("% qlkb")
                      else f"link {_kind(link)}, target {real.read_text()[:20]!r}"))
    cases.append(Case(16, "train --out in a read-only folder (not for root)", [*train, "--out", str(ro / "k.pl")],
                      (str(ro / "k.pl"),), ("refused", "accepted") if os.geteuid() == 0 else ("refused",)))
    # 17: two outputs on one path
    k = files.path("k.pl")
    own_kb = files.text("kk.pl", GOOD)
    same = [
        ("train --out = --qtable", [*train, "--out", str(k), "--qtable", str(k)]),
        ("train --out = --qtable (./ spelling)", [*train, "--out", str(k), "--qtable",
                                                  str(k.parent / "." / k.name)]),
        ("evaluate --out = --plot", ["evaluate", "--kbs", str(GOOD_KB), "--scenarios", "1", "--obstacles", "1",
                                     "--baselines", "", "--quiet", "--out", str(k.with_suffix(".png")), "--plot",
                                     str(k.with_suffix(".png"))]),
        ("evaluate --out = --records", ["evaluate", "--kbs", str(GOOD_KB), "--scenarios", "1", "--obstacles", "1",
                                        "--baselines", "", "--quiet", "--out", str(k), "--records", str(k)]),
        ("evaluate --out = its KB", ["evaluate", "--kbs", str(own_kb), "--scenarios", "1", "--obstacles", "1",
                                     "--baselines", "", "--quiet", "--out", str(own_kb)]),
        ("simulate --plot = --timeline", ["simulate", "--kb", str(GOOD_KB), "--obstacles", "1", "--max-time", "1",
                                          "--plot", str(k.with_suffix(".png")), "--timeline",
                                          str(k.with_suffix(".png"))]),
    ]
    hard = files.text("h.pl", "")
    hard_link = hard.parent / "h2.pl"
    os.link(hard, hard_link)
    same.append(("train --out and --qtable hard links of one file", [*train, "--out", str(hard), "--qtable",
                                                                     str(hard_link)]))
    sym = files.path("s.pl")
    os.symlink(hard, sym)
    same.append(("train --out and --qtable: a symlink and its target", [*train, "--out", str(hard), "--qtable",
                                                                        str(sym)]))
    for label, argv in same:
        cases.append(Case(17, label, argv, ("same file", "one file", "both", "--out", "--plot", "--qtable")))
    # 18: stale temporaries of our naming go; others stay; a KB newer than its Q-table is told
    folder = files.path("w")
    folder.mkdir()
    stale = [folder / ".k.pl.999999999.abcd1234.tmp", folder / ".k.pl.zz99yy88.tmp"]
    foreign = [folder / ".k.pl.mine.tmp", folder / "k.pl.tmp", folder / ".other.pl.999999999.abcd1234.tmp"]
    for p in (*stale, *foreign):
        p.write_text("x")
    old = time.time() - 3600
    for p in stale:
        os.utime(p, (old, old))

    def stale_check() -> str | None:
        left = [p.name for p in stale if p.exists()]
        gone = [p.name for p in foreign if not p.exists()]
        if left or gone:
            return f"stale temporaries left {left}, others removed {gone}"
        return None
    cases.append(Case(18, "stale .k.pl.*.tmp removed by the next write", [*train, "--out", str(folder / "k.pl")], (),
                      ("accepted",), check=stale_check))
    pair = files.path("pair")
    pair.mkdir()
    kb, qt = pair / "k.pl", pair / "k.qtable.json"

    def out_of_step() -> tuple[str, str]:
        code, out = qlkb([*train, "--out", str(kb), "--qtable", str(qt)], 120)
        if code != 0:
            return "violated", f"train failed: {out[-200:]}"
        old_q = qt.read_bytes()
        code, out = qlkb([*train, "--seed", "2", "--out", str(kb)], 120)
        qt.write_bytes(old_q)  # a new KB, the old Q-table: as after a kill between the two renames
        code, out = qlkb(["simulate", "--kb", str(kb), "--controller", "qtable", "--qtable", str(qt), "--obstacles",
                          "1", "--max-time", "1"], 60)
        case = Case(18, "", needles=(str(qt),))
        return classify(case, code, out)
    cases.append(Case(18, "a new KB with the old Q-table / simulate --controller qtable", run=out_of_step))
    dir_out = files.path("adir")
    dir_out.mkdir()
    cases.append(Case(18, "train --out DIR names DIR, not a temporary", [*train, "--out", str(dir_out)],
                      (str(dir_out),), check=lambda: None if not any(dir_out.parent.glob(".*.tmp")) else "temp left"))
    return cases


# -- UDP: the server --------------------------------------------------------------------------------

class Serve:
    """A ``qlkb serve`` on 127.0.0.1 and a free port."""

    def __init__(self, extra: tuple[str, ...] = ()):
        self.proc = subprocess.Popen([PY, "-m", "qlkb.cli", "serve", "--kb", str(GOOD_KB), "--escape-kb",
                                      str(ESCAPE_KB), "--host", HOST, "--port", "0", *extra], cwd=TARGET,
                                     stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, start_new_session=True)
        line = self.proc.stdout.readline()
        match = re.search(r"udp://127\.0\.0\.1:(\d+)", line)
        if not match:
            self.proc.kill()
            raise RuntimeError(f"qlkb serve did not start: {line!r} {self.proc.stderr.read()[-500:]}")
        self.port = int(match.group(1))
        self.addr = (HOST, self.port)

    def alive(self) -> bool:
        return self.proc.poll() is None

    def stats(self, timeout: float = 5.0) -> dict | None:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(timeout)
            s.sendto(pr.encode(pr.stats_message(1)), self.addr)
            try:
                return json.loads(s.recvfrom(9000)[0])["stats"]
            except (TimeoutError, OSError, ValueError, KeyError):
                return None

    def rss_mb(self) -> float:
        with open(f"/proc/{self.proc.pid}/status") as f:
            return int(re.search(r"VmRSS:\s+(\d+) kB", f.read()).group(1)) / 1024

    def cpu_seconds(self) -> float:
        with open(f"/proc/{self.proc.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.proc.stdout.close()
        self.proc.stderr.close()


def hello(sock: socket.socket, addr, client: str = "attack", key: bytes | None = None) -> str | None:
    nonce = secrets.token_hex(16)
    sock.sendto(pr.encode(pr.hello_message(1, client, nonce), key), addr)
    try:
        doc = json.loads(sock.recvfrom(9000)[0])
    except (TimeoutError, ValueError):
        return None
    return doc.get("token") if doc.get("nonce") == nonce else None


def percept_doc(seq: int, t: float, token: str, **over) -> dict:
    doc = {"v": 1, "type": "percept", "seq": seq, "token": token, "t": t, "goal": 0,
           "robot": {"x": 1.0, "y": 2.0}, "target": {"x": 5.0, "y": 2.0},
           "obstacles": [{"x": 1.3, "y": 2.3, "r": 0.09}]}
    doc.update(over)
    return doc


#: A bad request large enough to get an error reply (an unknown field ``pad`` in a percept).
BIG_BAD = pr.encode(pr.padded({"v": 1, "type": "percept", "seq": 1}))

#: The server's counters of datagrams it answered with nothing.
DROPS = ("not_requests", "bad", "stale", "duplicates", "unauthenticated", "own_address", "replies_rate_limited",
         "replies_too_large", "session_errors", "internal_errors")


def can_forge() -> bool:
    """Whether this process may open a raw socket (to forge a datagram's source address)."""
    try:
        socket.socket(socket.AF_INET, socket.SOCK_RAW, socket.IPPROTO_RAW).close()
    except PermissionError:
        return False
    return True


def spoof(payload: bytes, src: tuple[str, int], dst: tuple[str, int]) -> bool:
    """Send one UDP datagram with a forged source address (a raw socket: root only)."""
    try:
        raw = socket.socket(socket.AF_INET, socket.SOCK_RAW, socket.IPPROTO_RAW)
    except PermissionError:
        return False
    with raw:
        udp = struct.pack("!HHHH", src[1], dst[1], 8 + len(payload), 0) + payload
        ip = struct.pack("!BBHHHBBH4s4s", 0x45, 0, 20 + len(udp), 0, 0, 64, socket.IPPROTO_UDP, 0,
                         socket.inet_aton(src[0]), socket.inet_aton(dst[0]))
        raw.sendto(ip + udp, (dst[0], 0))
    return True


class UdpBattery:
    """The server-side UDP cases: each sends its datagrams, then the server must still answer."""

    def __init__(self, server: Serve, rng: random.Random):
        self.server = server
        self.rng = rng
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.settimeout(2.0)
        self.token = hello(self.sock, server.addr, "attack_good")
        self.seq = 0

    def fresh_token(self) -> str:
        token = hello(self.sock, self.server.addr, "attack_good")
        if token:
            self.token = token
            self.seq = 0
        return self.token or ""

    def next_seq(self) -> int:
        self.seq += 1
        return self.seq

    def healthy(self) -> tuple[str, str] | None:
        """None if the server still decides a good percept; else the outcome."""
        if not self.server.alive():
            return "crash", f"the server exited with {self.server.proc.returncode}"
        self.seq += 1
        try:
            self.sock.sendto(pr.encode(percept_doc(self.seq, 0.1 * self.seq, self.token or "")), self.server.addr)
            for _ in range(50):
                doc = json.loads(self.sock.recvfrom(9000)[0])
                if doc.get("type") == "decision" and doc.get("seq") == self.seq:
                    return None
                if doc.get("type") == "error" and doc.get("code") == "session":
                    self.fresh_token()
                    return self.healthy()
        except (TimeoutError, OSError, ValueError):
            pass
        return "hang", "the server gave no decision to a good percept afterwards"

    def datagram_case(self, item: int, label: str, data: bytes | Callable[[], bytes], counter: str | None,
                      needles: tuple[str, ...] = (), expect: str = "refused") -> Case:
        def run(data=data) -> tuple[str, str]:
            if callable(data):
                data = data()
            before = self.server.stats() or {}
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
                s.settimeout(0.3)
                s.sendto(data, self.server.addr)
                try:
                    reply = s.recvfrom(9000)[0]
                except (TimeoutError, OSError):
                    reply = None
            bad = self.healthy()
            if bad:
                return bad
            after = self.server.stats() or {}
            if reply is not None:
                if len(reply) > max(len(data), 1) and not reply.startswith(b'{"v":1,"type":"decision"') \
                        and b'"decision"' not in reply[:40]:
                    return "violated", f"a reply of {len(reply)} bytes to {len(data)} (an amplifier)"
                try:
                    doc = json.loads(reply)
                except ValueError:
                    return "violated", f"a reply that is no JSON: {reply[:80]!r}"
                if doc.get("type") == "decision":
                    return "accepted", f"decided: {doc.get('action')}"
                if doc.get("type") == "error":
                    text = doc.get("error", "")
                    if expect == "no reply":
                        return "violated", f"an error reply to a datagram that should get none: {text}"
                    if not needles or any(n in text for n in needles):
                        return "refused", f"error: {text[:200]}"
                    return "unnamed", f"error without {needles!r}: {text[:200]}"
                if doc.get("type") in ("welcome", "stats_reply"):
                    return "accepted", f"{doc['type']}"
                return "violated", f"an unexpected reply: {reply[:120]!r}"
            grew = {k: after.get(k, 0) - before.get(k, 0) for k in DROPS if after.get(k, 0) > before.get(k, 0)}
            if grew and (counter is None or counter in grew or expect == "refused"):
                return "refused", "no reply; " + ", ".join(f"{k} +{v}" for k, v in grew.items())
            return "unnamed", f"no reply, and no drop counted ({counter}: {before.get(counter)} -> {after.get(counter)})"
        return Case(item, f"datagram: {label}", run=run, serial=True,
                    expect=("refused",) if expect in ("refused", "no reply") else (expect,))

    def cases(self) -> list[Case]:
        rng = self.rng
        token0 = "0" * 32
        base = percept_doc(5, 0.5, token0)
        enc = lambda d: json.dumps(d).encode()  # noqa: E731
        out: list[Case] = []
        nr = "not_requests"
        for label, data in [
            ("[ x 1000", b"[" * 1000), ("[ x 8000", b"[" * 8000), ('{"a": x 2000', b'{"a":' * 1600),
            ("[ x 129 inside a percept", enc({**base, "x": 0})[:-1] + b',"deep":' + b"[" * 129 + b"]" * 129 + b"}"),
            ("9000 bytes", b" " * 9000), ("65507 bytes", b"{" + b" " * 65000 + b"}"), ("empty", b""),
            ("not UTF-8", b'{"v":1,"type":"percept","x":"\xff"}'), ("NaN", enc(base).replace(b'"t": 0.5', b'"t": NaN')),
            ("Infinity", enc(base).replace(b'"t": 0.5', b'"t": Infinity')), ("a JSON array", b"[1,2,3]"),
            ("a JSON string", b'"percept"'), ("a number", b"1"), ("null", b"null"),
            ("type missing", enc({"v": 1, "seq": 1})), ("type fly", enc({"v": 1, "type": "fly", "seq": 1})),
            ("type 5", enc({"v": 1, "type": 5})),
        ]:
            out.append(self.datagram_case(1, label, data, nr, expect="no reply"))
        out.append(self.datagram_case(1, "a lone surrogate (a request too small to answer)",
                                      b'{"v":1,"type":"percept","client":"\\ud800"}', None, expect="no reply"))
        for i in range(40):  # random bytes and mutated percepts, seeded
            raw = rng.randbytes(rng.randrange(1, 600)) if i % 2 else bytearray(enc(base))
            if not i % 2:
                for _ in range(rng.randrange(1, 6)):
                    raw[rng.randrange(len(raw))] = rng.randrange(256)
            out.append(self.datagram_case(1, f"fuzz #{i}", bytes(raw), None, expect="refused"))
        for c in out[-40:]:
            c.run = self._any_drop(c.run)
        # 2: replies are never answered; not from the server's own address
        for label, doc in [
            ("an error reply", {"v": 1, "type": "error", "seq": 1, "code": "bad_request", "error": "loop?"}),
            ("a decision", {"v": 1, "type": "decision", "seq": 1, "action": "west"}),
            ("a welcome", {"v": 1, "type": "welcome", "seq": 1, "client": "x", "nonce": "0" * 32,
                           "token": "1" * 32, "goals": 1}),
            ("a stats_reply", {"v": 1, "type": "stats_reply", "seq": 1, "stats": {}, "clients": 0}),
        ]:
            out.append(self.datagram_case(2, label, enc(doc), nr, expect="no reply"))
        forged = can_forge()  # the cases that forge a source address need a raw socket (root); else left out
        if forged:
            out.append(Case(2, "forged: a bad request from the server's own address", run=self._spoof_own, serial=True))
            out.append(Case(2, "forged: bad requests from another server's address", run=self._spoof_other,
                            serial=True))
        out.append(Case(2, "two servers wired into a loop by a relay", run=self._loop, serial=True))
        out.append(Case(2, "error replies rate-limited per source (300 bad requests)", run=self._rate, serial=True))
        # 4: spoofing
        out.append(Case(4, "a spoofed percept with seq 2^53-1 and a guessed token", run=self._spoof_seq, serial=True))
        out.append(Case(4, "a spoofed percept with the real token from another port", run=self._stolen_token,
                        serial=True))
        out.append(Case(4, "two simulate --remote runs at once on one server: no cross-talk", run=self._two_runs,
                        serial=True, timeout=180))
        if forged:
            out.append(Case(4, "forged: a percept from the client's own address, guessed token",
                            run=self._raw_spoof_client, serial=True))
        else:
            print("attack: not root: the 3 cases that forge a source address are left out", file=sys.stderr)
        # 6: stricter fields; stats is no amplifier
        pad = lambda d: pr.encode(pr.padded(d))  # noqa: E731
        for label, data, needles in [
            ('"v": true', enc({**base, "v": True}), ("v",)), ('"v": 1.0', enc({**base, "v": 1.0}), ("v",)),
            ('"v": 2', enc({**base, "v": 2}), ("version", "v")),
            ('"seq": 1.0', enc({**base, "seq": 1.0}), ("seq",)), ('"seq": -1', enc({**base, "seq": -1}), ("seq",)),
            ('"seq": 2^53', enc({**base, "seq": 2**53}), ("seq",)),
            ('"goal": true', enc({**base, "goal": True}), ("goal",)),
            ('"t": 1e10', enc({**base, "t": 1e10}), ("t",)),
            ('"t": "0"', enc({**base, "t": "0"}), ("t",)), ("x a string", enc({**base, "robot": {"x": "1", "y": 2}}),
                                                            ("robot.x",)),
            ("robot.x 1e400", enc(base).replace(b'"x": 1.0', b'"x": 1e400', 1), ("robot.x",)),
            ("65 obstacles", enc({**base, "obstacles": [{"x": 1, "y": 1, "r": 0.1}] * 65}), ("obstacles",)),
            ("r 0", enc({**base, "obstacles": [{"x": 1, "y": 1, "r": 0}]}), ("obstacles[0].r",)),
            ("r -1", enc({**base, "obstacles": [{"x": 1, "y": 1, "r": -1}]}), ("obstacles[0].r",)),
            ("obstacles not a list", enc({**base, "obstacles": {"x": 1}}), ("obstacles",)),
            ("an unknown field", enc({**base, "evil": 1}), ("evil",)),
            ("an unknown field in robot", enc({**base, "robot": {"x": 1, "y": 2, "z": 3}}), ("z",)),
            ("token missing", enc({k: v for k, v in base.items() if k != "token"}), ("token",)),
            ("token not hex", enc({**base, "token": "Z" * 32}), ("token",)),
            ("a random token", enc({**base, "token": secrets.token_hex(16)}), ("session", "token")),
            ("client with a space", enc({**base, "client": "a b"}), ("client",)),
            ("client of 65 characters", enc({**base, "client": "a" * 65}), ("client",)),
            ("hello unpadded", enc({"v": 1, "type": "hello", "seq": 1, "client": "x", "nonce": "0" * 32}), ("pad",)),
            ("hello with a bad nonce", pad({"v": 1, "type": "hello", "seq": 1, "client": "x", "nonce": "xyz"}),
             ("nonce",)),
            ("hello with a bad client", pad({"v": 1, "type": "hello", "seq": 1, "client": "é", "nonce": "0" * 32}),
             ("client",)),
            ("stats unpadded (the amplifier)", enc({"v": 1, "type": "stats", "seq": 1}), ("pad",)),
            ("stats with an unknown field", pad({"v": 1, "type": "stats", "seq": 1, "clients": 1}), ("clients",)),
            ("stats with v true", pad({"v": True, "type": "stats", "seq": 1}), ("v",)),
        ]:
            out.append(self.datagram_case(6, label, data, "bad", needles))
        for label, data in [
            ("duplicate type", b'{"v":1,"type":"percept","type":"stats","seq":1}'),
            ("duplicate seq", enc(base).replace(b'"seq": 5', b'"seq": 5, "seq": 6')),
            ("duplicate key in robot", enc(base).replace(b'"x": 1.0', b'"x": 1.0, "x": 9.0', 1)),
        ]:
            out.append(self.datagram_case(6, label, data, nr, expect="no reply"))
        out.append(Case(6, 'a percept of the real session with "goal": 5 (one goal)', run=self._goal_5, serial=True))
        out.append(Case(6, "a stats reply is never larger than its request", run=self._stats_size, serial=True))
        # 3: memory (last: they fill the tables)
        out.append(Case(3, "3,000 distinct client ids: RSS flat", run=self._many_ids, serial=True, timeout=120))
        out.append(Case(3, "2,000 restarts of one client: RSS flat", run=self._restarts, serial=True, timeout=120))
        out.append(Case(1, "a flood of 20,000 hostile datagrams, then a good percept", run=self._flood, serial=True))
        for c in out:
            c.run = self._alive_first(c.run)
        return out

    def _alive_first(self, inner: Callable[[], tuple[str, str]]) -> Callable[[], tuple[str, str]]:
        """A case against a server that has already exited is a crash at once (not a wait)."""
        def run() -> tuple[str, str]:
            if not self.server.alive():
                return "crash", f"the server had exited ({self.server.proc.returncode}) before this case"
            return inner()
        return run

    def _sessions(self, n: int, client: Callable[[int], str], seconds: float = 60.0) -> str | None:
        """N handshakes, each from a new address and followed by a decided percept; a problem or None."""
        end = time.monotonic() + seconds
        failed = 0
        for i in range(n):
            if time.monotonic() > end:
                return f"only {i} of {n} sessions in {seconds:g} s"
            if not self.server.alive():
                return f"the server exited after {i} sessions"
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
                s.settimeout(1.0)
                token = hello(s, self.server.addr, client(i))
                if not token:
                    failed += 1
                    if failed >= 5:
                        return f"no welcome to {failed} hellos (after {i - failed + 1} sessions)"
                    continue
                s.sendto(pr.encode(percept_doc(0, 0.0, token)), self.server.addr)
                try:
                    s.recvfrom(9000)
                except TimeoutError:
                    pass
        return None

    def _any_drop(self, inner: Callable[[], tuple[str, str]]) -> Callable[[], tuple[str, str]]:
        """Fuzz: an error reply or no reply both pass, as long as the server lives and decides."""
        def run() -> tuple[str, str]:
            outcome, detail = inner()
            if outcome == "unnamed" and detail.startswith("no reply"):
                return "refused", "no reply (counted as a drop)"
            return outcome, detail
        return run

    def _spoof_own(self) -> tuple[str, str]:
        before = self.server.stats() or {}
        cpu = self.server.cpu_seconds()
        if not spoof(BIG_BAD, self.server.addr, self.server.addr):
            return "violated", "no raw socket after all"
        time.sleep(1.0)
        after = self.server.stats() or {}
        used = self.server.cpu_seconds() - cpu
        if after.get("datagrams", 0) - before.get("datagrams", 0) > 50 or used > 0.5:
            return "violated", f"a loop: {after.get('datagrams', 0) - before.get('datagrams', 0)} datagrams, {used:.2f} s CPU"
        return self.healthy() or ("refused", f"dropped; own_address +{after.get('own_address', 0) - before.get('own_address', 0)}")

    def _spoof_other(self) -> tuple[str, str]:
        other = Serve()
        try:
            b0, o0 = self.server.stats() or {}, other.stats() or {}
            if not spoof(BIG_BAD, other.addr, self.server.addr):
                return "violated", "no raw socket after all"
            time.sleep(1.0)
            b1, o1 = self.server.stats() or {}, other.stats() or {}
            n = (b1.get("datagrams", 0) - b0.get("datagrams", 0)) + (o1.get("datagrams", 0) - o0.get("datagrams", 0))
            if n > 10:
                return "violated", f"the two servers exchanged {n} datagrams"
            return self.healthy() or ("refused", f"one error reply to the other server, unanswered there ({n} datagrams)")
        finally:
            other.stop()

    def _loop(self) -> tuple[str, str]:
        """A relay forwards whatever one server sends it to the other; one bad request starts it."""
        other = Serve()
        relay_a = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        relay_b = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        relay_a.bind((HOST, 0))
        relay_b.bind((HOST, 0))
        relay_a.settimeout(0.05)
        relay_b.settimeout(0.05)
        forwarded = 0
        try:
            relay_a.sendto(BIG_BAD, self.server.addr)  # answered with an error: the relay passes it on
            end = time.monotonic() + 2.0
            while time.monotonic() < end:
                for here, there, dst in ((relay_a, relay_b, other.addr), (relay_b, relay_a, self.server.addr)):
                    try:
                        data = here.recvfrom(9000)[0]
                    except TimeoutError:
                        continue
                    forwarded += 1
                    there.sendto(data, dst)
        finally:
            relay_a.close()
            relay_b.close()
            other.stop()
        if forwarded > 5:
            return "violated", f"a loop: {forwarded} datagrams in 2 s"
        if forwarded == 0:
            return "unnamed", "the bad request got no error reply: the loop was never tried"
        return self.healthy() or ("refused", f"{forwarded} datagram(s) relayed (the error reply), then silence")

    def _rate(self) -> tuple[str, str]:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(0.5)
            bad = pr.encode(pr.padded({"v": 1, "type": "stats", "seq": 1, "evil": 1}))
            for _ in range(300):
                s.sendto(bad, self.server.addr)
            replies = 0
            try:
                while True:
                    s.recvfrom(9000)
                    replies += 1
            except TimeoutError:
                pass
        if replies > 60:
            return "violated", f"{replies} error replies to 300 bad requests from one source"
        return self.healthy() or ("refused", f"{replies} error replies to 300 bad requests")

    def _spoof_seq(self) -> tuple[str, str]:
        token = self.fresh_token()
        ok = self.healthy()
        if ok:
            return ok
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as evil:
            for guess in ("0" * 32, secrets.token_hex(16), token[:-1] + ("0" if token[-1] != "0" else "1")):
                evil.sendto(pr.encode(percept_doc(pr.MAX_SEQ, 1.0, guess, client="attack_good")), self.server.addr)
        time.sleep(0.1)
        return self.healthy() or ("refused", "real percepts still decided after the spoof")

    def _stolen_token(self) -> tuple[str, str]:
        token = self.fresh_token()
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as evil:
            evil.settimeout(1.0)
            evil.sendto(pr.encode(percept_doc(pr.MAX_SEQ, 1.0, token)), self.server.addr)
            try:
                doc = json.loads(evil.recvfrom(9000)[0])
            except TimeoutError:
                doc = {}
        if doc.get("type") == "decision":
            return "violated", "a percept with a stolen token from another address was decided"
        return self.healthy() or ("refused", f"{doc.get('code')}: {doc.get('error', 'no reply')[:120]}")

    def _two_runs(self) -> tuple[str, str]:
        """Two runs at once, each the same as its in-process run (they once shared ``robot_1``)."""
        def argv(seed: int, remote: bool) -> list[str]:
            return ["simulate", "--kb", str(GOOD_KB), "--escape-kb", str(ESCAPE_KB), "--obstacles", "6", "--dynamic",
                    "3", "--seed", str(seed), "--json", *(["--remote", f"{HOST}:{self.server.port}"] if remote else [])]

        results: dict[int, tuple[int | None, str]] = {}
        threads = [threading.Thread(target=lambda k=k: results.__setitem__(k, qlkb(argv(k, True), 150)))
                   for k in (3, 4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for k in (3, 4):
            code, out = results[k]
            if code != 0:
                return classify(Case(4, "", timeout=150), code, out)
            local_code, local = qlkb(argv(k, False), 150)
            remote = json.loads(out[out.index("{"):])
            remote.pop("remote", None)
            mine = json.loads(local[local.index("{"):])
            remote.pop("controller"), mine.pop("controller")  # remote:HOST:PORT, agent:KB
            if remote != mine:
                return "violated", f"seed {k}: the remote run differs from the in-process run"
        return self.healthy() or ("refused", "each concurrent run is its in-process run, tick for tick")

    def _raw_spoof_client(self) -> tuple[str, str]:
        token = self.fresh_token()
        ok = self.healthy()
        if ok:
            return ok
        src = self.sock.getsockname()
        wrong = token[:-1] + ("0" if token[-1] != "0" else "1")
        if not spoof(pr.encode(percept_doc(pr.MAX_SEQ, 1.0, wrong)), src, self.server.addr):
            return "violated", "no raw socket after all"
        time.sleep(0.1)
        try:  # the server's error reply to the forged datagram arrives here: drain it
            self.sock.settimeout(0.2)
            while True:
                self.sock.recvfrom(9000)
        except (TimeoutError, OSError):
            pass
        finally:
            self.sock.settimeout(2.0)
        return self.healthy() or ("refused", "the session survived a forged percept from its own address")

    def _goal_5(self) -> tuple[str, str]:
        self.sock.sendto(pr.encode(percept_doc(self.next_seq(), 0.1, self.token or "", goal=5)), self.server.addr)
        try:
            doc = json.loads(self.sock.recvfrom(9000)[0])
        except TimeoutError:
            return "unnamed", "no reply"
        if doc.get("type") == "decision":
            return "accepted", "decided for a goal the mission does not have"
        text = doc.get("error", "")
        return self.healthy() or (("refused" if "goal" in text else "unnamed"), f"error: {text[:200]}")

    def _stats_size(self) -> tuple[str, str]:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(2.0)
            req = pr.encode(pr.stats_message(1))
            s.sendto(req, self.server.addr)
            reply = s.recvfrom(9000)[0]
        if len(reply) > len(req):
            return "violated", f"stats reply {len(reply)} bytes for a request of {len(req)}"
        return "refused", f"stats reply {len(reply)} <= request {len(req)} bytes"

    def _many_ids(self, n: int = 3000) -> tuple[str, str]:
        """Distinct client ids, each from its own address: the session table evicts, RSS stays flat."""
        problem = self._sessions(300, lambda i: f"warm_{i}")
        start = self.server.rss_mb() if self.server.alive() else 0.0
        problem = problem or self._sessions(n, lambda i: f"id_{i}")
        if problem:
            return ("crash" if "exited" in problem else "hang"), problem
        grown = self.server.rss_mb() - start
        if grown > 20:
            return "violated", f"RSS grew {grown:+.1f} MB over {n} ids"
        return self.healthy() or ("refused", f"RSS {grown:+.1f} MB over {n} distinct ids (bound 20 MB)")

    def _restarts(self, n: int = 2000) -> tuple[str, str]:
        """One client id restarted: each time a new process (a new port), a hello and a first percept."""
        problem = self._sessions(200, lambda i: "attack_restarted")
        start = self.server.rss_mb() if self.server.alive() else 0.0
        problem = problem or self._sessions(n, lambda i: "attack_restarted")
        if problem:
            return ("crash" if "exited" in problem else "hang"), problem
        grown = self.server.rss_mb() - start
        if grown > 20:
            return "violated", f"RSS grew {grown:+.1f} MB over {n} restarts"
        return self.healthy() or ("refused", f"RSS {grown:+.1f} MB over {n} restarts of one client")

    def _flood(self) -> tuple[str, str]:
        rng = random.Random(9)
        junk = [b"[" * 1000, b"x" * 9000, b'{"v":1,"type":"error","seq":1,"code":"bad_request","error":"e"}',
                json.dumps({"v": 1, "type": "percept", "seq": 1}).encode()]
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            for i in range(20_000):
                s.sendto(junk[i % 4] if i % 5 else rng.randbytes(100), self.server.addr)
        time.sleep(0.5)
        return self.healthy() or ("refused", "the server decided a good percept after the flood")


# -- UDP: the client against lying servers (5) -------------------------------------------------------

class Liar:
    """A fake server: welcomes every hello, answers every percept with ``reply(doc)``."""

    def __init__(self, reply: Callable[[dict], bytes | None], from_other_port: bool = False):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind((HOST, 0))
        self.sock.settimeout(0.1)
        self.other = socket.socket(socket.AF_INET, socket.SOCK_DGRAM) if from_other_port else None
        self.port = self.sock.getsockname()[1]
        self.reply = reply
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    def _serve(self) -> None:
        while not self.stop.is_set():
            try:
                data, addr = self.sock.recvfrom(9000)
                doc = json.loads(data)
            except (TimeoutError, ValueError):
                continue
            if doc.get("type") == "hello":
                out = json.dumps({"v": 1, "type": "welcome", "seq": doc["seq"], "client": doc["client"],
                                  "nonce": doc["nonce"], "token": "f" * 32, "goals": 1}).encode()
                self.sock.sendto(out, addr)
                continue
            out = self.reply(doc)
            if out is not None:
                (self.other or self.sock).sendto(out, addr)

    def close(self) -> None:
        self.stop.set()
        self.thread.join()
        self.sock.close()
        if self.other:
            self.other.close()


def decision(doc: dict, **over) -> bytes:
    d = {"v": 1, "type": "decision", "seq": doc.get("seq"), "token": doc.get("token"), "t": doc.get("t"),
         "goal": doc.get("goal"), "action": "east", "advance": False, "cf": 0.5, "rule": "r", "kb": "k",
         "mode": "go", "events": [], "received": 1.0, "sent": 1.0}
    d.update(over)
    return json.dumps({k: v for k, v in d.items() if v is not ...}).encode()


def client_cases() -> list[Case]:
    lies: list[tuple[str, Callable[[dict], bytes | None], bool]] = [
        ("no action", lambda d: decision(d, action=...), False),
        ("action fly", lambda d: decision(d, action="fly"), False),
        ('cf "abc"', lambda d: decision(d, cf="abc"), False),
        ("cf 7", lambda d: decision(d, cf=7), False),
        ("cf NaN", lambda d: decision(d).replace(b'"cf": 0.5', b'"cf": NaN'), False),
        ("advance \"yes\"", lambda d: decision(d, advance="yes"), False),
        ("events [[1, 2]]", lambda d: decision(d, events=[[1, 2]]), False),
        ("goal 3", lambda d: decision(d, goal=3), False),
        ("an unknown field", lambda d: decision(d, evil=True), False),
        ("another token", lambda d: decision(d, token="e" * 32), False),
        ("a reply from another port", lambda d: decision(d), True),
        ("[ x 1000", lambda d: b"[" * 1000, False),
        ("9000 bytes", lambda d: b" " * 9000, False),
        ("not UTF-8", lambda d: b"\xff\xfe", False),
        ("silence", lambda d: None, False),
        ("an error reply", lambda d: json.dumps({"v": 1, "type": "error", "seq": d.get("seq"), "token": d.get("token"),
                                                 "code": "internal", "error": "\u001b]0;owned\u0007"}).encode(), False),
    ]
    cases = []
    for label, reply, other in lies:
        def run(reply=reply, other=other, label=label) -> tuple[str, str]:
            liar = Liar(reply, other)
            try:
                code, out = qlkb(["simulate", "--kb", str(GOOD_KB), "--obstacles", "1", "--dynamic", "0",
                                  "--max-time", "0.3", "--remote", f"{HOST}:{liar.port}", "--json"], 60)
            finally:
                liar.close()
            case = Case(5, label, needles=())
            outcome, detail = classify(case, code, out)
            if outcome != "accepted":
                return outcome, detail
            try:
                doc = json.loads(out[out.index("{"):])
            except ValueError:
                return "violated", f"no JSON outcome: {out[-200:]}"
            remote = doc.get("remote", {})
            if remote.get("faults", 0) < 3:
                return "violated", f"a lie was executed: {remote}"
            if _RAW.search(out):
                return "violated", "control characters from the server printed raw"
            return "refused", f"every tick a fault: faults {remote.get('faults')}, invalid {remote.get('invalid_replies')}, " \
                              f"foreign {remote.get('foreign_replies')}"
        cases.append(Case(5, f"a lying server: {label}", run=run))

    def advance_lie() -> tuple[str, str]:
        liar = Liar(lambda d: decision(d, action="stop", advance=True))
        try:
            code, out = qlkb(["simulate", "--kb", str(GOOD_KB), "--obstacles", "1", "--dynamic", "0", "--max-time",
                              "0.5", "--remote", f"{HOST}:{liar.port}", "--json"], 60)
        finally:
            liar.close()
        outcome, detail = classify(Case(5, ""), code, out)
        if outcome != "accepted":
            return outcome, detail
        doc = json.loads(out[out.index("{"):])
        if doc.get("outcome") in ("victory", "success", "reached", "complete"):
            return "violated", f"'advance: true' made a standing robot succeed: {doc.get('outcome')}"
        return "refused", f"the world decided: {doc.get('outcome')}"
    cases.append(Case(5, "a lying server: advance true while the robot stands", run=advance_lie))
    return cases


def remote_binding_cases(files: Files) -> list[Case]:
    short = files.text("short.key", "abc")
    good = files.text("good.key", "0123456789abcdef0123456789abcdef")
    sim = ["simulate", "--kb", str(GOOD_KB), "--obstacles", "1", "--max-time", "0.3"]
    return [
        Case(4, "serve --host 0.0.0.0 without --allow-remote", ["serve", "--kb", str(GOOD_KB), "--host", "0.0.0.0",
                                                                "--port", "0"], ("--allow-remote",), timeout=20),
        Case(4, "serve --host 10.0.0.1 without --allow-remote", ["serve", "--kb", str(GOOD_KB), "--host", "10.0.0.1",
                                                                 "--port", "0"], ("--allow-remote",), timeout=20),
        Case(4, "simulate --remote 10.0.0.1:5800 without --allow-remote", [*sim, "--remote", "10.0.0.1:5800"],
             ("--allow-remote",), timeout=20),
        Case(4, "serve --key-file of 3 bytes", ["serve", "--kb", str(GOOD_KB), "--key-file", str(short), "--port", "0"],
             (str(short),), timeout=20),
        Case(4, "serve --key-file missing", ["serve", "--kb", str(GOOD_KB), "--key-file", str(files.base / "nokey"),
                                             "--port", "0"], ("nokey",), timeout=20),
        Case(4, "simulate --remote --key-file against a server without one", [*sim, "--remote", "127.0.0.1:9",
                                                                              "--key-file", str(good)], (),
             ("accepted", "refused"), timeout=60),
    ]


def keyed_cases(files: Files) -> list[Case]:
    """With --key-file, a datagram without a valid MAC is dropped unanswered."""
    key = b"0123456789abcdef0123456789abcdef"
    kf = files.raw("k.key", key)

    def run() -> tuple[str, str]:
        srv = Serve(("--key-file", str(kf)))
        try:
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
                s.settimeout(0.5)
                for data in (pr.encode(pr.hello_message(1, "x", "0" * 32)),
                             pr.encode(pr.hello_message(1, "x", "0" * 32), b"another key of 32 bytes........."),
                             pr.encode(pr.hello_message(1, "x", "0" * 32), key)[:-3] + b'0"}'):
                    s.sendto(data, srv.addr)
                    try:
                        s.recvfrom(9000)
                        return "violated", "an unsigned or badly signed hello was answered"
                    except TimeoutError:
                        pass
                s.settimeout(5)
                s.sendto(pr.encode(pr.hello_message(1, "x", "1" * 32), key), srv.addr)
                ok = pr.verify(s.recvfrom(9000)[0], key)
            return ("refused", "unsigned and badly signed hellos dropped; a signed one answered, signed") if ok \
                else ("violated", "the welcome is not signed")
        finally:
            srv.stop()
    return [Case(4, "--key-file: unsigned, wrongly keyed and altered datagrams dropped", run=run, serial=True)]


# -- main --------------------------------------------------------------------------------------------

def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=2, help="commands run at once (default 2)")
    ap.add_argument("--item", type=int, action="append", help="only this issue item (repeat)")
    ap.add_argument("--verbose", action="store_true", help="print every case, not only the failures")
    ap.add_argument("--seed", type=int, default=9, help="the seed of the random datagrams")
    ap.add_argument("--root", type=Path, default=ROOT,
                    help="attack the qlkb of this checkout (e.g. an older commit's `git archive`); default: this one")
    args = ap.parse_args()
    global TARGET
    TARGET = args.root.resolve()
    base = Path(tempfile.mkdtemp(prefix="qlkb-attack-"))
    files = Files(base)
    start = time.monotonic()
    server = None
    try:
        cases = (hostile_kb_cases(files) + path_cases(files) + scenario_cases(files) + value_cases(files)
                 + sigint_cases() + write_cases(files) + client_cases() + remote_binding_cases(files)
                 + keyed_cases(files))
        want = set(args.item or ITEMS)
        needs_server = want & {1, 2, 3, 4, 6}
        if needs_server:
            server = Serve()
            cases += UdpBattery(server, random.Random(args.seed)).cases()
        cases = [c for c in cases if c.item in want]
        print(f"attack: {len(cases)} cases (files in {base})", flush=True)
        serial = [c for c in cases if c.serial]
        parallel = [c for c in cases if not c.serial]
        pool = ThreadPoolExecutor(max(1, args.jobs))
        try:
            futures = [pool.submit(run_case, c) for c in parallel]
            for c in serial:  # meanwhile, the UDP cases one at a time
                run_case(c)
            for f in futures:
                f.result()
        except KeyboardInterrupt:  # the cases done so far are reported; the rest are "not run"
            print("attack: interrupted; the cases not run are left out", file=sys.stderr)
            pool.shutdown(wait=False, cancel_futures=True)
            cases = [c for c in cases if c.outcome]
        else:
            pool.shutdown()
    finally:
        if server is not None:
            server.stop()
        for p in base.rglob("*"):
            if p.is_dir() and not p.is_symlink():
                os.chmod(p, 0o755)
        shutil.rmtree(base, ignore_errors=True)
    return report(cases, time.monotonic() - start, args.verbose)


def report(cases: list[Case], seconds: float, verbose: bool) -> int:
    by_item: dict[int, Counter] = defaultdict(Counter)
    wrong: list[Case] = []
    for c in cases:
        by_item[c.item][c.outcome] += 1
        if c.outcome in BAD or c.outcome not in c.expect:
            wrong.append(c)
            by_item[c.item]["unexpected"] += 1
    cols = (*OUTCOMES, "unexpected")
    print(f"\n{'item':<5}{'what':<64}{'cases':>6}" + "".join(f"{c[:9]:>10}" for c in cols))
    total: Counter = Counter()
    for item in sorted(by_item):
        row = by_item[item]
        n = sum(row[o] for o in OUTCOMES)
        total.update(row)
        print(f"{item:<5}{ITEMS[item][:63]:<64}{n:>6}" + "".join(f"{row[c]:>10}" for c in cols))
    n = sum(total[o] for o in OUTCOMES)
    print(f"{'all':<5}{'':<64}{n:>6}" + "".join(f"{total[c]:>10}" for c in cols))
    print(f"\n{n} cases in {seconds:.0f} s: {total['crash']} crashes, {total['hang']} hangs, "
          f"{total['traceback']} tracebacks, {total['violated']} violated checks (growth, loops, replaced files, "
          f"lies believed), {total['unnamed']} refusals not naming the input, {len(wrong)} not as expected")
    for c in cases if verbose else wrong:
        mark = "!!" if c in wrong else "  "
        print(f"{mark} [{c.item}] {c.name}: {c.outcome} (expected {'/'.join(c.expect)}; {c.seconds:.1f} s) "
              f"{c.detail[:300]}")
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main())

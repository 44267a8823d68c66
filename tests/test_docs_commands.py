"""Every `qlkb ...` command of the docs' ```sh blocks runs, at a tiny budget, so the docs stay true.

The commands are taken from the ```sh blocks of README.md and docs/*.md (lines joined at a
trailing backslash, comments dropped, `.venv/bin/qlkb` read as `qlkb`) and run in order, per
page, with qlkb's own click command in this process (no new Python or SWI-Prolog per command),
in a temporary folder that links to the repository's read-only inputs (kbs/, suites/, tests/,
examples/). What changes, and why:

* budgets: `train --episodes N` runs N/500 episodes (checkpoints alike); `evaluate` runs 1
  scenario of the first obstacle count (`--scenarios 1`), one scenario file of a folder, in at most
  10 simulated seconds, in one process (`--workers 1`); `simulate --animate` 1 simulated second;
* outputs into the repository (kbs/, docs/, suites/, out/) or absolute paths (/tmp/...) are
  written to the temporary folder instead, so the shipped KBs and the docs' results are never
  touched; relative names (`my_kb.pl`, read by the next command) stay as they are;
* inputs the page names without making them: `s.json` is written by `qlkb scenario` (as
  docs/cli.md says), `m.json` is the mission example of docs/scenarios.md.

Not run, with the reason in :data:`SKIPPED`: `qlkb repl` (it replaces the process with an
interactive SWI-Prolog; tests/test_prolog_and_cli.py drives it), `qlkb serve` (it runs until
stopped) and `simulate --remote` (it needs that server; tests/test_remote.py runs the pair on
loopback), and `make` targets (not qlkb commands; `make demo` is the simulate command of
docs/results.md). A page whose ```sh blocks name a command not covered here fails the test.
"""

from __future__ import annotations

import json
import os
import re
import shlex
from pathlib import Path

import pytest
from click.testing import CliRunner

from qlkb.cli import main

from .conftest import ROOT

PAGES = ["README.md", *sorted(str(p.relative_to(ROOT)) for p in (ROOT / "docs").glob("*.md"))]
LINKED = ("kbs", "suites", "tests", "examples")          # read-only inputs, linked into the folder
PROTECTED = ("kbs", "docs", "suites", "tests", "examples", "out", "prolog", "qlkb")
OUTPUTS = ("--out", "--plot", "--timeline", "--records", "--qtable", "--out-dir")
SKIPPED = {
    "repl": "replaces the process with an interactive SWI-Prolog (tests/test_prolog_and_cli.py drives it)",
    "serve": "a server that runs until stopped (tests/test_remote.py runs it with simulate --remote)",
    "--remote": "needs a running qlkb serve (tests/test_remote.py runs the pair on loopback)",
}
BUDGET_DIVISOR = 500         # train: N episodes run as N / 500
EVALUATE_MAX_TIME = "10"     # evaluate: simulated seconds per episode
ANIMATE_MAX_TIME = "1"       # simulate --animate: simulated seconds (10 frames; test_figure_formats tests the rest)


def sh_commands(page: str) -> list[list[str]]:
    """The `qlkb` commands of a page's ```sh blocks, as argument lists (without `qlkb`)."""
    text = (ROOT / page).read_text(encoding="utf-8")
    commands = []
    for block in re.findall(r"^```sh\n(.*?)^```", text, re.S | re.M):
        for line in block.replace("\\\n", " ").splitlines():
            words = shlex.split(line, comments=True)
            if words and words[-1] == "&":
                words = words[:-1]
            if ">" in words:  # a shell redirection of the output: the command is what comes before it
                words = words[:words.index(">")]
            if words and Path(words[0]).name == "qlkb":
                commands.append(words[1:])
    return commands


def _value(args: list[str], option: str) -> str | None:
    return args[args.index(option) + 1] if option in args[:-1] else None


def _set(args: list[str], option: str, value: str) -> list[str]:
    if option in args[:-1]:
        i = args.index(option)
        return [*args[:i + 1], value, *args[i + 2:]]
    return [*args, option, value]


def skip_reason(args: list[str]) -> str | None:
    for key, reason in SKIPPED.items():
        if key in args:
            return reason
    return None


def tiny(args: list[str], index: int) -> list[str]:
    """The command at a tiny budget, with its outputs kept out of the repository."""
    args = list(args)
    command = args[0]
    for option in OUTPUTS:
        value = _value(args, option)
        if value is not None and (os.path.isabs(value) or Path(value).parts[0] in PROTECTED):
            args = _set(args, option, f"redirected_{index}/{Path(value).name}")
    if command == "train":
        episodes = int(_value(args, "--episodes") or 500_000)
        args = _set(args, "--episodes", str(max(episodes // BUDGET_DIVISOR, 10)))
        stops = _value(args, "--checkpoints")
        if stops:
            args = _set(args, "--checkpoints", ",".join(str(int(c) // BUDGET_DIVISOR) for c in stops.split(",")))
        args.append("--quiet")
    if command == "evaluate":
        files = _value(args, "--scenario-files")
        if files is not None:
            first = sorted((ROOT / files).glob("*.json"))[0] if (ROOT / files).is_dir() else None
            if first is not None:
                args = _set(args, "--scenario-files", f"{files.rstrip('/')}/{first.name}")
        else:
            counts = _value(args, "--obstacles") or "3-9"
            args = _set(args, "--obstacles", re.split(r"[-,]", counts)[0])
            args = _set(args, "--scenarios", "1")
        if "--workers" in args:
            args = _set(args, "--workers", "1")
        args = _set(args, "--max-time", EVALUATE_MAX_TIME)
        args.append("--quiet")
    if command == "simulate" and "--animate" in args:  # a frame a tick: the drawing is the cost
        args = _set(args, "--max-time", ANIMATE_MAX_TIME)
    return args


def _mission_example() -> str:
    """The mission file example of docs/scenarios.md (the ```json block with a top-level escape_kb)."""
    text = (ROOT / "docs" / "scenarios.md").read_text(encoding="utf-8")
    return next(b for b in re.findall(r"^```json\n(.*?)^```", text, re.S | re.M) if '"escape_kb"' in b)


@pytest.fixture
def docs_folder(tmp_path, monkeypatch):
    for name in LINKED:
        (tmp_path / name).symlink_to(ROOT / name, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    assert CliRunner().invoke(main, ["scenario", "--obstacles", "8", "--dynamic", "4", "--seed", "28",
                                     "--out", "s.json"]).exit_code == 0
    (tmp_path / "m.json").write_text(_mission_example(), encoding="utf-8")
    json.loads((tmp_path / "m.json").read_text())
    return tmp_path


def test_the_docs_have_commands_to_check():
    every = [c for page in PAGES for c in sh_commands(page)]
    assert len(every) >= 30
    assert {c[0] for c in every} >= {"train", "simulate", "evaluate", "diff", "lint", "show", "serve"}


def test_a_tiny_budget_keeps_the_command_and_its_outputs_out_of_the_repository():
    args = tiny(["evaluate", "--kbs", "kbs/goto_ball_*.pl", "--scenarios", "500", "--obstacles", "3-9",
                 "--out", "docs/results/evaluation.json", "--plot", "/tmp/f6.png", "--workers", "2"], 4)
    assert args == ["evaluate", "--kbs", "kbs/goto_ball_*.pl", "--scenarios", "1", "--obstacles", "3",
                    "--out", "redirected_4/evaluation.json", "--plot", "redirected_4/f6.png", "--workers", "1",
                    "--max-time", EVALUATE_MAX_TIME, "--quiet"]
    assert tiny(["train", "--episodes", "500000", "--checkpoints", "10000,250000", "--out", "kbs/x_{episodes}.pl"],
                0) == ["train", "--episodes", "1000", "--checkpoints", "20,500", "--out", "redirected_0/x_{episodes}.pl",
                       "--quiet"]
    assert tiny(["train", "--out", "my_kb.pl"], 0) == ["train", "--out", "my_kb.pl", "--episodes", "1000", "--quiet"]


FIGURES = ("--plot", "--timeline")
_RAN: set[tuple[str, ...]] = set()        # tiny commands run already (the same command on two pages runs once)
_DRAWN: set[tuple[str, str]] = set()      # (command, figure option) drawn once already


def _key(command: list[str]) -> tuple[str, ...]:
    """The command with its output names blanked: two pages' copies of one command are one key."""
    out = list(command)
    for k, word in enumerate(out[:-1]):
        if word in OUTPUTS:
            out[k + 1] = "*"
    return tuple(out)


def _fewer_figures(command: list[str]) -> list[str]:
    """The command without the figure options of a kind already drawn (each figure is drawn once:
    drawing is the costly part, and tests/test_figures.py tests the figures themselves)."""
    out = list(command)
    for option in FIGURES:
        if option in out[:-1]:
            if (out[0], option) in _DRAWN:
                i = out.index(option)
                del out[i:i + 2]
            else:
                _DRAWN.add((out[0], option))
    return out


@pytest.mark.parametrize("page", [p for p in PAGES if sh_commands(p)])
def test_the_commands_of_the_page_run(page, docs_folder):
    shipped = {p: p.read_bytes() for p in (ROOT / "kbs").rglob("*") if p.is_file()}  # kbs/abstractions/ too
    ran = 0
    for i, args in enumerate(sh_commands(page)):
        if skip_reason(args):
            continue
        command = tiny(args, i)
        if _key(command) in _RAN:
            ran += 1
            continue
        _RAN.add(_key(command))
        command = _fewer_figures(command)
        result = CliRunner().invoke(main, command)
        expected = 1 if args[0] == "diff" else 0  # diff exits 1 when the KBs differ, as cli.md says
        assert result.exit_code == expected, f"{page}: qlkb {shlex.join(args)}\n(ran as qlkb {shlex.join(command)})\n" \
                                             f"{result.output}{result.exception!r}"
        for option in OUTPUTS:
            value = _value(command, option)
            if value and option != "--out-dir" and "{episodes}" not in value:
                assert Path(value).exists(), f"{page}: qlkb {shlex.join(command)} did not write {value}"
        ran += 1
    assert ran or all(skip_reason(a) for a in sh_commands(page))
    assert {p: p.read_bytes() for p in (ROOT / "kbs").rglob("*") if p.is_file()} == shipped


def _bodies_blocks() -> list[str]:
    text = (ROOT / "docs" / "bodies.md").read_text(encoding="utf-8")
    return re.findall(r"^```python\n(.*?)^```", text, re.S | re.M)


def test_the_humanoid_example_of_bodies_md_runs(docs_folder, capsys):
    """bodies.md's humanoid ```python block runs as it is (in the temporary folder)."""
    block = next(b for b in _bodies_blocks() if "HumanoidBody" in b)
    exec(compile(block, "docs/bodies.md", "exec"), {"__name__": "docs_example"})
    outcome, ticks, heading, speed = capsys.readouterr().out.split()
    assert (outcome, int(ticks)) == ("success", 110) and 0 <= float(speed) <= 0.2


def test_the_irsim_example_of_bodies_md_calls_what_exists():
    """bodies.md's IR-SIM ```python block: its imports resolve and every call binds to the function's
    signature. (Running it costs 2.5 s, mostly IR-SIM and the figure; its episode is the one the
    IR-SIM command of the page runs, above, and tests/test_irsim.py checks.)"""
    import ast
    import importlib
    import inspect

    block = next(b for b in _bodies_blocks() if "run_irsim_episode" in b)
    tree = ast.parse(block)
    names = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            for alias in node.names:
                names[alias.asname or alias.name] = getattr(importlib.import_module(node.module), alias.name)
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id in names]
    assert {c.func.id for c in calls} == {"KBAgent", "engine", "plot_field", "run_irsim_episode", "Params", "SimParams"}
    for call in calls:
        signature = inspect.signature(names[call.func.id])
        signature.bind(*[None] * len(call.args), **{k.arg: None for k in call.keywords})


def test_the_time_comment_of_a_command_matches_the_time_its_output_prints():
    """A ```sh block ending in `# N s` followed by the block of its output ("... episodes in X s"):
    N is X rounded to the second (scripts/fill_results.py pastes both from one run)."""
    pairs = []
    for page in PAGES:
        text = (ROOT / page).read_text(encoding="utf-8")
        blocks = re.findall(r"^```(\w*)\n(.*?)^```", text, re.S | re.M)
        for k, (kind, command) in enumerate(blocks):
            said = re.search(r"#\s*(\d+(?:\.\d+)?) s\b", command) if kind == "sh" else None
            following = next((b for kind2, b in blocks[k + 1:] if kind2 in ("", "sh")), "")
            printed = re.search(r"^\d+ episodes in (\d+(?:\.\d+)?) s$", following, re.M)
            if said and printed:
                pairs.append((page, float(said.group(1)), float(printed.group(1))))
    assert len(pairs) >= 4
    for page, said, printed in pairs:
        assert abs(said - printed) <= 0.5, (page, said, printed)

"""Every file qlkb writes: atomic, never onto a device, FIFO or directory, never two outputs on one
file, no temporary files left behind, and a KB and its Q-table that can tell when they are out of step.

End to end through the CLI on tiny budgets, plus the writer itself (issue 9, items 16-18).
"""

import json
import os
import re
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from qlkb.cli import main

from .conftest import KBS, ROOT


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def train(out, *more, episodes=30):
    return run("train", "--quiet", "--episodes", episodes, "--out", out, *more)


def dead_pid() -> int:
    """The pid of a process that has ended (its number is free until the system reuses it)."""
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


# -- item 16: special files --------------------------------------------------------------------------

def test_train_out_onto_a_fifo_is_refused_and_the_fifo_stays(tmp_path):
    fifo = tmp_path / "pipe.pl"
    os.mkfifo(fifo)
    res = train(fifo)
    assert res.exit_code == 1, res.output
    assert f"{fifo}: is a FIFO; qlkb writes only regular files" in res.output
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert "trained" not in res.output  # refused before training
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe.pl"]


def test_train_out_onto_a_character_device_is_refused_and_the_device_stays(tmp_path):
    device = tmp_path / "null"
    try:
        os.mknod(device, stat.S_IFCHR | 0o666, os.makedev(1, 3))  # a private /dev/null
    except PermissionError:
        pytest.skip("making a device node needs root")
    res = train(device, "--qtable", tmp_path / "q.json")
    assert res.exit_code == 1, res.output
    assert "is a character device; qlkb writes only regular files" in res.output
    assert stat.S_ISCHR(os.lstat(device).st_mode)
    assert not (tmp_path / "q.json").exists()


def test_a_symlink_is_followed_the_link_stays_and_its_target_is_replaced(tmp_path):
    target = tmp_path / "real.pl"
    target.write_text("old\n")
    link = tmp_path / "link.pl"
    link.symlink_to(target.name)
    res = train(link)
    assert res.exit_code == 0, res.output
    assert link.is_symlink() and os.readlink(link) == "real.pl"
    assert "\nrule(" in target.read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.pl", "real.pl"]


def test_a_symlink_to_a_fifo_is_refused_naming_both(tmp_path):
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "kb.pl").symlink_to("fifo")
    res = train(tmp_path / "kb.pl")
    assert res.exit_code == 1
    assert "is a FIFO (the link points to" in res.output and "fifo" in res.output


def test_out_a_directory_names_the_path_not_a_temporary_file(tmp_path):
    folder = tmp_path / "kbs"
    folder.mkdir()
    res = train(folder)
    assert res.exit_code == 1, res.output
    assert f"Error: {folder}: is a directory" in res.output
    assert ".tmp" not in res.output
    assert list(folder.iterdir()) == []


def test_write_errors_name_the_target_never_the_temporary_file(tmp_path):
    from qlkb.knowledge.kbfile import write_atomically

    (tmp_path / "file").write_text("x")
    with pytest.raises(OSError) as info:
        write_atomically(tmp_path / "file" / "kb.pl", "text")  # a folder on the path is a file
    assert info.value.filename == str(tmp_path / "file" / "kb.pl")
    assert ".tmp" not in str(info.value)


def test_figures_are_refused_on_a_fifo_before_the_episode(tmp_path):
    os.mkfifo(tmp_path / "field.png")
    res = run("simulate", "--controller", "greedy", "--obstacles", 1, "--dynamic", 0, "--plot", tmp_path / "field.png")
    assert res.exit_code == 1 and "is a FIFO" in res.output, res.output
    assert "outcome" not in res.output


def test_records_onto_a_fifo_are_refused_and_the_fifo_stays(tmp_path):
    os.mkfifo(tmp_path / "r.jsonl")
    res = run("evaluate", "--kbs", KBS[0], "--controllers", "kb", "--baselines", "", "--scenarios", 2,
              "--obstacles", 3, "--records", tmp_path / "r.jsonl")
    assert res.exit_code == 1 and "r.jsonl: is a FIFO" in res.output, res.output
    assert stat.S_ISFIFO(os.stat(tmp_path / "r.jsonl").st_mode) and not (tmp_path / "r.jsonl.partial").exists()


def test_every_writer_in_the_package_goes_through_write_atomically():
    """No other way to write a file: write_text, write_bytes, savefig to a path, open(..., 'w').

    kbfile.py holds write_atomically itself; report.py's RecordWriter streams the per-scenario
    records under .partial names and renames them when the run is done (its targets are checked
    by output_target like every other: test_records_onto_a_fifo_are_refused_and_the_fifo_stays).
    bench/attack.py writes no output of qlkb's: only its hostile input files, in a fresh temporary
    folder of its own.
    """
    pattern = re.compile(r"\.write_text\(|\.write_bytes\(|open\([^)]*['\"][wax]b?['\"]|savefig\((?!buffer)")
    offenders = []
    for path in [*(ROOT / "qlkb").rglob("*.py"), *(ROOT / "bench").rglob("*.py")]:
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            streaming = path.name == "report.py" and '".partial", "w"' in line
            inputs = path.name == "attack.py"
            if pattern.search(line) and not line.lstrip().startswith("#") and path.name != "kbfile.py" and not streaming \
                    and not inputs:
                offenders.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()}")
    assert offenders == []


def test_figure_is_written_atomically_in_memory_first(tmp_path, monkeypatch):
    import qlkb.experiments.figures as figures

    written = []
    monkeypatch.setattr(figures, "write_atomically", lambda path, data: written.append((path, data)) or Path(path))
    fig = figures._new_figure(1, 1)
    figures._save(fig, tmp_path / "f.png")
    assert written and written[0][1][:8] == b"\x89PNG\r\n\x1a\n"
    assert not (tmp_path / "f.png").exists()


# -- item 17: two outputs on one file ------------------------------------------------------------------

@pytest.mark.parametrize("extra, message", [
    (["--qtable", "{dir}/kb.pl"], "--qtable (30 episodes) {dir}/kb.pl is the same file as --out (30 episodes)"),
    (["--qtable", "{dir}/sub/../kb.pl"], "is the same file as --out"),
    (["--qtable", "{dir}/alias.pl"], "is the same file as --out"),
    (["--checkpoints", "10", "--qtable", "{dir}/q.json"], "--qtable (30 episodes) {dir}/q.json is the same file as "
                                                         "--qtable (10 episodes)"),
])
def test_train_refuses_two_outputs_on_one_file_before_training(tmp_path, extra, message):
    (tmp_path / "sub").mkdir()
    (tmp_path / "alias.pl").symlink_to("kb.pl")
    out = tmp_path / ("kb_{episodes}.pl" if "--checkpoints" in extra else "kb.pl")
    res = train(out, *[e.format(dir=tmp_path) for e in extra])
    assert res.exit_code == 2, res.output
    assert message.format(dir=tmp_path) in res.output
    assert "one would overwrite the other" in res.output and "trained" not in res.output
    assert not (tmp_path / "kb.pl").exists() and not (tmp_path / "q.json").exists()


def test_evaluate_refuses_out_equal_to_plot_or_to_a_kb(tmp_path):
    args = ["evaluate", "--controllers", "", "--baselines", "greedy", "--scenarios", 1, "--obstacles", 1]
    res = run(*args, "--out", tmp_path / "r.json", "--plot", tmp_path / "r.json")
    assert res.exit_code == 2 and "--plot" in res.output and "one would overwrite the other" in res.output
    kb = tmp_path / "kb.pl"
    kb.write_bytes(KBS[0].read_bytes())
    res = run("evaluate", "--kbs", kb, "--controllers", "kb", "--baselines", "", "--scenarios", 1, "--obstacles", 1,
              "--out", kb)
    assert res.exit_code == 2 and "is the input of --kbs" in res.output, res.output
    assert kb.read_bytes() == KBS[0].read_bytes()
    assert not (tmp_path / "r.json").exists()


def test_simulate_refuses_plot_equal_to_timeline_or_to_its_scenario(tmp_path):
    res = run("simulate", "--controller", "greedy", "--plot", tmp_path / "f.png", "--timeline", tmp_path / "f.png")
    assert res.exit_code == 2 and "--timeline" in res.output and "same file as --plot" in res.output
    assert run("scenario", "--obstacles", 1, "--dynamic", 0, "--out", tmp_path / "s.json").exit_code == 0
    before = (tmp_path / "s.json").read_bytes()
    res = run("simulate", "--controller", "greedy", "--scenario", tmp_path / "s.json", "--plot", tmp_path / "s.json")
    assert res.exit_code == 2 and "is the input of --scenario" in res.output
    assert (tmp_path / "s.json").read_bytes() == before


# -- item 18: temporary files and the KB / Q-table pair -----------------------------------------------

def test_stale_temporary_files_of_our_naming_are_removed_by_the_next_write(tmp_path):
    from qlkb.knowledge.kbfile import STALE_TEMP_SECONDS

    gone = dead_pid()
    old = time.time() - STALE_TEMP_SECONDS - 60
    files = {
        f".kb.pl.{gone}.abcd_123.tmp": True,          # our naming, its writer is dead
        ".kb.pl.k2j4h5g6.tmp": True,                  # older qlkb's naming (no pid), and old
        f".kb.pl.{os.getpid()}.zzzzzzzz.tmp": False,  # a live writer's, fresh
        ".kb.pl.fresh123.tmp": False,                 # older naming but fresh: maybe being written
        f".kb.pl.{gone}.abcd_123.tmp.keep": False,    # not our suffix
        f".other.pl.{gone}.abcd_123.tmp": False,      # another file's
        f"kb.pl.{gone}.abcd_123.tmp": False,          # not hidden: not ours
    }
    for name in files:
        (tmp_path / name).write_text("partial")
    os.utime(tmp_path / ".kb.pl.k2j4h5g6.tmp", (old, old))
    res = train(tmp_path / "kb.pl")
    assert res.exit_code == 0, res.output
    left = {p.name for p in tmp_path.iterdir()}
    assert left == {"kb.pl", *(name for name, stale in files.items() if not stale)}


def test_stale_cleanup_leaves_folders_and_links_alone(tmp_path):
    from qlkb.knowledge.kbfile import remove_stale_temps

    gone = dead_pid()
    (tmp_path / f".kb.pl.{gone}.abcdefgh.tmp").mkdir()
    (tmp_path / f".kb.pl.{gone}.hgfedcba.tmp").symlink_to("elsewhere")
    assert remove_stale_temps(tmp_path / "kb.pl") == []
    assert len(list(tmp_path.iterdir())) == 2


def test_a_write_killed_in_its_window_leaves_only_a_temporary_file_that_the_next_write_removes(tmp_path):
    """SIGKILL between writing the temporary file and the rename: the target is untouched."""
    (tmp_path / "kb.pl").write_text("the old KB\n")
    code = ("import os, qlkb.knowledge.kbfile as k\n"
            "os.replace = lambda *a: os.kill(os.getpid(), 9)\n"
            f"k.write_atomically({str(tmp_path / 'kb.pl')!r}, 'new')\n")
    killed = subprocess.run([sys.executable, "-c", code], cwd=ROOT, timeout=60)
    assert killed.returncode == -9
    temps = [p.name for p in tmp_path.iterdir() if p.name != "kb.pl"]
    assert len(temps) == 1 and re.fullmatch(r"\.kb\.pl\.\d+\.[a-z0-9_]{8}\.tmp", temps[0]), temps
    assert (tmp_path / "kb.pl").read_text() == "the old KB\n"
    assert train(tmp_path / "kb.pl").exit_code == 0
    assert [p.name for p in tmp_path.iterdir()] == ["kb.pl"]


def test_the_qtable_records_the_digest_of_its_kb(tmp_path):
    import hashlib

    res = train(tmp_path / "kb_{episodes}.pl", "--checkpoints", 10, "--qtable", tmp_path / "kb_{episodes}.qtable.json")
    assert res.exit_code == 0, res.output
    for n in (10, 30):
        doc = json.loads((tmp_path / f"kb_{n}.qtable.json").read_text())
        assert doc["kb_sha256"] == hashlib.sha256((tmp_path / f"kb_{n}.pl").read_bytes()).hexdigest()


def test_a_kb_and_qtable_out_of_step_are_refused_by_the_qtable_baseline_and_lint_warns(tmp_path):
    kb, q = tmp_path / "kb.pl", tmp_path / "kb.qtable.json"
    assert train(kb, "--qtable", q).exit_code == 0
    res = run("simulate", "--kb", kb, "--controller", "qtable", "--obstacles", 1, "--dynamic", 0)
    assert res.exit_code == 0, res.output
    assert train(kb, "--seed", 2, episodes=40).exit_code == 0  # a new KB; the old Q-table stays beside it
    res = run("simulate", "--kb", kb, "--controller", "qtable", "--obstacles", 1, "--dynamic", 0)
    assert res.exit_code == 1
    assert f"{q} was written with another KB than {kb}" in res.output and "out of step" in res.output
    res = run("evaluate", "--kbs", kb, "--controllers", "qtable", "--baselines", "", "--scenarios", 1,
              "--obstacles", 1)
    assert res.exit_code == 1 and "out of step" in res.output
    res = run("lint", kb)
    assert res.exit_code == 0 and f"warning: {q} was written with another KB" in res.stderr


def test_shipped_qtables_match_their_kbs():
    from qlkb.knowledge.qtable import pair_problem

    for kb in sorted((ROOT / "kbs").glob("*.pl")):
        qtable = kb.with_suffix(".qtable.json")
        assert "kb_sha256" in json.loads(qtable.read_text())
        assert pair_problem(kb, qtable) is None

"""bench/record_ticks.py and bench/replay_ticks.pl: a lockstep run of the cognitive level recorded in
the process and replayed in plain swipl, with the same commands (a hash of them), and the
replayer treats its file as data."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _replay(path: Path, repeats: int = 2) -> subprocess.CompletedProcess:
    return subprocess.run(["swipl", str(ROOT / "bench" / "replay_ticks.pl"), str(path), str(repeats)],
                          capture_output=True, text=True, timeout=120)


def _record(tmp_path: Path, agents: int, scenarios: int, obstacles: int) -> Path:
    ticks = tmp_path / "ticks.txt"
    rec = subprocess.run([sys.executable, str(ROOT / "bench" / "record_ticks.py"), "--agents", str(agents),
                          "--scenarios", str(scenarios), "--obstacles", str(obstacles), "--out", str(ticks)],
                         capture_output=True, text=True, timeout=300)
    assert rec.returncode == 0, rec.stderr
    return ticks


def test_a_recorded_run_replays_with_the_same_commands_each_time_and_a_changed_input_changes_the_hash(tmp_path):
    ticks = _record(tmp_path, 6, 12, 5)
    text = ticks.read_text()
    assert text.startswith("kb(goto_ball_500000,") and text.count("start_mission(") == 12
    assert not list(tmp_path.glob("*.part"))
    out = _replay(ticks)
    assert out.returncode == 0, out.stderr
    ticks_line = re.search(r"([\d,]+) agent-ticks in ([\d,]+) calls", out.stdout)
    assert ticks_line and int(ticks_line.group(1).replace(",", "")) > 12
    hashes = re.findall(r"commands hash (\w+)", out.stdout)
    assert len(hashes) == 2 and hashes[0] == hashes[1]
    # another robot position in one situation: another command somewhere, so another hash
    changed = tmp_path / "changed.txt"
    changed.write_text(re.sub(r"robot\((\d+)\.(\d)", lambda m: f"robot({int(m.group(1)) + 1}.{m.group(2)}", text,
                              count=40))
    other = _replay(changed, 1)
    assert other.returncode == 0, other.stderr
    assert re.findall(r"commands hash (\w+)", other.stdout)[0] != hashes[0]


def test_the_replayer_runs_nothing_from_its_file_and_names_the_line_it_refuses(tmp_path):
    marker = tmp_path / "ran"
    bad = tmp_path / "bad.txt"
    bad.write_text("cognitive:end_mission(a).\n"
                   f"shell('touch {marker}').\n")
    out = _replay(bad, 1)
    assert out.returncode == 1
    assert f"{bad}:2: not a recorded call" in out.stderr
    assert not marker.exists()
    broken = tmp_path / "broken.txt"
    broken.write_text("cognitive:end_mission(a).\ncognitive:end_mission(\n")
    out = _replay(broken, 1)
    assert out.returncode == 1 and "Traceback" not in out.stderr
    assert str(broken) in out.stderr


def _can_count_instructions() -> bool:
    import shutil
    return all(shutil.which(t) for t in ("valgrind", "cc")) and Path("/usr/include/valgrind/callgrind.h").exists()


@pytest.mark.skipif(not _can_count_instructions(), reason="needs valgrind and a C compiler")
def test_the_instruction_count_covers_the_ticks_only_and_gives_the_replays_hash(tmp_path):
    ticks = _record(tmp_path, 3, 3, 3)
    plain = _replay(ticks, 1)
    hash_ = re.findall(r"commands hash (\w+)", plain.stdout)[0]
    n = int(re.search(r"([\d,]+) agent-ticks in", plain.stdout).group(1).replace(",", ""))
    out = subprocess.run([str(ROOT / "bench" / "replay_instructions.sh"), str(ticks)],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    m = re.search(r"(\d+) agent-ticks, (\d+) instructions inside batch:tick_all/4, (\d+) an agent-tick; "
                  r"commands hash (\w+)", out.stdout)
    assert m, out.stdout
    assert int(m.group(1)) == n and m.group(4) == hash_
    # the reading of the file and the mission starts are not counted: a tick is thousands of
    # instructions, the whole replay hundreds of millions
    assert 1_000 < int(m.group(3)) < 10_000_000
    assert int(m.group(2)) < 100_000_000
    # --without leaves the calls of a predicate (and what they call) out of the count, and says so;
    # the same decisions: the same hash
    out = subprocess.run([str(ROOT / "bench" / "replay_instructions.sh"), "--without",
                          "cognitive:watch_efficiency/2,cognitive:instinct/5", str(ticks)],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    w = re.search(r"(\d+) instructions inside batch:tick_all/4 without cognitive:watch_efficiency/2,"
                  r"cognitive:instinct/5, (\d+) an agent-tick; commands hash (\w+)", out.stdout)
    assert w, out.stdout
    assert w.group(3) == hash_
    assert 0 < int(w.group(1)) < int(m.group(2)) * 0.95
    bad = subprocess.run([str(ROOT / "bench" / "replay_instructions.sh"), "--without", "cognitive:nope/3",
                          str(ticks)], capture_output=True, text=True, timeout=600)
    assert bad.returncode == 2 and "--without cognitive:nope/3: not a defined" in bad.stderr
    # a predicate compiled inline where it is called is never reached through its wrapper: refused,
    # not counted as costing nothing
    inline = subprocess.run([str(ROOT / "bench" / "replay_instructions.sh"), "--without",
                             "cognitive:update_counters/3", str(ticks)], capture_output=True, text=True, timeout=600)
    assert inline.returncode == 2 and "--without cognitive:update_counters/3: never called" in inline.stderr


def test_the_instruction_count_refuses_a_missing_file_with_a_message(tmp_path):
    out = subprocess.run([str(ROOT / "bench" / "replay_instructions.sh"), str(tmp_path / "none.txt")],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "cannot read" in out.stderr and "Traceback" not in out.stderr

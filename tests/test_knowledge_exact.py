"""Exact text and numbers of the knowledge layer: rules and CFs from a hand-made Q-table, the KB
file's bytes, the Q-table JSON and the policy table.

Written to kill the mutants `make mutate` found alive (docs/testing.md). The training result is
built by hand, so every certainty factor, note and line can be worked out from it.
"""

import errno
import json
import os
import stat
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from qlkb import __version__
from qlkb.knowledge.kbfile import (
    FORMAT_VERSION,
    kb_text,
    prolog_atom,
    prolog_value,
    reproduce_command,
    rule_text,
    write_atomically,
    write_kb,
)
from qlkb.knowledge.qtable import qtable_json, write_qtable
from qlkb.knowledge.report import convergence_table, policy_table, rules_listing
from qlkb.knowledge.rules import Rule, normalise_reward, policy_of, rules_from_training
from qlkb.learning.qlearning import TrainingResult
from qlkb.params import Params


def _result(task="goto_ball", safe_moves=10, safe_reward_sum=2.0, **params):
    """A training result: state 1 greedy east (tried 4 times, rewards summing to 6), state 2
    greedy south never tried, state 3 never visited, the rest greedy north tried once (reward -4)."""
    q = np.zeros((16, 8))
    visits = np.zeros((16, 8), dtype=np.int64)
    reward_sum = np.zeros((16, 8))
    q[0, 2] = 1.5
    visits[0, 2], reward_sum[0, 2] = 4, 6.0
    visits[0, 0], reward_sum[0, 0] = 2, -8.0
    q[1, 4] = 0.25
    visits[1, 1] = 3
    for s in range(3, 16):
        q[s, 0] = -0.5
        q[s, 1:] = -1.0
        visits[s, 0], reward_sum[s, 0] = 1, -4.0
    return TrainingResult(
        params=Params(task=task, episodes=1234, seed=5, **params), episodes=1234, q=q, visits=visits,
        reward_sum=reward_sum, safe_moves=safe_moves, safe_reward_sum=safe_reward_sum, victories=7,
        collisions=3, timeouts=2, not_safe_moves=40, seconds=1.0,
    )


def test_normalise_reward_maps_minus_4_to_4_onto_0_to_1_and_clips():
    assert [normalise_reward(r) for r in (-4.0, -2.0, 0.0, 1.0, 4.0)] == [0.0, 0.25, 0.5, 0.625, 1.0]
    assert normalise_reward(-5.0) == 0.0 and normalise_reward(9.0) == 1.0
    assert isinstance(normalise_reward(1), float)


def test_rules_from_training_of_a_hand_made_q_table():
    rules = rules_from_training(_result())
    assert [r.id for r in rules] == [f"rule_{k}" for k in range(1, 20)]
    r1, r2, r3, r4 = rules[:4]
    assert (r1.zone, r1.target, r1.obstacle, r1.action, r1.cf) == ("not_safe", "r1", "r1", "east", 0.6875)
    assert r1.note.startswith("state 1: visited 6 times, east 4 times with mean reward 1.5000\n  Q: north 0.000000, ")
    assert "east 1.500000" in r1.note
    assert (r2.action, r2.cf, r2.target, r2.obstacle) == ("south", 0.0, "r1", "r2")
    assert r2.note.startswith("state 2: visited 3 times, but south was never tried there: CF 0")
    assert (r3.action, r3.cf) == ("north", 0.0)
    assert r3.note.startswith("state 3: never visited in training: the action is the tie-break default (north), CF 0")
    assert (r4.action, r4.cf, r4.target, r4.obstacle) == ("north", 0.0, "r1", "r4")
    assert rules[15].target == "r4" and rules[15].obstacle == "r4" and rules[4].target == "r2"
    assert [r.state for r in rules] == list(range(1, 17)) + [None] * 3


def test_rules_17_to_19():
    rules = rules_from_training(_result())
    r17, r18, r19 = rules[16:]
    assert (r17.zone, r17.action, r17.cf) == ("safe", None, 0.525)  # mean 0.2 -> (0.2 + 4) / 8
    assert r17.note == "safe zone: 10 moves towards the target, mean reward 0.2000"
    assert (r18.zone, r18.action, r18.cf) == ("victory", "success", 1.0)
    assert (r19.zone, r19.action, r19.cf) == ("collision", "stop", 1.0)
    none = rules_from_training(_result(safe_moves=0, safe_reward_sum=0.0))[16]
    assert (none.action, none.cf, none.note) == (None, 0.0, "safe zone: no safe-zone move in training, CF 0")
    esc = rules_from_training(_result(task="escape"))[16]
    assert (esc.zone, esc.action, esc.cf) == ("safe", "success", 1.0)


def test_rule_state_and_policy_of():
    rules = rules_from_training(_result())
    assert policy_of(rules).tolist() == [2, 4, 0] + [0] * 13
    assert Rule("x", "not_safe", "west", 0.5, target="r3", obstacle="r2").state == 10
    assert Rule("x", "not_safe", "west", 0.5, target="r3").state is None
    assert Rule("x", "not_safe", "west", 0.5, obstacle="r3").state is None
    assert policy_of([Rule("x", "not_safe", "success", 1.0, target="r1", obstacle="r1")]).tolist() == [-1] * 16


def test_rule_text_of_each_kind_of_rule():
    assert rule_text(Rule("rule_10", "not_safe", "west", 0.5, target="r3", obstacle="r2")) == (
        "rule(rule_10, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],\n"
        "     robot(action, west), 0.5000).\n")
    assert rule_text(Rule("rule_17", "safe", None, 0.52345)) == (
        "rule(rule_17, [robot(zone, safe), target(direction, X)],\n     robot(action, X), 0.5234).\n")
    assert rule_text(Rule("rule_18", "victory", "success", 1.0)) == (
        "rule(rule_18, [robot(zone, victory)],\n     robot(action, success), 1.0000).\n")


def test_prolog_atoms_and_values():
    assert prolog_atom("goto_ball") == "goto_ball" and prolog_atom("aB9_") == "aB9_"
    assert prolog_atom("1/n") == "'1/n'" and prolog_atom("Ab") == "'Ab'" and prolog_atom("a b") == "'a b'"
    assert prolog_atom("it's\\\n") == "'it\\'s\\\\\\n'"
    assert prolog_atom("ab\n") == "'ab\\n'"
    assert [prolog_value(v) for v in (True, False, 3, 0.5, 1e20, 2.0, "carry")] == [
        "true", "false", "3", "0.5", "1e+20", "2.0", "carry"]
    assert prolog_value(float(10**16)) == "1e+16"


def test_reproduce_command_names_only_what_differs_from_the_defaults():
    assert reproduce_command(Params()) == "qlkb train --episodes 500000 --seed 1"
    assert reproduce_command(Params(episodes=20, seed=3, gamma=0.5, exit_update="end")) == (
        "qlkb train --episodes 20 --seed 3 --gamma 0.5 --exit-update end")


def test_kb_text_header_meta_and_rules():
    text = kb_text(_result(gamma=0.8))
    lines = text.splitlines()
    assert lines[0] == "% qlkb knowledge base: task goto_ball, 1234 episodes, seed 5"
    assert lines[1] == f"% Written by qlkb {__version__}; made again, byte for byte, by:"
    assert lines[2] == "%     qlkb train --episodes 1234 --seed 5 --gamma 0.8 --out FILE"
    assert lines[3] == "%"
    assert "%   gamma            0.8         discount factor of eq. 4, in [0, 1]" in lines
    assert "% Training: 7 victories, 3 collisions, 2 timeouts;" in lines
    assert "% 40 not-safe moves (learned), 10 safe moves." in lines
    meta = [ln for ln in lines if ln.startswith("kb_meta(")]
    assert FORMAT_VERSION == 1
    assert meta[:3] == ["kb_meta(format, 1).", "kb_meta(goal, goto_ball).", "kb_meta(field_length, 6.05)."]
    assert "kb_meta(learning_rate, '1/n')." in meta and "kb_meta(gamma, 0.8)." in meta
    assert meta[-4:] == [f"kb_meta(qlkb_version, {prolog_atom(__version__)}).", "kb_meta(training_victories, 7).",
                         "kb_meta(training_collisions, 3).", "kb_meta(training_timeouts, 2)."]
    assert text.count("\nrule(") == 19
    assert "\n% state 1: visited 6 times, east 4 times with mean reward 1.5000\n" in text
    assert "%   Q: north 0.000000" in text  # note lines are commented, trailing blanks stripped
    assert all(ln == ln.rstrip() for ln in lines)
    assert text.endswith("robot(action, stop), 1.0000).\n")


def test_write_kb_and_qtable_write_exactly_their_text(tmp_path):
    r = _result()
    kb = write_kb(tmp_path / "sub" / "deeper" / "k.pl", r)
    assert kb.read_text() == kb_text(r)
    qt = write_qtable(tmp_path / "q.json", r)
    assert qt.read_text() == qtable_json(r)
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["deeper", "k.pl", "q.json", "sub"]
    # readable by everyone like any other file (a temporary file starts as 0600)
    assert stat.S_IMODE(kb.stat().st_mode) == 0o644 and stat.S_IMODE(qt.stat().st_mode) == 0o644


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "k.pl"
    target.write_text("old\n")
    with pytest.raises(UnicodeEncodeError):
        write_atomically(target, "rule(x).\ud800\n")  # a lone surrogate cannot be written as UTF-8
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["k.pl"]


def test_qtable_json_holds_every_count():
    r = _result()
    doc = json.loads(qtable_json(r))
    assert doc["format"] == 1 and doc["episodes"] == 1234 and doc["actions"][2] == "east"
    assert doc["q"][0][2] == 1.5 and doc["visits"][0][2] == 4 and doc["reward_sum"][0][0] == -8.0
    assert (doc["safe_moves"], doc["safe_reward_sum"]) == (10, 2.0)
    assert (doc["victories"], doc["collisions"], doc["timeouts"], doc["not_safe_moves"]) == (7, 3, 2, 40)
    assert doc["params"]["seed"] == 5 and doc["params"]["task"] == "goto_ball"
    assert qtable_json(r).endswith("}\n") and qtable_json(r) == qtable_json(r)


def test_qtable_json_layout_is_sorted_keys_indented_by_one():
    text = qtable_json(_result())
    assert text.startswith('{\n "actions": [\n  "north",\n  "northeast",\n')
    keys = list(json.loads(text, object_pairs_hook=lambda pairs: pairs))
    assert [k for k, _ in keys] == sorted(k for k, _ in keys)
    assert '\n "safe_moves": 10,\n' in text


def _kb(rules, **meta):
    return SimpleNamespace(name="k", meta={"goal": "goto_ball", "episodes": 9, "seed": 2, **meta}, rules=rules)


def test_policy_table_lists_states_then_zone_rules():
    rules = rules_from_training(_result())
    lines = policy_table(_kb(rules)).splitlines()
    assert lines[0] == "k: goal goto_ball, 9 episodes, seed 2"
    assert lines[1] == "state  target  obstacle  action          CF  rule"
    assert lines[2] == "-" * 50 and lines[19] == "-" * 50
    assert lines[3] == "    1  r1      r1        east        0.6875  rule_1"
    assert lines[18] == "   16  r4      r4        north       0.0000  rule_16"
    assert lines[20] == "zone safe                 target direction  0.5250  rule_17"
    assert lines[22] == "zone collision            stop              1.0000  rule_19"
    assert len(lines) == 23
    missing = policy_table(_kb(rules[1:])).splitlines()
    assert missing[3] == "    1  r1      r1        (no rule)"
    assert missing[4] == "    2  r1      r2        south       0.0000  rule_2"
    assert len(missing) == 23


def test_rules_listing_is_the_rule_facts_in_order():
    rules = rules_from_training(_result())
    listing = rules_listing(_kb(rules))
    assert listing == "".join(rule_text(r) for r in rules).rstrip("\n")
    assert listing.startswith("rule(rule_1, ") and listing.endswith("robot(action, stop), 1.0000).")


def test_cfs_are_rounded_to_4_places():
    # mean reward 1/3: CF (1/3 + 4) / 8 = 0.541666...
    r = _result(safe_moves=3, safe_reward_sum=1.0)
    r.reward_sum[0, 2] = 4 / 3
    rules = rules_from_training(r)
    assert rules[0].cf == 0.5417 and rules[16].cf == 0.5417


@pytest.mark.parametrize("mean,cf", [(1.5, 0.6875), (-4.0, 0.0), (4.0, 1.0)])
def test_cf_is_the_normalised_mean_reward_rounded_to_4_places(mean, cf):
    r = _result()
    r.reward_sum[0, 2] = mean * 4
    assert rules_from_training(r)[0].cf == cf


def test_convergence_table_rows():
    from qlkb.learning.convergence import CheckpointRow

    pol_a = (0, 1, 2, 3, 4, 5, 6, 7) * 2
    pol_b = (1, 1, 2, 3, 4, 5, 6, 7) * 2
    rows = [CheckpointRow("1/n", "carry", 1.0, 1, 100, pol_a, None, 0.5, 0.25, 0.25),
            CheckpointRow("1/n", "carry", 1.0, 2, 100, pol_b, 3, 0.98765, 0.0124, 0.0),
            CheckpointRow("1", "end", 0.5, 1, 200, pol_a, 0, 1.0, 0.0, 0.0)]
    lines = convergence_table(rows).splitlines()
    assert lines[0].startswith("| learning rate | exit update | ε | seed | episodes | changed states |")
    assert lines[1] == "|---|---|---|---|---:|---:|---:|---:|---:|---:|---|"
    assert len(lines) == 5
    assert lines[2] == ("| 1/n | carry | 1 | 1 | 100 |  | 2 | 50.00% | 25.00% | 25.00% | "
                        "N NE E SE S SW W NW N NE E SE S SW W NW |")
    assert lines[3] == ("| 1/n | carry | 1 | 2 | 100 | 3 | 2 | 98.77% | 1.24% | 0.00% | "
                        "NE NE E SE S SW W NW NE NE E SE S SW W NW |")
    assert lines[4].startswith("| 1 | end | 0.5 | 1 | 200 | 0 |  | 100.00% | 0.00% | 0.00% | N NE ")


# -- the atomic writer's clean-up of stale temporary files, and the KB / Q-table pair --------------

def _temp(folder, name, age, now):
    """A temporary file of our naming in ``folder``, last modified ``age`` seconds before ``now``."""
    path = folder / name
    path.write_text("partial")
    os.utime(path, (now - age, now - age))
    return path


def test_a_temporary_file_is_stale_only_when_older_than_stale_temp_seconds(tmp_path):
    from qlkb.knowledge.kbfile import STALE_TEMP_SECONDS, remove_stale_temps

    assert STALE_TEMP_SECONDS == 600.0
    now = 1_700_000_000.0
    live = os.getpid()  # a live writer: only age makes its file stale
    exactly = _temp(tmp_path, f".kb.pl.{live}.aaaaaaaa.tmp", 600.0, now)
    older = _temp(tmp_path, f".kb.pl.{live}.bbbbbbbb.tmp", 600.5, now)
    younger = _temp(tmp_path, f".kb.pl.{live}.cccccccc.tmp", 599.5, now)
    assert remove_stale_temps(tmp_path / "kb.pl", now=now) == [older]
    assert exactly.exists() and younger.exists() and not older.exists()


def test_a_temporary_file_of_another_live_process_is_kept_until_it_is_old(tmp_path):
    from qlkb.knowledge.kbfile import remove_stale_temps

    now = 1_700_000_000.0
    # a live writer that is not us: a child of this test (never the test runner's parent), which
    # blocks the signals a liveness check could send by mistake and reports those pending when
    # its stdin closes: asking whether it is alive (signal 0) must send it nothing
    code = ("import signal, sys\n"
            "signal.pthread_sigmask(signal.SIG_BLOCK, set(signal.Signals) - {signal.SIGKILL, signal.SIGSTOP})\n"
            "print('ready', flush=True)\n"
            "sys.stdin.read()\n"
            "print(sorted(s.name for s in signal.sigpending()), flush=True)\n")
    child = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline() == "ready\n"
        other = _temp(tmp_path, f".kb.pl.{child.pid}.aaaaaaaa.tmp", 10.0, now)
        assert remove_stale_temps(tmp_path / "kb.pl", now=now) == []
        assert other.exists()
        assert remove_stale_temps(tmp_path / "kb.pl", now=now + 600.0) == [other]
        out, _ = child.communicate(timeout=30)
        assert out == "[]\n"  # no signal reached it
    finally:
        child.kill()
        child.wait()


def test_a_temporary_file_naming_a_pid_too_large_for_the_system_is_treated_as_live(tmp_path):
    from qlkb.knowledge.kbfile import remove_stale_temps

    now = 1_700_000_000.0
    huge = _temp(tmp_path, ".kb.pl.123456789012345678901234567890.aaaaaaaa.tmp", 10.0, now)  # os.kill: OverflowError
    assert remove_stale_temps(tmp_path / "kb.pl", now=now) == []
    assert huge.exists()


def test_stale_cleanup_in_a_missing_folder_finds_nothing(tmp_path):
    from qlkb.knowledge.kbfile import remove_stale_temps

    assert remove_stale_temps(tmp_path / "no" / "such" / "kb.pl") == []


def test_stale_cleanup_skips_a_file_that_vanished_after_the_listing_and_goes_on(tmp_path, monkeypatch):
    from qlkb.knowledge import kbfile

    now = 1_700_000_000.0
    stale = _temp(tmp_path, ".kb.pl.bbbbbbbb.tmp", 700.0, now)
    monkeypatch.setattr(kbfile.os, "listdir", lambda folder: [".kb.pl.aaaaaaaa.tmp", stale.name])  # first one gone
    assert kbfile.remove_stale_temps(tmp_path / "kb.pl", now=now) == [stale]


def test_stale_cleanup_leaves_other_users_files_alone(tmp_path, monkeypatch):
    from qlkb.knowledge import kbfile

    now = 1_700_000_000.0
    old = _temp(tmp_path, ".kb.pl.bbbbbbbb.tmp", 700.0, now)
    real_uid = os.getuid()
    monkeypatch.setattr(kbfile.os, "getuid", lambda: real_uid + 1)  # the file is now someone else's
    assert kbfile.remove_stale_temps(tmp_path / "kb.pl", now=now) == []
    assert old.exists()


def test_stale_cleanup_goes_on_when_a_removal_fails(tmp_path, monkeypatch):
    from qlkb.knowledge import kbfile

    now = 1_700_000_000.0
    first = _temp(tmp_path, ".kb.pl.aaaaaaaa.tmp", 700.0, now)
    second = _temp(tmp_path, ".kb.pl.bbbbbbbb.tmp", 700.0, now)
    real_unlink = os.unlink

    def unlink(path):
        if Path(path) == first:
            raise PermissionError(errno.EACCES, "Permission denied", str(path))
        real_unlink(path)

    monkeypatch.setattr(kbfile.os, "unlink", unlink)
    assert kbfile.remove_stale_temps(tmp_path / "kb.pl", now=now) == [second]
    assert first.exists() and not second.exists()


def test_a_temporary_name_too_long_for_the_folder_is_an_error_naming_the_target(tmp_path):
    target = tmp_path / ("k" * 240)  # a legal name, but .NAME.PID.XXXXXXXX.tmp is over 255 bytes
    with pytest.raises(OSError) as info:
        write_atomically(target, "text")
    assert info.value.errno == errno.ENAMETOOLONG
    assert info.value.filename == str(target)
    assert info.value.strerror == os.strerror(errno.ENAMETOOLONG)
    assert list(tmp_path.iterdir()) == []


def test_a_failed_replace_is_an_error_naming_the_target_and_removes_the_temporary(tmp_path, monkeypatch):
    from qlkb.knowledge import kbfile

    target = tmp_path / "k.pl"
    target.write_text("old\n")

    def replace(src, dst):
        raise OSError(errno.EXDEV, "Invalid cross-device link", src)

    monkeypatch.setattr(kbfile.os, "replace", replace)
    with pytest.raises(OSError) as info:
        write_atomically(target, "new\n")
    assert (info.value.errno, info.value.strerror, info.value.filename) == \
        (errno.EXDEV, "Invalid cross-device link", str(target))
    assert [p.name for p in tmp_path.iterdir()] == ["k.pl"] and target.read_text() == "old\n"


def test_output_target_error_codes_name_the_kind_of_file(tmp_path):
    from qlkb.knowledge.kbfile import output_target

    assert output_target(tmp_path / "new.pl") == tmp_path / "new.pl"
    with pytest.raises(IsADirectoryError) as info:
        output_target(tmp_path)
    assert info.value.errno == errno.EISDIR and info.value.filename == str(tmp_path)
    assert info.value.strerror == "is a directory; qlkb writes only regular files"
    fifo = tmp_path / "f"
    os.mkfifo(fifo)
    link = tmp_path / "link"
    link.symlink_to(fifo)
    with pytest.raises(OSError) as info:
        output_target(link)
    assert info.value.errno == errno.EINVAL and info.value.filename == str(link)
    assert info.value.strerror == f"is a FIFO (the link points to {fifo}); qlkb writes only regular files"
    (tmp_path / "plain").write_text("x")
    with pytest.raises(NotADirectoryError) as info:
        output_target(tmp_path / "plain" / "kb.pl")
    assert info.value.strerror == "a folder on the path is a file"


def test_kb_digest_is_the_sha256_of_the_utf8_bytes():
    import hashlib

    from qlkb.knowledge.qtable import kb_digest

    text = "rule(1, [], robot(action, north), 0.5000).\n% é\n"
    assert kb_digest(text) == hashlib.sha256(text.encode("utf-8")).hexdigest()
    assert kb_digest(text.encode("utf-8")) == kb_digest(text)


def test_qtable_json_records_the_kb_digest_only_when_given_the_kb():
    from qlkb.knowledge.qtable import kb_digest

    r = _result()
    assert "kb_sha256" not in json.loads(qtable_json(r))
    assert json.loads(qtable_json(r, kb_text=""))["kb_sha256"] == kb_digest("")


def test_pair_problem_names_a_mismatch_and_passes_what_it_cannot_check(tmp_path):
    from qlkb.knowledge.qtable import kb_digest, pair_problem

    kb, q = tmp_path / "kb.pl", tmp_path / "q.json"
    kb.write_text("the KB\n")
    q.write_text(json.dumps({"kb_sha256": kb_digest("the KB\n")}))
    assert pair_problem(kb, q) is None
    q.write_text(json.dumps({"kb_sha256": kb_digest("another KB\n")}))
    assert pair_problem(kb, q) == (f"{q} was written with another KB than {kb} (its kb_sha256 does not match the "
                                   "KB's bytes): the pair is out of step; train them again together")
    assert pair_problem(tmp_path / "missing.pl", q) is None  # unreadable: the loaders name it
    for text in ("{not json", json.dumps([1, 2]), json.dumps({"q": []})):
        q.write_text(text)
        assert pair_problem(kb, q) is None


def test_stale_cleanup_goes_on_past_a_folder_of_our_naming(tmp_path, monkeypatch):
    from qlkb.knowledge import kbfile

    now = 1_700_000_000.0
    (tmp_path / ".kb.pl.aaaaaaaa.tmp").mkdir()
    stale = _temp(tmp_path, ".kb.pl.bbbbbbbb.tmp", 700.0, now)
    monkeypatch.setattr(kbfile.os, "listdir", lambda folder: [".kb.pl.aaaaaaaa.tmp", stale.name])  # folder first
    assert kbfile.remove_stale_temps(tmp_path / "kb.pl", now=now) == [stale]
    assert (tmp_path / ".kb.pl.aaaaaaaa.tmp").is_dir()


def test_a_failed_replace_whose_temporary_is_already_gone_still_names_the_target(tmp_path, monkeypatch):
    from qlkb.knowledge import kbfile

    target = tmp_path / "k.pl"

    def replace(src, dst):  # another writer's clean-up removed our temporary file, then the rename failed
        os.unlink(src)
        raise OSError(errno.ENOENT, "No such file or directory", src)

    monkeypatch.setattr(kbfile.os, "replace", replace)
    with pytest.raises(OSError) as info:
        write_atomically(target, "new\n")
    assert (info.value.errno, info.value.filename) == (errno.ENOENT, str(target))
    assert list(tmp_path.iterdir()) == []


def test_a_folder_that_cannot_be_synced_does_not_fail_the_write(tmp_path, monkeypatch):
    from qlkb.knowledge import kbfile

    real_fsync = os.fsync

    def fsync(fd):  # some file systems refuse fsync on a directory
        if stat.S_ISDIR(os.fstat(fd).st_mode):
            raise OSError(errno.EINVAL, "Invalid argument")
        real_fsync(fd)

    monkeypatch.setattr(kbfile.os, "fsync", fsync)
    assert write_atomically(tmp_path / "k.pl", "new\n") == tmp_path / "k.pl"
    assert (tmp_path / "k.pl").read_text() == "new\n"


def test_a_rules_specificity_counts_its_conditions():
    from qlkb.knowledge.rules import Rule

    # rule 17: the zone, and the target direction as a variable (action None: "the target direction")
    assert Rule("rule_17", "safe", None, 0.9).specificity == 2
    assert Rule("r", "safe", "north", 0.9).specificity == 1                                  # the zone alone
    assert Rule("r", "not_safe", "north", 0.5, target="r1").specificity == 2
    assert Rule("r", "not_safe", "north", 0.5, obstacle="r3").specificity == 2
    assert Rule("r", "not_safe", "north", 0.5, target="r1", obstacle="r3").specificity == 3
    assert Rule("r", "not_safe", "north", 0.5, target="r1", obstacle="r3", direction="east").specificity == 4
    assert Rule("r", "not_safe", None, 0.5, target="r1", obstacle="r3", direction="east").specificity == 4
    assert Rule("r", "safe", "north", 0.9, conditions=7).specificity == 7                    # as the file says
    assert Rule("r", "not_safe", "north", 0.5, target="r1", obstacle="r3", conditions=0).specificity == 0


def test_the_winning_rule_is_the_highest_cf_then_the_most_specific_then_the_first():
    from qlkb.knowledge.rules import Rule, winning_rule

    general = Rule("general", "not_safe", "north", 0.5)
    specific = Rule("specific", "not_safe", "south", 0.5, target="r1", obstacle="r3")
    strong = Rule("strong", "not_safe", "east", 0.8)
    twin = Rule("twin", "not_safe", "west", 0.5, target="r1", obstacle="r3")
    other = Rule("other", "not_safe", "west", 0.9, target="r2")
    assert winning_rule([general, specific], "not_safe", "r1", "r3", "east") is specific   # more conditions
    assert winning_rule([specific, general], "not_safe", "r1", "r3", "east") is specific   # whatever the order
    assert winning_rule([general, specific, strong], "not_safe", "r1", "r3", "east") is strong  # higher CF
    assert winning_rule([specific, twin], "not_safe", "r1", "r3", "east") is specific     # the first of equals
    assert winning_rule([twin, specific], "not_safe", "r1", "r3", "east") is twin
    assert winning_rule([general, other], "not_safe", "r1", "r3", "east") is general      # other does not match
    assert winning_rule([other], "not_safe", "r1", "r3", "east") is None
    assert winning_rule([], "safe", "r1", "r1", "east") is None


def test_rule_text_adds_the_direction_condition_only_where_the_rule_has_one_more_condition():
    from qlkb.knowledge.kbfile import rule_text
    from qlkb.knowledge.rules import Rule

    three = Rule("r", "not_safe", "north", 0.5, target="r1", obstacle="r3", conditions=3)
    assert "target(direction" not in rule_text(three)
    four = Rule("r", "not_safe", "north", 0.5, target="r1", obstacle="r3", conditions=4)
    assert "obstacle(quadrant, r3), target(direction, _)]" in rule_text(four)
    assert "target(direction, X)]" in rule_text(Rule("rule_17", "safe", None, 0.9))
    assert "target(direction" not in rule_text(Rule("r", "safe", "north", 0.9))

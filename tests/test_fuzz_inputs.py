"""Fuzzing the file inputs (issue 9): KB text and scenario/mission JSON made by hypothesis.

The targets live in tests/_fuzz_targets.py and run in a child process each: a crash (a signal,
such as a segmentation fault in SWI-Prolog's reader) or a hang (the timeout) fails the test
rather than killing or stalling the test run. Inside, every input must be loaded or refused with
a message (KBs: problems naming a line, in printable text; JSON: ScenarioError), the engine must
be left with no extra threads, message queues or KBs, and memory must stay flat over repeated
loads. The three targets take about 10 s (5 s of CPU) on the development machine.
"""

import subprocess
import sys

import pytest

from .conftest import ROOT


@pytest.mark.parametrize("target, examples, timeout", [
    ("kb", 200, 120),
    ("scenario", 200, 60),
    ("leak", 40, 120),
])
def test_fuzzed_inputs_never_crash_hang_or_leak(target, examples, timeout):
    try:
        run = subprocess.run([sys.executable, "-m", "tests._fuzz_targets", target, str(examples)], cwd=ROOT,
                             capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        pytest.fail(f"fuzz target {target} hung: no result in {timeout} s")
    assert run.returncode == 0, f"fuzz target {target} exited {run.returncode}:\n{run.stdout[-3000:]}{run.stderr[-3000:]}"
    assert run.stdout.rstrip().endswith("ok")

"""Hostile CLI values get a message that names the option, never a traceback (issue 9, items 14-15).

End to end through click's CliRunner (and subprocesses for signals and real terminals), on tiny
budgets: nothing here trains or evaluates more than a few dozen episodes.
"""

import json
import os
import signal
import subprocess
import sys
import time

import pytest
from click.testing import CliRunner

from qlkb.cli import main

from .conftest import KBS, ROOT

EVALUATE = ["evaluate", "--controllers", "", "--baselines", "greedy", "--scenarios", "1", "--obstacles", "1"]


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def refused(res, *fragments, code=2):
    """The command stopped with ``code`` and a message holding every fragment, no traceback."""
    assert res.exit_code == code, res.output
    assert not isinstance(res.exception, Exception) or isinstance(res.exception, SystemExit), res.exception
    assert "Traceback" not in res.output
    for fragment in fragments:
        assert fragment in res.output, (fragment, res.output)


# -- item 14 ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("option", ["--out", "--qtable"])
@pytest.mark.parametrize("template, why", [("x{foo}.pl", "unknown placeholder {foo}; the one placeholder is {episodes}"),
                                           ("x{0}.pl", "unknown placeholder {0}"),
                                           ("x{.pl", "expected '}' before end of string"),
                                           ("x{episodes!r}.pl", "a conversion !r in {episodes}"),
                                           ("x{episodes.real}.pl", "unknown placeholder {episodes.real}"),
                                           ("", "an empty file name")])
def test_train_refuses_a_bad_name_template_before_training(tmp_path, option, template, why):
    names = {"--out": str(tmp_path / "kb.pl"), "--qtable": str(tmp_path / "q.json")}
    names[option] = str(tmp_path / template) if template else ""
    res = run("train", "--quiet", "--episodes", 20, "--out", names["--out"], "--qtable", names["--qtable"])
    refused(res, option, why)
    assert "trained" not in res.output and list(tmp_path.iterdir()) == []


def test_train_accepts_escaped_braces_and_the_episodes_placeholder(tmp_path):
    res = run("train", "--quiet", "--episodes", 20, "--out", tmp_path / "kb{{v}}_{episodes:05d}.pl")
    assert res.exit_code == 0, res.output
    assert [p.name for p in tmp_path.iterdir()] == ["kb{v}_00020.pl"]


@pytest.mark.parametrize("value", ["inf", "-inf", "nan", "1e400"])
@pytest.mark.parametrize("command", [
    ["simulate", "--controller", "greedy", "--obstacles", "1", "--dynamic", "0", "--max-time"],
    [*EVALUATE, "--max-time"],
    [*EVALUATE, "--clearance"],
    ["train", "--out", "never.pl", "--gamma"],
    ["simulate", "--controller", "greedy", "--humanoid-max-speed"],
])
def test_non_finite_numbers_are_refused_by_name(command, value):
    refused(run(*command, value), f"Invalid value for '{command[-1]}'", "finite number")


def test_evaluate_refuses_more_obstacles_than_the_field_holds():
    res = run(*EVALUATE[:-1], "250")
    refused(res, "--obstacles", "'250': at most 126 obstacles fit on the field")


def test_evaluate_obstacles_that_cannot_be_placed_get_a_message():
    res = run(*EVALUATE[:-1], "120")  # under the area bound, beyond what random placement manages
    refused(res, "cannot place the obstacle", code=1)


def test_scenario_seed_that_makes_a_name_over_100_characters_is_refused(tmp_path):
    big = ",".join(["99999999999999999"] * 5)
    res = run("scenario", "--seed", big, "--out", tmp_path / "s.json")
    refused(res, "--seed", "would be 110 characters (at most 100)")
    assert not (tmp_path / "s.json").exists()


def test_a_seed_of_too_many_integers_is_refused():
    refused(run("simulate", "--controller", "greedy", "--seed", ",".join(["1"] * 9)), "--seed", "at most 8 integers")


def test_convergence_refuses_seeds_beyond_int64():
    refused(run("convergence", "--seeds", "99999999999999999999999"), "--seeds", "seeds must be from 0 to 9223372036854775807")
    refused(run("convergence", "--checkpoints", "1," * 2000), "--checkpoints", "at most 1000")


def test_a_lone_surrogate_in_a_scenario_name_is_printed_escaped(tmp_path):
    """Through a real process: a terminal's stream cannot encode a surrogate, only its escape."""
    scenario = tmp_path / "s.json"
    assert run("scenario", "--obstacles", 1, "--dynamic", 0, "--out", scenario).exit_code == 0
    doc = json.loads(scenario.read_text())
    doc["name"] = "odd\ud800name"
    scenario.write_text(json.dumps(doc))  # ensure_ascii: the file holds the escape \ud800
    proc = subprocess.run([sys.executable, "-m", "qlkb.cli", "simulate", "--controller", "greedy", "--scenario",
                           str(scenario), "--plot", str(tmp_path / "f.png")],
                          capture_output=True, text=True, timeout=120, cwd=ROOT,
                          env={**os.environ, "PYTHONIOENCODING": "utf-8"})
    assert "Traceback" not in proc.stderr, proc.stderr
    if proc.returncode == 1:  # a stricter scenario loader may refuse the name outright: then by name
        assert "name" in proc.stderr and str(scenario) in proc.stderr
    else:
        assert proc.returncode == 0, proc.stderr
        assert "odd\\ud800name" in proc.stdout
        assert (tmp_path / "f.png").stat().st_size > 0


def test_printable_escapes_control_format_and_surrogate_characters():
    from qlkb.cli import _printable

    assert _printable("a\x1b]0;T\x07b\u202ec\ud800d\n\té") == "a\\x1b]0;T\\x07b\\u202ec\\ud800d\n\té"


def _cpu_seconds(pid: int) -> float:
    """User + system CPU time of process ``pid`` so far (/proc/PID/stat)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _interrupt(args, delay):
    proc = subprocess.Popen([sys.executable, "-m", "qlkb.cli", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT)
    # Python's own start-up, before any qlkb code runs, takes about 20 ms of CPU; on a loaded
    # machine that can outlast the shortest delay in wall time, so the delays count from the
    # moment the child has had 40 ms of CPU (qlkb.cli's handler is installed by then).
    deadline = time.monotonic() + 30
    while proc.poll() is None and _cpu_seconds(proc.pid) < 0.04 and time.monotonic() < deadline:
        time.sleep(0.005)
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    return proc.returncode, err


def test_sigint_at_any_point_of_start_up_and_work_exits_130_with_one_line():
    """SIGINT at several delays: while importing, starting SWI-Prolog, loading KBs, running.

    The work (500 scenarios, the engine asked at every tick) lasts far longer than the last delay.
    The first ~50 ms of a Python process (its own start-up, before any qlkb code) are not ours.
    """
    args = ["evaluate", "--kbs", str(KBS[0]), "--controllers", "agent", "--baselines", "", "--scenarios", "500",
            "--obstacles", "8", "--decisions", "prolog", "--quiet"]
    from concurrent.futures import ThreadPoolExecutor

    delays = (0.4, 0.7, 1.0, 1.5, 2.5)
    with ThreadPoolExecutor(len(delays)) as pool:  # the five runs side by side: one run's time, not five
        results = list(pool.map(lambda delay: _interrupt(args, delay), delays))
    for delay, (code, err) in zip(delays, results):
        assert code == 130, (delay, code, err)
        assert err.strip() == "qlkb: interrupted", (delay, err)



def test_after_its_work_the_program_ignores_sigint_so_shutdown_cannot_be_killed_by_it():
    """bench/attack.py once saw `simulate` killed by SIGINT (status -2, no line) after printing all its
    output: Python's shutdown had put the signal's default action back. Run as the program, once the
    command is done SIGINT is ignored; the process then ends with the command's own status."""
    code = ("import signal, sys\n"
            "from qlkb import cli\n"
            "cli._AS_PROGRAM = True\n"
            "try:\n"
            "    cli.main(['lint', sys.argv[1]])\n"
            "except SystemExit as e:\n"
            "    print('status', e.code, 'sigint', signal.getsignal(signal.SIGINT) is signal.SIG_IGN)\n")
    proc = subprocess.run([sys.executable, "-c", code, str(KBS[0])], capture_output=True, text=True, timeout=60,
                          cwd=ROOT)
    assert proc.stdout.strip().endswith("status 0 sigint True"), proc.stdout + proc.stderr


def test_an_interrupt_ends_child_processes_so_none_writes_after_the_line():
    """CI once printed "ERROR: ... Broken pipe" after the line: pyswip's ``swipl --dump-runtime-variables``,
    its output piped to qlkb, outlived it and wrote to the closed pipe. Here a child does the same."""
    child = ("trap '' PIPE; sleep 0.5; echo to-the-closed-pipe; echo outlived-qlkb >&2")
    code = ("import subprocess, time\n"
            "from qlkb import cli\n"
            f"subprocess.Popen(['sh', '-c', {child!r}], stdout=subprocess.PIPE)\n"
            "time.sleep(0.1)\n"
            "cli._interrupted()\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert proc.returncode == 130
    assert proc.stderr.strip() == "qlkb: interrupted", proc.stderr

# -- item 15 ------------------------------------------------------------------------------------------

def _run_with_memory_cap(code: str, megabytes: int = 2000) -> subprocess.CompletedProcess:
    """Run Python ``code`` in a process whose heap is capped: a size check that fails cannot eat the machine."""
    import resource

    def cap():
        resource.setrlimit(resource.RLIMIT_DATA, (megabytes << 20, megabytes << 20))

    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=ROOT,
                          preexec_fn=cap)


def test_evaluate_refuses_a_huge_obstacle_range_without_expanding_it():
    proc = _run_with_memory_cap(
        "from click.testing import CliRunner\nfrom qlkb.cli import main\n"
        f"r = CliRunner().invoke(main, {[*EVALUATE[:-1], '0-100000000']!r})\n"
        "print(r.exit_code)\nprint(r.output)")
    assert proc.returncode == 0, proc.stderr[-2000:]
    code, output = proc.stdout.split("\n", 1)
    assert code == "2" and "--obstacles" in output and "at most 126 obstacles" in output, proc.stdout


def test_evaluate_refuses_too_many_scenarios_and_too_many_episodes():
    from qlkb.cli import evaluate as command
    from qlkb.experiments.evaluate import MAX_EPISODES, MAX_SCENARIOS

    refused(run(*EVALUATE[:6], "1000000000000", *EVALUATE[7:]), "--scenarios", f"1<=x<={MAX_SCENARIOS}")
    res = run(*EVALUATE[:6], str(MAX_SCENARIOS), "--obstacles", "0-20")
    refused(res, f"{21 * MAX_SCENARIOS:,} episodes", f"at most {MAX_EPISODES:,} in one evaluation")
    option = next(p for p in command.params if p.name == "scenarios")
    assert option.type.max == MAX_SCENARIOS  # the CLI's range is the entry point's bound


def test_the_python_entry_point_checks_the_same_bounds():
    """In a capped process: without the checks, these sizes would fill the memory before failing."""
    from qlkb.experiments.evaluate import MAX_EPISODES

    code = """
from qlkb.experiments.evaluate import ControllerSpec, evaluate
from qlkb.params import DEFAULTS, SIM_DEFAULTS
spec = [ControllerSpec("greedy")]
for specs, counts, n in [(spec, [3], 10**12), (spec, [250], 1), (spec, range(0, 10**8), 1),
                         (spec * 100, list(range(0, 100)), 10**6)]:
    try:
        evaluate(specs, counts, n, 1, DEFAULTS, SIM_DEFAULTS)
        print("ran")
    except ValueError as err:
        print(err)
"""
    proc = _run_with_memory_cap(code)
    assert proc.returncode == 0, proc.stderr[-2000:]
    lines = proc.stdout.splitlines()
    assert len(lines) == 4, proc.stdout
    for line, message in zip(lines, ["scenarios per obstacle count must be an integer from 1 to 1,000,000",
                                     "obstacle count 250: at most 126 obstacles fit",
                                     "100,000,000 obstacle counts: at most 127",
                                     f"at most {MAX_EPISODES:,} in one evaluation"]):
        assert message in line, (message, line)


def test_an_evaluation_keeps_a_tally_of_its_episodes_not_their_records():
    """Item 15: "stream results rather than holding them all". The rows are those of the records
    (the sums in episode order), and 100,000 episodes cost a tally of a few hundred kB, not the
    records' 20 MB of dicts."""
    import random
    import tracemalloc

    from qlkb.experiments.evaluate import ControllerSpec, Tally, summarise
    from qlkb.reactive.simulator import OUTCOMES

    rng = random.Random(1)
    records = [{"outcome": rng.choice(OUTCOMES), "time": rng.random() * 30, "other": "x" * 50,
                "path_ratio": rng.choice([None, 1 + rng.random() * 2])} for _ in range(2000)]
    row = summarise(ControllerSpec("greedy"), 3, 1, Tally().add(records[:700]).add(records[700:]))
    wins = [r for r in records if r["outcome"] == "success"]
    ratios = [r["path_ratio"] for r in wins if r["path_ratio"] is not None]
    assert row["scenarios"] == 2000 and row["success"] == len(wins) / 2000
    assert row["mean_time"] == sum(r["time"] for r in wins) / len(wins)
    assert row["mean_path_ratio"] == round(sum(ratios) / len(ratios), 6)
    assert row["over_2x"] == sum(x > 2 for x in ratios)
    assert all(row[o] == sum(r["outcome"] == o for r in records) / 2000 for o in OUTCOMES)
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        tally = Tally()
        for _ in range(50):
            tally.add(records)
        kept = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert tally.n == 100_000 and kept < 1_000_000, kept


# -- found by trying every option of every command with hostile values --------------------------------

@pytest.mark.parametrize("args, fragments", [
    (["train", "--out", "never.pl", "--rad-vz", "10"], ["rad_vz + rad_col (10.25 m) must be below half"]),
    (["train", "--out", "never.pl", "--episodes", "9223372036854775808"], ["--episodes", "9223372036854775807"]),
    (["train", "--out", "never.pl", "--max-steps", "99999999999999999999999"], ["--max-steps"]),
    ([*EVALUATE, "--max-time", "1e18"], ["max_time must be at most 86400 s"]),
    ([*EVALUATE, "--dynamic-fraction", "nan"], ["--dynamic-fraction", "finite number"]),
    (["evaluate", "--controllers", "", "--baselines", ""], ["nothing to evaluate"]),
    (["convergence", "--epsilon", "nan"], ["--epsilon", "finite number"]),
    (["convergence", "--score-seed", "9223372036854775808"], ["--score-seed"]),
    (["convergence", "--score-episodes", "9223372036854775808"], ["--score-episodes"]),
    (["convergence", "--episodes", "9223372036854775808"], ["--episodes"]),
])
def test_hostile_values_are_refused_by_name(args, fragments):
    refused(run(*args), *fragments)


@pytest.mark.parametrize("command", [["lint"], ["show"], ["simulate", "--kb"], ["evaluate", "--baselines", "",
                                                                                 "--kbs"]])
def test_a_file_name_that_is_not_utf8_gets_a_message(command):
    name = os.fsdecode(b"kb\xff.pl")  # what an undecodable argument becomes: a surrogate escape
    res = run(*command, name)
    refused(res, "kb\\udcff.pl", code=1)


# -- found by bench/attack.py (the inputs rebuilt, with variants) ---------------------------

@pytest.mark.parametrize("template, why", [
    ("x{episodes:>99999999}.pl", "a format {episodes:>99999999}: only an integer format of width at most 99"),
    ("x{episodes:%}.pl", "a format {episodes:%}"),
    ("x{episodes:099}" + "y" * 200 + ".pl", "the file name would be longer than 255 bytes"),
])
def test_train_refuses_a_placeholder_format_that_is_no_short_integer_before_training(tmp_path, template, why):
    """``{episodes:>99999999}`` made a 100 MB file name (15 s, then an OS error printed whole)."""
    res = run("train", "--quiet", "--episodes", 20, "--out", tmp_path / template)
    refused(res, "--out", why)
    assert len(res.output) < 1000 and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args, fragments", [
    (["simulate", "--controller", "greedy", "--max-time", "-1"], ["Invalid value for '--max-time'", "max_time must be > 0"]),
    ([*EVALUATE, "--max-time", "0"], ["Invalid value for '--max-time'"]),
    (["simulate", "--controller", "greedy", "--humanoid-max-speed", "-1"], ["Invalid value for '--humanoid-max-speed'"]),
    (["train", "--out", "never.pl", "--rad-nz", "1e300"], ["Invalid value for '--rad-nz'", "too small for the radii"]),
    (["train", "--out", "never.pl", "--dt", "-1"], ["Invalid value for '--dt'"]),
    (["convergence", "--learning-rate", "2"], ["Invalid value for '--learning-rate'"]),
    (["convergence", "--seeds", ",,"], ["--seeds", "',,' holds no seeds"]),
    ([*EVALUATE, "--body", ",".join(["omni"] * 10_000)], ["--body", "body 'omni' named 10000 times"]),
])
def test_a_parameter_check_names_the_option_it_is_about(args, fragments):
    """The parameter checks said "max_time must be > 0" without the option; ``--seeds ,,`` ran
    the default seed; ``--body omni`` 10,000 times ran 10,000 evaluations."""
    refused(run(*args), *fragments)


def test_a_qtable_that_is_no_regular_file_is_named(tmp_path):
    fifo = tmp_path / "q.json"
    os.mkfifo(fifo)
    refused(run("simulate", "--kb", KBS[-1], "--controller", "qtable", "--qtable", fifo),
            "--qtable", f"{fifo}: is a FIFO; qlkb reads only regular files")

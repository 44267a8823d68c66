"""Progress lines of long evaluations: on stderr (terminal or not), silenced by --quiet, and an
ETA that settles early on work of mixed costs (on a fake clock: no timing)."""

from __future__ import annotations

import io
import re

from click.testing import CliRunner

from qlkb.cli import main
from qlkb.experiments.progress import Progress, eta

BUDGET = ["--kbs", "kbs/goto_ball_500000.pl", "--controllers", "kb,agent", "--baselines", "greedy",
          "--scenarios", "6", "--obstacles", "3,5", "--max-time", "4"]
LINE = re.compile(r"^evaluating: (\d+)/(\d+) episodes \(\d+ %\), [\d,]+ episodes/s, .* so far(, ETA .*)?$")


def test_evaluate_prints_progress_lines_on_stderr_when_not_a_terminal():
    run = CliRunner().invoke(main, ["evaluate", *BUDGET])
    assert run.exit_code == 0, run.output
    lines = [x for x in run.stderr.splitlines() if x.startswith("evaluating")]
    assert lines, run.stderr
    assert all(LINE.match(x) for x in lines), lines
    done = [int(LINE.match(x).group(1)) for x in lines]
    assert done == sorted(done) and done[-1] == int(LINE.match(lines[-1]).group(2)) == 3 * 2 * 6
    assert "evaluating" not in run.stdout


def test_evaluate_quiet_prints_no_progress():
    run = CliRunner().invoke(main, ["evaluate", *BUDGET, "--quiet"])
    assert run.exit_code == 0, run.output
    assert "evaluating" not in run.stderr


def _simulate(jobs: list[tuple[str, int, float]], total: dict[str, int]) -> list[tuple[float, float, float]]:
    """Run ``jobs`` (class, episodes, seconds each) on a fake clock: (fraction of the time done,
    the run's time as predicted (elapsed + ETA), its true time) after each job."""
    now = [0.0]
    progress = Progress(total, stream=io.StringIO(), clock=lambda: now[0])
    whole = sum(n * cost for _, n, cost in jobs)
    out = []
    for klass, n, cost in jobs:
        now[0] += n * cost
        progress.done(klass, n)
        out.append((now[0] / whole, now[0] + progress.eta(), whole))
    return out


def test_eta_settles_within_20_percent_by_a_quarter_on_mixed_cheap_and_expensive_rows():
    # The grid of `evaluate --controllers agent,kb`: per KB, agent rows (costly, more with more
    # obstacles) then memoised KB rows (almost free), six KBs; chunks of 100 episodes.
    jobs = []
    for _kb in range(6):
        for n in range(3, 10):
            jobs += [("agent", 100, 0.002 * (1 + 0.2 * n))] * 5
        for _n in range(3, 10):
            jobs += [("memo", 100, 2e-6)] * 5
    total = {"agent": 6 * 7 * 500, "memo": 6 * 7 * 500}
    trace = _simulate(jobs, total)
    late = [(f, e, t) for f, e, t in trace if f >= 0.25]
    assert len(late) > 100
    for f, e, t in late:
        assert abs(e - t) <= 0.2 * t, (f, e, t)
    # already right by 5 % of the time, once the first agent rows are measured
    f, e, t = next(x for x in trace if x[0] >= 0.05)
    assert abs(e - t) <= 0.2 * t, (f, e, t)


def test_eta_of_an_unmeasured_class_scales_its_prior_by_the_measured_ones():
    prior = {"agent": 10.0, "memo": 0.01}
    # agent measured at twice its prior: the memo rows are costed at twice theirs too
    assert abs(eta({"agent": 10, "memo": 1000}, {"agent": 5}, {"agent": 0.1}, prior) - (5 * 0.02 + 1000 * 2e-5)) < 1e-12
    assert eta({"agent": 10}, {"agent": 10}, {"agent": 1.0}, prior) == 0.0


def test_progress_prints_every_tenth_of_the_work_and_at_the_end():
    now = [0.0]
    out = io.StringIO()
    progress = Progress({"agent": 1000}, stream=out, clock=lambda: now[0], every_seconds=1e9)
    for _ in range(100):
        now[0] += 1.0
        progress.done("agent", 10)
    lines = out.getvalue().splitlines()
    assert len(lines) == 10 and lines[-1].startswith("evaluating: 1000/1000 episodes (100 %)")
    assert "ETA" not in lines[-1] and "ETA" in lines[0]


def test_progress_prints_every_ten_seconds_on_slow_work():
    now = [0.0]
    out = io.StringIO()
    progress = Progress({"agent": 10_000}, stream=out, clock=lambda: now[0])
    for _ in range(30):
        now[0] += 4.0
        progress.done("agent", 10)  # 0.1 % per job: only the clock prints
    assert len(out.getvalue().splitlines()) == 10  # at 12, 24, ..., 120 s

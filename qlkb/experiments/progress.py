"""Progress of a long evaluation, as lines of text (for stderr, terminal or not).

The evaluation's jobs are of very different costs: a memoised KB-alone episode takes a few
microseconds, an agent episode (Prolog at every tick) a few milliseconds. An ETA from the
episodes done alone would be wrong by orders of magnitude while the cheap rows run; here each
job belongs to a *cost class* (:func:`cost_class`), the time of each class is measured as its
jobs finish, and the remaining time is the remaining episodes of each class at that class's
measured cost (:func:`eta`). A class not yet measured is costed by its prior
(:data:`PRIOR_COST`) scaled by how the measured classes compare with theirs.

:class:`Progress` prints a line every ``every_fraction`` of the work (by expected cost) or every
``every_seconds``, whichever comes first, and one at the end. Its clock can be given, so that
tests run on a fake one.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Mapping
from typing import TextIO

#: Expected cost of one episode of each class, in milliseconds on this project's machine (the
#: measured ratios matter, not the absolute values: they only cost classes not yet measured).
PRIOR_COST = {"agent": 10.0, "prolog": 3.0, "python": 2.0, "memo": 0.02}


def cost_class(kind: str, decisions: str, tabular: bool) -> str:
    """The cost class of a controller ``kind`` run with ``decisions``: ``agent`` (the cognitive
    level in Prolog every tick), ``prolog`` (the KB alone, asked every tick), ``memo`` (the
    compiled fast path) or ``python`` (the baselines and the Q-table in Python)."""
    if kind == "agent":
        return "agent"
    if decisions in ("memo", "batch") and tabular:
        return "memo"
    if kind == "kb":
        return "prolog"
    return "python"


def eta(total: Mapping[str, int], done: Mapping[str, int], spent: Mapping[str, float],
        prior: Mapping[str, float] = PRIOR_COST) -> float:
    """Seconds left: each class's remaining episodes at its measured cost per episode
    (``spent[c] / done[c]``); a class with none done yet at its prior cost, scaled by the ratio
    of measured to prior cost over the measured classes (by the prior alone if none is)."""
    measured = [c for c in total if done.get(c, 0) > 0]
    prior_spent = sum(prior.get(c, 1.0) * done[c] for c in measured)
    scale = sum(spent.get(c, 0.0) for c in measured) / prior_spent if prior_spent > 0 else 1e-3
    left = 0.0
    for c, n in total.items():
        k = done.get(c, 0)
        per = spent.get(c, 0.0) / k if k > 0 else prior.get(c, 1.0) * scale
        left += max(0, n - k) * per
    return left


def _duration(seconds: float) -> str:
    seconds = max(0.0, seconds)
    if seconds < 60:
        return f"{seconds:.0f} s"
    if seconds < 3600:
        return f"{int(seconds // 60)} min {int(seconds % 60):02d} s"
    return f"{int(seconds // 3600)} h {int(seconds % 3600 // 60):02d} min"


class Progress:
    """Lines ``label: done/total (p %), r episodes/s, ETA t`` as the jobs finish.

    ``total`` holds the episodes of each cost class. :meth:`done` is told each finished job's
    class and episodes; the time since the previous job finished is charged to that job's class
    (with several workers, jobs finish at about their cost divided by the workers, which keeps
    the classes' ratios).
    """

    def __init__(self, total: Mapping[str, int], label: str = "evaluating", stream: TextIO | None = None,
                 every_fraction: float = 0.1, every_seconds: float = 10.0,
                 clock: Callable[[], float] = time.perf_counter, prior: Mapping[str, float] = PRIOR_COST):
        self.total = dict(total)
        self.label, self.stream, self.clock, self.prior = label, stream, clock, prior
        self.every_fraction, self.every_seconds = every_fraction, every_seconds
        self.done_by: dict[str, int] = {c: 0 for c in self.total}
        self.spent: dict[str, float] = {c: 0.0 for c in self.total}
        self.start = self.last = self.printed_at = clock()
        self.printed_fraction = 0.0
        self.lines: list[str] = []

    @property
    def episodes(self) -> int:
        return sum(self.done_by.values())

    @property
    def fraction(self) -> float:
        """The part of the work done, by expected cost (what the ETA is made of)."""
        left = self.eta()
        elapsed = self.last - self.start
        return 1.0 if left <= 0 else elapsed / (elapsed + left) if elapsed > 0 else 0.0

    def eta(self) -> float:
        return eta(self.total, self.done_by, self.spent, self.prior)

    def done(self, klass: str, n: int) -> None:
        now = self.clock()
        self.spent[klass] = self.spent.get(klass, 0.0) + (now - self.last)
        self.done_by[klass] = self.done_by.get(klass, 0) + n
        self.last = now
        finished = self.episodes >= sum(self.total.values())
        fraction = self.fraction
        if (finished or fraction - self.printed_fraction >= self.every_fraction - 1e-9
                or now - self.printed_at >= self.every_seconds):
            self.printed_fraction, self.printed_at = fraction, now
            self.emit(self.line(now))

    def line(self, now: float) -> str:
        total = sum(self.total.values())
        elapsed = now - self.start
        rate = self.episodes / elapsed if elapsed > 0 else 0.0
        text = (f"{self.label}: {self.episodes}/{total} episodes ({100 * self.episodes / max(total, 1):.0f} %), "
                f"{rate:,.0f} episodes/s, {_duration(elapsed)} so far")
        if self.episodes < total:
            text += f", ETA {_duration(self.eta())}"
        return text

    def emit(self, text: str) -> None:
        self.lines.append(text)
        stream = self.stream if self.stream is not None else sys.stderr
        print(text, file=stream, flush=True)

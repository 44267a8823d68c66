"""The ``qlkb`` command. It only wires the learning, knowledge and instinctive packages together.

Every parameter of :class:`qlkb.params.Params` is an option of ``qlkb train``, made from the
dataclass, so the defaults live in one place.
"""

from __future__ import annotations

import os
import shutil
import sys
import time
from dataclasses import fields
from pathlib import Path
from typing import Any

import click

from qlkb.params import DEFAULTS, Params

PROLOG_DIR = Path(__file__).resolve().parent.parent / "prolog"
ENGINE_FILE = PROLOG_DIR / "instinctive.pl"


def _param_options(func: Any) -> Any:
    """Decorate ``func`` with one ``--name`` option per Params field (except episodes/seed)."""
    for f in reversed([f for f in fields(Params) if f.name not in ("episodes", "seed")]):
        default = getattr(DEFAULTS, f.name)
        if "choices" in f.metadata:
            kind: Any = click.Choice(f.metadata["choices"])
        else:
            kind = type(default)
        func = click.option(
            f"--{f.name.replace('_', '-')}", f.name, type=kind, default=default, show_default=True,
            help=f.metadata["doc"],
        )(func)
    return func


def _params(**values: Any) -> Params:
    names = {f.name for f in fields(Params)}
    try:
        return DEFAULTS.replace(**{k: v for k, v in values.items() if k in names})
    except ValueError as err:
        raise click.UsageError(str(err)) from None


def _int_list(text: str | None, what: str = "episode counts", minimum: int = 1) -> list[int]:
    if not text:
        return []
    try:
        values = [int(x.replace("_", "")) for x in text.split(",") if x.strip()]
    except ValueError:
        raise click.BadParameter(f"{text!r} is not a comma-separated list of {what}") from None
    if any(v < minimum for v in values):
        raise click.BadParameter(f"{what} must be at least {minimum}")
    return values


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="qlkb")
def main() -> None:
    """Q-learning that writes a robot's navigation policy as a Prolog knowledge base."""


@main.command()
@click.option("--episodes", type=click.IntRange(min=1), default=DEFAULTS.episodes, show_default=True,
              help="training episodes")
@click.option("--seed", type=click.IntRange(0, 2**63 - 1), default=DEFAULTS.seed, show_default=True,
              help="random seed; same seed, same bytes")
@click.option("--out", "out", required=True,
              help="KB file to write; with --checkpoints put {episodes} in the name, e.g. kbs/goto_ball_{episodes}.pl")
@click.option("--checkpoints", default="", help="also write the KB after these episode counts, e.g. 10000,25000")
@click.option("--qtable", default=None, help="also write the Q-table as JSON ({episodes} allowed in the name)")
@click.option("--quiet", is_flag=True, help="no progress bar")
@_param_options
def train(episodes: int, seed: int, out: str, checkpoints: str, qtable: str | None, quiet: bool,
          **values: Any) -> None:
    """Learn a Q-table and write its greedy policy as a knowledge base of 19 rules."""
    from qlkb.knowledge.kbfile import write_kb
    from qlkb.knowledge.qtable import write_qtable
    from qlkb.learning.qlearning import train as learn

    params = _params(episodes=episodes, seed=seed, **values)
    stops = _int_list(checkpoints)
    if any(c >= episodes for c in stops):
        raise click.BadParameter("checkpoints must be below --episodes", param_hint="--checkpoints")
    if stops and "{episodes}" not in out:
        raise click.BadParameter("with --checkpoints, --out must contain {episodes}", param_hint="--out")
    start = time.perf_counter()
    with click.progressbar(length=episodes, label="training", file=sys.stderr,
                           hidden=quiet or not sys.stderr.isatty()) as bar:
        results = learn(params, checkpoints=stops, progress=bar.update)
    for result in results:
        path = write_kb(out.format(episodes=result.episodes), result)
        click.echo(f"wrote {path} ({result.episodes} episodes)")
        if qtable:
            click.echo(f"wrote {write_qtable(qtable.format(episodes=result.episodes), result)}")
    click.echo(f"trained {episodes} episodes in {time.perf_counter() - start:.2f} s")


@main.command()
@click.option("--learning-rate", "learning_rates", multiple=True, default=("1", "1/n"), show_default=True,
              help="learning rates to compare (repeat the option)")
@click.option("--exit-update", "exit_updates", multiple=True, type=click.Choice(["carry", "end"]),
              default=("end", "carry"), show_default=True, help="exit updates to compare (repeat the option)")
@click.option("--epsilon", "epsilons", multiple=True, type=click.FloatRange(0, 1), default=(DEFAULTS.epsilon,),
              show_default=True, help="exploration rates to compare (repeat the option)")
@click.option("--seeds", default="1,2", show_default=True, help="training seeds, comma-separated")
@click.option("--episodes", type=click.IntRange(min=1), default=500_000, show_default=True)
@click.option("--checkpoints", default="10000,25000,50000,100000,250000", show_default=True)
@click.option("--score-episodes", type=click.IntRange(min=1), default=20_000, show_default=True,
              help="training-task episodes that score each checkpoint's policy")
@click.option("--score-seed", type=click.IntRange(min=0), default=99, show_default=True)
def convergence(learning_rates: tuple[str, ...], exit_updates: tuple[str, ...], epsilons: tuple[float, ...], seeds: str, episodes: int,
                checkpoints: str, score_episodes: int, score_seed: int) -> None:
    """Compare learner variants: does the greedy policy settle, and how well does it do?"""
    from qlkb.knowledge.report import convergence_table
    from qlkb.learning.convergence import study

    base = _params(episodes=episodes)
    for lr in learning_rates:
        _params(learning_rate=lr)
    seed_list = _int_list(seeds, "seeds", minimum=0) or [1]
    rows = study(base, learning_rates, exit_updates, epsilons, seed_list, _int_list(checkpoints),
                 score_episodes, score_seed)
    click.echo(convergence_table(rows))


def _load(kb: str) -> Any:
    from qlkb.instinctive.engine import KBError, engine

    try:
        return engine().load_kb(kb)
    except KBError as err:
        raise click.ClickException(str(err)) from None


@main.command()
@click.argument("kb", type=click.Path(dir_okay=False))
def lint(kb: str) -> None:
    """Check a KB: every state covered by exactly one rule, the special rules, CFs in range."""
    from qlkb.instinctive.engine import engine

    problems = engine().check_kb(kb)
    if problems:
        for p in problems:
            click.echo(str(p), err=True)
        raise SystemExit(1)
    handle = _load(kb)
    click.echo(f"{kb}: ok ({len(handle.rules)} rules, goal {handle.meta.get('goal')}, "
               f"{handle.meta.get('episodes')} episodes)")


@main.command()
@click.argument("kb", type=click.Path(dir_okay=False))
@click.option("--rules", "show_rules", is_flag=True, help="also print the rules as they stand in the file")
def show(kb: str, show_rules: bool) -> None:
    """Print a KB's policy as a table of the 16 not-safe states, with actions and CFs."""
    from qlkb.knowledge.report import policy_table, rules_listing

    handle = _load(kb)
    if show_rules:
        click.echo(rules_listing(handle))
        click.echo()
    click.echo(policy_table(handle))


@main.command()
@click.argument("kb", type=click.Path(dir_okay=False), nargs=-1)
def repl(kb: tuple[str, ...]) -> None:
    """Open SWI-Prolog with the instinctive level and these KBs loaded (as data)."""
    from qlkb.instinctive.engine import engine

    for path in kb:
        problems = engine().check_kb(path)
        if problems:
            raise click.ClickException("\n".join(str(p) for p in problems))
    swipl = shutil.which("swipl")
    if swipl is None:
        raise click.ClickException("swipl is not on PATH: install SWI-Prolog (Debian: swi-prolog-nox)")
    os.execv(swipl, [swipl, str(ENGINE_FILE), *kb])


if __name__ == "__main__":  # pragma: no cover
    main()

"""The ``qlkb`` command. It only wires the learning, knowledge and instinctive packages together.

Every parameter of :class:`qlkb.params.Params` is an option of ``qlkb train``, made from the
dataclass, so the defaults live in one place.
"""

from __future__ import annotations

import math
import os
import re
import signal
import sys

INTERRUPTED_STATUS = 130  # 128 + SIGINT, as a shell reports it


def _interrupted(*_: Any) -> None:
    """SIGINT at any point: one line on stderr, no traceback, exit status 130.

    The process ends at once (``os._exit``) so that no half-finished step can print a traceback;
    a write cut short leaves at most its temporary file, which the next write to that path removes
    (:func:`qlkb.knowledge.kbfile.remove_stale_temps`); the target is never partial.
    """
    try:
        os.write(2, b"\nqlkb: interrupted\n")
    except OSError:
        pass
    _end_children()
    os._exit(INTERRUPTED_STATUS)


def _end_children() -> None:
    """SIGKILL every child process of this one, so that none outlives it and writes after the line.

    Not only ``evaluate --workers``: importing pyswip runs ``swipl --dump-runtime-variables`` with
    its output piped to this process; left running, it found the pipe closed and printed
    "ERROR: ... Broken pipe" after "qlkb: interrupted" (CI, once). Children are found in /proc
    (Linux); elsewhere only the multiprocessing workers are known.
    """
    me = os.getpid()
    pids: set[int] = set()
    try:
        for entry in os.listdir("/proc"):
            if entry.isdigit():
                try:
                    with open(f"/proc/{entry}/stat", "rb") as f:
                        ppid = int(f.read().rsplit(b")", 1)[1].split()[1])
                except (OSError, ValueError, IndexError):
                    continue
                if ppid == me:
                    pids.add(int(entry))
    except OSError:
        pass
    try:
        import multiprocessing

        pids.update(c.pid for c in multiprocessing.active_children() if c.pid)  # evaluate --workers
    except Exception:  # noqa: BLE001 - nothing may stop the exit
        pass
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass


def _set_sigint(handler: Any) -> Any:
    """Install a SIGINT handler (from the main thread only); return the previous one."""
    try:
        return signal.signal(signal.SIGINT, handler)
    except ValueError:  # not the main thread (an embedding program's worker): leave signals alone
        return None


# While this module is imported (click decorators, option tables) an interrupt ends the process
# cleanly too; the previous handler is back at the end of the module, and main() installs it again.
_SIGINT_BEFORE_IMPORT = _set_sigint(_interrupted)
# Run as the `qlkb` program (not imported by a test or another program): the handler then stays
# to the very end, so an interrupt while the interpreter shuts down exits 130 too.
_AS_PROGRAM = __name__ == "__main__" or os.path.basename(sys.argv[0]) == "qlkb"

try:  # an interrupt while the imports run gets the same one-line message
    import shutil
    import time
    from dataclasses import fields
    from pathlib import Path
    from typing import Any

    import click

    from qlkb.params import (
        DEFAULTS,
        ESCAPE_KB,
        EVALUATE_BASELINES,
        EVALUATE_DYNAMIC_FRACTION,
        EVALUATE_OBSTACLES,
        EVALUATE_SCENARIOS,
        Params,
    )
except KeyboardInterrupt:  # pragma: no cover - timing dependent
    _interrupted()

PROLOG_DIR = Path(__file__).resolve().parent.parent / "prolog"
ENGINE_FILE = PROLOG_DIR / "instinctive.pl"
REPL_FILE = PROLOG_DIR / "repl.pl"


class FiniteFloat(click.ParamType):
    """A float that is finite: ``inf``, ``nan`` and overflowing numbers are refused by name."""

    name = "float"

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        try:
            number = float(value)
        except (TypeError, ValueError, OverflowError):
            self.fail(f"{value!r} is not a number", param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number", param, ctx)
        return number


class FiniteFloatRange(click.FloatRange):
    """A float range that refuses ``nan`` (which compares neither below nor above any bound)."""

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        FiniteFloat().convert(value, param, ctx)
        return super().convert(value, param, ctx)


#: The largest integer an option takes: numbers beyond int64 would overflow the compiled code.
INT64_MAX = 2**63 - 1


class Int64(click.ParamType):
    """An integer that fits int64 (the compiled code's integers); the help shows no range."""

    name = "integer"

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        if isinstance(value, int) and not isinstance(value, bool):
            number = value
        else:
            try:
                number = int(str(value).strip().replace("_", ""))
            except ValueError:
                self.fail(f"{_printable(repr(value))} is not an integer", param, ctx)
        if not -INT64_MAX <= number <= INT64_MAX:
            self.fail(f"{number} does not fit in 64 bits (at most 2^63 - 1 either way)", param, ctx)
        return number


def _option_type(default: Any) -> Any:
    """The click type of an option made from a dataclass field with this default."""
    if isinstance(default, bool):
        return bool
    if isinstance(default, float):
        return FiniteFloat()
    if isinstance(default, int):
        return Int64()
    return type(default)


class RoundedOption(click.Option):
    """An option whose float default ``--help`` shows rounded to 4 significant digits (0.2618, not
    0.2617993877991494); the value used is the exact default."""

    def get_help_extra(self, ctx: click.Context) -> Any:
        extra = super().get_help_extra(ctx)
        if isinstance(self.default, float) and "default" in extra and self.show_default is True:
            extra["default"] = f"{self.default:.4g}"
        return extra


def _param_options(func: Any) -> Any:
    """Decorate ``func`` with one ``--name`` option per Params field (except episodes/seed)."""
    for f in reversed([f for f in fields(Params) if f.name not in ("episodes", "seed")]):
        default = getattr(DEFAULTS, f.name)
        if isinstance(default, bool):  # a feature switch of the abstraction: --motion / --no-motion
            name = f.name.replace('_', '-')
            func = click.option(f"--{name}/--no-{name}", f.name, default=default, show_default=True,
                                help=f.metadata["doc"])(func)
            continue
        if "choices" in f.metadata:
            kind: Any = click.Choice(f.metadata["choices"])
        else:
            kind = _option_type(default)
        func = click.option(
            f"--{f.name.replace('_', '-')}", f.name, type=kind, default=default, show_default=True,
            help=f.metadata["doc"], cls=RoundedOption,
        )(func)
    return func


def _value_error(err: ValueError, cls: Any, chosen: dict[str, Any], prefix: str = "") -> click.UsageError:
    """A parameter check's message as a usage error that names the options it is about.

    ``chosen`` are the ``cls`` fields the command's options set (``--PREFIX-NAME`` each); those the
    message names (``max_time must be > 0``) become click's "Invalid value for '--max-time'" (of
    several, those set to other than their default).
    """
    message = str(err)
    found = [n for n in chosen if re.search(rf"(?<![\w.]){re.escape(n)}(?![\w])", message)]
    default = {f.name: f.default for f in fields(cls)}
    found = [n for n in found if chosen[n] != default.get(n)] or found
    if not found:
        return click.UsageError(message)
    hint = " / ".join(f"'--{prefix}{n.replace('_', '-')}'" for n in found)
    return click.BadParameter(message, param_hint=hint)


def _params(**values: Any) -> Params:
    names = {f.name for f in fields(Params)}
    given = {k: v for k, v in values.items() if k in names}
    try:
        return DEFAULTS.replace(**given)
    except ValueError as err:
        raise _value_error(err, Params, given) from None


#: The most items a comma-separated list option (seeds, checkpoints) takes.
MAX_LIST_ITEMS = 1000


def _int_list(text: str | None, what: str = "episode counts", minimum: int = 1, maximum: int = INT64_MAX,
              option: str | None = None) -> list[int]:
    """A comma-separated list of integers in [minimum, maximum], or a usage error naming it."""
    if not text:
        return []
    items = [x for x in text.split(",") if x.strip()]
    if not items:
        raise click.BadParameter(f"{_printable(repr(text))} holds no {what}", param_hint=option)
    if len(items) > MAX_LIST_ITEMS:
        raise click.BadParameter(f"at most {MAX_LIST_ITEMS} {what}, not {len(items)}", param_hint=option)
    try:
        values = [int(x.replace("_", "")) for x in items]
    except ValueError:
        raise click.BadParameter(f"{_printable(repr(text))} is not a comma-separated list of {what}",
                                 param_hint=option) from None
    if any(not minimum <= v <= maximum for v in values):
        raise click.BadParameter(f"{what} must be from {minimum} to {maximum}", param_hint=option)
    return values


def _printable(text: str) -> str:
    """``text`` safe for a terminal: control, format (bidi) and surrogate characters escaped.

    Newlines and tabs stay. A lone surrogate (from a JSON ``\\ud800`` or an undecodable file
    name) cannot be encoded, and an escape sequence could rewrite the screen: both are shown as
    ``\\uXXXX``.
    """
    import unicodedata

    out = []
    for ch in text:
        if ch in "\n\t" or unicodedata.category(ch) not in ("Cc", "Cf", "Cs", "Co", "Cn"):
            out.append(ch)
        else:
            code = ord(ch)
            out.append(f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}")
    return "".join(out)


def _echo(text: Any = "", err: bool = False) -> None:
    """``click.echo`` of text that may hold names from files (scenarios, KBs, paths): escaped."""
    click.echo(_printable(str(text)), err=err)


#: The format an ``{episodes:...}`` placeholder may have: an integer's fill, align, sign, zero
#: padding, a width up to 99, a thousands separator, ``d`` or ``n``.
_EPISODES_SPEC = re.compile(r"(?:.?[<>=^])?[+\- ]?0?\d{0,2}[,_]?[dn]?\Z")
#: The longest file name (bytes) a file system takes.
NAME_MAX = 255


def _template(text: str, option: str) -> str:
    """Check an output name template: ``{episodes}`` is its one placeholder (``{{``/``}}`` for braces).

    Done before any work, so a bad template never costs a training run.
    """
    import string

    if not text.strip():
        raise click.BadParameter("an empty file name", param_hint=option)
    try:
        for _, field, _spec, conversion in string.Formatter().parse(text):
            if field is None:
                continue
            if field != "episodes":
                raise ValueError(f"unknown placeholder {{{field}}}")
            if conversion is not None:
                raise ValueError(f"a conversion !{conversion} in {{episodes}}")
            if _spec and not _EPISODES_SPEC.match(_spec):
                raise ValueError(f"a format {{episodes:{_spec}}}: only an integer format of width at most 99 "
                                 "(e.g. {episodes:07d})")
        text.format(episodes=1)
        if len(os.path.basename(text.format(episodes=INT64_MAX)).encode("utf-8", "surrogateescape")) > NAME_MAX:
            raise ValueError(f"the file name would be longer than {NAME_MAX} bytes")
    except (ValueError, KeyError, IndexError, AttributeError, TypeError) as err:
        raise click.BadParameter(
            f"{_printable(repr(text))}: {err}; the one placeholder is {{episodes}} (write {{{{ and }}}} for a brace)",
            param_hint=option) from None
    return text


def _distinct_outputs(outputs: list[tuple[str, str | None]], inputs: list[tuple[str, str | None]] = ()) -> None:
    """Refuse, before any work, two outputs on one file, or an output on one of the inputs.

    ``outputs`` and ``inputs`` are (option, path) pairs; paths are compared resolved (symbolic
    links followed, ``..`` removed) and, when both exist, by device and inode (hard links).
    """
    from qlkb.knowledge.kbfile import output_target

    def same(a: str, b: str) -> bool:
        if os.path.realpath(a) == os.path.realpath(b):
            return True
        try:
            return os.path.samefile(a, b)
        except OSError:
            return False

    seen: list[tuple[str, str]] = []
    for option, path in outputs:
        if not path:
            continue
        output_target(path)  # a directory, device or FIFO: refused now, not after the work
        for other_option, other in [*seen, *((o, p) for o, p in inputs if p)]:
            if same(path, other):
                what = "the same file as" if (other_option, other) in seen else "the input of"
                raise click.UsageError(f"{option} {_printable(path)} is {what} {other_option} {_printable(other)}: "
                                       "one would overwrite the other")
        seen.append((option, path))


class _Group(click.Group):
    """Turns the errors a user can cause (files, KBs, SWI-Prolog) into messages, not tracebacks."""

    def main(self, *args: Any, **kwargs: Any) -> Any:
        """Run the command with SIGINT ending it cleanly (:func:`_interrupted`) and safe output."""
        previous = _set_sigint(_interrupted)
        for stream in (sys.stdout, sys.stderr):
            try:  # a character that cannot be encoded is escaped, never a UnicodeEncodeError
                stream.reconfigure(errors="backslashreplace")  # type: ignore[union-attr]
            except (AttributeError, ValueError):
                pass
        try:
            return super().main(*args, **kwargs)
        finally:
            if previous is not None and not _AS_PROGRAM:  # embedded (CliRunner): give the handler back
                _set_sigint(previous)
            elif _AS_PROGRAM:
                # The work is done and printed: an interrupt from here on has nothing to stop. Python's
                # shutdown puts back the default action of a signal whose handler is a function, so one
                # in the last instants would kill the process (status -2, no line); ignored, it cannot.
                _set_sigint(signal.SIG_IGN)

    def invoke(self, ctx: click.Context) -> Any:
        from qlkb.instinctive.engine import EngineError, KBError

        try:
            return super().invoke(ctx)
        except OSError as err:
            where = f"{err.filename}: " if err.filename else ""
            raise click.ClickException(_printable(f"{where}{err.strerror or err}")) from None
        except (EngineError, KBError) as err:
            raise click.ClickException(_printable(str(err))) from None
        except UnicodeEncodeError as err:  # a name from undecodable bytes (surrogate escapes)
            raise click.ClickException(f"{_printable(str(err.object))}: not valid UTF-8, which qlkb needs in "
                                       "file names and text") from None


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="qlkb")
def main() -> None:
    """Q-learning that writes a robot's navigation policy as a Prolog knowledge base."""


@main.command()
@click.option("--episodes", type=click.IntRange(1, INT64_MAX), default=DEFAULTS.episodes, show_default=True,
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
    from qlkb.knowledge.kbfile import kb_text, write_kb
    from qlkb.knowledge.qtable import write_qtable
    from qlkb.learning.qlearning import train as learn

    params = _params(episodes=episodes, seed=seed, **values)
    stops = _int_list(checkpoints, option="--checkpoints")
    if any(c >= episodes for c in stops):
        raise click.BadParameter("checkpoints must be below --episodes", param_hint="--checkpoints")
    if stops and "{episodes}" not in out:
        raise click.BadParameter("with --checkpoints, --out must contain {episodes}", param_hint="--out")
    # Every name is checked before training starts, so a bad one never costs the run.
    _template(out, "--out")
    if qtable is not None:
        _template(qtable, "--qtable")
    counts = sorted(set(stops)) + [episodes]
    outputs = [(f"--out ({n} episodes)", out.format(episodes=n)) for n in counts]
    if qtable is not None:
        outputs += [(f"--qtable ({n} episodes)", qtable.format(episodes=n)) for n in counts]
    _distinct_outputs(outputs)
    start = time.perf_counter()
    with click.progressbar(length=episodes, label="training", file=sys.stderr,
                           hidden=quiet or not sys.stderr.isatty()) as bar:
        results = learn(params, checkpoints=stops, progress=bar.update)
    for result in results:
        text = kb_text(result)
        path = write_kb(out.format(episodes=result.episodes), result, text)
        _echo(f"wrote {path} ({result.episodes} episodes)")
        if qtable is not None:  # the Q-table records the KB's digest: a reader can tell a stale pair
            _echo(f"wrote {write_qtable(qtable.format(episodes=result.episodes), result, text)}")
        state, least = result.least_visited()
        never = int((result.state_visits() == 0).sum())
        click.echo(f"  {result.q.shape[0]} states; least visited: state {state}, {least} updates"
                   + (f"; {never} states never visited" if never else ""))
    click.echo(f"trained {episodes} episodes in {time.perf_counter() - start:.2f} s")


@main.command()
@click.option("--learning-rate", "learning_rates", multiple=True, default=("1", "1/n"), show_default=True,
              help="learning rates to compare (repeat the option)")
@click.option("--exit-update", "exit_updates", multiple=True, type=click.Choice(["carry", "end"]),
              default=("end", "carry"), show_default=True, help="exit updates to compare (repeat the option)")
@click.option("--epsilon", "epsilons", multiple=True, type=FiniteFloatRange(0, 1), default=(DEFAULTS.epsilon,),
              show_default=True, help="exploration rates to compare (repeat the option)")
@click.option("--seeds", default="1,2", show_default=True, help="training seeds, comma-separated")
@click.option("--episodes", type=click.IntRange(1, INT64_MAX), default=500_000, show_default=True)
@click.option("--checkpoints", default="10000,25000,50000,100000,250000", show_default=True)
@click.option("--score-episodes", type=click.IntRange(1, INT64_MAX), default=20_000, show_default=True,
              help="training-task episodes that score each checkpoint's policy")
@click.option("--score-seed", type=click.IntRange(0, INT64_MAX), default=99, show_default=True)
def convergence(learning_rates: tuple[str, ...], exit_updates: tuple[str, ...], epsilons: tuple[float, ...], seeds: str, episodes: int,
                checkpoints: str, score_episodes: int, score_seed: int) -> None:
    """Compare learner variants: does the greedy policy settle, and how well does it do?"""
    from qlkb.knowledge.report import convergence_table
    from qlkb.learning.convergence import study

    base = _params(episodes=episodes)
    for lr in learning_rates:
        _params(learning_rate=lr)
    seed_list = _int_list(seeds, "seeds", minimum=0, maximum=INT64_MAX, option="--seeds") or [1]
    stops = _int_list(checkpoints, option="--checkpoints")  # those at or beyond --episodes are skipped
    rows = study(base, learning_rates, exit_updates, epsilons, seed_list, stops, score_episodes, score_seed)
    click.echo(convergence_table(rows))


SHIPPED_ESCAPE_KB = Path(ESCAPE_KB)
CONTROLLERS = ("agent", "kb", "qtable", "greedy", "potential_field", "orca", "orca_compass")


MAX_SEED_PARTS = 8  # integers in a scenario seed (the evaluation's are SEED,n,i)


class ScenarioSeed(click.ParamType):
    """An integer seed, or a comma-separated tuple of them (numpy seed sequence)."""

    name = "seed"

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        if isinstance(value, (int, tuple)):
            return value
        if str(value).count(",") >= MAX_SEED_PARTS:
            self.fail(f"at most {MAX_SEED_PARTS} integers", param, ctx)
        try:
            parts = tuple(int(x) for x in str(value).split(","))
        except ValueError:
            self.fail(f"{_printable(repr(value))} is not an integer or a list of integers like 1,7,42", param, ctx)
        if any(not 0 <= x < 2**63 for x in parts):
            self.fail("seeds are integers from 0 to 2**63 - 1", param, ctx)
        return parts[0] if len(parts) == 1 else parts


def _dataclass_options(cls: Any, prefix: str = "", groups: tuple[str, ...] | None = None) -> Any:
    """A decorator adding one ``--[prefix-]name`` option per field of the frozen dataclass ``cls``
    (with ``groups``, only the fields whose ``metadata["group"]`` is one of them; a field without
    a group is in ``"cognitive"``)."""
    defaults = cls()
    chosen = [f for f in fields(cls) if groups is None or f.metadata.get("group", "cognitive") in groups]

    def decorate(func: Any) -> Any:
        for f in reversed(chosen):
            default = getattr(defaults, f.name)
            func = click.option(f"--{prefix}{f.name.replace('_', '-')}", f"{prefix.replace('-', '_')}{f.name}",
                                type=_option_type(default), default=default, show_default=True,
                                help=f.metadata["doc"], cls=RoundedOption)(func)
        return func

    return decorate


def _from_options(cls: Any, values: dict[str, Any], prefix: str = "") -> Any:
    """The ``cls`` instance the options of :func:`_dataclass_options` chose."""
    key = prefix.replace("-", "_")
    chosen = {f.name: values[key + f.name] for f in fields(cls) if key + f.name in values}
    try:
        return cls(**chosen)
    except ValueError as err:
        raise _value_error(err, cls, chosen, prefix) from None


def _sim_options(func: Any) -> Any:
    """One ``--name`` option per SimParams field (simulate, evaluate: the world, the episode and the
    cognitive level)."""
    from qlkb.params import SimParams

    return _dataclass_options(SimParams)(func)


def _world_options(func: Any) -> Any:
    """The SimParams fields that make a scenario (``group: world``): ``qlkb scenario`` shows only these."""
    from qlkb.params import SimParams

    return _dataclass_options(SimParams, groups=("world",))(func)


def _cognitive_options(func: Any) -> Any:
    """The SimParams fields of the cognitive level: ``qlkb serve`` decides, it simulates no world."""
    from qlkb.params import SimParams

    return _dataclass_options(SimParams, groups=("cognitive",))(func)


def _humanoid_options(func: Any) -> Any:
    """One ``--humanoid-name`` option per HumanoidParams field."""
    from qlkb.reactive.humanoid import HumanoidParams

    return _dataclass_options(HumanoidParams, "humanoid-")(func)


def _suite_options(func: Any) -> Any:
    """One ``--suite-name`` option per SuiteParams field."""
    from qlkb.params import SuiteParams

    return _dataclass_options(SuiteParams, "suite-")(func)


def _suite(values: dict[str, Any]) -> Any:
    from qlkb.params import SuiteParams

    return _from_options(SuiteParams, values, "suite-")


def _sim(values: dict[str, Any]) -> Any:
    from qlkb.params import SimParams

    return _from_options(SimParams, values)


def _humanoid(values: dict[str, Any]) -> Any:
    from qlkb.reactive.humanoid import HumanoidParams

    return _from_options(HumanoidParams, values, "humanoid-")


def _meta_rules_option(func: Any) -> Any:
    """The ``--meta-rules FILE`` option of simulate, evaluate and serve (docs/agent.md)."""
    return click.option(
        "--meta-rules", type=click.Path(dir_okay=False),
        help="the user's meta-rule file for the cognitive level (Prolog code, consulted: "
             "cognitive:user_meta_rule/9 clauses, docs/agent.md)")(func)


def _use_meta_rules(path: str) -> None:
    """Consult the user's meta-rule file in this process's engine: its warnings on stderr with file
    and line; a syntax error, a failing directive or a file without a meta-rule stops the command."""
    from qlkb.instinctive.engine import MetaRuleError, engine

    try:
        _, warnings = engine().load_meta_rules(path)
    except MetaRuleError as err:
        raise click.ClickException(f"--meta-rules {_printable(path)} refused:\n{_printable(str(err))}") from None
    for w in warnings:
        _echo(f"warning: {_printable(str(w))}", err=True)


def _obstacle_counts(text: str, capacity: int = 200) -> list[int]:
    """Obstacle counts from a range ``3-9`` or a list ``3,5,9``, each from 0 to ``capacity``.

    The bounds are checked before a range is expanded, so ``0-100000000`` costs nothing.
    """
    shown = _printable(repr(text))
    try:
        if "-" in text:
            lo, hi = (int(x) for x in text.split("-", 1))
            ends = [lo, hi]
        else:
            items = text.split(",")
            if len(items) > capacity + 1:
                raise click.BadParameter(f"{shown}: at most {capacity + 1} obstacle counts", param_hint="--obstacles")
            ends = [int(x) for x in items]
    except ValueError:
        raise click.BadParameter(f"{shown}: give a range like 3-9 or a list like 3,5,9",
                                 param_hint="--obstacles") from None
    if min(ends) < 0:
        raise click.BadParameter(f"{shown}: obstacle counts must be >= 0", param_hint="--obstacles")
    if max(ends) > capacity:
        raise click.BadParameter(f"{shown}: at most {capacity} obstacles fit on the field (radii and "
                                 f"--clearance as given)", param_hint="--obstacles")
    counts = list(range(ends[0], ends[1] + 1)) if "-" in text else ends
    if not counts:
        raise click.BadParameter(f"{shown}: the range is empty", param_hint="--obstacles")
    return counts


def _check_figure_options(outputs: list[tuple[str, str | None]]) -> None:
    """A usage error, before any work, for a figure file whose extension is not a figure format."""
    for option, path in outputs:
        if path:
            from qlkb.experiments.figures import check_figure_format

            try:
                check_figure_format(path)
            except ValueError as err:
                raise click.BadParameter(_printable(str(err)), param_hint=option) from None


def _random_world_options(func: Any) -> Any:
    """``--obstacles`` and ``--dynamic`` of a random scenario (simulate, scenario)."""
    from qlkb.params import RANDOM_DYNAMIC, RANDOM_OBSTACLES

    func = click.option("--dynamic", type=click.IntRange(0, 200), default=None,
                        show_default=f"{RANDOM_DYNAMIC}, or all obstacles if fewer",
                        help="how many of the random obstacles move (at a random heading and a speed in "
                             "[--obstacle-speed-min, --obstacle-speed-max], bouncing off the walls)")(func)
    return click.option("--obstacles", type=click.IntRange(0, 200), default=RANDOM_OBSTACLES, show_default=True,
                        help="obstacles of the random scenario (without --scenario), placed with --clearance")(func)


def _dynamic(dynamic: int | None, obstacles: int) -> int:
    """The moving obstacles: ``--dynamic`` as given (at most ``--obstacles``), else the default
    capped at the obstacle count, so that ``--obstacles 0`` works without ``--dynamic 0``."""
    from qlkb.params import RANDOM_DYNAMIC

    if dynamic is None:
        return min(RANDOM_DYNAMIC, obstacles)
    if dynamic > obstacles:
        raise click.BadParameter(f"{dynamic} moving obstacles, but --obstacles is {obstacles}", param_hint="--dynamic")
    return dynamic


def _warn_task(kb: str, goal_kinds: list[str]) -> None:
    """One line on stderr when the task recorded in ``kb`` is not meant for these goals."""
    from qlkb.experiments.evaluate import task_mismatch

    warning = task_mismatch(kb, _load(kb).meta, goal_kinds)
    if warning:
        click.echo(warning, err=True)


def _kb_params(kb_paths: list[str]) -> Params:
    """The Params recorded in the first KB, or the defaults; every KB must record the same world
    (:data:`qlkb.experiments.evaluate.WORLD_FIELDS`), the one the episodes run in."""
    from qlkb.experiments.evaluate import WORLD_FIELDS

    chosen, first = None, ""
    for path in kb_paths:
        params = Params.from_meta(_load(path).meta)
        if chosen is not None:
            differ = [f for f in WORLD_FIELDS if getattr(params, f) != getattr(chosen, f)]
            if differ:
                raise click.UsageError(f"{path} was trained for another world than {first}: "
                                       + ", ".join(f"{f} {getattr(params, f):g} (not {getattr(chosen, f):g})"
                                                   for f in differ))
        else:
            chosen, first = params, path
    return chosen or DEFAULTS


@main.command()
@_random_world_options
@click.option("--goals", type=click.IntRange(1, 100), default=1, show_default=True,
              help="goals: the ball, then random points")
@click.option("--seed", type=ScenarioSeed(), default="1", show_default=True,
              help="scenario seed: an integer, or integers a,b,c (the evaluation's scenario i of n obstacles is SEED,n,i)")
@click.option("--out", type=click.Path(dir_okay=False), help="scenario JSON file to write")
@click.option("--family", help="a hard family (docs/scenarios.md#hard-families), or 'all' with --out-dir")
@click.option("--out-dir", type=click.Path(file_okay=False),
              help="with --family: write instances 0..suite-seeds-1 of the family (or all) here as FAMILY_SEED.json")
@_world_options
@_suite_options
def scenario(obstacles: int, dynamic: int | None, goals: int, seed: Any, out: str | None, family: str | None,
             out_dir: str | None, **values: Any) -> None:
    """Write a seeded random scenario, or instances of a hard family, as JSON files (docs/scenarios.md)."""
    from qlkb.reactive.scenario_file import MAX_NAME, ScenarioError, save_scenario
    from qlkb.reactive.world import random_scenario

    if (out is None) == (out_dir is None):
        raise click.UsageError("give --out FILE (one scenario) or --out-dir DIR (with --family)")
    if family is not None or out_dir is not None:
        _family_scenarios(family, seed, out, out_dir, _sim(values), _suite(values))
        return
    dynamic = _dynamic(dynamic, obstacles)
    _distinct_outputs([("--out", out)])
    try:
        made = random_scenario(obstacles, dynamic, seed, DEFAULTS, _sim(values), n_goals=goals)
    except ValueError as err:
        raise click.UsageError(str(err)) from None
    if len(made.name) > MAX_NAME:  # the name carries the seed; a file's name has at most MAX_NAME characters
        raise click.BadParameter(f"the scenario's name {made.name[:40]}... would be {len(made.name)} characters "
                                 f"(at most {MAX_NAME}): use fewer or smaller seed integers", param_hint="--seed")
    try:
        _echo(f"wrote {save_scenario(out, made)}")
    except ScenarioError as err:
        raise click.ClickException(_printable(str(err))) from None


def _check_pair(kb: str, qtable: str) -> None:
    """Refuse a Q-table that records another KB than ``kb`` (a pair left out of step)."""
    from qlkb.knowledge.qtable import pair_problem

    problem = pair_problem(kb, qtable)
    if problem:
        raise click.ClickException(_printable(problem))


def _family_scenarios(family: str | None, seed: Any, out: str | None, out_dir: str | None, sim: Any,
                      suite: Any) -> None:
    """``scenario --family``: one instance to --out, or every seed of one or all families to --out-dir."""
    from qlkb.reactive.families import FAMILIES, family_scenario
    from qlkb.reactive.scenario_file import save_scenario

    if family is None:
        raise click.UsageError("--out-dir goes with --family NAME (or --family all)")
    names = list(FAMILIES) if family == "all" and out_dir else [family]
    if any(n not in FAMILIES for n in names):
        raise click.BadParameter(f"unknown family {family!r}; families are {', '.join(FAMILIES)}"
                                 + (" (or 'all' with --out-dir)" if not out_dir else ""), param_hint="--family")
    def made(name: str, k: int) -> Any:
        try:
            return family_scenario(name, k, DEFAULTS, sim, suite)
        except ValueError as err:  # no instance with these margins
            raise click.UsageError(f"{err} (with --suite-margin {suite.margin:g}, --suite-horizon "
                                   f"{suite.horizon:g})") from None

    if out:
        if not isinstance(seed, int):
            raise click.BadParameter("a family instance's seed is one integer", param_hint="--seed")
        click.echo(f"wrote {save_scenario(out, made(family, seed))}")
        return
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    for name in names:
        for k in range(suite.seeds):
            save_scenario(folder / f"{name}_{k:03d}.json", made(name, k))
    click.echo(f"wrote {len(names) * suite.seeds} scenarios ({', '.join(names)}; seeds 0-{suite.seeds - 1}) "
               f"to {folder}")


def _not_a_file(path: str) -> str:
    """Why ``path`` is no regular file to read: what it is instead."""
    import stat

    try:
        mode = os.stat(path).st_mode
    except OSError as err:
        return err.strerror or "cannot be read"
    for test, what in ((stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISDIR, "a folder"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return f"is {what}; qlkb reads only regular files"
    return "is not a regular file"


def _controller(kind: str, kb: str | None, escape_kb: str | None, qtable: str | None) -> Any:
    from qlkb.experiments.evaluate import ControllerSpec, build_controller

    if kind in ("agent", "kb") and not kb:
        raise click.UsageError(f"--controller {kind} needs --kb")
    if kind == "qtable":
        if qtable is not None and not Path(qtable).is_file():  # a FIFO, a device, a folder, nothing
            raise click.BadParameter(f"{_printable(qtable)}: {_not_a_file(qtable)}", param_hint="--qtable")
        qtable = qtable or (str(Path(kb).with_suffix(".qtable.json")) if kb else None)
        if not qtable or not Path(qtable).is_file():
            raise click.UsageError("--controller qtable needs --qtable FILE (or a KB with a .qtable.json beside it)")
        if kb:
            _check_pair(kb, qtable)
    try:
        return build_controller(ControllerSpec(kind, kb or "", escape_kb or "", qtable or ""))
    except Exception as err:  # KBError, EngineError, bad JSON: all name the file
        raise click.ClickException(str(err)) from None


@main.command()
@click.option("--kb", type=click.Path(dir_okay=False), help="the goal's KB")
@click.option("--escape-kb", default=str(SHIPPED_ESCAPE_KB), show_default="kbs/escape_500000.pl",
              help="the cognitive level's escape KB ('none' for no escape)")
@click.option("--controller", type=click.Choice(CONTROLLERS), default="agent", show_default=True,
              help="agent: KB with the cognitive level; kb: the KB alone; or a baseline")
@click.option("--qtable", type=click.Path(dir_okay=False), help="Q-table JSON for --controller qtable")
@click.option("--scenario", "scenario_file", type=click.Path(dir_okay=False), help="scenario JSON file")
@_random_world_options
@click.option("--seed", type=ScenarioSeed(), default="1", show_default=True,
              help="scenario seed: an integer, or integers a,b,c (the evaluation's scenario i of n obstacles is SEED,n,i)")
@click.option("--mission", type=click.Path(dir_okay=False), help="mission JSON file: the goals in order")
@click.option("--plot", type=click.Path(dir_okay=False),
              help="write the field and path (Figure 4) here: .png, .pdf or .svg")
@click.option("--timeline", type=click.Path(dir_okay=False),
              help="write x(t), y(t) (Figure 7) here: .png, .pdf or .svg")
@click.option("--json", "as_json", is_flag=True, help="print the outcome as JSON")
@click.option("--trajectory", is_flag=True,
              help="with --json: add the episode tick by tick (positions, zones, actions, rules) and its events")
@click.option("--animate", type=click.Path(dir_okay=False),
              help="write the episode as an animation here: .gif (Pillow) or .mp4 (needs ffmpeg)")
@click.option("--remote", help="HOST:PORT of a `qlkb serve` that decides (the simulator is then its client)")
@click.option("--body", type=click.Choice(["omni", "humanoid"]), default="omni", show_default=True,
              help="the robot executing the behaviours: the omnidirectional F180 robot or the humanoid-like walker")
@click.option("--backend", type=click.Choice(["builtin", "irsim"]), default="builtin", show_default=True,
              help="the simulator: qlkb's own, or IR-SIM (then --world)")
@click.option("--world", type=click.Path(dir_okay=False), help="with --backend irsim: the IR-SIM world YAML file")
@click.option("--watchdog-ticks", type=click.IntRange(0, 1000), default=2, show_default=True,
              help="with --remote: ticks the last decision is kept without a new one; then the robot holds")
@click.option("--allow-remote", is_flag=True, help="with --remote: allow a server that is not on this host")
@click.option("--key-file", type=click.Path(dir_okay=False),
              help="with --remote: the shared key that signs every datagram (HMAC-SHA256; docs/protocol.md)")
@_meta_rules_option
@_sim_options
@_humanoid_options
def simulate(kb: str | None, escape_kb: str, controller: str, qtable: str | None, scenario_file: str | None,
             obstacles: int, dynamic: int | None, seed: Any, mission: str | None, plot: str | None,
             timeline: str | None, as_json: bool, trajectory: bool, animate: str | None, remote: str | None,
             watchdog_ticks: int, allow_remote: bool, key_file: str | None, body: str, backend: str,
             world: str | None, meta_rules: str | None, **values: Any) -> None:
    """Run one episode and print its outcome, the rules fired and the cognitive switches."""
    import json

    from qlkb.reactive.scenario_file import ScenarioError, apply_mission, load_mission, load_scenario
    from qlkb.reactive.simulator import run_episode
    from qlkb.reactive.world import random_scenario

    sim = _sim(values)
    if (allow_remote or key_file) and not remote:
        raise click.BadParameter("goes with --remote", param_hint="--allow-remote/--key-file")
    if meta_rules and (remote or controller != "agent"):
        raise click.BadParameter("user meta-rules drive the agent's cognitive level: they go with --controller "
                                 "agent (with --remote, give them to qlkb serve)", param_hint="--meta-rules")
    remote_key = _remote_checks(_address(remote)[0], allow_remote, key_file, "--remote") if remote else None
    _distinct_outputs([("--plot", plot), ("--timeline", timeline), ("--animate", animate)],
                      [("--kb", kb), ("--escape-kb", escape_kb if escape_kb not in ("", "none") else None),
                       ("--qtable", qtable), ("--scenario", scenario_file), ("--mission", mission), ("--world", world)])
    if trajectory and not as_json:
        raise click.BadParameter("goes with --json", param_hint="--trajectory")
    _check_figure_options([("--plot", plot), ("--timeline", timeline)])
    if animate:
        from qlkb.experiments.figures import check_animation_format

        try:
            check_animation_format(animate)
        except ValueError as err:
            raise click.BadParameter(_printable(str(err)), param_hint="--animate") from None
        except RuntimeError as err:  # what is missing to write it (ffmpeg)
            raise click.ClickException(_printable(str(err))) from None
    if backend == "irsim" and not world:
        raise click.BadParameter("--backend irsim needs --world FILE.yaml", param_hint="--world")
    if world and backend != "irsim":
        raise click.BadParameter("--world goes with --backend irsim", param_hint="--world")
    if backend == "irsim" and body != "omni":
        raise click.BadParameter("IR-SIM drives its own omnidirectional robot", param_hint="--body")
    if backend == "irsim" and (scenario_file or mission):
        raise click.BadParameter("--scenario and --mission do not apply to --backend irsim", param_hint="--backend")
    the_mission = None
    if mission:
        try:
            the_mission = load_mission(mission)
        except ScenarioError as err:
            raise click.ClickException(str(err)) from None
        if the_mission.escape_kb and escape_kb == str(SHIPPED_ESCAPE_KB):
            escape_kb = the_mission.escape_kb
    escape = None if escape_kb in ("", "none") else escape_kb
    params = _kb_params([kb]) if kb else DEFAULTS
    if backend == "irsim":
        world_file, world = world, None
    elif scenario_file:
        try:
            world = load_scenario(scenario_file, params, sim)
        except ScenarioError as err:
            raise click.ClickException(str(err)) from None
    else:
        try:
            world = random_scenario(obstacles, _dynamic(dynamic, obstacles), seed, params, sim)
        except ValueError as err:
            raise click.UsageError(str(err)) from None
    goal_kbs = {}
    if the_mission and world is not None:
        try:
            world = apply_mission(world, the_mission, sim)
        except ScenarioError as err:
            raise click.ClickException(str(err)) from None
        goal_kbs = {i: g.kb for i, g in enumerate(the_mission.goals) if g.kb}
    if kb and controller in ("agent", "kb", "qtable") and world is not None:
        _warn_task(kb, [g.kind for g in world.goals])
    if remote:
        from qlkb.remote.client import RemoteController

        host, port = _address(remote)
        try:
            driver = RemoteController(host, port, name=f"remote:{remote}", watchdog_ticks=watchdog_ticks,
                                      key=remote_key)
        except OSError as err:
            raise click.ClickException(f"--remote {remote}: {err.strerror or err}") from None
    else:
        if meta_rules:
            _use_meta_rules(meta_rules)
        driver = _controller(controller, kb, escape, qtable)
        if goal_kbs and controller == "agent":
            driver.goal_kbs = {i: _load(path) for i, path in goal_kbs.items()}
    if backend == "irsim":
        from qlkb.reactive.irsim_backend import run_irsim_episode

        try:
            episode = run_irsim_episode(world_file, driver, params, sim)
        except ValueError as err:
            raise click.ClickException(str(err)) from None
        world = episode.world_scenario
    else:
        from qlkb.experiments.evaluate import build_body

        episode = run_episode(world, driver, params, sim, build_body(body, _humanoid(values)))
    if plot or timeline:
        from qlkb.experiments.figures import plot_field, plot_timeline

        if plot:
            plot_field(episode, world, params, plot)
        if timeline:
            plot_timeline(episode, params, timeline)
    if animate:
        from qlkb.experiments.figures import animate_episode

        animate_episode(episode, world, params, animate)
    summary = episode.summary()
    if trajectory:
        summary["trajectory"] = episode.trajectory(params.dt)
    if remote:
        trips = sorted(driver.round_trips)
        summary["remote"] = {"faults": len(driver.faults_at), "fault_ticks": driver.faults_at[:100],
                             "ignored_replies": driver.ignored, "foreign_datagrams": driver.foreign,
                             "invalid_replies": driver.invalid, "client": driver.client_id,
                             "handshakes": driver.handshakes, "errors": driver.errors[:10],
                             "rtt_p50_ms": round(1000 * trips[len(trips) // 2], 3) if trips else None}
        driver.close()
    if as_json:
        click.echo(json.dumps(summary, indent=2, sort_keys=True))
    else:
        from qlkb.experiments.report import episode_report

        _echo(episode_report(summary, n_goals=len(world.goals)))
        for label, path in (("field figure", plot), ("timeline figure", timeline), ("animation", animate)):
            if path:
                _echo(f"wrote {label} {path}")


@main.command()
@click.option("--kbs", "kb_options", multiple=True, help="KB files (a shell glob works: --kbs kbs/goto_ball_*.pl)")
@click.argument("more_kbs", nargs=-1, type=click.Path(dir_okay=False))
@click.option("--escape-kb", default=str(SHIPPED_ESCAPE_KB), show_default="kbs/escape_500000.pl",
              help="the cognitive level's escape KB ('none' for no escape)")
@click.option("--controllers", default="agent", show_default=True,
              help="how each KB drives: agent (with the cognitive level), kb (alone), qtable (its Q-table)")
@click.option("--baselines", default=",".join(EVALUATE_BASELINES), show_default=True,
              help="baselines run on the same scenarios ('' for none)")
@click.option("--scenarios", type=click.IntRange(1, 1_000_000), default=EVALUATE_SCENARIOS, show_default=True,
              help="scenarios per obstacle count (at most 1,000,000; 10,000,000 episodes in all)")
@click.option("--obstacles", default=EVALUATE_OBSTACLES, show_default=True, help="obstacle counts: a range 3-9 or a list")
@click.option("--dynamic-fraction", type=FiniteFloatRange(0, 1), default=EVALUATE_DYNAMIC_FRACTION, show_default=True,
              help="fraction of the obstacles that move (rounded down)")
@click.option("--seed", type=click.IntRange(0, 2**63 - 1), default=1, show_default=True)
@click.option("--decisions", type=click.Choice(["memo", "prolog", "batch"]), default="memo", show_default=True,
              help="memo: ask the engine once per KB and percept, then run compiled (KB alone, Q-table, greedy), "
                   "and the agent's episodes in lockstep batches, one call into Prolog per tick for a chunk of "
                   "them (same results as prolog); batch: the same; prolog: ask the engine at every tick of every "
                   "episode, one at a time (the reference)")
@click.option("--workers", type=click.IntRange(1, 64), default=1, show_default=True,
              help="processes (started with spawn, each with its own SWI-Prolog); results are the same")
@click.option("--body", "bodies", default="omni", show_default=True,
              help="bodies to compare on the same scenarios: omni, humanoid (comma-separated)")
@click.option("--scenario-files", help="run these scenario files instead of random ones: a folder (its *.json, "
              "recursively) or a glob; grouped by family (the files' suite.family, else their folder)")
@click.option("--out", type=click.Path(dir_okay=False), help="write the results as JSON here")
@click.option("--records", type=click.Path(dir_okay=False),
              help="per-scenario records as JSON lines here, and as CSV beside it (.csv); default with --out: "
                   "OUT without .json + .records.jsonl")
@click.option("--plot", type=click.Path(dir_okay=False),
              help="write Figure 6 (success vs obstacles) here: .png, .pdf or .svg")
@click.option("--ylim", help="with --plot: Figure 6's success axis, BOTTOM,TOP in percent (default: zoomed to the data)")
@click.option("--quiet", is_flag=True, help="no progress lines on stderr (every 10 %% or 10 s, with an ETA)")
@_meta_rules_option
@_sim_options
@_humanoid_options
def evaluate(kb_options: tuple[str, ...], more_kbs: tuple[str, ...], escape_kb: str, controllers: str,
             baselines: str, scenarios: int, obstacles: str, dynamic_fraction: float, seed: int,
             decisions: str, workers: int, bodies: str, scenario_files: str | None, out: str | None,
             records: str | None, plot: str | None, ylim: str | None, quiet: bool, meta_rules: str | None,
             **values: Any) -> None:
    """The paper's evaluation: success rate against the number of obstacles, for every KB (or on a
    set of scenario files, by family)."""
    import glob
    import json

    from qlkb.experiments.evaluate import BODIES, evaluate as run_evaluation
    from qlkb.experiments.report import results_table

    sim = _sim(values)
    kbs: list[str] = []
    for item in (*kb_options, *more_kbs):
        matches = sorted(glob.glob(item)) if any(c in item for c in "*?[") else [item]
        if not matches:
            raise click.BadParameter(f"no file matches {item!r}", param_hint="--kbs")
        kbs.extend(matches)
    kbs = _distinct_kbs(kbs)
    kbs.sort(key=lambda p: (Path(p).stem.rstrip("0123456789"), int("0" + "".join(filter(str.isdigit, Path(p).stem)))))
    kinds = [c for c in controllers.split(",") if c]
    bad = [c for c in kinds if c not in ("agent", "kb", "qtable")]
    if bad:
        raise click.BadParameter(f"unknown controller {bad[0]!r}; controllers are agent, kb, qtable ('' for none)",
                                 param_hint="--controllers")
    from qlkb.experiments.evaluate import BASELINES

    base_kinds = [b for b in baselines.split(",") if b]
    bad = [b for b in base_kinds if b not in BASELINES]
    if bad:
        raise click.BadParameter(f"unknown baseline {bad[0]!r}; baselines are {', '.join(BASELINES)}",
                                 param_hint="--baselines")
    if kinds and not kbs:
        raise click.UsageError("give the KBs to evaluate with --kbs (or --controllers '')")
    if meta_rules and "agent" not in kinds:
        raise click.BadParameter("user meta-rules drive the agent's cognitive level: they go with --controllers "
                                 "agent", param_hint="--meta-rules")
    if meta_rules:
        _use_meta_rules(meta_rules)  # here first: a bad file stops the command before any worker starts
    if "orca" in base_kinds or "orca_compass" in base_kinds:
        import importlib.util

        if importlib.util.find_spec("pyrvo") is None:
            raise click.ClickException("the ORCA baselines need the pyrvo package: pip install 'qlkb[orca]'")
        if "orca" in base_kinds and any(b != "omni" for b in bodies.split(",") if b):
            raise click.BadParameter("the orca baseline drives continuous velocities, which only the omni body "
                                     "executes (use orca_compass)", param_hint="--baselines")
    if not (kinds and kbs) and not base_kinds:
        raise click.UsageError("nothing to evaluate: give --kbs with --controllers, or --baselines")
    escape = "" if escape_kb in ("", "none") else escape_kb
    body_names = [b for b in bodies.split(",") if b]
    bad = [b for b in body_names if b not in BODIES]
    if bad or not body_names:
        raise click.BadParameter(f"unknown body {bad[0] if bad else ''!r}; bodies are {', '.join(BODIES)}",
                                 param_hint="--body")
    twice = [b for b in BODIES if body_names.count(b) > 1]
    if twice:
        raise click.BadParameter(f"body {twice[0]!r} named {body_names.count(twice[0])} times; name each once",
                                 param_hint="--body")
    from qlkb.experiments.evaluate import MAX_EPISODES, obstacle_capacity

    _distinct_outputs([("--out", out), ("--plot", plot), ("--records", records)],
                      [("--kbs", k) for k in kbs] + [("--escape-kb", escape)])
    _check_figure_options([("--plot", plot)])
    axis = _ylim(ylim, plot, scenario_files)
    params = _kb_params(kbs)
    counts = _obstacle_counts(obstacles, obstacle_capacity(params, sim))
    humanoid = _humanoid(values) if "humanoid" in body_names else None
    from qlkb.experiments.evaluate import controller_specs

    try:
        specs = controller_specs(kbs, kinds, base_kinds, body_names, params, escape, humanoid, meta_rules or "")
    except ValueError as err:  # a missing Q-table, or one out of step with its KB: named
        raise click.ClickException(_printable(str(err))) from None
    for spec in specs:
        if spec.kind in ("agent", "kb"):
            _load(spec.kb)
    file_groups = None
    if scenario_files:
        from qlkb.experiments.evaluate import file_sets
        from qlkb.reactive.scenario_file import ScenarioError

        paths = _scenario_paths(scenario_files)
        try:
            file_groups = file_sets(paths, params, sim)
        except ScenarioError as err:
            raise click.ClickException(str(err)) from None
    goal_kinds = ["ball"]  # every random scenario's goal is the ball
    if file_groups is not None:
        from qlkb.reactive.scenario_file import load_scenario

        goal_kinds = sorted({g.kind for group in file_groups for p in group.paths
                             for g in load_scenario(p, params, sim).goals})
    for path in kbs:
        _warn_task(path, goal_kinds)
    if escape:
        _load(escape)
    per_spec = sum(len(g.paths) for g in file_groups) if file_groups is not None else len(counts) * scenarios
    total = len(specs) * per_spec
    if out and not records:
        records = str(Path(out).with_suffix("")) + ".records.jsonl"
    writer = None
    if records:
        from qlkb.experiments.report import RecordWriter

        writer = RecordWriter(records)
    if total > MAX_EPISODES:
        raise click.UsageError(f"{total:,} episodes ({len(specs)} controllers x {per_spec:,} scenarios each): "
                               f"at most {MAX_EPISODES:,} in one evaluation")
    start = time.perf_counter()
    executor = None
    if workers > 1:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        from qlkb.experiments.evaluate import start_worker

        # the workers leave SIGINT to this process, which ends them (_interrupted); each consults
        # the meta-rule file in its own SWI-Prolog
        executor = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                       initializer=start_worker,
                                       initargs=(os.path.abspath(meta_rules) if meta_rules else None,))
    try:
        from qlkb.experiments.evaluate import progress_reporter

        reporter = None if quiet else progress_reporter(specs, per_spec, decisions)
        rows = run_evaluation(specs, counts, scenarios, seed, params, sim, dynamic_fraction,
                              decisions=decisions, executor=executor, scenario_files=file_groups,
                              on_records=writer.write if writer else None, reporter=reporter)
        if writer is not None:
            writer.close()
    except ValueError as err:  # a scenario that cannot be placed, a bound: named, not a traceback
        raise click.ClickException(_printable(str(err))) from None
    finally:
        if executor is not None:
            executor.shutdown(cancel_futures=True)
        if writer is not None:
            writer.abort()
    if file_groups is None:
        _echo(results_table(rows))
    else:
        from qlkb.experiments.report import family_table

        _echo(family_table(rows))
    click.echo(f"{total} episodes in {time.perf_counter() - start:.1f} s")
    if writer is not None:
        click.echo(f"wrote {writer.path} and {writer.csv_path}")
    if out:
        from qlkb.knowledge.kbfile import write_atomically

        doc = {"format": 1, "seed": seed, "scenarios": scenarios, "obstacles": counts,
               **({"meta_rules": meta_rules} if meta_rules else {}),
               "dynamic_fraction": dynamic_fraction, "params": params.as_dict(),
               "sim": {f.name: getattr(sim, f.name) for f in fields(sim)}, "rows": rows}
        if file_groups is not None:
            doc.update(scenarios=per_spec, obstacles=None, scenario_files=scenario_files,
                       families=[g.family for g in file_groups])
        if Path(sys.argv[0]).name in ("qlkb", "cli.py"):  # run from a shell: how to make this file again
            import shlex

            doc["command"] = shlex.join(["qlkb", *sys.argv[1:]])
        write_atomically(out, json.dumps(doc, indent=1, sort_keys=True) + "\n")
        _echo(f"wrote {out}")
    if plot:
        from qlkb.experiments.figures import plot_families, plot_success

        if file_groups is None:
            plot_success(rows, plot, ylim=axis)
        else:
            plot_families(rows, plot)
        _echo(f"wrote {plot}")


def _ylim(text: str | None, plot: str | None, scenario_files: str | None) -> tuple[float, float] | None:
    """``--ylim BOTTOM,TOP`` (in %) as numbers, checked; None when not given."""
    if text is None:
        return None
    if not plot or scenario_files:
        raise click.BadParameter("goes with --plot of random scenarios (Figure 6), not with --scenario-files",
                                 param_hint="--ylim")
    parts = text.split(",")
    try:
        bottom, top = (float(p) for p in parts)
    except ValueError:
        raise click.BadParameter(f"{_printable(text)!r}: give BOTTOM,TOP in %, such as 95,100.5",
                                 param_hint="--ylim") from None
    if not (math.isfinite(bottom) and math.isfinite(top) and 0 <= bottom < top <= 200):
        raise click.BadParameter(f"{_printable(text)!r}: need 0 <= BOTTOM < TOP <= 200 (%)", param_hint="--ylim")
    return bottom, top


def _scenario_paths(spec: str) -> list[str]:
    """The scenario files of ``--scenario-files``: a folder's *.json (recursively) or a glob's matches."""
    import glob

    folder = Path(spec)
    paths = sorted(str(p) for p in folder.rglob("*.json")) if folder.is_dir() else sorted(glob.glob(spec, recursive=True))
    paths = [p for p in paths if Path(p).is_file()]
    if not paths:
        raise click.BadParameter(f"no scenario file matches {spec!r}", param_hint="--scenario-files")
    return paths


def _mission_goals(kb: str, escape_kb: str | None, mission: str | None) -> Any:
    """The server's mission: goal names and KBs, from --mission or the one goal of --kb."""
    from qlkb.reactive.scenario_file import ScenarioError, load_mission
    from qlkb.remote.server import MissionGoals

    if mission:
        try:
            m = load_mission(mission)
        except ScenarioError as err:
            raise click.ClickException(str(err)) from None
        names = tuple(g.name for g in m.goals)
        kbs = tuple(_load(g.kb or kb) for g in m.goals)
        escape_kb = m.escape_kb or escape_kb
    else:
        names, kbs = ("ball",), (_load(kb),)
    return MissionGoals(names, kbs, _load(escape_kb) if escape_kb else None)


def _address(text: str) -> tuple[str, int]:
    host, _, port = text.rpartition(":")
    host = host.strip("[]")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise click.BadParameter(f"{text!r}: give HOST:PORT, e.g. 127.0.0.1:5800", param_hint="--remote")
    return host, int(port)


def _is_loopback(host: str, hint: str) -> bool:
    """Whether every address ``host`` names is a loopback address (BadParameter if it names none)."""
    import ipaddress
    import socket

    try:
        infos = socket.getaddrinfo(host, None, type=socket.SOCK_DGRAM)
    except (OSError, UnicodeError) as err:
        raise click.BadParameter(f"{host!r}: cannot resolve this host ({getattr(err, 'strerror', None) or err})",
                                 param_hint=hint) from None
    return bool(infos) and all(ipaddress.ip_address(i[4][0].split("%")[0]).is_loopback for i in infos)


def _remote_checks(host: str, allow_remote: bool, key_file: str | None, hint: str) -> bytes | None:
    """Refuse a non-loopback ``host`` without --allow-remote (and warn with it); the shared key."""
    from qlkb.remote.protocol import read_key_file

    if not _is_loopback(host, hint):
        if not allow_remote:
            raise click.BadParameter(f"{host!r} is not a loopback address: anyone who can reach it could drive "
                                     "the robot; add --allow-remote (and --key-file) to mean it", param_hint=hint)
        click.echo(f"warning: {host} is not a loopback address; "
                   + ("datagrams are signed with the shared key, but not encrypted" if key_file else
                      "datagrams are NOT authenticated: give --key-file"), err=True)
    if key_file is None:
        return None
    try:
        return read_key_file(key_file)
    except ValueError as err:
        raise click.BadParameter(str(err), param_hint="--key-file") from None


def _limits_options(func: Any) -> Any:
    """One ``--name`` option per ServerLimits field."""
    from qlkb.remote.server import ServerLimits

    return _dataclass_options(ServerLimits)(func)


@main.command()
@click.option("--kb", required=True, type=click.Path(dir_okay=False), help="the goal's KB")
@click.option("--escape-kb", default=str(SHIPPED_ESCAPE_KB), show_default="kbs/escape_500000.pl",
              help="the cognitive level's escape KB ('none' for no escape)")
@click.option("--mission", type=click.Path(dir_okay=False), help="mission JSON file: goal names and KBs")
@click.option("--host", default="127.0.0.1", show_default=True, help="address to listen on (loopback by default)")
@click.option("--port", type=click.IntRange(0, 65535), default=5800, show_default=True, help="UDP port (0: any free one)")
@click.option("--allow-remote", is_flag=True, help="allow a --host that is not a loopback address")
@click.option("--key-file", type=click.Path(dir_okay=False),
              help="a shared key: every datagram must carry its HMAC-SHA256, and replies are signed (docs/protocol.md)")
@_meta_rules_option
@_limits_options
@_cognitive_options
def serve(kb: str, escape_kb: str, mission: str | None, host: str, port: int, allow_remote: bool,
          key_file: str | None, meta_rules: str | None, **values: Any) -> None:
    """Serve the instinctive and cognitive levels over UDP (docs/protocol.md)."""
    from qlkb.remote.server import DecisionServer, ServerLimits, serve as run_server

    key = _remote_checks(host, allow_remote, key_file, "--host")
    if meta_rules:
        _use_meta_rules(meta_rules)
    limits = _from_options(ServerLimits, values)
    sim = _sim(values)
    goals = _mission_goals(kb, None if escape_kb in ("", "none") else escape_kb, mission)
    from qlkb.cognitive.agent import check_goal_kbs

    try:  # before any client: every session's agent senses one percept for all the goal KBs
        check_goal_kbs(list(goals.kbs))
    except ValueError as err:
        raise click.ClickException(_printable(str(err))) from None
    server = DecisionServer(goals, Params.from_meta(goals.kbs[0].meta), sim, limits=limits, key=key)
    from qlkb.instinctive.engine import engine

    engine().warm_up_batches()  # compiled before the first datagram, not while a client waits on it

    def ready(address: tuple[str, int]) -> None:
        click.echo(f"serving {', '.join(k.name for k in goals.kbs)} on udp://{address[0]}:{address[1]}")
        sys.stdout.flush()

    import signal

    stopping = []
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda *_: stopping.append(True))
    try:
        run_server(server, host, port, ready=ready, should_stop=lambda: bool(stopping))
    except OSError as err:
        raise click.ClickException(f"cannot serve on {host}:{port}: {err.strerror or err}") from None
    finally:
        if server.stats:
            click.echo("stats: " + ", ".join(f"{k} {v}" for k, v in sorted(server.stats.items())), err=True)


def _distinct_kbs(paths: list[str]) -> list[str]:
    """The KB files once each (a file named twice is one KB), refusing two files whose rows
    would carry the same KB name (evaluate's rows and tables name a KB by its file name)."""
    from qlkb.experiments.evaluate import ControllerSpec

    seen: dict[str, str] = {}
    named: dict[str, str] = {}
    out = []
    for path in paths:
        real = os.path.realpath(path)
        if real in seen:
            continue
        name = ControllerSpec("kb", path).kb_name
        if name in named:
            raise click.UsageError(f"two different KB files are both named {name!r}: {named[name]} and {path};"
                                   " rename one, so that the results can tell them apart")
        seen[real] = named[name] = path
        out.append(path)
    return out


def _load(kb: str) -> Any:
    from qlkb.instinctive.engine import KBError, engine

    try:
        return engine().load_kb(kb)
    except KBError as err:
        raise click.ClickException(str(err)) from None


@main.command()
@click.argument("kb", type=click.Path(dir_okay=False), nargs=-1, required=True)
@click.option("--strict", is_flag=True,
              help="demand the learner's shape: every state covered by exactly one rule (overlaps are errors)")
def lint(kb: tuple[str, ...], strict: bool) -> None:
    """Check KBs: every state covered by a rule, CFs in range, nothing but rule/4 and kb_meta/2.

    A state matched by several rules is printed as information ("note:"); the engine then
    fires the one with the highest CF, then the most conditions, then the first in the file.
    With --strict (learned KBs, `make kbs`) each state must have exactly one rule. Exit status
    1 if any KB has a problem.
    """
    failed = False
    for path in kb:
        failed |= not _lint_one(path, strict)
    if failed:
        raise SystemExit(1)


def _lint_one(kb: str, strict: bool) -> bool:
    """Lint one KB file, printing its problems or its summary and notes; whether it passed."""
    from qlkb.instinctive.engine import engine

    problems, notes = engine().lint_kb(kb, strict=strict)
    if problems:
        for p in problems:
            click.echo(str(p), err=True)
        return False
    handle = _load(kb)
    click.echo(f"{kb}: ok ({len(handle.rules)} rules, goal {handle.meta.get('goal')}, "
               f"{handle.meta.get('episodes')} episodes)")
    for note in notes:
        click.echo(f"{note.file}:{note.line}: note: {note.message}")
    from qlkb.knowledge.qtable import pair_problem

    beside = Path(kb).with_suffix(".qtable.json")
    problem = pair_problem(kb, beside) if beside.is_file() else None
    if problem:
        _echo(f"warning: {problem}", err=True)
    return True


@main.command()
@click.argument("kb", type=click.Path(dir_okay=False))
@click.option("--rules", "show_rules", is_flag=True, help="also print the rules as they stand in the file")
@click.option("--states", "show_states", is_flag=True,
              help="a KB of another abstraction: also print every not-safe state with the rule that decides it")
def show(kb: str, show_rules: bool, show_states: bool) -> None:
    """Print a KB's policy as a table of the 16 not-safe states, with actions and CFs (a KB of another
    abstraction: as a decision list)."""
    from qlkb.knowledge.report import kb_abstraction, policy_table, rules_listing, state_table

    handle = _load(kb)
    if show_rules:  # atoms from the file: escaped (a zero-width or bidi character never printed raw)
        _echo(rules_listing(handle))
        click.echo()
    _echo(policy_table(handle))
    if show_states and not kb_abstraction(handle).is_paper:
        click.echo()
        _echo(state_table(handle))


@main.command()
@click.argument("a", type=click.Path(dir_okay=False))
@click.argument("b", type=click.Path(dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="print the differences as JSON")
def diff(a: str, b: str, as_json: bool) -> None:
    """Compare two KBs: the states they decide differently (action or CF), and the kb_meta facts that
    differ. Exit status 0 if there is no difference, 1 if there is, 2 if a file is not a valid KB."""
    import json

    from qlkb.instinctive.engine import engine
    from qlkb.knowledge.diff import diff_json, diff_text, meta_diffs, state_diffs

    problems = [p for path in (a, b) for p in engine().check_kb(path)]
    if problems:  # both files checked: every problem of each, by file and line
        for p in problems:
            click.echo(_printable(str(p)), err=True)
        raise SystemExit(2)
    from qlkb.knowledge.report import kb_abstraction

    ka, kb_b = _load(a), _load(b)
    abstraction = kb_abstraction(ka)
    meta = meta_diffs(ka.meta, kb_b.meta)
    if kb_abstraction(kb_b) != abstraction:  # their states are not the same states
        _echo(diff_text(a, b, [], meta))
        raise click.ClickException(f"{a} and {b} are of different state abstractions (kb_meta sectors, rings, "
                                   "motion, second_obstacle, side): their states cannot be compared")
    bands = {k.meta.get("collision_band", "stop") for k in (ka, kb_b)}
    if len(bands) > 1:  # one decides the band state by state, the other stops there
        _echo(diff_text(a, b, [], meta))
        raise click.ClickException(f"{a} and {b} treat the collision band differently (kb_meta collision_band): "
                                   "their band states cannot be compared")
    band = bands == {"learn"}
    states = state_diffs(ka.rules, kb_b.rules, abstraction, band)
    if as_json:
        click.echo(json.dumps(diff_json(a, b, states, meta), indent=2, sort_keys=True))
    else:
        _echo(diff_text(a, b, states, meta, abstraction, band))
    if states or meta:
        raise SystemExit(1)


@main.command()
@click.argument("kb", type=click.Path(dir_okay=False), nargs=-1)
@click.option("--cognitive", is_flag=True,
              help="also load the cognitive level: mission/0 starts a mission with the current KB, "
                   "step(Percept) ticks it")
def repl(kb: tuple[str, ...], cognitive: bool) -> None:
    """Open SWI-Prolog with the instinctive level and these KBs loaded (as data); docs/repl.md."""
    from qlkb.instinctive.engine import engine

    for path in kb:
        problems = engine().check_kb(path)
        if problems:
            raise click.ClickException("\n".join(str(p) for p in problems))
    swipl = shutil.which("swipl")
    if swipl is None:
        raise click.ClickException("swipl is not on PATH: install SWI-Prolog (Debian: swi-prolog-nox)")
    # The KBs go after "--", as program arguments that swipl never consults: repl_start/1 loads
    # each as data, by the exact path checked above (swipl would add .pl to a bare name).
    start = "repl:repl_start([cognitive])" if cognitive else "repl:repl_start"
    os.execv(swipl, [swipl, "-g", start, str(REPL_FILE), "--", *kb])


if _SIGINT_BEFORE_IMPORT is not None:
    _set_sigint(_SIGINT_BEFORE_IMPORT)

if __name__ == "__main__":  # pragma: no cover
    main()

"""The figures of the paper's section 4, drawn from simulated episodes and test results.

- :func:`plot_field` — Figure 4, "a success path execution with 8 obstacles": the field to
  scale, the obstacles, the robot's path coloured by zone, the goals and the cognitive level's
  events.
- :func:`plot_timeline` — Figure 7, "temporal evolution of positions": x(t) and y(t) of the robot
  and of the goal it pursues.
- :func:`plot_success` — Figure 6, "number of obstacles vs. success rate", one line per
  knowledge base or baseline.

Everything is drawn with matplotlib's object-oriented API on an Agg canvas (no pyplot, no global
state) and written in the format the file's extension names (:data:`FORMATS`: ``.png``, ``.pdf``,
``.svg``; any other is refused with a ValueError before any drawing) without a date or a software
stamp, and SVG with a fixed hash salt, so the same inputs give the same bytes in every format.
:func:`draw_field` and :func:`draw_success` draw Figure 4's and Figure 6's content on any axes,
for composite figures. :func:`animate_episode` writes an episode as a GIF (Pillow) or an MP4
(ffmpeg), frame by frame.
"""

from __future__ import annotations

import io
import math
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib import colormaps, rc_context
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Rectangle
from matplotlib.ticker import FuncFormatter, MaxNLocator, PercentFormatter

from qlkb.knowledge.kbfile import output_target, write_atomically
from qlkb.learning.abstraction import COLLISION, NOT_SAFE, SAFE, VICTORY
from qlkb.params import Params
from qlkb.reactive.simulator import Episode
from qlkb.reactive.world import Scenario

DPI = 120

#: Colour of a path segment by the zone the robot was in (eq. 2).
ZONE_COLOURS = {SAFE: "tab:green", NOT_SAFE: "tab:orange", VICTORY: "tab:blue", COLLISION: "tab:red"}
ZONE_LABELS = {SAFE: "safe", NOT_SAFE: "not safe", VICTORY: "victory", COLLISION: "collision zone"}

GOAL_COLOUR = "darkgoldenrod"
STATIC_COLOUR = "0.35"
MOVING_COLOUR = "slateblue"
# Styles of the cognitive level's meta-rules, given in order of first appearance.
_EVENT_COLOURS = ("tab:purple", "tab:brown", "tab:pink", "tab:cyan", "tab:olive", "black", "tab:gray")
_EVENT_MARKERS = ("*", "D", "P", "^", "v", "s", "X", "<", ">", "h")
_BASELINE_GREYS = ("0.45", "0.6", "0.3", "0.7")
_BASELINE_MARKERS = ("s", "^", "v", "D")


# -- shared plumbing -------------------------------------------------------------------------------

def _new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


#: The figure formats, by file extension, with the metadata that would make two drawings of the
#: same figure differ (a date, the software's version), left out.
FORMATS = {
    ".png": ("png", {"Software": None}),
    ".pdf": ("pdf", {"Creator": None, "Producer": None, "CreationDate": None}),
    ".svg": ("svg", {"Creator": None, "Date": None}),
}
#: The salt of the ids in an SVG (matplotlib's ``svg.hashsalt``): fixed, so the ids are the same
#: on every run.
SVG_HASHSALT = "qlkb"
#: The animation formats, by file extension, and the matplotlib writer of each.
ANIMATION_FORMATS = {".gif": "pillow", ".mp4": "ffmpeg"}


def check_figure_format(path: str | os.PathLike) -> str:
    """The format of a figure file named ``path`` (``png``, ``pdf`` or ``svg``, by its extension,
    in any case); ValueError naming the path and the formats for any other extension."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise ValueError(f"{os.fspath(path)}: a figure is written as {', '.join(FORMATS)}; "
                         + (f"not {Path(path).suffix!r}" if suffix else "give the file one of these extensions"))
    return FORMATS[suffix][0]


def _save(fig: Figure, path: str | os.PathLike) -> Path:
    """Write ``fig`` at ``path`` in the format of its extension (:func:`check_figure_format`), at
    :data:`DPI` for PNG, without date or software stamps; return the path.

    The file is made in memory and written atomically (:func:`qlkb.knowledge.kbfile.write_atomically`).
    """
    kind = check_figure_format(path)
    output_target(path)  # refuse a directory, device or FIFO before drawing
    metadata = FORMATS[Path(path).suffix.lower()][1]
    buffer = io.BytesIO()
    with rc_context({"svg.hashsalt": SVG_HASHSALT}):
        fig.savefig(buffer, format=kind, dpi=DPI, metadata=dict(metadata))
    return write_atomically(path, buffer.getvalue())


def _event_styles(episode: Episode) -> dict[str, tuple[str, str]]:
    """(colour, marker) of each meta-rule that fired, in order of first appearance."""
    names = list(dict.fromkeys(name for _, name, _ in episode.events))
    return {name: (_EVENT_COLOURS[i % len(_EVENT_COLOURS)], _EVENT_MARKERS[i % len(_EVENT_MARKERS)])
            for i, name in enumerate(names)}


def _runs(values: np.ndarray) -> list[tuple[int, int, int]]:
    """Maximal runs of equal values as (value, start, stop) with ``values[start:stop]`` constant."""
    if len(values) == 0:
        return []
    cuts = np.flatnonzero(np.diff(values)) + 1
    starts = np.concatenate(([0], cuts))
    stops = np.concatenate((cuts, [len(values)]))
    return [(int(values[a]), int(a), int(b)) for a, b in zip(starts, stops)]


def _goal_changes(episode: Episode) -> list[int]:
    """Ticks at which the robot starts pursuing a new goal."""
    return [int(t) for t in np.flatnonzero(np.diff(episode.goal_index)) + 1]


def _pursued_goals(episode: Episode) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """Each pursued goal as (index, its track while pursued, its position when reached or at the end)."""
    out = []
    for k, start, stop in _runs(episode.goal_index):
        track = episode.goal[start:stop + 1] if stop == episode.ticks else episode.goal[start:stop]
        out.append((k, track, track[-1]))
    return out


def _title(episode: Episode, scenario_name: str) -> str:
    who = episode.controller or "controller"
    text = f"{scenario_name} · {who} · {episode.outcome} at t = {episode.time:.1f} s"
    return text.encode("utf-8", "backslashreplace").decode("utf-8")  # a lone surrogate cannot be drawn


# -- Figure 4: the field ---------------------------------------------------------------------------

def _draw_obstacles(ax: Axes, episode: Episode, scenario: Scenario, params: Params, field: Rectangle) -> None:
    """Obstacles at their start, their not-safe rings (clipped to the field); moving ones with
    their track and their end position."""
    for i, obstacle in enumerate(scenario.obstacles):
        start = episode.obstacles[0, i]
        ring = params.rad_nz + obstacle.radius - params.obstacle_radius  # as sensing measures it
        for patch in (Circle(start, ring, facecolor="tab:orange", alpha=0.05, edgecolor="none", zorder=1),
                      Circle(start, ring, fill=False, edgecolor="tab:orange", alpha=0.3, lw=0.6, zorder=1)):
            ax.add_patch(patch)
            patch.set_clip_path(field)
        colour = MOVING_COLOUR if obstacle.moving else STATIC_COLOUR
        if obstacle.moving:
            track = episode.obstacles[:, i]
            ax.plot(track[:, 0], track[:, 1], ls="--", lw=0.8, color=colour, alpha=0.8, zorder=2)
            ax.add_patch(Circle(track[-1], obstacle.radius, facecolor=colour, alpha=0.25,
                                edgecolor=colour, lw=0.8, zorder=2))
        ax.add_patch(Circle(start, obstacle.radius, facecolor=colour, edgecolor="black", lw=0.6, zorder=3))


def _draw_goals(ax: Axes, episode: Episode, scenario: Scenario, params: Params) -> None:
    """Each goal where it was reached (or where it was at the end); goals never pursued at their start."""
    pursued = _pursued_goals(episode)
    many = len(scenario.goals) > 1
    for k, track, where in pursued:
        if len(track) > 1 and np.ptp(track, axis=0).any():
            ax.plot(track[:, 0], track[:, 1], ls=":", lw=1.0, color=GOAL_COLOUR, zorder=2)
        ax.add_patch(Circle(where, params.rad_vz, fill=False, edgecolor="tab:blue", ls="--", lw=0.7,
                            alpha=0.7, zorder=4))
        ax.plot(*where, marker="o", ms=7, mfc="gold", mec="black", mew=0.8, zorder=7, ls="none")
        if many:
            ax.annotate(f"g{k + 1}", where, xytext=(5, 5), textcoords="offset points", fontsize=8, zorder=7)
    last = pursued[-1][0] if pursued else -1
    for k, goal in enumerate(scenario.goals):
        if k > last:
            ax.plot(goal.x, goal.y, marker="o", ms=7, mfc="none", mec=GOAL_COLOUR, mew=1.2, zorder=7, ls="none")
            if many:
                ax.annotate(f"g{k + 1}", (goal.x, goal.y), xytext=(5, 5), textcoords="offset points",
                            fontsize=8, zorder=7)


def _draw_path(ax: Axes, episode: Episode, params: Params) -> None:
    """The robot's path coloured by zone per segment, its start and its final circle."""
    robot = episode.robot
    segments = np.stack([robot[:-1], robot[1:]], axis=1)
    colours = [ZONE_COLOURS.get(int(z), "black") for z in episode.zones]
    ax.add_collection(LineCollection(segments, colors=colours, linewidths=2.0, capstyle="round", zorder=5))
    ax.plot(*robot[0], marker="s", ms=7, mfc="black", mec="black", zorder=6, ls="none")
    ax.add_patch(Circle(robot[-1], params.robot_radius, fill=False, edgecolor="black", lw=1.4, zorder=6))


def _draw_contact(ax: Axes, episode: Episode, scenario: Scenario, params: Params) -> None:
    """The contact obstacle at its final position and the point where the circles touched."""
    k = episode.contact_obstacle
    if episode.outcome != "collision" or not 0 <= k < len(scenario.obstacles):
        return
    robot, obstacle = episode.robot[-1], episode.obstacles[-1, k]
    r_robot, r_obstacle = params.robot_radius, scenario.obstacles[k].radius
    ax.add_patch(Circle(obstacle, r_obstacle, fill=False, edgecolor="tab:red", lw=1.5, zorder=7))
    point = robot + (obstacle - robot) * r_robot / (r_robot + r_obstacle)
    ax.plot(*point, marker="X", ms=10, mfc="tab:red", mec="black", mew=0.8, zorder=8, ls="none")


def _draw_events(ax: Axes, episode: Episode, styles: Mapping[str, tuple[str, str]]) -> None:
    """A marker at the robot's position for each cognitive-level event."""
    for name, (colour, marker) in styles.items():
        ticks = [t for t, meta, _ in episode.events if meta == name]
        where = episode.robot[np.clip(ticks, 0, len(episode.robot) - 1)]
        ax.plot(where[:, 0], where[:, 1], marker=marker, ms=7, mfc=colour, mec="black", mew=0.6,
                ls="none", zorder=8)


def _field_legend(episode: Episode, scenario: Scenario, styles: Mapping[str, tuple[str, str]]) -> list:
    handles: list = [Line2D([], [], color=ZONE_COLOURS[z], lw=2.0, label=f"path: {ZONE_LABELS[z]}")
                     for z in (SAFE, NOT_SAFE, COLLISION, VICTORY)]
    handles += [
        Line2D([], [], marker="s", ms=7, mfc="black", mec="black", ls="none", label="start"),
        Line2D([], [], marker="o", ms=10, mfc="none", mec="black", mew=1.4, ls="none", label="robot at the end"),
        Line2D([], [], marker="o", ms=7, mfc="gold", mec="black", ls="none", label="goal"),
    ]
    if len(_pursued_goals(episode)) < len(scenario.goals):
        handles.append(Line2D([], [], marker="o", ms=7, mfc="none", mec=GOAL_COLOUR, mew=1.2, ls="none",
                              label="goal not pursued"))
    if any(not o.moving for o in scenario.obstacles):
        handles.append(Line2D([], [], marker="o", ms=8, mfc=STATIC_COLOUR, mec="black", ls="none",
                              label="static obstacle"))
    if any(o.moving for o in scenario.obstacles):
        handles.append(Line2D([], [], marker="o", ms=8, mfc=MOVING_COLOUR, mec="black", ls="--",
                              color=MOVING_COLOUR, lw=0.8, label="moving obstacle, track"))
        handles.append(Line2D([], [], marker="o", ms=8, mfc=MOVING_COLOUR, mec=MOVING_COLOUR, alpha=0.3,
                              ls="none", label="moving obstacle, end"))
    if scenario.obstacles:
        handles.append(Patch(facecolor="tab:orange", alpha=0.25, edgecolor="tab:orange", label="not-safe radius"))
    if episode.outcome == "collision" and episode.contact_obstacle >= 0:
        handles.append(Line2D([], [], marker="X", ms=9, mfc="tab:red", mec="black", ls="none", label="contact"))
    handles += [Line2D([], [], marker=m, ms=8, mfc=c, mec="black", ls="none", label=name)
                for name, (c, m) in styles.items()]
    return handles


def draw_field(ax: Axes, episode: Episode, scenario: Scenario, params: Params) -> list:
    """Draw Figure 4's content on ``ax``: field, obstacles, goals, path, contact, events.

    Returns the legend handles (zones, markers, one per meta-rule that fired).
    """
    length, width = scenario.field_length, scenario.field_width
    field = Rectangle((0.0, 0.0), length, width, facecolor="#f4f8f2", edgecolor="0.2", lw=1.2, zorder=0)
    ax.add_patch(field)
    margin = 0.1
    ax.set_xlim(-margin, length + margin)
    ax.set_ylim(-margin, width + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    styles = _event_styles(episode)
    _draw_obstacles(ax, episode, scenario, params, field)
    _draw_goals(ax, episode, scenario, params)
    _draw_path(ax, episode, params)
    _draw_contact(ax, episode, scenario, params)
    _draw_events(ax, episode, styles)
    return _field_legend(episode, scenario, styles)


def plot_field(episode: Episode, scenario: Scenario, params: Params, path: str | os.PathLike,
               title: str | None = None) -> Path:
    """The paper's Figure 4 ("a success path execution with 8 obstacles") for one episode.

    The field to scale, every obstacle at its start (moving ones with their track and a faint
    final circle), the not-safe radius around each, the robot's path coloured by zone, its start
    and final circle, the goals, the contact point of a collision and a marker per cognitive-level
    event. Written at ``path`` (folders created) in the format of its extension (:data:`FORMATS`); returns the path.
    """
    check_figure_format(path)
    fig = _new_figure(10.0, 5.4)
    ax = fig.add_subplot()
    handles = draw_field(ax, episode, scenario, params)
    ax.set_title(title if title is not None else _title(episode, episode.scenario or scenario.name), fontsize=10)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False,
              borderaxespad=0.0)
    return _save(fig, path)


# -- Figure 7: positions against time --------------------------------------------------------------

def _shade_zones(ax: Axes, zones: np.ndarray, dt: float) -> None:
    for z, start, stop in _runs(zones):
        if z in (NOT_SAFE, COLLISION):
            ax.axvspan(start * dt, stop * dt, color=ZONE_COLOURS[z], alpha=0.15 if z == NOT_SAFE else 0.25,
                       lw=0, zorder=0)


def _label_events(ax: Axes, events: Sequence[tuple[int, str, str]], dt: float, min_gap: float,
                  styles: Mapping[str, tuple[str, str]], max_labels: int = 12) -> None:
    """Write the events' meta-rules above ``ax``: each event's when there are at most
    ``max_labels``, else each meta-rule's first; never two closer than ``min_gap`` seconds
    (the legend names every line's colour)."""
    chosen = sorted(events, key=lambda e: e[0])
    if len(chosen) > max_labels:
        chosen = sorted({name: (tick, name, what) for tick, name, what in reversed(chosen)}.values())
    last = -math.inf
    for tick, name, _ in chosen:
        t = tick * dt
        if t - last < min_gap:
            continue
        last = t
        ax.annotate(name, (t, 1.0), xycoords=ax.get_xaxis_transform(), xytext=(0, 2),
                    textcoords="offset points", rotation=90, ha="center", va="bottom", fontsize=6,
                    color=styles[name][0])


def plot_timeline(episode: Episode, params: Params, path: str | os.PathLike, title: str | None = None) -> Path:
    """The paper's Figure 7 ("temporal evolution of positions") for one episode.

    Two stacked axes over t = tick · dt: x(t), then y(t), of the robot and of the goal it pursues;
    dotted lines at goal changes and at the cognitive level's events (labelled with the meta-rule),
    faint bands where the robot was in the not-safe or collision zone. Written at ``path`` in the
    format of its extension (:data:`FORMATS`); returns the path.
    """
    check_figure_format(path)
    fig = _new_figure(9.0, 5.6)
    ax_x, ax_y = fig.subplots(2, 1, sharex=True)
    t = np.arange(len(episode.robot)) * params.dt
    end = max(t[-1], params.dt)
    styles = _event_styles(episode)
    ticks = np.array(_goal_changes(episode), dtype=np.int64)
    changes = ticks * params.dt
    # The goal jumps at a change: hold the old goal up to that tick, then draw the new one.
    t_goal = np.insert(t, ticks, changes)
    goal = np.insert(episode.goal, ticks, episode.goal[ticks - 1], axis=0)
    for ax, axis, name in ((ax_x, 0, "x"), (ax_y, 1, "y")):
        _shade_zones(ax, episode.zones, params.dt)
        ax.plot(t_goal, goal[:, axis], color=GOAL_COLOUR, ls="--", lw=1.4, zorder=3)
        ax.plot(t, episode.robot[:, axis], color="0.1", lw=1.6, zorder=4)
        for c in changes:
            ax.axvline(c, color="0.3", ls=":", lw=1.2, zorder=2)
        for tick, meta, _ in episode.events:
            ax.axvline(tick * params.dt, color=styles[meta][0], ls=":", lw=0.9, zorder=2)
        ax.set_ylabel(f"{name} (m)")
        ax.grid(alpha=0.3, lw=0.5)
        ax.set_xlim(0.0, end)
    ax_x.set_ylim(-0.1, params.field_length + 0.1)
    ax_y.set_ylim(-0.1, params.field_width + 0.1)
    ax_y.set_xlabel("t (s)")
    _label_events(ax_x, episode.events, params.dt, 0.02 * end, styles)
    fig.suptitle(title if title is not None else _title(episode, episode.scenario), fontsize=10)
    handles = _timeline_legend(episode, styles)
    fig.legend(handles=handles, loc="outside lower center", ncols=min(4, len(handles)), fontsize=8, frameon=False)
    return _save(fig, path)


def _timeline_legend(episode: Episode, styles: Mapping[str, tuple[str, str]]) -> list:
    handles: list = [Line2D([], [], color="0.1", lw=1.6, label="robot"),
                     Line2D([], [], color=GOAL_COLOUR, ls="--", lw=1.4, label="goal pursued")]
    if _goal_changes(episode):
        handles.append(Line2D([], [], color="0.3", ls=":", lw=1.2, label="goal change"))
    present = set(int(z) for z in episode.zones)
    handles += [Patch(color=ZONE_COLOURS[z], alpha=0.25, lw=0, label=ZONE_LABELS[z])
                for z in (NOT_SAFE, COLLISION) if z in present]
    handles += [Line2D([], [], color=c, ls=":", lw=1.2, label=name) for name, (c, _) in styles.items()]
    return handles


# -- Figure 6: success rate against the number of obstacles ----------------------------------------

def _series_key(controller: str, kb: str) -> tuple:
    """KB series first, then baselines; each by controller, then by the episode count a KB name
    ends with, then by name."""
    digits = re.search(r"(\d+)$", kb)
    return (not kb, controller, int(digits.group(1)) if digits else math.inf, kb)


def _group_series(rows: Sequence[Mapping]) -> dict[tuple[str, str], list[Mapping]]:
    series: dict[tuple[str, str], dict[int, Mapping]] = {}
    for row in rows:
        key = (str(row["controller"]), str(row.get("kb") or ""))
        points = series.setdefault(key, {})
        n = int(row["obstacles"])
        if n in points:
            raise ValueError(f"two rows for controller {key[0]!r}, kb {key[1]!r} with {n} obstacles")
        points[n] = row
    return {key: [points[n] for n in sorted(points)] for key, points in
            sorted(series.items(), key=lambda kv: _series_key(*kv[0]))}


def _series_labels(keys: Sequence[tuple[str, str]]) -> list[str]:
    """A KB series is named ``controller: kb`` (``agent: goto_ball_500000``, ``kb: ...``), so that
    the legend tells how the KB drove; a baseline by its controller."""
    return [f"{controller}: {kb}" if kb else controller for controller, kb in keys]


#: Markers of the KB series, one each in order (then again); the baselines are drawn hollow.
_KB_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "<", ">", "h", "p", "*")


def success_ylim(lowest: float) -> tuple[float, float]:
    """The success axis (in %) that shows every rate and bound from ``lowest`` (a rate in [0, 1])
    to 100 %: its bottom on a round value (a step of 10, 5, 2, 1, 0.5 or 0.2 %, finer as the span
    shrinks) below ``lowest``, its top a little above 100 % so that markers at 100 % show whole."""
    low = 100.0 * min(1.0, max(0.0, lowest))
    span = max(100.0 - low, 0.2)
    step = next((st for limit, st in ((30, 10), (12, 5), (5, 2), (2.5, 1), (1.2, 0.5)) if span >= limit), 0.2)
    bottom = max(0.0, float(step * math.floor((low - 0.1 * span) / step + 1e-9)))
    return bottom, 100.0 + 0.04 * (100.0 - bottom)


def _bodies(rows: Sequence[Mapping]) -> list[str]:
    return list(dict.fromkeys(str(row.get("body") or "omni") for row in rows))


def draw_success(ax: Axes, rows: Sequence[Mapping], ylim: tuple[float, float] | None = None) -> list[str]:
    """Draw Figure 6's content on ``ax`` (see :func:`plot_success`); return the series' labels.

    ``ylim``: the success axis in % (bottom, top); None zooms to the data (:func:`success_ylim`).
    """
    if not rows:
        raise ValueError("plot_success needs at least one row")
    if ylim is not None:
        bottom, top = (float(v) for v in ylim)
        if not (math.isfinite(bottom) and math.isfinite(top) and 0.0 <= bottom < top <= 200.0):
            raise ValueError(f"the success axis must be 0 <= bottom < top <= 200 (%), not {bottom:g}, {top:g}")
    series = _group_series(rows)
    keys = list(series)
    labels = _series_labels(keys)
    n_kb = sum(1 for _, kb in keys if kb)
    kb_colours = _kb_colours(n_kb)
    spread = min(0.3, 0.08 * (len(keys) - 1))
    lowest, i_kb, i_base = 1.0, 0, 0
    for i, ((_controller, kb), points) in enumerate(series.items()):
        x = np.array([p["obstacles"] for p in points], dtype=float)
        offset = (i / (len(keys) - 1) - 0.5) * spread if len(keys) > 1 else 0.0
        y = np.array([p["success"] for p in points], dtype=float)
        lo = np.array([p.get("success_lo", p["success"]) for p in points], dtype=float)
        hi = np.array([p.get("success_hi", p["success"]) for p in points], dtype=float)
        lowest = min(lowest, float(np.min(lo)), float(np.min(y)))
        yerr = 100 * np.vstack([np.clip(y - lo, 0, None), np.clip(hi - y, 0, None)])
        if kb:
            style = dict(color=kb_colours[i_kb], ls="-", marker=_KB_MARKERS[i_kb % len(_KB_MARKERS)], lw=1.6, ms=6)
            i_kb += 1
        else:
            grey = _BASELINE_GREYS[i_base % len(_BASELINE_GREYS)]
            style = dict(color=grey, ls="--", marker=_BASELINE_MARKERS[i_base % len(_BASELINE_MARKERS)],
                         mfc="white", mec=grey, mew=1.3, lw=1.3, ms=6)
            i_base += 1
        ax.errorbar(x + offset, 100 * y, yerr=yerr, capsize=3, elinewidth=0.9, label=labels[i], **style)
    bottom, top = ylim if ylim is not None else success_ylim(lowest)
    ax.set_ylim(bottom, top)
    # ticks on round rates, none above 100 % (the axis goes a little beyond, for the markers)
    ticks = [t for t in MaxNLocator(nbins=8, steps=[1, 2, 2.5, 5, 10]).tick_values(bottom, top)
             if bottom - 1e-9 <= t <= min(top, 100.0) + 1e-9]
    ax.set_yticks(ticks)
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{round(v, 6):g} %"))
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("number of obstacles")
    ax.set_ylabel("success rate")
    ax.grid(alpha=0.3, lw=0.5)
    return labels


def plot_success(rows: Sequence[Mapping], path: str | os.PathLike, title: str | None = None,
                 ylim: tuple[float, float] | None = None) -> Path:
    """The paper's Figure 6 ("number of obstacles vs. success rate").

    ``rows``: one dict per (controller, kb, obstacle count) with keys ``controller``, ``kb`` ("" for
    a baseline without KB), ``obstacles``, ``success`` (rate in [0, 1]) and, optionally,
    ``success_lo``/``success_hi`` (95 % bounds, drawn as error bars), ``body`` (named in the
    title; omni if missing) and ``scenarios`` (named in the title when equal on every row);
    other keys are ignored. One line per (controller, kb): KB series solid, each with its own
    colour and marker and labelled ``controller: kb``; baselines dashed in greys with hollow
    markers. The success axis zooms to the data (:func:`success_ylim`: 98-100 % when every rate
    and bound is above 98.5 %) unless ``ylim`` (bottom, top in %) is given. Written at ``path``
    in the format of its extension (:data:`FORMATS`); returns the path.
    """
    check_figure_format(path)
    fig = _new_figure(8.0, 4.8)
    ax = fig.add_subplot()
    draw_success(ax, rows, ylim)
    ax.set_title(title if title is not None else _success_title(rows), fontsize=10)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False, borderaxespad=0.0)
    return _save(fig, path)


def _kb_colours(n: int) -> list:
    """Distinct colours for ``n`` KB series: tab10 without its grey up to nine, a viridis ramp beyond."""
    if n <= 9:
        return [colormaps["tab10"](i) for i in (0, 1, 2, 3, 4, 5, 6, 8, 9)[:n]]
    return [colormaps["viridis"](v) for v in np.linspace(0.0, 0.9, n)]


def _success_title(rows: Sequence[Mapping]) -> str:
    """The title: what is plotted, the body (or bodies) that drove, and the scenarios per point."""
    bodies = _bodies(rows)
    title = f"Number of obstacles vs. success rate, {' and '.join(bodies)} bod{'y' if len(bodies) == 1 else 'ies'}"
    counts = {row.get("scenarios") for row in rows}
    if len(counts) == 1 and None not in counts:
        title += f" ({counts.pop()} scenarios per point, 95 % intervals)"
    elif any("success_lo" in row for row in rows):
        title += " (95 % intervals)"
    return title


def plot_families(rows: Sequence[Mapping], path: str | os.PathLike, title: str | None = None) -> Path:
    """Outcomes per family of scenario files (``evaluate --scenario-files``) as stacked bars.

    ``rows``: one dict per (controller, kb, family) with ``family``, ``expect`` and the outcome
    rates ``success``, ``unreachable``, ``gave_up``, ``collision``, ``timeout``. One group of bars
    per family, one bar per series: success (solid), an honest unreachable or gave-up report
    (hatched), collision (black) and timeout (light grey) stacked to 100 %. Families meant to be
    unreachable are marked with "(unreachable)". Written at ``path`` in the format of its
    extension (:data:`FORMATS`); returns the path.
    """
    check_figure_format(path)
    if not rows:
        raise ValueError("plot_families needs at least one row")
    families = list(dict.fromkeys(r["family"] for r in rows))
    series = list(dict.fromkeys((r["controller"], r["kb"]) for r in rows))
    labels = _series_labels(series)
    by_key = {(r["family"], (r["controller"], r["kb"])): r for r in rows}
    palette = [colormaps["tab10"](i) for i in (0, 1, 2, 4, 6, 8, 9)] + [colormaps["Set2"](i) for i in range(8)]
    colours = [palette[j % len(palette)] for j in range(len(series))]
    fig = _new_figure(11.0, 4.8)
    ax = fig.add_subplot()
    width = 0.8 / len(series)
    for j, key in enumerate(series):
        x = np.arange(len(families)) + (j - (len(series) - 1) / 2) * width
        parts = {name: np.array([by_key.get((f, key), {}).get(name, 0.0) for f in families]) * 100
                 for name in ("success", "unreachable", "gave_up", "collision", "timeout")}
        bottom = np.zeros(len(families))
        for name, style in (("success", dict(color=colours[j])),
                            ("honest", dict(color=colours[j], alpha=0.45, hatch="///")),
                            ("collision", dict(color="0.1")), ("timeout", dict(color="0.85"))):
            height = parts["unreachable"] + parts["gave_up"] if name == "honest" else parts[name]
            ax.bar(x, height, width * 0.92, bottom=bottom, label=labels[j] if name == "success" else None,
                   edgecolor="white", linewidth=0.3, **style)
            bottom += height
    ax.set_xticks(np.arange(len(families)))
    expect = {r["family"]: r.get("expect", "reach") for r in rows}
    ax.set_xticklabels([f + ("\n(unreachable)" if expect[f] == "unreachable" else "") for f in families],
                       fontsize=8, rotation=30, ha="right")
    ax.set_ylim(0, 101)
    ax.yaxis.set_major_formatter(PercentFormatter(100))
    ax.set_ylabel("episodes")
    ax.grid(axis="y", alpha=0.3, lw=0.5)
    counts = {r.get("scenarios") for r in rows}
    ax.set_title(title if title is not None else
                 "Outcomes per family: success (solid), unreachable/gave up (hatched), collision (black), timeout (grey)"
                 + (f"; {counts.pop()} scenarios each" if len(counts) == 1 else ""), fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False, borderaxespad=0.0)
    return _save(fig, path)


# -- an episode as an animation ------------------------------------------------------------------

#: At most this many frames in an animation (longer episodes show every k-th tick, in real time).
ANIMATION_MAX_FRAMES = 300
#: Dots per inch of an animation's frames (a 8 x 4.6 in figure: 640 x 368 pixels).
ANIMATION_DPI = 80


def check_animation_format(path: str | os.PathLike) -> str:
    """The matplotlib writer for an animation named ``path``: ``pillow`` for ``.gif``, ``ffmpeg``
    for ``.mp4``. ValueError naming the path for another extension; RuntimeError saying what is
    missing when ffmpeg is not installed for an ``.mp4``."""
    from matplotlib import animation, rcParams

    suffix = Path(path).suffix.lower()
    if suffix not in ANIMATION_FORMATS:
        raise ValueError(f"{os.fspath(path)}: an animation is written as {' or '.join(ANIMATION_FORMATS)}; "
                         + (f"not {Path(path).suffix!r}" if suffix else "give the file one of these extensions"))
    writer = ANIMATION_FORMATS[suffix]
    if writer == "ffmpeg" and not animation.writers.is_available("ffmpeg"):
        _use_bundled_ffmpeg()
    if writer == "ffmpeg" and not animation.writers.is_available("ffmpeg"):
        raise RuntimeError(f"{os.fspath(path)}: writing an .mp4 needs the ffmpeg program, which is not installed "
                           f"(matplotlib looks for {rcParams['animation.ffmpeg_path']!r} on PATH); install it "
                           "(apt-get install ffmpeg, brew install ffmpeg) or write a .gif instead")
    return writer


def _use_bundled_ffmpeg() -> None:
    """Point matplotlib at the ffmpeg program of the ``video`` extra (imageio-ffmpeg ships one in
    its wheel) when there is none on PATH; nothing if that extra is not installed."""
    from matplotlib import rcParams

    try:
        import imageio_ffmpeg

        exe = imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):  # not installed, or its binary is missing
        return
    if rcParams["animation.ffmpeg_path"] == "ffmpeg":  # the default, not the user's own choice
        rcParams["animation.ffmpeg_path"] = exe


def animation_frames(ticks: int, max_frames: int = ANIMATION_MAX_FRAMES) -> list[int]:
    """The ticks an animation of an episode of ``ticks`` ticks shows: every k-th from the start,
    k as small as keeps them to ``max_frames``, and always the last one."""
    stride = max(1, math.ceil((ticks + 1) / max(1, max_frames - 1)))
    frames = list(range(0, ticks + 1, stride))
    if frames[-1] != ticks:
        frames.append(ticks)
    return frames


def animate_episode(episode: Episode, scenario: Scenario, params: Params, path: str | os.PathLike,
                    max_frames: int = ANIMATION_MAX_FRAMES, dpi: int = ANIMATION_DPI) -> Path:
    """Write ``episode`` as an animation at ``path``: a GIF (Pillow) or an MP4 (ffmpeg), by its
    extension (:func:`check_animation_format`).

    Each frame shows the field to scale, the obstacles where they are at that tick (with their
    not-safe rings), the goal pursued, the robot coloured by its zone, its path so far coloured
    by zone, and the time and the cognitive level's last event; the last frame names the
    outcome. Frames are the ticks of :func:`animation_frames`, played in real time (one tick
    lasts ``params.dt``). Made in a temporary folder, then written atomically; returns the path.
    """
    import tempfile

    from matplotlib import animation

    writer_name = check_animation_format(path)
    output_target(path)
    frames = animation_frames(episode.ticks, max_frames)
    stride = frames[1] - frames[0] if len(frames) > 1 else 1
    fps = 1.0 / (params.dt * stride)
    fig = _new_figure(8.0, 4.6)
    ax = fig.add_subplot()
    length, width = scenario.field_length, scenario.field_width
    field = Rectangle((0.0, 0.0), length, width, facecolor="#f4f8f2", edgecolor="0.2", lw=1.2, zorder=0)
    ax.add_patch(field)
    ax.set_xlim(-0.1, length + 0.1)
    ax.set_ylim(-0.1, width + 0.1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    rings, bodies = [], []
    for i, obstacle in enumerate(scenario.obstacles):
        centre = episode.obstacles[0, i]
        ring = Circle(centre, params.rad_nz + obstacle.radius - params.obstacle_radius, facecolor="tab:orange",
                      alpha=0.08, edgecolor="tab:orange", lw=0.6, zorder=1)
        body = Circle(centre, obstacle.radius, facecolor=MOVING_COLOUR if obstacle.moving else STATIC_COLOUR,
                      edgecolor="black", lw=0.6, zorder=3)
        ax.add_patch(ring)
        ring.set_clip_path(field)
        ax.add_patch(body)
        rings.append(ring)
        bodies.append(body)
    segments = np.stack([episode.robot[:-1], episode.robot[1:]], axis=1)
    colours = [ZONE_COLOURS.get(int(z), "black") for z in episode.zones]
    path_so_far = LineCollection([], linewidths=2.0, capstyle="round", zorder=5)
    ax.add_collection(path_so_far)
    goal_ring = Circle(episode.goal[0], params.rad_vz, fill=False, edgecolor="tab:blue", ls="--", lw=0.7, zorder=4)
    ax.add_patch(goal_ring)
    (goal_dot,) = ax.plot(*episode.goal[0], marker="o", ms=7, mfc="gold", mec="black", mew=0.8, ls="none", zorder=7)
    robot = Circle(episode.robot[0], params.robot_radius, facecolor=ZONE_COLOURS[SAFE], edgecolor="black",
                   lw=1.2, zorder=6)
    ax.add_patch(robot)
    status = ax.text(0.01, 0.99, "", transform=ax.transAxes, ha="left", va="top", fontsize=8, zorder=9,
                     bbox=dict(facecolor="white", alpha=0.8, edgecolor="none", pad=2))
    name = _title(episode, episode.scenario or scenario.name).split(" · ")
    heading = " · ".join(name[:2])

    def draw(tick: int) -> None:
        for i, (ring, body) in enumerate(zip(rings, bodies)):
            ring.center = body.center = episode.obstacles[tick, i]
        path_so_far.set_segments(segments[:tick])
        path_so_far.set_color(colours[:tick])
        goal_ring.center = episode.goal[tick]
        goal_dot.set_data([episode.goal[tick, 0]], [episode.goal[tick, 1]])
        robot.center = episode.robot[tick]
        zone = int(episode.zones[min(tick, len(episode.zones) - 1)]) if len(episode.zones) else SAFE
        if tick == episode.ticks and episode.outcome in ("success", "collision"):  # where it ended
            zone = VICTORY if episode.outcome == "success" else COLLISION
        robot.set_facecolor(ZONE_COLOURS.get(zone, "black"))
        last = [f"{meta}: {what}" for t, meta, what in episode.events if t <= tick][-1:]
        status.set_text("\n".join([f"t = {tick * params.dt:.1f} s", *last]))
        end = f" · {episode.outcome} at t = {episode.time:.1f} s" if tick == episode.ticks else ""
        ax.set_title((heading + end).encode("utf-8", "backslashreplace").decode("utf-8"), fontsize=10)

    writer = animation.writers[writer_name](fps=fps)
    with tempfile.TemporaryDirectory(prefix="qlkb-animation-") as folder:
        scratch = Path(folder) / ("frames" + Path(path).suffix.lower())
        with writer.saving(fig, str(scratch), dpi):
            for tick in frames:
                draw(tick)
                writer.grab_frame()
        data = scratch.read_bytes()
    return write_atomically(path, data)

"""Figures for papers: .png/.pdf/.svg by extension (same seed, same bytes), Figure 6 zoomed with
distinct markers and `agent:`/`kb:` labels, and episodes as GIF animations."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner
from matplotlib.figure import Figure
from PIL import Image

from qlkb.cli import main
from qlkb.experiments import figures
from qlkb.experiments.figures import (
    animate_episode,
    animation_frames,
    check_animation_format,
    check_figure_format,
    draw_success,
    plot_field,
    plot_success,
    plot_timeline,
    success_ylim,
)
from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import STOP, Command, run_episode
from qlkb.reactive.world import random_scenario

from .conftest import ROOT

PARAMS, SIM = Params(), SimParams()
MAGIC = {".png": b"\x89PNG\r\n\x1a\n", ".pdf": b"%PDF-", ".svg": b"<?xml"}


class Straight:
    name = "straight"

    def reset(self, scenario, params, sim) -> None:
        pass

    def act(self, view) -> Command:
        if view.sensed.zone == 2:  # victory
            return Command(STOP, advance=True)
        return Command(view.sensed.direction, events=(("escape", f"tick {view.tick}"),) if view.tick == 5 else ())


@pytest.fixture(scope="module")
def episode():
    scenario = random_scenario(3, 2, 5, PARAMS, SIM)
    return run_episode(scenario, Straight(), PARAMS, SIM), scenario


def _rows(high: bool = True, bodies=("omni",)):
    rows = []
    for body in bodies:
        suffix = "" if body == "omni" else f"@{body}"
        for controller, kb in (("agent", "goto_ball_500000"), ("kb", "goto_ball_500000"), ("agent", "goto_ball_10000"),
                               ("greedy", ""), ("potential_field", "")):
            for n in (3, 5, 7):
                p = 1.0 - (0.001 * n if high else 0.05 * n) * (1.3 if not kb else 1)
                rows.append({"controller": controller + suffix, "kb": kb, "body": body, "obstacles": n,
                             "scenarios": 500, "success": p, "success_lo": p - 0.004, "success_hi": min(1.0, p + 0.003)})
    return rows


@pytest.mark.parametrize("suffix", [".pdf", ".SVG"])
def test_each_figure_is_written_in_the_format_of_its_extension_without_a_date(episode, suffix, tmp_path):
    ep, scenario = episode
    for name, draw in (("field", lambda p: plot_field(ep, scenario, PARAMS, p)),
                       ("timeline", lambda p: plot_timeline(ep, PARAMS, p))):
        data = draw(tmp_path / f"{name}{suffix}").read_bytes()
        assert data.startswith(MAGIC[suffix.lower()]), name
        assert b"CreationDate" not in data and b"<dc:date>" not in data and b"Matplotlib v" not in data
    again = plot_field(ep, scenario, PARAMS, tmp_path / f"again{suffix}").read_bytes()
    assert again == (tmp_path / f"field{suffix}").read_bytes()
    png = plot_success(_rows(), tmp_path / "success.png").read_bytes()
    assert png.startswith(MAGIC[".png"]) and b"Software" not in png
    assert check_figure_format("F.Png") == "png" and check_figure_format("f.svg") == "svg"


def test_pdf_and_svg_are_the_same_bytes_from_another_process(tmp_path):
    """The SVG's ids are salted and hashed (svg.hashsalt): without the fixed salt they differ per run."""
    here = {s: plot_success(_rows(), tmp_path / f"here{s}").read_bytes() for s in (".pdf", ".svg")}
    assert here[".pdf"].startswith(MAGIC[".pdf"]) and here[".svg"].startswith(MAGIC[".svg"])
    script = ("import sys; from tests.test_figure_formats import _rows; from qlkb.experiments.figures import "
              "plot_success; [plot_success(_rows(), sys.argv[1] + s) for s in ('.pdf', '.svg')]")
    subprocess.run([sys.executable, "-c", script, str(tmp_path / "there")], check=True, cwd=ROOT)
    for s in (".pdf", ".svg"):
        assert (tmp_path / f"there{s}").read_bytes() == here[s], s
    assert b'id="' in here[".svg"]  # it has ids, which the salt fixes


@pytest.mark.parametrize("name", ["f.jpg", "f", "f.png.txt", "f.eps"])
def test_other_extensions_are_refused_before_drawing(name, tmp_path, episode):
    with pytest.raises(ValueError, match=r"a figure is written as \.png, \.pdf, \.svg"):
        check_figure_format(name)
    with pytest.raises(ValueError, match="a figure is written as"):
        plot_field(*episode, PARAMS, tmp_path / name)
    assert not (tmp_path / name).exists()


def test_cli_refuses_a_figure_extension_it_cannot_write_with_a_usage_error(tmp_path):
    res = CliRunner().invoke(main, ["simulate", "--controller", "greedy", "--plot", str(tmp_path / "f.jpg")])
    assert res.exit_code == 2 and "--plot" in res.output and "not '.jpg'" in res.output
    assert "Traceback" not in res.output and not list(tmp_path.iterdir())
    res = CliRunner().invoke(main, ["evaluate", "--controllers", "", "--baselines", "greedy", "--scenarios", 1,
                                    "--obstacles", 1, "--plot", str(tmp_path / "f6.gif")])
    assert res.exit_code == 2 and "--plot" in res.output and "not '.gif'" in res.output


def test_figure6_zooms_to_rates_at_99_to_100_percent():
    ax = Figure().add_subplot()
    draw_success(ax, _rows(high=True))
    bottom, top = ax.get_ylim()
    lowest = 100 * min(r["success_lo"] for r in _rows(high=True))
    assert 98.0 <= bottom < lowest and 100.0 < top <= 100.5  # not the 90-101.5 % of before
    spread = Figure().add_subplot()
    draw_success(spread, _rows(high=False))
    assert spread.get_ylim()[0] <= 100 * min(r["success_lo"] for r in _rows(high=False))
    assert success_ylim(0.0)[0] == 0.0 and success_ylim(1.0)[0] >= 99.5
    for lowest in np.linspace(0.0, 1.0, 41):
        bottom, top = success_ylim(float(lowest))
        assert 0.0 <= bottom <= 100 * lowest and top > 100.0


def test_figure6_ylim_is_honoured_and_checked():
    ax = Figure().add_subplot()
    draw_success(ax, _rows(), ylim=(95.0, 100.5))
    assert ax.get_ylim() == (95.0, 100.5)
    with pytest.raises(ValueError, match="bottom < top"):
        draw_success(Figure().add_subplot(), _rows(), ylim=(100.0, 90.0))


def test_figure6_series_have_distinct_markers_and_labels_that_keep_agent_and_kb():
    ax = Figure().add_subplot()
    labels = draw_success(ax, _rows())
    assert labels == ["agent: goto_ball_10000", "agent: goto_ball_500000", "kb: goto_ball_500000", "greedy",
                      "potential_field"]
    lines = [c.lines[0] for c in ax.containers]  # one errorbar container a series
    markers = [line.get_marker() for line in lines]
    assert len(set(markers[:3])) == 3  # each KB series its own marker
    assert all(line.get_markerfacecolor() == "white" for line in lines[3:])  # baselines hollow
    assert [c.get_label() for c in ax.containers] == labels


def test_figure6_title_names_the_body_or_bodies(tmp_path):
    assert "omni body" in figures._success_title(_rows())
    assert "omni and humanoid bodies" in figures._success_title(_rows(bodies=("omni", "humanoid")))
    assert "500 scenarios per point" in figures._success_title(_rows())


def test_evaluate_plot_with_ylim_and_a_bad_ylim(tmp_path):
    args = ["evaluate", "--controllers", "", "--baselines", "greedy", "--scenarios", 2, "--obstacles", 2, "--quiet"]
    res = CliRunner().invoke(main, [*args, "--plot", str(tmp_path / "f6.svg"), "--ylim", "50,100.5"])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "f6.svg").read_bytes().startswith(b"<?xml")
    for bad, message in (("100,50", "0 <= BOTTOM < TOP"), ("a,b", "BOTTOM,TOP")):
        res = CliRunner().invoke(main, [*args, "--plot", str(tmp_path / "g.png"), "--ylim", bad])
        assert res.exit_code == 2 and message in res.output, res.output
    res = CliRunner().invoke(main, [*args, "--ylim", "0,100"])
    assert res.exit_code == 2 and "goes with --plot" in res.output


def test_animation_frames_keep_the_last_tick_and_the_bound():
    assert animation_frames(0) == [0]
    assert animation_frames(10, 300) == list(range(11))
    for ticks in (1, 7, 299, 300, 301, 899, 5000):
        frames = animation_frames(ticks, 300)
        assert frames[0] == 0 and frames[-1] == ticks and len(frames) <= 300 and frames == sorted(set(frames))


def test_animate_writes_a_gif_of_the_episode_frame_by_frame(episode, tmp_path):
    ep, scenario = episode
    gif = animate_episode(ep, scenario, PARAMS, tmp_path / "run.gif", max_frames=6)
    data = gif.read_bytes()
    assert data[:6] == b"GIF89a"
    frames = animation_frames(ep.ticks, 6)
    with Image.open(gif) as image:
        assert image.size == (640, 368) and image.n_frames == len(frames)
        stride = frames[1] - frames[0]
        assert image.info["duration"] == int(1000 * PARAMS.dt * stride)  # real time
        image.seek(0)
        first = np.asarray(image.convert("RGB")).copy()
        image.seek(image.n_frames - 1)
        last = np.asarray(image.convert("RGB")).copy()
    assert (first != last).any(axis=2).sum() > 200  # the robot moved, its path grew
    assert animate_episode(ep, scenario, PARAMS, tmp_path / "again.gif", max_frames=6).read_bytes() == data


def test_mp4_without_ffmpeg_says_what_is_missing(monkeypatch, tmp_path):
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    with pytest.raises(RuntimeError, match="needs the ffmpeg program, which is not installed"):
        check_animation_format(tmp_path / "run.mp4")
    res = CliRunner().invoke(main, ["simulate", "--controller", "greedy", "--animate", str(tmp_path / "run.mp4")])
    assert res.exit_code == 1 and "ffmpeg" in res.output and "Traceback" not in res.output
    assert not (tmp_path / "run.mp4").exists()


def test_animate_refuses_other_extensions(tmp_path):
    res = CliRunner().invoke(main, ["simulate", "--controller", "greedy", "--animate", str(tmp_path / "run.avi")])
    assert res.exit_code == 2 and "--animate" in res.output and ".gif or .mp4" in res.output


def test_animate_writes_an_mp4_with_the_bundled_ffmpeg(episode, tmp_path):
    """Without ffmpeg on PATH, the video extra's own (imageio-ffmpeg) writes the .mp4."""
    from matplotlib import rcParams

    ep, scenario = episode
    old = rcParams["animation.ffmpeg_path"]
    try:
        rcParams["animation.ffmpeg_path"] = "ffmpeg"  # the default: not on this machine's PATH
        mp4 = animate_episode(ep, scenario, PARAMS, tmp_path / "run.mp4", max_frames=6)
    finally:
        rcParams["animation.ffmpeg_path"] = old
    data = mp4.read_bytes()
    assert data[4:8] == b"ftyp" and len(data) > 1000

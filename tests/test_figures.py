"""The section 4 figures: each writes a readable PNG, of the right shape, byte for byte reproducible."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.image import imread

from qlkb.experiments.figures import _group_series, plot_field, plot_success, plot_timeline
from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import STOP, Command, Episode, View, reached, run_episode
from qlkb.reactive.world import random_scenario

PARAMS = Params()
SIM = SimParams()


class Straight:
    """Heads straight for the goal (or, with ``ram``, for the closest obstacle), blind to danger.

    Every ``every`` ticks it reports a made-up cognitive-level event, alternating two meta-rules.
    """

    def __init__(self, ram: bool = False, every: int = 0):
        self.name = "ram" if ram else "straight"
        self.ram = ram
        self.every = every

    def reset(self, scenario, params, sim) -> None:
        pass

    def act(self, view: View) -> Command:
        tick, sensed = view.tick, view.sensed
        events = ()
        if self.every and tick and tick % self.every == 0:
            events = ((("escape", "wait_for_clear")[tick // self.every % 2], f"tick {tick}"),)
        if reached(sensed):
            return Command(STOP, advance=True, events=events)
        if self.ram and sensed.closest >= 0:
            return Command(sensed.obstacle_direction, events=events)
        return Command(sensed.direction, events=events)


def _run(controller, n_obstacles=8, n_dynamic=3, seed=4, n_goals=1):
    scenario = random_scenario(n_obstacles, n_dynamic, seed, PARAMS, SIM, n_goals=n_goals)
    return run_episode(scenario, controller, PARAMS, SIM), scenario


@pytest.fixture(scope="module")
def eventful():
    """A two-goal episode with events and goal changes."""
    return _run(Straight(every=7), n_goals=2)


@pytest.fixture(scope="module")
def collision():
    episode, scenario = _run(Straight(ram=True), n_dynamic=0, seed=2)
    assert episode.outcome == "collision"
    return episode, scenario


def _png_shape(path) -> tuple[int, int]:
    image = imread(path)
    assert image.ndim == 3 and image.shape[2] in (3, 4)
    return image.shape[:2]


def _rows(kbs=("goto_ball_500000", "goto_ball_5000", "goto_ball_50000"), baselines=("greedy",)):
    rows = []
    for series, (controller, kb) in enumerate([("agent", kb) for kb in kbs] + [(b, "") for b in baselines]):
        for n in range(3, 10):
            p = max(0.05, 1.0 - 0.04 * n - 0.03 * series)
            rows.append({"controller": controller, "kb": kb, "obstacles": n, "dynamic": n // 2,
                         "scenarios": 500, "success": p, "success_lo": max(0.0, p - 0.04),
                         "success_hi": min(1.0, p + 0.04)})
    return rows


def test_field_is_wider_than_tall_and_reproducible(eventful, tmp_path):
    episode, scenario = eventful
    first = plot_field(episode, scenario, PARAMS, tmp_path / "sub" / "field.png")
    second = plot_field(episode, scenario, PARAMS, tmp_path / "again.png")
    assert first == tmp_path / "sub" / "field.png"
    height, width = _png_shape(first)
    assert width > 1.3 * height
    assert first.read_bytes() == second.read_bytes()


def test_field_changes_with_the_episode(eventful, collision, tmp_path):
    a = plot_field(*eventful, PARAMS, tmp_path / "a.png")
    b = plot_field(*collision, PARAMS, tmp_path / "b.png")
    assert a.read_bytes() != b.read_bytes()


def test_field_draws_a_collision_and_events(eventful, collision, tmp_path):
    episode, scenario = eventful
    assert {name for _, name, _ in episode.events} == {"escape", "wait_for_clear", "goal_reached"}
    assert len(set(episode.goal_index)) == 2 and scenario.n_dynamic == 3
    assert collision[0].contact_obstacle >= 0
    for name, (episode, scenario) in (("events", eventful), ("collision", collision)):
        height, width = _png_shape(plot_field(episode, scenario, PARAMS, tmp_path / f"{name}.png", title=name))
        assert width > height


def test_success_series_order():
    rows = [{"controller": c, "kb": kb, "obstacles": 3, "success": 0.5}
            for c, kb in [("greedy", ""), ("agent", "goto_ball_500000"), ("agent", "goto_ball_5000"),
                          ("agent", "goto_ball_50000"), ("agent", "custom")]]
    assert list(_group_series(rows)) == [("agent", "goto_ball_5000"), ("agent", "goto_ball_50000"),
                                         ("agent", "goto_ball_500000"), ("agent", "custom"), ("greedy", "")]


def test_field_copes_with_an_empty_field(tmp_path):
    episode, scenario = _run(Straight(), n_obstacles=0, n_dynamic=0)
    assert episode.outcome == "success"
    _png_shape(plot_field(episode, scenario, PARAMS, tmp_path / "empty.png"))


def test_timeline_shape_and_reproducibility(eventful, collision, tmp_path):
    episode, _ = eventful
    first = plot_timeline(episode, PARAMS, tmp_path / "t" / "timeline.png")
    second = plot_timeline(episode, PARAMS, tmp_path / "timeline2.png")
    height, width = _png_shape(first)
    assert width > height
    assert first.read_bytes() == second.read_bytes()
    _png_shape(plot_timeline(collision[0], PARAMS, tmp_path / "collision.png"))


def test_timeline_of_a_zero_tick_episode(tmp_path):
    robot = np.array([[1.0, 1.0]])
    episode = Episode(outcome="timeout", ticks=0, time=0.0, goals_reached=0, robot=robot,
                      goal=np.array([[2.0, 2.0]]), obstacles=np.zeros((1, 0, 2)),
                      zones=np.zeros(0, dtype=np.int64), actions=np.zeros(0, dtype=np.int64),
                      goal_index=np.zeros(0, dtype=np.int64))
    _png_shape(plot_timeline(episode, PARAMS, tmp_path / "zero.png"))


@pytest.mark.parametrize("kbs, baselines", [
    (("goto_ball_500000",), ()),
    ((), ("greedy",)),
    (tuple(f"goto_ball_{10 ** k}" for k in range(2, 14)), ("greedy", "random")),
])
def test_success_series_counts(kbs, baselines, tmp_path):
    rows = _rows(kbs, baselines)
    first = plot_success(rows, tmp_path / "s" / "success.png")
    height, width = _png_shape(first)
    assert width > height
    assert first.read_bytes() == plot_success(list(reversed(rows)), tmp_path / "again.png").read_bytes()


def test_success_without_bounds_and_with_a_single_point(tmp_path):
    rows = [{"controller": "agent", "kb": "goto_ball_5000", "obstacles": 5, "success": 1.0}]
    _png_shape(plot_success(rows, tmp_path / "one.png"))


def test_success_rejects_duplicates_and_nothing(tmp_path):
    rows = _rows(("goto_ball_5000",), ())
    with pytest.raises(ValueError, match="two rows"):
        plot_success(rows + rows[:1], tmp_path / "dup.png")
    with pytest.raises(ValueError):
        plot_success([], tmp_path / "none.png")

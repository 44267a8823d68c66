"""The Gymnasium environment: compliance, registration, determinism, eq. 3 rewards, the autopilot."""

import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils import seeding
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings, strategies as st

from qlkb.learning.abstraction import ZONE_NAMES, compass, region, state_index
from qlkb.learning.reward import reward
from qlkb.params import SimParams
from qlkb.reactive.gym_env import ENV_ID, NavigationEnv, register_envs
from qlkb.reactive.world import random_scenario

#: Every value eq. 3 can take.
EQ3_VALUES = {4.0, 3.0, 2.0, 1.0, 0.0, -1.0, -2.0, -3.0, -4.0}
ZONE = {name: i for i, name in enumerate(ZONE_NAMES)}
WORLDS = [dict(n_obstacles=1, n_dynamic=0), dict(n_obstacles=5, n_dynamic=2)]


def eq1_observation(env):
    """Eq. 1 minus one, from the positions: goal quadrant and closest obstacle's (all of one radius)."""
    robot, goal, obstacles = env.robot_xy, env.goal_xy, env.obstacles_xy
    closest = obstacles[np.argmin(np.hypot(*(obstacles - robot).T))]
    return state_index(region(*(goal - robot)), region(*(closest - robot))) - 1


def run(env, seed, actions=None, rng_seed=0):
    """One episode with the given actions (then random ones): [(obs, reward, terminated, truncated, info)]."""
    rng = np.random.default_rng(rng_seed)
    obs, info = env.reset(seed=seed)
    out = [(obs, 0.0, False, False, info)]
    k = 0
    while not (out[-1][2] or out[-1][3]):
        a = actions[k] if actions is not None and k < len(actions) else int(rng.integers(8))
        out.append(env.step(a))
        k += 1
    return out


@pytest.mark.parametrize("autopilot", [True, False])
@pytest.mark.parametrize("world", WORLDS, ids=["1obs", "5obs2dyn"])
def test_check_env_passes(world, autopilot):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checker reports problems as warnings
        check_env(gymnasium.make(ENV_ID, safe_autopilot=autopilot, **world).unwrapped)


def test_check_env_passes_with_ansi_render():
    env = gymnasium.make(ENV_ID, render_mode="ansi").unwrapped
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env)
    env.reset(seed=3)
    text = env.render()
    assert text.count("R") + text.count("X") >= 1 and "zone not_safe" in text


def test_make_by_id_after_import():
    env = gymnasium.make(ENV_ID, n_obstacles=5, n_dynamic=2)
    assert isinstance(env.unwrapped, NavigationEnv)
    assert env.unwrapped.n_obstacles == 5 and env.unwrapped.n_dynamic == 2
    obs, info = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    obs, r, terminated, truncated, info = env.step(0)
    assert env.observation_space.contains(obs)
    assert env.spec.max_episode_steps is None  # the env's own time limit, in simulated time


def test_register_envs_is_idempotent():
    spec = gymnasium.spec(ENV_ID)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # gymnasium warns when an id is registered twice
        register_envs()
        register_envs()
    assert gymnasium.spec(ENV_ID) == spec


def test_make_with_module_prefix_in_a_fresh_interpreter():
    code = ("import sys, gymnasium\n"
            "env = gymnasium.make('qlkb.reactive.gym_env:qlkb/Navigation-v0')\n"
            "obs, info = env.reset(seed=0)\n"
            "assert 0 <= obs < 16 and info['zone'] == 'not_safe'\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


@pytest.mark.parametrize("autopilot", [True, False])
@pytest.mark.parametrize("world", WORLDS, ids=["1obs", "5obs2dyn"])
def test_same_seed_same_trajectory(world, autopilot):
    def trajectory(seed):
        env = NavigationEnv(safe_autopilot=autopilot, **world)
        return [(o, r, te, tr, i["tick"], i["d_rg"], i["d_ro"]) for o, r, te, tr, i in run(env, seed)]

    assert trajectory(11) == trajectory(11)
    assert len({tuple(trajectory(s)) for s in (11, 12, 13)}) == 3


def test_reset_without_seed_continues_the_stream():
    env = NavigationEnv()
    env.reset(seed=5)
    first = env.scenario
    env.reset()
    assert env.scenario != first
    env.reset(seed=5)
    assert env.scenario == first


@pytest.mark.parametrize("max_time", [5.0, 20.0])
@pytest.mark.parametrize("autopilot", [True, False])
@pytest.mark.parametrize("world", WORLDS, ids=["1obs", "5obs2dyn"])
def test_random_episodes_end_within_the_time_limit(world, autopilot, max_time):
    env = NavigationEnv(sim=SimParams(max_time=max_time), safe_autopilot=autopilot, **world)
    limit = env.max_ticks
    assert limit == round(max_time / env.params.dt)
    outcomes = set()
    for seed in range(8):
        steps = run(env, seed)
        obs, r, terminated, truncated, info = steps[-1]
        assert len(steps) - 1 <= limit and info["tick"] <= limit
        assert terminated != truncated
        assert info["outcome"] == ("timeout" if truncated else "success" if info["zone"] == "victory"
                                   else "collision")
        if truncated:
            assert info["tick"] == limit
        assert all(i["tick"] <= limit for *_, i in steps)
        for o, *_ in steps:
            assert isinstance(o, int) and 0 <= o < 16
        with pytest.raises(RuntimeError, match=r"the episode has ended; call reset\(\)"):
            env.step(0)
        outcomes.add(info["outcome"])
    if not autopilot:
        assert "timeout" in outcomes  # a random walk rarely gets anywhere in 20 s


@pytest.mark.parametrize("world", WORLDS, ids=["1obs", "5obs2dyn"])
def test_rewards_are_eq3_of_each_move(world):
    """Without the autopilot one step is one move: its reward is eq. 3 of the two percepts."""
    env = NavigationEnv(safe_autopilot=False, **world)
    for seed in range(5):
        steps = run(env, seed)
        for (_, _, _, _, i0), (_, r, _, _, i1) in zip(steps, steps[1:]):
            expected = reward(ZONE[i0["zone"]], ZONE[i1["zone"]], i0["d_ro"], i1["d_ro"], i0["d_rg"], i1["d_rg"])
            assert r == expected and i1["move_rewards"] == (expected,)
            assert i1["tick"] == i0["tick"] + 1 and i1["autopilot_moves"] == 0


@pytest.mark.parametrize("world", WORLDS, ids=["1obs", "5obs2dyn"])
def test_autopilot_is_rule_17_between_the_agents_moves(world):
    """The autopilot env is the manual env driven towards the goal in the safe zone, steps summed."""
    auto = NavigationEnv(safe_autopilot=True, **world)
    manual = NavigationEnv(safe_autopilot=False, **world)
    for seed in range(4):
        actions = [int(a) for a in np.random.default_rng(seed).integers(8, size=2000)]
        steps = run(auto, seed, actions)
        obs, info = manual.reset(options={"scenario": auto.scenario})
        while info["tick"] < steps[0][4]["tick"]:  # reset's autopilot walk
            assert info["zone"] == "safe"
            assert info["goal_direction"] == compass(*(manual.goal_xy - manual.robot_xy))
            obs, r, te, tr, info = manual.step(info["goal_direction"])
        assert (obs, info["tick"]) == (steps[0][0], steps[0][4]["tick"])
        for a, (obs_a, r_a, te_a, tr_a, info_a) in zip(actions, steps[1:]):
            obs, r, te, tr, info = manual.step(a)
            total, moves = r, [r]
            while info["zone"] == "safe" and not (te or tr):
                obs, r, te, tr, info = manual.step(info["goal_direction"])
                total += r
                moves.append(r)
            assert (obs, te, tr, info["tick"]) == (obs_a, te_a, tr_a, info_a["tick"])
            assert info_a["move_rewards"] == tuple(moves) and r_a == pytest.approx(total)
            assert len(moves) == 1 + info_a["autopilot_moves"]
            assert set(moves) <= EQ3_VALUES


@settings(max_examples=25)
@given(seed=st.integers(0, 2**32 - 1), world=st.sampled_from(WORLDS),
       actions=st.lists(st.integers(0, 7), max_size=40))
def test_autopilot_observations_are_not_safe_states(seed, world, actions):
    env = NavigationEnv(safe_autopilot=True, **world)
    obs, info = env.reset(seed=seed)
    assert info["zone"] == "not_safe"
    assert obs == eq1_observation(env)
    for a in actions:
        obs, r, terminated, truncated, info = env.step(a)
        assert obs == eq1_observation(env)
        assert sum(info["move_rewards"]) == pytest.approx(r)
        assert set(info["move_rewards"]) <= EQ3_VALUES
        if terminated or truncated:
            assert not terminated or info["zone"] in ("victory", "collision")
            break
        assert info["zone"] == "not_safe"


def test_a_given_scenario_the_autopilot_finishes_is_refused():
    env = NavigationEnv()
    seed = next(s for s in range(100) if env.reset(seed=s)[1]["redraws"] > 0)
    rng, _ = seeding.np_random(seed)  # what reset(seed=seed) seeds np_random with
    first = random_scenario(1, 0, int(rng.integers(2**63)), env.params, env.sim)
    env.reset(seed=seed)
    assert env.scenario != first  # the first draw was discarded
    with pytest.raises(ValueError, match="before the agent's first decision"):
        env.reset(options={"scenario": first})


def test_bad_arguments():
    with pytest.raises(ValueError, match=r"need 0 <= n_dynamic \(2\) <= n_obstacles \(1\)"):
        NavigationEnv(n_obstacles=1, n_dynamic=2)
    with pytest.raises(ValueError, match="needs at least one obstacle"):
        NavigationEnv(n_obstacles=0)
    with pytest.raises(ValueError, match="render_mode must be None or one of"):
        NavigationEnv(render_mode="video")
    env = NavigationEnv()
    with pytest.raises(RuntimeError, match=r"call reset\(\) before step\(\)"):
        env.step(0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be an int in 0..7, not 8"):
        env.step(8)


def test_tabular_q_learning_runs_end_to_end():
    """A few hundred episodes of ε-greedy tabular Q-learning on the paper's training task."""
    env = gymnasium.make(ENV_ID)
    q = np.zeros((16, 8))
    rng = np.random.default_rng(0)
    alpha, gamma, epsilon = 0.1, 0.9, 0.2
    outcomes = {}
    for episode in range(300):
        s, info = env.reset(seed=episode)
        done = False
        while not done:
            a = int(rng.integers(8)) if rng.random() < epsilon else int(np.argmax(q[s]))
            s1, r, terminated, truncated, info = env.step(a)
            target = r if terminated else r + gamma * q[s1].max()
            q[s, a] += alpha * (target - q[s, a])
            s, done = s1, terminated or truncated
        outcomes[info["outcome"]] = outcomes.get(info["outcome"], 0) + 1
    assert sum(outcomes.values()) == 300 and "running" not in outcomes
    assert np.count_nonzero(q) >= 16  # many (state, action) pairs were updated
    assert outcomes.get("success", 0) > 0


def test_moves_are_the_simulators_and_obstacles_move_every_tick():
    """One compass move is speed·dt, clipped at the walls with the robot's radius; dynamic obstacles move."""
    from qlkb.reactive.world import Goal, Obstacle, Scenario

    scenario = Scenario(6.05, 4.05, robot=(1.0, 3.8), goals=(Goal(5.0, 0.5),),
                        obstacles=(Obstacle(5.5, 3.5), Obstacle(3.0, 1.0, vx=0.2, vy=0.1)))
    env = NavigationEnv(n_obstacles=2, n_dynamic=1, safe_autopilot=False)
    env.reset(options={"scenario": scenario})
    step = env.params.step_length
    env.step(2)  # east
    assert env.robot_xy == pytest.approx([1.0 + step, 3.8])
    env.step(1)  # northeast
    assert env.robot_xy == pytest.approx([1.0 + step + step * 0.5**0.5, 3.8 + step * 0.5**0.5])
    for _ in range(10):
        env.step(0)  # north, into the wall
    assert env.robot_xy[1] == 4.05 - env.params.robot_radius
    obstacles = env.obstacles_xy
    assert obstacles[0] == pytest.approx([5.5, 3.5])
    assert obstacles[1] == pytest.approx([3.0 + 12 * 0.2 * env.params.dt, 1.0 + 12 * 0.1 * env.params.dt])


def test_contact_is_a_collision_even_in_the_victory_zone():
    from qlkb.reactive.world import Goal, Obstacle, Scenario

    # the robot steps north into the ball's victory zone as a fast obstacle runs into it
    scenario = Scenario(6.05, 4.05, robot=(1.0, 1.0), goals=(Goal(1.0, 1.13),),
                        obstacles=(Obstacle(1.27, 1.05, vx=-1.0),))
    env = NavigationEnv(safe_autopilot=False)
    obs, info = env.reset(options={"scenario": scenario})
    assert info["zone"] == "not_safe" and not info["contact"]
    obs, r, terminated, truncated, info = env.step(0)
    assert info["d_rg"] <= env.params.rad_vz  # eq. 2 alone would say victory
    assert (terminated, truncated, r) == (True, False, -4.0)
    assert (info["zone"], info["outcome"], info["contact"]) == ("collision", "collision", True)


# -- rendering as an image (rgb_array, human) --------------------------------------------------------

def test_check_env_passes_with_rgb_array_render():
    env = gymnasium.make(ENV_ID, n_obstacles=5, n_dynamic=2, render_mode="rgb_array").unwrapped
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env)


def _pixel(env, xy):
    """(row, column) of the point ``xy`` (m) in the env's rgb_array image."""
    from qlkb.reactive.gym_env import _RENDER_MARGIN, RENDER_SCALE

    h = env.render().shape[0]
    return int(h - (xy[1] + _RENDER_MARGIN) * RENDER_SCALE), int((xy[0] + _RENDER_MARGIN) * RENDER_SCALE)


def test_rgb_array_is_the_field_to_scale_and_follows_the_robot():
    from qlkb.reactive.gym_env import _RGB, RENDER_SCALE

    env = NavigationEnv(n_obstacles=3, n_dynamic=1, render_mode="rgb_array", safe_autopilot=False)
    env.reset(seed=2)
    first = env.render()
    assert first.dtype == np.uint8 and first.shape == (432, 640, 3)  # 6.25 x 4.25 m at 100 px/m, padded to 16
    assert first.shape[1] >= (env.params.field_length + 0.2) * RENDER_SCALE
    start = env.robot_xy
    assert tuple(first[_pixel(env, start)]) == _RGB[ZONE_NAMES[ZONE["safe"]]]  # the robot, in its zone's colour
    for k, xy in enumerate(env.obstacles_xy):
        colour = _RGB["moving" if env.scenario.obstacles[k].moving else "static"]
        assert tuple(first[_pixel(env, xy)]) == colour
    for _ in range(6):
        env.step(int(env._sensed.direction))
    after = env.render()
    assert not np.array_equal(first, after)
    assert np.hypot(*(env.robot_xy - start)) > 0.25
    assert tuple(after[_pixel(env, env.robot_xy)]) == _RGB[ZONE_NAMES[env._zone]]
    assert tuple(after[_pixel(env, start)]) == _RGB["trail"]  # where it was: its track
    again = NavigationEnv(n_obstacles=3, n_dynamic=1, render_mode="rgb_array", safe_autopilot=False)
    again.reset(seed=2)
    assert np.array_equal(again.render(), first)  # same seed, same frame


def test_rgb_array_frames_are_collected_by_a_gymnasium_wrapper():
    """RenderCollection keeps every step's frame, as RecordVideo does before it encodes them."""
    from gymnasium.wrappers import RenderCollection

    env = RenderCollection(gymnasium.make(ENV_ID, render_mode="rgb_array"))
    env.reset(seed=0)
    for action in (0, 2, 4):
        env.step(action)
    frames = env.render()
    assert len(frames) == 4 and all(f.shape == (432, 640, 3) for f in frames)
    assert not np.array_equal(frames[0], frames[-1])


def test_human_render_without_a_display_is_refused_with_what_to_use(monkeypatch):
    import qlkb.reactive.gym_env as module

    monkeypatch.setattr(module, "has_display", lambda: False)
    with pytest.raises(ValueError, match="no display here.*render_mode='rgb_array'"):
        NavigationEnv(render_mode="human")
    with pytest.raises(ValueError, match="render_mode must be None or one of"):
        NavigationEnv(render_mode="rgb")


def test_human_render_shows_the_rgb_array_frame_in_a_window(monkeypatch):
    """The window's code path on matplotlib's headless Agg canvas (no display here)."""
    import matplotlib.pyplot as plt

    import qlkb.reactive.gym_env as module

    monkeypatch.setattr(module, "has_display", lambda: True)
    monkeypatch.setattr(NavigationEnv, "metadata", {**NavigationEnv.metadata,  # as made where a display exists
                                                    "render_modes": ["ansi", "rgb_array", "human"]})
    plt.switch_backend("Agg")
    monkeypatch.setattr(plt, "pause", lambda seconds: None)  # Agg cannot wait for a window
    env = NavigationEnv(render_mode="human")
    env.reset(seed=4)  # shows the first frame by itself
    fig, image = env._window
    assert np.array_equal(image.get_array(), env._image())
    env.step(0)
    assert np.array_equal(image.get_array(), env._image()) and env.render() is None
    env.close()
    assert env._window is None and not plt.fignum_exists(fig.number)


def test_record_video_writes_an_mp4_of_an_episode(tmp_path):
    """gymnasium's RecordVideo (moviepy, with the ffmpeg of the video extra) records the
    rgb_array frames of an episode, headless."""
    from gymnasium.wrappers import RecordVideo

    env = RecordVideo(gymnasium.make(ENV_ID, n_obstacles=3, n_dynamic=1, render_mode="rgb_array"),
                      video_folder=str(tmp_path / "videos"), episode_trigger=lambda e: True, disable_logger=True)
    env.reset(seed=3)
    for _ in range(12):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            break
    env.close()
    videos = sorted((tmp_path / "videos").glob("*.mp4"))
    assert len(videos) == 1
    data = videos[0].read_bytes()
    assert data[4:8] == b"ftyp" and len(data) > 1000  # an MP4 file, with frames in it

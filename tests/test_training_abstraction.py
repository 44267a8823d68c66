"""Training over a generalised abstraction: the episode generator with several (moving) obstacles,
the Q-table's size, the visits per state (qlkb.learning.qlearning, docs/method.md)."""

import math

import numpy as np
from click.testing import CliRunner
from hypothesis import example, given, settings, strategies as st

from qlkb.cli import main
from qlkb.learning import rng
from qlkb.learning.qlearning import OVX, OVY, OX, OY, move_obstacles, sample_scenario, train
from qlkb.params import Params

RICH = Params(episodes=400, seed=3, sectors=8, rings=2, motion=True, second_obstacle=True,
              train_obstacles=5, train_moving=2, train_speed_min=0.2, train_speed_max=0.4)


@given(st.integers(0, 2**32), st.integers(1, 6), st.data())
@settings(max_examples=30, deadline=None)
def test_episode_generator_places_every_obstacle_by_the_rules(seed, n, data):
    moving = data.draw(st.integers(0, n))
    p = Params()
    obs = np.zeros((n, 4))
    rx, ry, gx, gy = sample_scenario(rng.seed_state(seed), 0, p.field_length, p.field_width, p.robot_radius,
                                     p.obstacle_radius, p.rad_vz, p.rad_col, p.rad_nz, obs, moving, 0.1, 0.3)
    assert math.dist((rx, ry), (gx, gy)) > p.rad_vz
    for i in range(n):
        centre = (obs[i, OX], obs[i, OY])
        assert math.dist((rx, ry), centre) > p.rad_col and math.dist((gx, gy), centre) > p.rad_col + p.rad_vz
        assert p.obstacle_radius <= centre[0] <= p.field_length - p.obstacle_radius
        assert p.obstacle_radius <= centre[1] <= p.field_width - p.obstacle_radius
        speed = math.hypot(obs[i, OVX], obs[i, OVY])
        if i < moving:
            assert 0.1 - 1e-12 <= speed <= 0.3 + 1e-12
        else:
            assert speed == 0.0


@given(st.lists(st.tuples(st.floats(0, 6), st.floats(0, 4), st.floats(-2, 2), st.floats(-2, 2)), min_size=1,
                max_size=5), st.floats(0.01, 1.0))
def test_moving_obstacles_stay_on_the_field_and_keep_their_speed(rows, dt):
    lo_x, hi_x, lo_y, hi_y = 0.09, 5.96, 0.09, 3.96
    obs = np.array([(min(max(x, lo_x), hi_x), min(max(y, lo_y), hi_y), vx, vy) for x, y, vx, vy in rows])
    speeds = np.hypot(obs[:, OVX], obs[:, OVY])
    for _ in range(20):
        move_obstacles(obs, len(rows), dt, lo_x, hi_x, lo_y, hi_y)
        assert np.all((lo_x <= obs[:, OX]) & (obs[:, OX] <= hi_x) & (lo_y <= obs[:, OY]) & (obs[:, OY] <= hi_y))
    np.testing.assert_allclose(np.hypot(obs[:, OVX], obs[:, OVY]), speeds)


def test_a_rich_abstraction_trains_into_its_state_space_the_same_every_time():
    a, = train(RICH)
    b, = train(RICH)
    assert a.q.shape == (8 * 8 * 2 * 3 * 9, 8)
    assert a.q.tobytes() == b.q.tobytes() and np.array_equal(a.visits, b.visits)
    assert a.victories + a.collisions + a.timeouts == RICH.episodes
    seen = a.state_visits()
    state, least = a.least_visited()
    assert least == seen.min() == seen[state - 1] and seen.sum() == a.visits.sum()
    # the motion and second-obstacle features are learned from: some visited states have an
    # approaching closest obstacle, some a second obstacle within rad_nz
    from qlkb.learning.abstraction import Abstraction

    ab = Abstraction.of(RICH)
    visited = [ab.decode(s + 1) for s in np.flatnonzero(seen)]
    assert any(v[3] == 1 for v in visited) and any(v[4] <= 8 for v in visited)


def test_paper_task_with_one_static_obstacle_is_the_default_episode():
    # the generator's defaults draw exactly the paper's episode: same Q-table bit for bit
    p = Params(episodes=500, seed=5)
    a, = train(p)
    b, = train(p.replace(train_speed_max=0.9))  # no obstacle moves: the speeds are never drawn
    assert a.q.tobytes() == b.q.tobytes()


def test_train_reports_the_least_visited_state(tmp_path):
    res = CliRunner().invoke(main, ["train", "--episodes", "300", "--sectors", "8", "--quiet",
                                    "--out", str(tmp_path / "kb.pl")])
    assert res.exit_code == 0, res.output
    assert "64 states; least visited: state " in res.output


def test_motion_without_moving_training_obstacles_is_refused(tmp_path):
    res = CliRunner().invoke(main, ["train", "--episodes", "10", "--motion", "--out", str(tmp_path / "kb.pl")])
    assert res.exit_code == 2 and "train_moving" in res.output and not (tmp_path / "kb.pl").exists()


def test_the_gymnasium_env_observes_the_state_of_its_abstraction():
    import warnings

    from gymnasium.utils.env_checker import check_env

    from qlkb.learning.abstraction import Abstraction
    from qlkb.reactive.gym_env import NavigationEnv

    p = Params(sectors=8, rings=2, motion=True, train_obstacles=2, train_moving=1)
    env = NavigationEnv(n_obstacles=4, n_dynamic=2, params=p)
    assert env.observation_space.n == Abstraction.of(p).n_states == 384
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(env, skip_render_check=True)
    seen = set()
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        for _ in range(30):
            assert 0 <= obs < 384
            seen.add(obs)
            obs, _, terminated, truncated, _ = env.step(int(env.action_space.sample()))
            if terminated or truncated:
                break
    assert len(seen) > 1


@given(st.sampled_from([(4, 1, False, False), (8, 2, True, False), (4, 3, True, True), (8, 3, True, True),
                        (4, 2, False, False, True), (8, 1, True, True, True)]),
       st.lists(st.tuples(st.floats(0, 6), st.floats(0, 4), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5)),
                min_size=1, max_size=5),
       st.floats(0, 6), st.floats(0, 4), st.floats(0, 6), st.floats(0, 4))
@example((4, 1, False, False), [(1.0, 2.45653946423213, 0.0, 0.0)], 5.0, 0.6230193975122581, 0.0, 0.0)
@settings(max_examples=60, deadline=None)
def test_every_configuration_is_in_exactly_one_state_of_its_abstraction(abstraction, rows, rx, ry, gx, gy):
    """The learner's observation (qlkb.learning.qlearning._observe) of any robot, goal and obstacles
    is one state in 0..N-1, the one of the features computed one by one (an independent composition)."""
    from qlkb.learning.abstraction import Abstraction, motion, ring, second_sector, sector
    from qlkb.learning.qlearning import _observe

    a = Abstraction(*abstraction)
    _, _, rings, n_motion, n_second, n_side = a.radices
    obs = np.array(rows, dtype=np.float64)
    p = Params()
    _, d_ro, _, s = _observe(rx, ry, gx, gy, obs, p.rad_vz, p.rad_col, p.rad_nz, a.sectors, rings, n_motion, n_second,
                             0.05, n_side)
    assert 0 <= s < a.n_states
    # dx * dx, not dx ** 2: Python's ** (C's pow) can differ from the product in the last bit
    # (rx, ry = 5.0, 0.6230193975122581 and an obstacle at (1.0, 2.45653946423213))
    d = [math.sqrt((x - rx) * (x - rx) + (y - ry) * (y - ry)) for x, y, _, _ in rows]
    order = sorted(range(len(rows)), key=lambda i: (d[i], i))
    k = order[0]
    values = [sector(gx - rx, gy - ry, a.sectors), sector(rows[k][0] - rx, rows[k][1] - ry, a.sectors),
              ring(d[k], p.rad_col, p.rad_nz, a.rings) if a.rings > 1 else 1,
              motion(rx, ry, rows[k][0], rows[k][1], rows[k][2], rows[k][3], 0.05) if a.motion else 1, 1, 1]
    if a.side:  # the sign of the cross product goal x obstacle (0, on the goal's line: left)
        cross = (gx - rx) * (rows[k][1] - ry) - (gy - ry) * (rows[k][0] - rx)
        values[5] = 1 if cross >= 0 else 2
    if a.second_obstacle:
        k2 = order[1] if len(rows) > 1 else None
        values[4] = (a.sectors + 1 if k2 is None else
                     second_sector(rows[k2][0] - rx, rows[k2][1] - ry, d[k2], p.rad_nz, a.sectors))
    assert d_ro == d[k]
    assert s + 1 == a.encode(tuple(values))

"""The reactive level: world, sensing, the tick loop; properties of scenarios and episodes."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from qlkb.learning.abstraction import COLLISION, NOT_SAFE, SAFE, region, state_index, zone
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import escape_point, sense
from qlkb.reactive.simulator import STOP, Command, run_episode
from qlkb.reactive.world import Goal, Obstacle, ObstacleField, Scenario, random_scenario

P, SIM = Params(), SimParams()


class Scripted:
    """Moves in one direction for ever (advancing in the victory zone)."""

    def __init__(self, action):
        self.action, self.name = action, f"scripted:{action}"

    def reset(self, scenario, params, sim):
        pass

    def act(self, view):
        if view.sensed.zone == 2:
            return Command(STOP, advance=True)
        return Command(self.action)


@settings(max_examples=40)
@given(n=st.integers(0, 12), seed=st.integers(0, 2**32))
def test_random_scenarios_keep_their_clearance(n, seed):
    s = random_scenario(n, n // 2, seed, P, SIM)
    bodies = [(*s.robot, P.robot_radius)] + [(g.x, g.y, SIM.ball_radius) for g in s.goals] + \
        [(o.x, o.y, o.radius) for o in s.obstacles]
    for i, (x, y, r) in enumerate(bodies):
        assert r <= x <= s.field_length - r and r <= y <= s.field_width - r
        for (x2, y2, r2) in bodies[i + 1:]:
            assert math.hypot(x - x2, y - y2) - r - r2 >= SIM.clearance - 1e-12
    assert s.n_dynamic == n // 2
    speeds = [math.hypot(o.vx, o.vy) for o in s.obstacles if o.moving]
    assert all(SIM.obstacle_speed_min <= v <= SIM.obstacle_speed_max for v in speeds)
    assert random_scenario(n, n // 2, seed, P, SIM) == s  # seeded


@settings(max_examples=60)
@given(st.floats(0.2, 5.8), st.floats(0.2, 3.8), st.floats(0.2, 5.8), st.floats(0.2, 3.8),
       st.lists(st.tuples(st.floats(0.1, 5.9), st.floats(0.1, 3.9)), min_size=1, max_size=6))
def test_sensing_agrees_with_the_abstraction(rx, ry, gx, gy, obstacles):
    pos = np.array(obstacles)
    s = sense(np.array([rx, ry]), np.array([gx, gy]), pos, np.full(len(pos), P.obstacle_radius),
              np.zeros_like(pos), np.zeros(len(pos), bool), P)
    d = np.hypot(*(pos - [rx, ry]).T)
    k = int(np.argmin(d))
    assert s.closest == k and math.isclose(s.d_ro, d[k])
    assert s.zone == zone(math.hypot(gx - rx, gy - ry), d[k], P.rad_vz, P.rad_col, P.rad_nz)
    assert s.state == state_index(region(gx - rx, gy - ry), region(pos[k, 0] - rx, pos[k, 1] - ry))
    assert s.danger_quadrants == len({region(*(pos[i] - [rx, ry])) for i in np.nonzero(d <= P.rad_nz)[0]})


def test_walls_are_walls_and_contact_is_a_collision():
    empty = Scenario(6.05, 4.05, (1.0, 1.0), (Goal(5.0, 3.0),), ())
    ep = run_episode(empty, Scripted(6), P, SIM.replace(max_time=5.0))  # west, into the wall
    assert ep.outcome == "timeout" and np.allclose(ep.robot[-1], [P.robot_radius, 1.0])
    wall = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(5.0, 2.0),), (Obstacle(2.0, 2.0),))
    ep = run_episode(wall, Scripted(2), P, SIM)  # east, straight into the obstacle
    assert ep.outcome == "collision" and ep.contact_obstacle == 0
    gap = math.hypot(*(ep.robot[-1] - ep.obstacles[-1, 0])) - 2 * P.robot_radius
    assert gap < 0 and COLLISION in ep.zones and NOT_SAFE in ep.zones and ep.zones[0] == SAFE


@pytest.mark.parametrize("radius", [0.05, 0.09, 0.4, 1.0, 2.0])
def test_contact_is_with_each_obstacles_own_radius(radius):
    """Straight east at 0.05 m a tick towards a surface 1.013 m away: contact at tick 21 (1.05 m)."""
    ox = 0.5 + P.robot_radius + radius + 1.013
    s = Scenario(6.05, 4.05, (0.5, 2.025), (Goal(0.2, 0.2),), (Obstacle(ox, 2.025, radius),))
    ep = run_episode(s, Scripted(2), P, SIM)
    assert (ep.outcome, ep.ticks, ep.contact_obstacle) == ("collision", 21, 0)
    assert math.isclose(ep.robot[-1, 0], 0.5 + 21 * P.step_length)


def test_the_issues_0_4_m_obstacle_is_touched_at_tick_21_not_27():
    s = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(0.2, 0.2),), (Obstacle(2.5, 2.0, 0.4),))
    assert run_episode(s, Scripted(2), P, SIM).ticks == 21
    small = Scenario(6.05, 4.05, (1.0, 2.0), (Goal(0.2, 0.2),), (Obstacle(2.5, 2.0, 0.09),))
    assert run_episode(small, Scripted(2), P, SIM).ticks == 27


def test_contact_against_the_second_closest_obstacle_names_that_obstacle():
    """A small obstacle is nearer by centre, the large one is touched; a far one is listed last."""
    near = Obstacle(1.05, 2.6, 0.05)                  # 0.6 m from the robot's path, never touched
    large = Obstacle(0.5 + P.robot_radius + 1.0 + 0.513, 2.0, 1.0)  # its surface 0.513 m ahead
    far = Obstacle(5.5, 0.5)
    s = Scenario(6.05, 4.05, (0.5, 2.0), (Goal(0.2, 0.2),), (near, large, far))
    ep = run_episode(s, Scripted(2), P, SIM)
    assert (ep.outcome, ep.ticks, ep.contact_obstacle) == ("collision", 11, 1)
    centre = np.hypot(*(ep.obstacles[-1] - ep.robot[-1]).T)
    assert centre[0] < centre[1] < centre[2]  # touched the second closest by centre distance


@settings(max_examples=60)
@given(st.floats(0.2, 5.8), st.floats(0.2, 3.8),
       st.lists(st.tuples(st.floats(0.1, 5.9), st.floats(0.1, 3.9), st.sampled_from([0.03, 0.09, 0.3, 0.8, 2.0])),
                min_size=2, max_size=6))
def test_sensing_reports_the_obstacle_with_the_nearest_surface(rx, ry, obstacles):
    """With several radii the closest obstacle is the nearest surface, not the nearest centre."""
    pos = np.array([o[:2] for o in obstacles])
    radius = np.array([o[2] for o in obstacles])
    s = sense(np.array([rx, ry]), np.array([3.0, 2.0]), pos, radius, np.zeros_like(pos),
              np.zeros(len(pos), bool), P)
    surface = np.hypot(*(pos - [rx, ry]).T) - radius
    k = int(np.argmin(surface))
    assert s.closest == k and s.d_ro == surface[k] + P.obstacle_radius
    assert s.obstacle_region == region(pos[k, 0] - rx, pos[k, 1] - ry)
    assert s.danger_quadrants == len({region(*(pos[i] - [rx, ry])) for i in range(len(pos))
                                      if surface[i] + P.obstacle_radius <= P.rad_nz})


def test_sensing_picks_a_large_obstacle_behind_a_small_one():
    robot = np.array([1.0, 2.0])
    pos = np.array([[1.0, 2.5], [2.5, 2.0], [5.0, 3.5]])   # centres 0.5, 1.5 and 4.3 m away
    radius = np.array([0.05, 1.3, 0.09])                    # surfaces 0.45, 0.2 and 4.2 m away
    s = sense(robot, np.array([5.0, 1.0]), pos, radius, np.zeros_like(pos), np.zeros(3, bool), P)
    assert s.closest == 1 and math.isclose(s.d_ro, 0.2 + P.obstacle_radius)
    assert s.zone == NOT_SAFE and s.obstacle_direction == 2  # east


def test_obstacles_bounce_and_follow_waypoints():
    s = Scenario(6.05, 4.05, (1, 1), (Goal(5, 3),), (
        Obstacle(5.9, 2.0, vx=0.5), Obstacle(1.0, 3.0, waypoints=((2.0, 3.0), (1.0, 3.0)), speed=0.25)))
    field = ObstacleField(s)
    xs = []
    for _ in range(100):
        field.step(0.1)
        xs.append(field.pos.copy())
    xs = np.array(xs)
    assert xs[:, 0, 0].max() <= 6.05 - 0.09 + 1e-12 and field.vel[0, 0] < 0  # bounced back
    assert np.allclose(xs[39, 1], [2.0, 3.0]) and np.allclose(xs[79, 1], [1.0, 3.0])  # 1 m at 0.25 m/s
    assert (1.0 - 1e-9 <= xs[:, 1, 0]).all() and (xs[:, 1, 0] <= 2.0 + 1e-9).all()


def test_a_single_point_path_parks_the_obstacle():
    s = Scenario(6.05, 4.05, (1, 1), (Goal(5, 3),), (Obstacle(2.0, 2.0, waypoints=((2.0, 2.0),), speed=0.3),))
    field = ObstacleField(s)
    field.step(0.1)
    assert np.allclose(field.pos[0], [2.0, 2.0])


def test_episodes_are_deterministic_and_recorded():
    s = random_scenario(6, 3, 4, P, SIM)
    a = run_episode(s, Scripted(1), P, SIM)
    b = run_episode(s, Scripted(1), P, SIM)
    assert a.outcome == b.outcome and np.array_equal(a.robot, b.robot) and np.array_equal(a.obstacles, b.obstacles)
    assert len(a.robot) == len(a.goal) == len(a.obstacles) == a.ticks + 1 == len(a.zones) + 1
    assert a.time == a.ticks * P.dt


@given(st.floats(0.2, 5.8), st.floats(0.2, 3.8), st.floats(0.0, 2 * math.pi), st.floats(0.3, 0.5))
def test_escape_point_is_inside_the_field_and_away_from_the_obstacle(rx, ry, angle, d):
    robot = np.array([rx, ry])
    obs = robot + d * np.array([[math.cos(angle), math.sin(angle)]])
    point = escape_point(robot, obs, np.array([0.09]), np.zeros((1, 2)), P, 6.05, 4.05)
    r = P.robot_radius
    assert r <= point[0] <= 6.05 - r and r <= point[1] <= 4.05 - r
    assert math.isclose(math.hypot(*(point - robot)), 1.0) or np.allclose(point, [6.05 / 2, 4.05 / 2])
    # straight away from the obstacle when that point is inside the field; turned only otherwise
    away = (robot - obs[0]) / d
    straight = robot + away
    if r <= straight[0] <= 6.05 - r and r <= straight[1] <= 4.05 - r:
        assert np.allclose(point, straight, atol=1e-9)
    else:
        assert not np.allclose(point, straight)

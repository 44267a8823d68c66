"""Exact values of the reactive level: sensing with mixed radii, the escape point, the obstacles'
motion, the robot's moves and the tick loop's outcomes.

Written to kill the mutants `make mutate` found alive (docs/testing.md). Every expected value
is worked out by hand from the geometry in the comments, not taken from the code under test.
"""

import math

import numpy as np
import pytest

from qlkb.learning.abstraction import COLLISION, NOT_SAFE, SAFE, VICTORY
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import Sensed, escape_point, sense
from qlkb.reactive.simulator import STOP, Command, Episode, run_episode
from qlkb.reactive.world import (
    Goal,
    Obstacle,
    ObstacleField,
    Scenario,
    bounce_walls,
    move_robot,
    move_robot_velocity,
    random_scenario,
)

P, SIM = Params(), SimParams()
S = math.sqrt(0.5)


def _sense(robot, goal, obstacles, params=P):
    """sense() for obstacles given as (x, y, radius[, vx, vy[, moving]])."""
    pos = np.array([o[:2] for o in obstacles], dtype=float).reshape(-1, 2)
    rad = np.array([o[2] for o in obstacles], dtype=float)
    vel = np.array([o[3:5] if len(o) > 3 else (0.0, 0.0) for o in obstacles], dtype=float).reshape(-1, 2)
    mov = np.array([o[5] if len(o) > 5 else len(o) > 3 for o in obstacles], dtype=bool)
    return sense(np.array(robot, float), np.array(goal, float), pos, rad, vel, mov, params)


# -- sensing ----------------------------------------------------------------------------------------
def test_sense_reports_the_obstacle_whose_surface_is_nearest_with_mixed_radii():
    # robot (2, 2). Surface-corrected distances (centre - radius + 0.09):
    #   O0 east  (2.7, 2) r 0.09: 0.7          (nearest-but-one centre, safe)
    #   O1 south (2, 1)   r 0.6 : 1.0 - 0.51 = 0.49  (farthest centre, not safe)
    #   O2 west  (1.6, 2) r 0.1 : 0.4 - 0.01 = 0.39  (the closest)
    s = _sense((2, 2), (3, 2), [(2.7, 2, 0.09), (2, 1, 0.6), (1.6, 2, 0.1)])
    assert s.closest == 2
    assert s.d_ro == pytest.approx(0.39, abs=1e-12)
    assert s.zone == NOT_SAFE
    assert s.obstacle_region == 3 and s.obstacle_direction == 6  # west
    assert s.danger_quadrants == 2  # O1 (R4) and O2 (R3) are within rad_nz; O0 is not
    assert (s.target_region, s.direction, s.d_rg) == (1, 2, 1.0)


def test_sense_second_closest_centre_is_closest_surface():
    # the big obstacle is farther by centre (0.8 vs 0.6) but nearer by surface (0.49 vs 0.6)
    s = _sense((2, 2), (2, 3), [(2.6, 2, 0.09), (2, 1.2, 0.4)])
    assert s.closest == 1
    assert s.d_ro == pytest.approx(0.49, abs=1e-12)
    assert s.obstacle_region == 4 and s.obstacle_direction == 4  # south


def test_sense_counts_an_obstacle_exactly_at_rad_nz_as_danger():
    # radii that are exact binary fractions, so centre - r + r is exactly the centre distance
    p = P.replace(obstacle_radius=0.125)
    s = _sense((2, 2), (4, 2), [(2.5, 2, 0.125), (2, 1.5, 0.125), (1.375, 2, 0.125)], p)
    # distances 0.5 (R1, == rad_nz), 0.5 (R4, == rad_nz), 0.625 (R3, outside)
    assert s.danger_quadrants == 2
    assert s.d_ro == 0.5 and s.zone == NOT_SAFE and s.closest == 0


def test_sense_counts_danger_quadrants_by_both_coordinates():
    # four obstacles within rad_nz, one in each quadrant; all have dy of the same size
    s = _sense((2, 2), (3, 2), [(2.3, 2.1, 0.09), (1.7, 2.1, 0.09), (1.7, 1.9, 0.09), (2.3, 1.9, 0.09)])
    assert s.danger_quadrants == 4
    s = _sense((2, 2), (3, 2), [(2.3, 2.1, 0.09), (1.7, 2.1, 0.09)])
    assert s.danger_quadrants == 2


def test_sense_direction_points_from_the_robot_to_the_goal():
    s = _sense((2, 2), (1, 2), [(2.7, 2, 0.09)])
    assert (s.direction, s.target_region, s.d_rg) == (6, 3, 1.0)  # west
    s = _sense((2, 2), (2, 1), [(2.7, 2, 0.09)])
    assert (s.direction, s.target_region) == (4, 4)  # south


def test_sense_approaching_needs_a_moving_closest_obstacle_heading_towards_the_robot():
    towards = _sense((2, 2), (3, 3), [(2.4, 2, 0.09, -0.2, 0.0)])
    away = _sense((2, 2), (3, 3), [(2.4, 2, 0.09, 0.2, 0.0)])
    sideways = _sense((2, 2), (3, 3), [(2.4, 2, 0.09, 0.0, 0.2)])
    parked = _sense((2, 2), (3, 3), [(2.4, 2, 0.09, -0.2, 0.0, False)])
    assert (towards.closest_moving, towards.closest_approaching) == (True, True)
    assert (away.closest_moving, away.closest_approaching) == (True, False)
    assert (sideways.closest_moving, sideways.closest_approaching) == (True, False)
    assert (parked.closest_moving, parked.closest_approaching) == (False, False)


def test_sense_without_obstacles_is_safe_with_the_obstacle_east():
    s = _sense((1, 1), (3, 1), [])
    assert s.closest == -1 and s.d_ro == math.inf and s.zone == SAFE
    assert (s.obstacle_region, s.obstacle_direction, s.danger_quadrants) == (1, 2, 0)
    assert (s.closest_moving, s.closest_approaching) == (False, False)


def test_sense_zones_victory_and_collision():
    assert _sense((1, 1), (1.05, 1), [(1.2, 1, 0.09)]).zone == VICTORY  # victory wins over collision
    assert _sense((1, 1), (3, 1), [(1.2, 1, 0.09)]).zone == COLLISION
    assert _sense((1, 1), (3, 1), [(1.6, 1, 0.09)]).zone == SAFE


def test_sensed_state_and_facts():
    s = Sensed(zone=NOT_SAFE, target_region=3, obstacle_region=2, direction=5, d_rg=1.0, d_ro=0.3,
               closest=0, obstacle_direction=0, danger_quadrants=1, closest_moving=False,
               closest_approaching=False)
    assert s.state == 10
    assert s.facts() == ("not_safe", "r3", "r2", "southwest")


# -- the escape point -------------------------------------------------------------------------------
def _escape(robot, obstacles, length=6.05, width=4.05, **kw):
    pos = np.array([o[:2] for o in obstacles], float).reshape(-1, 2)
    rad = np.array([o[2] for o in obstacles], float)
    vel = np.array([o[3:5] if len(o) > 3 else (0, 0) for o in obstacles], float).reshape(-1, 2)
    return escape_point(np.array(robot, float), pos, rad, vel, P, length, width, **kw)


def test_escape_point_is_one_metre_straight_away_from_a_single_obstacle():
    np.testing.assert_allclose(_escape((3, 2), [(3.4, 2, 0.09)]), (2, 2), atol=1e-12)
    np.testing.assert_allclose(_escape((3, 2), [(3, 1.7, 0.09)]), (3, 3), atol=1e-12)
    np.testing.assert_allclose(_escape((3, 2), [(3, 1.7, 0.09)], reach=0.5), (3, 2.5), atol=1e-12)


def test_escape_point_flees_where_a_moving_obstacle_will_be():
    # moving north at 1 m/s from (3, 1.5), south of the robot: in 1 s (the default) it is at
    # (3, 2.5), north of the robot, so the robot flees south
    np.testing.assert_allclose(_escape((3, 2), [(3, 1.5, 0.09, 0.0, 1.0)]), (3, 1), atol=1e-12)
    # looking 0.25 s ahead it is at (3, 1.75), still south: flee north
    np.testing.assert_allclose(_escape((3, 2), [(3, 1.5, 0.09, 0.0, 1.0)], lookahead=0.25), (3, 3), atol=1e-12)
    # moving north at 0.5 m/s from (3.5, 2), east of the robot: in 1 s at (3.5, 2.5), so the robot
    # flees south-west (2 s ahead, at (3.5, 3), it would flee at atan(2) below west)
    np.testing.assert_allclose(_escape((3, 2), [(3.5, 2.0, 0.09, 0.0, 0.5)]), (3 - S, 2 - S), atol=1e-12)


def test_escape_point_weighs_obstacles_within_the_horizon_by_inverse_square_gap():
    # east gap 0.5 - 0.09 = 0.41, north gap 0.8 - 0.09 = 0.71; push = -(1/0.41², 1/0.71²)
    p = _escape((3, 2), [(3.5, 2, 0.09), (3, 2.8, 0.09)])
    h = math.atan2(-1 / 0.71**2, -1 / 0.41**2)
    np.testing.assert_allclose(p, (3 + math.cos(h), 2 + math.sin(h)), atol=1e-12)


def test_escape_point_ignores_obstacles_beyond_the_horizon():
    # north gap 1.5 - 0.09 > 1: ignored, so it flees due west of the east obstacle
    np.testing.assert_allclose(_escape((3, 2), [(3.5, 2, 0.09), (3, 3.5, 0.09)]), (2, 2), atol=1e-12)
    # with a 2 m horizon both count
    p = _escape((3, 2), [(3.5, 2, 0.09), (3, 3.5, 0.09)], horizon=2.0)
    h = math.atan2(-1 / 1.41**2, -1 / 0.41**2)
    np.testing.assert_allclose(p, (3 + math.cos(h), 2 + math.sin(h)), atol=1e-12)


def test_escape_point_uses_the_closest_when_none_is_within_the_horizon():
    # gaps 1.91 (north) and 2.41 (east): only the north one counts, so it flees due south
    np.testing.assert_allclose(_escape((3, 2), [(5.5, 2, 0.09), (3, 4.0, 0.09)]), (3, 1), atol=1e-12)


def test_escape_point_turns_along_a_wall_north_first_then_south():
    # pushed east into the wall at x = 5.96: east, north-east and south-east are outside; north is in
    np.testing.assert_allclose(_escape((5.9, 2), [(5.5, 2, 0.09)]), (5.9, 3.0), atol=1e-12)
    # in the north-east corner: north (turn +2) is outside too, south (turn -2) is in
    np.testing.assert_allclose(_escape((5.9, 3.5), [(5.5, 3.5, 0.09)]), (5.9, 2.5), atol=1e-12)


def test_escape_point_turns_45_degrees_first_one_way_then_the_other():
    # east is outside (x 6.2 > 5.96); north-east is in: turn +1
    np.testing.assert_allclose(_escape((5.2, 2), [(4.8, 2, 0.09)]), (5.2 + S, 2 + S), atol=1e-12)
    # near the north wall too, north-east is outside (y 4.21): turn -1, south-east
    np.testing.assert_allclose(_escape((5.2, 3.5), [(4.8, 3.5, 0.09)]), (5.2 + S, 3.5 - S), atol=1e-12)
    # the east point (6.0, 2) lies within one robot radius beyond the wall's limit: still outside
    np.testing.assert_allclose(_escape((5.0, 2), [(4.6, 2, 0.09)]), (5 + S, 2 + S), atol=1e-12)
    # north, (3, 4.0), is beyond the north limit 3.96 by less than a radius: outside; +45° from
    # north is north-west
    np.testing.assert_allclose(_escape((3, 3.0), [(3, 2.6, 0.09)]), (3 - S, 3 + S), atol=1e-12)


def test_escape_point_turns_three_and_four_times_in_a_narrow_field():
    # a 1.5 m wide field (y in [0.09, 1.41]), pushed east near its east end: E, NE, SE, N, S are
    # outside; north-west (turn +3) is in when the robot is low, south-west (-3) when it is high
    np.testing.assert_allclose(_escape((5.5, 0.5), [(5.1, 0.5, 0.09)], 6.05, 1.5), (5.5 - S, 0.5 + S), atol=1e-12)
    np.testing.assert_allclose(_escape((5.5, 1.0), [(5.1, 1.0, 0.09)], 6.05, 1.5), (5.5 - S, 1.0 - S), atol=1e-12)
    # a 1 m wide field: only west (turn 4) is in
    np.testing.assert_allclose(_escape((5.5, 0.5), [(5.1, 0.5, 0.09)], 6.05, 1.0), (4.5, 0.5), atol=1e-12)


@pytest.mark.parametrize("robot,obstacle,point", [
    ((5.375, 2.0), (4.975, 2.0), (5.875, 2.0)),   # east, exactly at length - r
    ((0.625, 2.0), (1.025, 2.0), (0.125, 2.0)),   # west, exactly at r
    ((3.0, 3.375), (3.0, 2.975), (3.0, 3.875)),   # north, exactly at width - r
    ((3.0, 0.625), (3.0, 1.025), (3.0, 0.125)),   # south, exactly at r
])
def test_escape_point_on_the_field_limit_is_inside(robot, obstacle, point):
    # robot radius 0.125 on a 6 x 4 field, reach 0.5: every number here is exact in binary
    p = escape_point(np.array(robot), np.array([obstacle]), np.array([0.09]), np.zeros((1, 2)),
                     P.replace(robot_radius=0.125), 6.0, 4.0, reach=0.5)
    np.testing.assert_allclose(p, point, atol=1e-12)


def test_escape_point_counts_an_obstacle_exactly_at_the_horizon():
    # east gap exactly 1.0 (centre 1.125, r 0.125), north gap 0.5: both count
    p = _escape((3, 2), [(4.125, 2, 0.125), (3, 2.625, 0.125)])
    h = math.atan2(-1 / 0.5**2, -1 / 1.0**2)
    np.testing.assert_allclose(p, (3 + math.cos(h), 2 + math.sin(h)), atol=1e-12)


def test_escape_point_floors_the_gap_of_an_overlapping_obstacle_at_1_mm():
    # O0 overlaps the robot (gap -0.04, floored at 0.001); O1 north, gap 0.41
    p = _escape((3, 2), [(3.05, 2, 0.09), (3, 2.5, 0.09)])
    h = math.atan2(-1 / 0.41**2, -1 / 0.001**2)
    np.testing.assert_allclose(p, (3 + math.cos(h), 2 + math.sin(h)), atol=1e-12)


def test_escape_point_heads_for_the_middle_of_the_field_when_perfectly_balanced():
    p = _escape((2, 2), [(1.6, 2, 0.09), (2.4, 2, 0.09)])
    d = np.array([3.025 - 2, 2.025 - 2])
    np.testing.assert_allclose(p, np.array([2, 2]) + d / np.hypot(*d), atol=1e-12)


def test_escape_point_is_the_field_centre_when_no_direction_fits():
    # a 1.5 m field: no point 1 m from its centre is inside [0.09, 1.41]²
    np.testing.assert_allclose(_escape((0.75, 0.75), [(0.75, 0.4, 0.09)], 1.5, 1.5), (0.75, 0.75))


def test_escape_point_of_an_obstacle_centred_on_the_robot_heads_for_the_middle():
    # centre distance 0: no direction away from it (and no NaN); the middle of the field,
    # (3.025, 2.025), is due north-east of (3, 2)
    p = _escape((3, 2), [(3, 2, 0.09)])
    np.testing.assert_allclose(p, (3 + S, 2 + S), atol=1e-12)


# -- obstacles ---------------------------------------------------------------------------------------
def test_obstacle_moving_needs_a_velocity_or_waypoints_with_speed():
    assert not Obstacle(1, 1).moving
    assert Obstacle(1, 1, vx=0.1).moving and Obstacle(1, 1, vy=-0.1).moving
    assert not Obstacle(1, 1, waypoints=((2, 2),), speed=0.0).moving
    assert Obstacle(1, 1, waypoints=((2, 2),), speed=0.3).moving
    assert not Obstacle(1, 1, speed=0.3).moving


BALL = Goal(5.0, 2.0)


def _scenario(obstacles, goals=(BALL,), robot=(1.0, 2.0), length=6.05, width=4.05):
    return Scenario(length, width, robot, tuple(goals), tuple(obstacles), name="exact")


def test_scenario_counts_its_moving_obstacles():
    s = _scenario([Obstacle(1, 1), Obstacle(2, 2, vx=0.1), Obstacle(3, 3, waypoints=((1, 1),), speed=1.0)])
    assert s.n_dynamic == 2


def test_obstacle_field_starts_towards_the_first_waypoint_at_its_speed():
    f = ObstacleField(_scenario([Obstacle(1, 1, 0.2, waypoints=((2, 1), (2, 2)), speed=0.5), Obstacle(4, 3, 0.3)]))
    np.testing.assert_array_equal(f.pos, [[1, 1], [4, 3]])
    np.testing.assert_array_equal(f.radius, [0.2, 0.3])
    np.testing.assert_allclose(f.vel, [[0.5, 0], [0, 0]])
    assert f.moving.tolist() == [True, False]


def test_waypoint_obstacle_follows_its_closed_path():
    f = ObstacleField(_scenario([Obstacle(1, 1, waypoints=((2, 1), (2, 2)), speed=0.5)]))
    f.step(1.0)
    np.testing.assert_allclose(f.pos[0], (1.5, 1))
    f.step(1.0)  # exactly at the first waypoint: now heads for the second
    np.testing.assert_allclose(f.pos[0], (2, 1))
    np.testing.assert_allclose(f.vel[0], (0, 0.5))
    f.step(3.0)  # 1.5 m: 1 m to (2, 2), then back towards (2, 1) for 0.5 m
    np.testing.assert_allclose(f.pos[0], (2, 1.5))
    np.testing.assert_allclose(f.vel[0], (0, -0.5))


def test_single_waypoint_obstacle_parks_on_it():
    f = ObstacleField(_scenario([Obstacle(0.5, 1, waypoints=((1, 1),), speed=1.0)]))
    f.step(1.0)
    np.testing.assert_allclose(f.pos[0], (1, 1))
    np.testing.assert_allclose(f.vel[0], (0, 0))
    f.step(1.0)
    np.testing.assert_allclose(f.pos[0], (1, 1))


def test_moving_obstacles_bounce_off_each_wall_by_their_own_radius():
    f = ObstacleField(_scenario([
        Obstacle(0.15, 2, 0.09, vx=-0.1),   # x 0.05 < 0.09: back to 0.13
        Obstacle(5.9, 2, 0.09, vx=0.2),     # x 6.1 > 5.96: back to 5.82
        Obstacle(3, 0.5, 0.4, vy=-0.2),     # y 0.3 < 0.4: back to 0.5
        Obstacle(3, 3.5, 0.4, vy=0.2),      # y 3.7 > 3.65: back to 3.6
        Obstacle(2, 2, 0.09),               # static
    ]))
    f.step(1.0)
    np.testing.assert_allclose(f.pos, [[0.13, 2], [5.82, 2], [3, 0.5], [3, 3.6], [2, 2]], atol=1e-12)
    np.testing.assert_allclose(f.vel, [[0.1, 0], [-0.2, 0], [0, 0.2], [0, -0.2], [0, 0]], atol=1e-12)


def test_bounce_walls_leaves_masked_out_circles_alone():
    pos = np.array([[0.05, 2.0], [0.05, 2.0]])
    vel = np.array([[-0.1, 0.0], [-0.1, 0.0]])
    bounce_walls(pos, vel, np.array([0.09, 0.09]), 6.05, 4.05, np.array([True, False]))
    np.testing.assert_allclose(pos, [[0.13, 2.0], [0.05, 2.0]])
    np.testing.assert_allclose(vel, [[0.1, 0.0], [-0.1, 0.0]])


def test_move_robot_takes_one_step_and_stops_at_the_walls():
    step = P.speed * P.dt  # 0.05
    np.testing.assert_allclose(move_robot(np.array([1.0, 1.0]), 0, P, 6.05, 4.05), (1, 1 + step))
    np.testing.assert_allclose(move_robot(np.array([1.0, 1.0]), 3, P, 6.05, 4.05), (1 + step * S, 1 - step * S))
    np.testing.assert_allclose(move_robot(np.array([0.1, 0.1]), 5, P, 6.05, 4.05), (0.09, 0.09))
    np.testing.assert_allclose(move_robot(np.array([5.95, 3.95]), 1, P, 6.05, 4.05), (5.96, 3.96))


def test_random_scenario_names_kinds_and_dynamics():
    s = random_scenario(4, 2, 7, P, SIM, n_goals=3)
    assert s.name == "random_4obs_2dyn_3goals_seed7" and s.seed == 7
    assert [(g.kind, g.name) for g in s.goals] == [("ball", "ball"), ("point", "point_1"), ("point", "point_2")]
    assert [o.moving for o in s.obstacles] == [True, True, False, False]
    assert all(o.radius == P.obstacle_radius for o in s.obstacles)
    assert random_scenario(1, 0, (1, 2), P, SIM).name == "random_1obs_0dyn_seed1_2"
    assert (s.field_length, s.field_width) == (P.field_length, P.field_width)


def test_random_scenario_rejects_bad_counts_and_crowds():
    with pytest.raises(ValueError, match=r"need 0 <= dynamic \(3\) <= obstacles \(2\)"):
        random_scenario(2, 3, 1, P, SIM)
    with pytest.raises(ValueError, match=r"need 0 <= dynamic \(-1\) <= obstacles \(2\)"):
        random_scenario(2, -1, 1, P, SIM)
    with pytest.raises(ValueError, match="cannot place the obstacle"):
        random_scenario(200, 0, 1, P, SIM)


# -- the tick loop ---------------------------------------------------------------------------------
class Scripted:
    """Moves ``action`` every tick; advances to the next goal in its victory zone."""

    def __init__(self, action, rule="r"):
        self.action, self.rule, self.name = action, rule, "scripted"

    def reset(self, scenario, params, sim):
        self.resets = getattr(self, "resets", 0) + 1

    def act(self, view):
        if view.sensed.zone == VICTORY:
            return Command(STOP, advance=True, rule="won", events=(("m", f"goal {view.goal_index}"),))
        return Command(self.action, rule=self.rule)


def test_contact_uses_each_obstacles_own_radius():
    # moving east at 0.05 m a tick from x = 1 towards a 0.4 m obstacle at x = 2: contact below
    # 0.09 + 0.4 = 0.49 m, i.e. at x > 1.51: tick 11 (x = 1.55); a 0.09 m one only at tick 17
    big = run_episode(_scenario([Obstacle(1.0, 2.6), Obstacle(2.0, 2.0, 0.4)]), Scripted(2), P, SIM)
    assert (big.outcome, big.ticks, big.contact_obstacle) == ("collision", 11, 1)
    small = run_episode(_scenario([Obstacle(1.0, 2.6), Obstacle(2.0, 2.0, 0.09)]), Scripted(2), P, SIM)
    assert (small.outcome, small.ticks, small.contact_obstacle) == ("collision", 17, 1)


def test_contact_is_with_the_obstacle_that_touches_not_the_nearest_centre():
    # at tick 11 (x = 1.55) O0 at (1.55, 2.2) is 0.2 m away by centre but r 0.05 (gap 0.06);
    # O1 at (2.0, 2.0) r 0.4 is 0.45 m away by centre (gap -0.04): O1 touches
    e = run_episode(_scenario([Obstacle(1.55, 2.25, 0.05), Obstacle(2.0, 2.0, 0.4)]), Scripted(2), P, SIM)
    assert (e.outcome, e.ticks, e.contact_obstacle) == ("collision", 11, 1)


def test_success_after_every_goal_in_order():
    # the world decides: goal 1 is 0.5 m east, reached (d_rg <= 0.1) after the 8th move, at
    # x = 1.4, and the world moves on to goal 2 before the controller is asked again (so it never
    # senses the victory zone nor claims it); goal 2 at x = 2.0 is then 0.6 m away: reached
    # 10 moves later, at tick 18, x = 1.9. No tick is spent holding still in a victory zone.
    e = run_episode(_scenario([], goals=(Goal(1.5, 2.0), Goal(2.0, 2.0, kind="point", name="p"))),
                    Scripted(2), P, SIM)
    assert (e.outcome, e.goals_reached, e.contact_obstacle) == ("success", 2, -1)
    assert e.ticks == 18 and e.time == pytest.approx(1.8)
    assert e.goal_index.tolist() == [0] * 8 + [1] * 10
    assert e.robot.shape == (19, 2) and e.goal.shape == (19, 2) and e.obstacles.shape == (19, 0, 2)
    np.testing.assert_allclose(e.robot[8], (1.4, 2.0))
    np.testing.assert_allclose(e.robot[-1], (1.9, 2.0))
    np.testing.assert_allclose(e.goal[7], (1.5, 2.0))
    np.testing.assert_allclose(e.goal[8], (2.0, 2.0))  # recorded after the world moved on
    np.testing.assert_allclose(e.goal[0], (1.5, 2.0))
    np.testing.assert_allclose(e.goal[-1], (2.0, 2.0))
    assert e.actions.tolist() == [2] * 18
    assert e.zones.tolist() == [SAFE] * 18
    assert e.events == [(8, "goal_reached", "ball reached (world: d_rg=0.100 m)"),
                        (18, "goal_reached", "p reached (world: d_rg=0.100 m)")]
    assert e.rule_counts() == {"r": 18} and e.false_claims == 0


def test_a_claim_of_success_outside_the_victory_zone_is_logged_and_changes_nothing():
    class Claimer(Scripted):
        def act(self, view):
            return Command(2 if view.tick % 2 else STOP, advance=view.tick % 2 == 0, rule="claim")

    # east on odd ticks only, claiming success on the even ones: 16 ticks to the 8 moves that
    # reach goal 1 (x = 1.4 after tick 15); the 8 claims at ticks 0, 2, ..., 14 are false
    e = run_episode(_scenario([], goals=(Goal(1.5, 2.0),)), Claimer(2), P, SIM)
    assert (e.outcome, e.ticks, e.goals_reached, e.false_claims) == ("success", 16, 1, 8)
    assert [t for t, m, _ in e.events if m == "false_claim"] == list(range(0, 16, 2))
    assert e.events[0] == (0, "false_claim", "scripted/claim claimed success at d_rg=0.500 m")
    assert e.events[-1] == (16, "goal_reached", "ball reached (world: d_rg=0.100 m)")


def test_timeout_after_max_time_and_the_summary():
    e = run_episode(_scenario([Obstacle(3, 3)]), Scripted(STOP, rule=""), P, SIM.replace(max_time=1.0))
    assert (e.outcome, e.ticks, e.goals_reached) == ("timeout", 10, 0)
    assert e.time == pytest.approx(1.0)
    np.testing.assert_allclose(e.robot[-1], (1, 2))
    assert e.summary() == {
        "scenario": "exact", "controller": "scripted", "body": "omni", "outcome": "timeout",
        "ticks": 10, "time": 1.0, "goals_reached": 0, "rules_fired": {}, "switches": [],
        "contact_obstacle": -1, "kbs_used": {}, "reason": "",
    }


def test_rule_counts_sort_by_count_then_name():
    e = run_episode(_scenario([]), Scripted(STOP), P, SIM.replace(max_time=0.3))
    e.rules = ["b", "a", "", "b", "c", "a", "b"]
    assert list(e.rule_counts().items()) == [("b", 3), ("a", 2), ("c", 1)]


def test_a_rolling_ball_moves_and_bounces_off_the_wall():
    # 1 m/s east from x = 6.0: after 0.1 s at 6.1 > 6.05 - 0.0215, reflected to 5.957
    ball = Goal(6.0, 2.0, vx=1.0)
    e = run_episode(_scenario([], goals=(ball,)), Scripted(STOP), P, SIM.replace(max_time=0.2))
    np.testing.assert_allclose(e.goal[1], (2 * (6.05 - 0.0215) - 6.1, 2.0), atol=1e-12)
    np.testing.assert_allclose(e.goal[2], (2 * (6.05 - 0.0215) - 6.2, 2.0), atol=1e-12)
    assert ball.x == 6.0  # the scenario itself is not changed


# -- more exact cases (mutants of world.py and simulator.py) -----------------------------------------
def test_waypoints_with_zero_speed_leave_the_obstacle_to_its_velocity():
    f = ObstacleField(_scenario([Obstacle(1, 1, vx=0.2, waypoints=((2, 2),), speed=0.0)]))
    f.step(1.0)
    np.testing.assert_allclose(f.pos[0], (1.2, 1))


def test_a_three_point_path_is_followed_in_order():
    f = ObstacleField(_scenario([Obstacle(1, 1, waypoints=((2, 1), (2, 2), (1, 2)), speed=1.0)]))
    # 1 m a second: each waypoint in turn, then back towards the first, (2, 1), √2 m away
    for expected in [(2, 1), (2, 2), (1, 2), (1 + S, 2 - S)]:
        f.step(1.0)
        np.testing.assert_allclose(f.pos[0], expected, atol=1e-12)


def test_an_obstacle_starting_on_its_first_waypoint_moves_on_at_once():
    f = ObstacleField(_scenario([Obstacle(1, 1, waypoints=((1, 1), (2, 1)), speed=0.5)]))
    f.step(1.0)
    np.testing.assert_allclose(f.pos[0], (1.5, 1), atol=1e-12)


def test_a_parked_obstacle_does_not_stop_the_others():
    f = ObstacleField(_scenario([
        Obstacle(1, 1, waypoints=((1, 1), (1, 1)), speed=1.0),  # a path of one point, twice
        Obstacle(3, 1, waypoints=((4, 1),), speed=0.5),
        Obstacle(3, 3, vx=0.1),
    ]))
    f.step(1.0)
    np.testing.assert_allclose(f.pos, [[1, 1], [3.5, 1], [3.1, 3]], atol=1e-12)


def test_a_circle_exactly_on_the_wall_limit_keeps_its_velocity():
    # radius 0.25 on a 6 x 4 field: the limits 0.25 and 3.75 are exact in binary
    pos = np.array([[0.25, 2.0], [5.75, 2.0], [3.0, 0.25], [3.0, 3.75]])
    vel = np.array([[-0.5, 0.0], [0.5, 0.0], [0.0, -0.5], [0.0, 0.5]])
    bounce_walls(pos, vel, np.full(4, 0.25), 6.0, 4.0)
    np.testing.assert_array_equal(pos, [[0.25, 2.0], [5.75, 2.0], [3.0, 0.25], [3.0, 3.75]])
    np.testing.assert_array_equal(vel, [[-0.5, 0.0], [0.5, 0.0], [0.0, -0.5], [0.0, 0.5]])


def test_random_scenario_has_one_goal_by_default_and_names_what_cannot_be_placed():
    assert len(random_scenario(2, 0, 1, P, SIM).goals) == 1
    with pytest.raises(ValueError, match=r"^cannot place the goal 1 with clearance 10\.0 m on the field \(0 obstacles, 1 goals\)$"):
        random_scenario(0, 0, 1, P, SIM.replace(clearance=10.0))
    with pytest.raises(ValueError, match=r"^cannot place the obstacle 1 with clearance 10\.0 m"):
        random_scenario(1, 0, 1, P, SIM.replace(clearance=10.0), n_goals=0)


def test_random_obstacle_headings_are_uniform_over_the_circle():
    quadrants = np.zeros(4)
    sim = SIM.replace(clearance=0.0)
    for seed in range(300):
        for o in random_scenario(8, 8, seed, P, sim).obstacles:
            quadrants[int((math.atan2(o.vy, o.vx) % (2 * math.pi)) // (math.pi / 2))] += 1
    np.testing.assert_allclose(quadrants / quadrants.sum(), 0.25, atol=0.04)


def test_command_and_episode_defaults():
    c = Command(3)
    assert (c.action, c.advance, c.rule, c.cf, c.kb, c.mode, c.events) == (3, False, "", 0.0, "", "", ())
    e = Episode("timeout", 0, 0.0, 0, *(np.zeros((1, 2)),) * 2, np.zeros((1, 0, 2)), *(np.zeros(0),) * 3)
    assert (e.contact_obstacle, e.controller, e.scenario, e.body, e.rules) == (-1, "", "", "omni", [])


def test_rule_counts_break_ties_by_rule_name():
    e = run_episode(_scenario([]), Scripted(STOP), P, SIM.replace(max_time=0.3))
    e.rules = ["b", "a", "b", "a", "c", ""]
    assert list(e.rule_counts().items()) == [("a", 2), ("b", 2), ("c", 1)]


def test_summary_rounds_the_time_to_milliseconds():
    p = P.replace(dt=0.0123)
    e = run_episode(_scenario([]), Scripted(STOP), p, SIM.replace(max_time=3 * 0.0123))
    assert e.ticks == 3 and e.summary()["time"] == 0.037


def test_success_with_one_goal_records_it_last():
    # reached by the world after the 8th move (x = 1.4, d_rg = 0.1): 8 ticks, 9 positions
    e = run_episode(_scenario([], goals=(Goal(1.5, 2.0),)), Scripted(2), P, SIM)
    assert (e.outcome, e.ticks, e.goals_reached) == ("success", 8, 1)
    np.testing.assert_allclose(e.goal[-1], (1.5, 2.0))
    assert e.robot.shape == (9, 2)


def test_touching_is_not_yet_a_collision():
    # robot and obstacle radius 0.125 (contact 0.25), steps of 0.0625 m: every number exact.
    # The gap is exactly 0 after 4 ticks (not a collision) and -0.0625 after 5.
    p = P.replace(robot_radius=0.125, speed=0.5, dt=0.125, rad_col=0.3, rad_nz=0.6)
    e = run_episode(_scenario([Obstacle(1.5, 2.0, 0.125)], robot=(1.0, 2.0)), Scripted(2), p, SIM)
    assert (e.outcome, e.ticks, e.contact_obstacle) == ("collision", 5, 0)


def test_move_robot_velocity_clips_the_speed_then_the_walls():
    # speed 0.5 m/s, dt 0.1 s, robot radius 0.09 on a 6.05 x 4.05 field
    robot = np.array([1.0, 2.0])
    # slower than the speed limit: taken as it is (0.3, -0.4) * 0.1
    np.testing.assert_allclose(move_robot_velocity(robot, (0.3, -0.4), P, 6.05, 4.05), (1.03, 1.96), atol=1e-15)
    # exactly at the limit (norm 0.5): unchanged; twice the limit: halved to (0.3, 0.4) m/s
    np.testing.assert_allclose(move_robot_velocity(robot, (-0.3, 0.4), P, 6.05, 4.05), (0.97, 2.04), atol=1e-15)
    np.testing.assert_allclose(move_robot_velocity(robot, (0.6, 0.8), P, 6.05, 4.05), (1.03, 2.04), atol=1e-15)
    # four times the limit (norm 2): scaled by 0.5 / 2, not by 0.5 * 2; the heading is kept
    np.testing.assert_allclose(move_robot_velocity(robot, (-1.2, -1.6), P, 6.05, 4.05), (0.97, 1.96), atol=1e-15)
    # at the walls: the centre stays radius 0.09 inside, on every side
    np.testing.assert_allclose(move_robot_velocity(np.array([0.1, 0.1]), (-0.3, -0.4), P, 6.05, 4.05), (0.09, 0.09))
    np.testing.assert_allclose(move_robot_velocity(np.array([5.95, 3.95]), (0.3, 0.4), P, 6.05, 4.05),
                               (5.96, 3.96))
    np.testing.assert_array_equal(move_robot_velocity(robot, (0.0, 0.0), P, 6.05, 4.05), robot)


@pytest.mark.parametrize("bad", [(1.0,), (1.0, 2.0, 3.0), (math.nan, 0.0), (0.0, math.inf)])
def test_move_robot_velocity_refuses_what_is_not_two_finite_numbers(bad):
    with pytest.raises(ValueError, match=r"^a velocity is two finite numbers \(vx, vy\), not "):
        move_robot_velocity(np.array([1.0, 2.0]), bad, P, 6.05, 4.05)


# -- the world decides (simulator.goal_reached, advance_reached, claim_events, abandon_reason) --------
class Scripted2(Scripted):
    """As Scripted, with a KB name and an optional honest ending at tick ``end``."""

    def __init__(self, action, kb="", end=None, claim=False):
        super().__init__(action)
        self.kb, self.end, self.claim = kb, end, claim

    def act(self, view):
        if view.tick == self.end:
            return Command(STOP, advance=self.claim, outcome="gave_up", kb=self.kb,
                           events=(("a", "first reason"), ("b", "last reason")))
        return Command(self.action, advance=self.claim, rule=self.rule, kb=self.kb)


def test_a_goal_exactly_rad_vz_away_is_reached():
    # every number exact in binary: steps of 0.0625 m, rad_vz 0.125; after 6 moves from x = 1.0
    # the robot is at 1.375, exactly 0.125 m from the goal at 1.5: reached at tick 6, not 7
    p = P.replace(speed=0.5, dt=0.125, rad_vz=0.125)
    e = run_episode(_scenario([], goals=(Goal(1.5, 2.0),)), Scripted(2), p, SIM)
    assert (e.outcome, e.ticks) == ("success", 6)
    assert e.events == [(6, "goal_reached", "ball reached (world: d_rg=0.125 m)")]


def test_goals_already_reached_at_the_start_and_on_one_spot_are_all_counted_at_once():
    # the robot starts on goal 0; goals 1 and 2 are on one spot 0.5 m east (reached together)
    goals = (Goal(1.0, 2.0, name="here"), Goal(1.5, 2.0, kind="point", name=""), Goal(1.5, 2.0, kind="point"))
    e = run_episode(_scenario([], goals=goals), Scripted(2), P, SIM)
    assert (e.outcome, e.ticks, e.goals_reached) == ("success", 8, 3)
    assert e.events == [(0, "goal_reached", "here reached (world: d_rg=0.000 m)"),
                        (8, "goal_reached", "goal_1 reached (world: d_rg=0.100 m)"),
                        (8, "goal_reached", "ball reached (world: d_rg=0.100 m)")]
    assert e.goal_index.tolist() == [1] * 8
    e = run_episode(_scenario([], goals=(Goal(1.05, 2.0),)), Scripted(2), P, SIM)
    assert (e.outcome, e.ticks, e.goals_reached, e.robot.shape) == ("success", 0, 1, (1, 2))


def test_a_false_claim_names_the_kb_and_the_rule():
    e = run_episode(_scenario([]), Scripted2(STOP, kb="goto", claim=True), P, SIM.replace(max_time=0.2))
    assert e.events == [(0, "false_claim", "goto/r claimed success at d_rg=4.000 m"),
                        (1, "false_claim", "goto/r claimed success at d_rg=4.000 m")]
    assert e.false_claims == 2 and e.outcome == "timeout"


def test_an_honest_ending_counts_its_tick_and_gives_the_last_reason():
    e = run_episode(_scenario([]), Scripted2(2, end=3, claim=True), P, SIM)
    assert (e.outcome, e.ticks, e.goals_reached, e.reason) == ("gave_up", 4, 0, "last reason")
    assert e.robot.shape == (5, 2)
    np.testing.assert_allclose(e.robot[-1], (1.15, 2.0))  # three moves, then held still
    assert [m for _, m, _ in e.events] == ["false_claim"] * 3 + ["a", "b", "false_claim"]
    assert e.summary()["reason"] == "last reason" and e.summary()["outcome"] == "gave_up"


def test_a_velocity_command_moves_the_omni_robot_at_that_velocity():
    class Drift(Scripted):
        def act(self, view):
            return Command(2, velocity=(0.3, 0.4))

    # 0.5 m/s north-east-ish: 0.03 m east and 0.04 m north a tick; the goal (1.3, 2.4) is 0.5 m
    # away, within 0.1 after 8 ticks (0.1 m left)
    e = run_episode(_scenario([], goals=(Goal(1.3, 2.4),)), Drift(2), P, SIM)
    assert (e.outcome, e.ticks) == ("success", 8)
    np.testing.assert_allclose(e.robot[1], (1.03, 2.04), atol=1e-12)


def test_an_obstacle_reaching_a_path_of_one_repeated_point_parks_there_instead_of_looping():
    """A path [(1, 1), (1, 1)] reached with time left in the tick looped forever in ObstacleField.step."""
    s = Scenario(6.05, 4.05, (5.0, 3.0), (Goal(5.5, 3.5),),
                 (Obstacle(1.0, 1.02, waypoints=((1.0, 1.0), (1.0, 1.0)), speed=0.3),))
    field = ObstacleField(s)
    field.step(0.1)  # 0.02 m to go, 0.03 m of travel: arrives with 0.01 m left over
    assert tuple(field.pos[0]) == (1.0, 1.0)
    field.step(0.1)
    assert tuple(field.pos[0]) == (1.0, 1.0) and tuple(field.vel[0]) == (0.0, 0.0)

"""The humanoid-like body: its kinematic limits hold at every tick, and the shipped KBs drive it unchanged."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from qlkb.cognitive.agent import KBAgent
from qlkb.learning.abstraction import ACTION_VECTORS
from qlkb.params import Params, SimParams
from qlkb.reactive.bodies import STOP
from qlkb.reactive.humanoid import HumanoidBody, HumanoidParams, wrap_angle
from qlkb.reactive.simulator import run_episode
from qlkb.reactive.world import Goal, Scenario, random_scenario

P = Params()
EPS = 1e-9
#: The humanoid walks at 0.2 m/s, 2.5 times slower than the 0.5 m/s omnidirectional robot, and
#: turns before it walks, so it gets 240 s instead of the default 90 s.
SIM = SimParams().replace(max_time=240.0)

humanoid_params = st.builds(
    HumanoidParams,
    max_speed=st.floats(0.05, 0.5),
    max_accel=st.floats(0.05, 2.0),
    max_turn_rate=st.floats(0.2, 5.0),
    face_tolerance=st.floats(0.0, 1.0),
)
actions = st.lists(st.integers(STOP, 7), min_size=1, max_size=200)
dts = st.floats(0.02, 0.2)


def open_field(robot=(3.0, 2.0), goal=(5.0, 3.0), length=6.05, width=4.05) -> Scenario:
    return Scenario(length, width, robot, (Goal(*goal),), (), name="open")


def start(h: HumanoidParams, robot, goal, **field) -> HumanoidBody:
    body = HumanoidBody(h)
    body.reset(open_field(robot, goal, **field), P)
    return body


points = st.tuples(st.floats(P.robot_radius, 6.05 - P.robot_radius),
                   st.floats(P.robot_radius, 4.05 - P.robot_radius))


def test_reset_stands_still_facing_the_first_goal():
    body = HumanoidBody()
    position = body.reset(open_field((1.0, 1.0), (2.0, 2.0)), P)
    assert tuple(position) == (1.0, 1.0)
    assert body.speed == 0.0 and body.heading == pytest.approx(math.pi / 4)


@given(humanoid_params, points, points, actions, dts)
def test_every_tick_respects_the_walkers_limits(h, robot, goal, plan, dt):
    body = start(h, robot, goal)
    r = P.robot_radius
    for action in plan:
        before, heading, speed = body.position.copy(), body.heading, body.speed
        after = body.execute(action, dt).copy()
        turn = abs(wrap_angle(body.heading - heading))
        step = math.dist(before, after)
        assert -math.pi < body.heading <= math.pi
        assert 0.0 <= body.speed <= h.max_speed + EPS
        assert step <= h.max_speed * dt + EPS
        assert turn <= h.max_turn_rate * dt + EPS
        assert r - EPS <= after[0] <= 6.05 - r + EPS and r - EPS <= after[1] <= 4.05 - r + EPS
        if body.clipped:
            assert body.speed == 0.0  # walked into a wall: stands still against it
        else:
            assert abs(body.speed - speed) <= h.max_accel * dt + EPS
            assert after == pytest.approx(before + body.speed * dt * np.array(
                [math.cos(body.heading), math.sin(body.heading)]), abs=1e-12)
        if action == STOP:
            assert turn == 0.0 and body.speed <= speed
        elif body.heading_error(action) > h.face_tolerance:
            assert body.speed <= speed  # not facing the behaviour's direction: slows down, never speeds up


@given(humanoid_params, st.integers(0, 7), st.floats(-math.pi, math.pi), dts)
def test_from_rest_it_turns_in_place_until_it_faces_the_behaviour(h, action, heading, dt):
    body = start(h, (50.0, 50.0), (50.0 + math.cos(heading), 50.0 + math.sin(heading)),
                 length=100.0, width=100.0)
    for _ in range(math.ceil(math.pi / (h.max_turn_rate * dt)) + 1):
        position = tuple(body.execute(action, dt))
        if body.heading_error(action) <= h.face_tolerance:
            break  # facing it after this tick's turn: it may take its first step in the same tick
        assert position == (50.0, 50.0)
    assert body.heading_error(action) <= h.face_tolerance


@given(humanoid_params, st.lists(st.integers(0, 7), max_size=60), dts)
def test_a_stop_sequence_brings_it_to_rest_in_bounded_time(h, walk, dt):
    body = start(h, (50.0, 50.0), (51.0, 50.0), length=100.0, width=100.0)
    for action in walk:
        body.execute(action, dt)
    for _ in range(math.ceil(h.max_speed / (h.max_accel * dt))):
        body.execute(STOP, dt)
    assert body.speed == 0.0
    here, heading = body.position.copy(), body.heading
    for _ in range(5):
        assert tuple(body.execute(STOP, dt)) == tuple(here) and body.heading == heading


@given(humanoid_params, st.integers(0, 7), st.floats(-math.pi, math.pi), dts)
def test_a_behaviour_held_long_enough_walks_that_way_at_top_speed(h, action, heading, dt):
    body = start(h, (50.0, 50.0), (50.0 + math.cos(heading), 50.0 + math.sin(heading)),
                 length=100.0, width=100.0)
    turn_ticks = math.ceil(math.pi / (h.max_turn_rate * dt))
    ramp_ticks = math.ceil(h.max_speed / (h.max_accel * dt))
    for _ in range(turn_ticks + ramp_ticks + 1):
        body.execute(action, dt)
    before = body.position.copy()
    after = body.execute(action, dt)
    assert body.speed == pytest.approx(h.max_speed) and body.heading_error(action) == 0.0
    assert after - before == pytest.approx(h.max_speed * dt * ACTION_VECTORS[action], abs=1e-12)


def test_walking_into_a_wall_stops_it_against_the_wall():
    body = start(HumanoidParams(), (3.0, 3.9), (3.0, 4.0))  # facing north, 0.06 m from the wall's margin
    for _ in range(20):
        body.execute(0, P.dt)
    assert body.position[1] == 4.05 - P.robot_radius and body.clipped and body.speed == 0.0


#: The outcome and ticks of the agent walking as the humanoid in random scenarios 0..5 (deterministic).
#: Since the planner breaks ties towards the goal (prolog/cognitive.pl, heuristic/6), scenarios 2 and 3
#: of (3, 1) give up: the walker cannot follow the route's first waypoint, and each plan from near it
#: gives the same one (over seeds 0..39 of (3, 1), (5, 2), (7, 2), (9, 3): 141 successes of 160, 142
#: before; 12 gave up, 8 before; 7 collisions, 10 before).
HUMANOID_EPISODES = {
    (3, 1): [("success", 340), ("success", 110), ("gave_up", 346), ("success", 297), ("success", 117),
             ("success", 143)],
    (5, 2): [("success", 340), ("success", 110), ("success", 244), ("success", 282), ("success", 117),
             ("success", 143)],
}


@pytest.mark.parametrize("n_obstacles, n_dynamic", [(3, 1), (5, 2)])
def test_the_shipped_kbs_drive_the_humanoid_unchanged(kbs, n_obstacles, n_dynamic):
    kb, escape = kbs
    h = HumanoidParams()
    outcomes = []
    for seed in range(6):
        scenario = random_scenario(n_obstacles, n_dynamic, seed, P, SIM)
        ep = run_episode(scenario, KBAgent(kb, escape), P, SIM, body=HumanoidBody(h))
        outcomes.append((ep.outcome, ep.ticks))
        assert ep.body == "humanoid"
        steps = np.hypot(*np.diff(ep.robot, axis=0).T)
        assert steps.max() <= h.max_speed * P.dt + EPS  # the walker moved, not the 0.5 m/s robot
        if ep.outcome == "success":
            ball = scenario.goals[0]
            walked = math.dist(scenario.robot, (ball.x, ball.y)) - P.rad_vz
            assert ep.time >= walked / h.max_speed - P.dt
    assert outcomes == HUMANOID_EPISODES[n_obstacles, n_dynamic]


def test_the_controller_is_given_the_walkers_top_speed():
    """The cognitive level's one move is the body's (Body.controller_params): the walker's
    max_speed * dt, everything else as given; the omnidirectional robot's params unchanged."""
    from qlkb.reactive.bodies import OmniBody

    h = HumanoidParams(max_speed=0.15)
    given = HumanoidBody(h).controller_params(P)
    assert given.speed == 0.15 and given.step_length == pytest.approx(0.015)
    assert given.replace(speed=P.speed) == P
    assert OmniBody().controller_params(P) is P


def test_the_walker_walking_straight_at_the_goal_is_not_slow(kbs):
    """Walking straight at the goal across an open field, no stall watch fires: the efficiency
    watch expects of a tick what the walker covers (once it expected the omnidirectional robot's
    move, 2.5 times as long, and slow_progress fired on every window, planning again and again)."""
    kb, escape = kbs
    ep = run_episode(open_field((1.0, 1.0), (5.0, 3.0)), KBAgent(kb, escape), P, SIM, body=HumanoidBody())
    assert ep.outcome == "success"
    assert [m for _, m, _ in ep.events] == ["goal_reached"]

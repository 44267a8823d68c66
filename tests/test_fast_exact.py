"""The compiled fast path against the reference simulator, scenario by scenario: outcome and ticks
on scenarios with mixed radii, moving (bouncing) obstacles and walls; its input packing; and the
decision table against the KB's own rules.

Written to kill the mutants `make mutate` found alive (docs/testing.md). The reference is
:func:`qlkb.reactive.simulator.run_episode` driven by a controller that looks the same decision
table up from :func:`qlkb.reactive.sensing.sense`'s percept, so the two differ only in the code
that the fast path re-implements (sensing, moving, bouncing, contact).
"""

import dataclasses
import math

import numpy as np
import pytest

from qlkb.experiments.fast import OUTCOME_NAMES, STOP, SUCCESS, decision_table, scenario_arrays, simulate_batch
from qlkb.knowledge.rules import policy_of
from qlkb.learning.abstraction import ACTIONS, COLLISION, NOT_SAFE, SAFE, VICTORY
from qlkb.params import Params, SimParams
from qlkb.reactive.simulator import STOP as SIM_STOP, Command, run_episode
from qlkb.reactive.world import Goal, Obstacle, Scenario, random_scenario

from .conftest import ROOT

P, SIM = Params(), SimParams()
KB = ROOT / "kbs" / "goto_ball_500000.pl"


class TableController:
    """The instinctive level as a lookup of a decision table, for the reference simulator."""

    name = "table"

    def __init__(self, table):
        self.table = table

    def reset(self, scenario, params, sim):
        pass

    def act(self, view):
        s = view.sensed
        a = int(self.table[s.zone, s.target_region - 1, s.obstacle_region - 1, s.direction])
        if a == SUCCESS:
            return Command(SIM_STOP, advance=True)
        return Command(SIM_STOP if a == STOP else a)


@pytest.fixture(scope="module")
def kb_table():
    from qlkb.instinctive.engine import engine

    kb = engine().load_kb(str(KB), name="fast_exact_kb")
    return decision_table(kb.name), kb


def _scenario(robot, goal, obstacles, name="s"):
    return Scenario(P.field_length, P.field_width, robot, (Goal(*goal),), tuple(obstacles), name=name)


def _mixed_scenarios():
    out = []
    radii = (0.09, 0.25, 0.4, 0.6, 0.15)
    for seed in range(8):
        s = random_scenario(5, 3, seed + 100, P, SIM.replace(clearance=0.6))
        obs = tuple(dataclasses.replace(o, radius=radii[(j + seed) % 5], vx=3 * o.vx, vy=3 * o.vy)
                    for j, o in enumerate(s.obstacles))
        out.append(dataclasses.replace(s, obstacles=obs))
    # hand-made: head-on into a 0.6 m obstacle; a bouncing 0.4 m obstacle at the wall; no obstacles;
    # robot pinned against the north wall heading north-west towards a goal beyond a big obstacle
    out.append(_scenario((1.0, 2.0), (5.0, 2.0), [Obstacle(2.5, 2.0, 0.6)], "head_on"))
    out.append(_scenario((1.0, 1.0), (5.0, 1.0), [Obstacle(3.0, 0.5, 0.4, vx=0.4, vy=-0.6)], "wall_bounce"))
    out.append(_scenario((1.0, 1.0), (1.5, 1.5), [], "empty"))
    out.append(_scenario((3.0, 3.9), (0.5, 3.9), [Obstacle(2.0, 3.5, 0.5), Obstacle(1.0, 1.0, 0.09, vx=-0.5)],
                         "wall"))
    return out


def _path(e):
    return float(np.hypot(*np.diff(e.robot, axis=0).T).sum())


def _min_gap(scenario, e):
    """The smallest surface gap between the robot and an obstacle over the recorded positions."""
    if not scenario.obstacles:
        return math.inf
    radius = np.array([o.radius for o in scenario.obstacles])
    d = np.hypot(*(e.obstacles - e.robot[:, None, :]).transpose(2, 0, 1))
    return float((d - (P.robot_radius + radius)).min())


def _compare(table, scenarios, sim=SIM):
    """(outcome, ticks) of the fast path and of the simulator, scenario by scenario; the false
    claims and path lengths must agree too (asserted here)."""
    codes, ticks, path_m, gaps, claims = simulate_batch(table, scenario_arrays(scenarios), P, sim,
                                                        P.field_length, P.field_width)
    fast = [(OUTCOME_NAMES[c], int(t)) for c, t in zip(codes, ticks)]
    episodes = [run_episode(s, TableController(table), P, sim) for s in scenarios]
    ref = [(e.outcome, e.ticks) for e in episodes]
    assert claims.tolist() == [e.false_claims for e in episodes]
    np.testing.assert_allclose(path_m, [_path(e) for e in episodes], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(gaps, [_min_gap(s, e) for s, e in zip(scenarios, episodes)], rtol=1e-12, atol=1e-12)
    return fast, ref


def test_fast_path_matches_the_simulator_per_scenario_with_mixed_radii_and_moving_obstacles(kb_table):
    table, _ = kb_table
    fast, ref = _compare(table, _mixed_scenarios())
    assert fast == ref
    assert {o for o, _ in ref} >= {"success", "collision"}  # the set exercises both endings


def test_fast_path_collides_with_a_big_obstacle_at_the_tick_its_radius_gives():
    # always east: contact below 0.09 + 0.6 = 0.69 m of the centre at x = 2.5, i.e. x > 1.81: tick 17
    table = np.full((4, 4, 4, 8), 2, dtype=np.int8)
    s = _scenario((1.0, 2.0), (5.0, 2.0), [Obstacle(2.5, 2.6, 0.09), Obstacle(2.5, 2.0, 0.6)])
    fast, ref = _compare(table, [s])
    assert fast == ref == [("collision", 17)]


def test_fast_path_senses_the_nearest_surface_not_the_nearest_centre():
    # STOP in the not-safe zone, east elsewhere. O1's surface (0.6 m radius) is nearer than O0's
    # centre: the robot stops in O1's not-safe zone and times out; sensing by centre would
    # report O0 (safe) and go on east into O1.
    table = np.full((4, 4, 4, 8), 2, dtype=np.int8)
    table[NOT_SAFE] = STOP
    s = _scenario((1.0, 2.0), (5.0, 2.0), [Obstacle(1.0, 2.55, 0.09), Obstacle(2.5, 2.0, 0.6)])
    sim = SIM.replace(max_time=3.0)
    fast, ref = _compare(table, [s], sim)
    assert fast == ref == [("timeout", 30)]


def test_fast_path_success_timeout_and_hold_still():
    table = np.full((4, 4, 4, 8), STOP, dtype=np.int8)
    table[VICTORY] = SUCCESS
    table[SAFE, :, :, 2] = 2  # east when the goal is east
    s = _scenario((1.0, 2.0), (1.5, 2.0), [Obstacle(4.0, 3.0, 0.3, vx=0.3, vy=0.2)])
    # the world sees the goal reached after the 8th move (x = 1.4, d_rg = 0.1), before the KB
    # could sense its victory zone and claim it: success at tick 8
    fast, ref = _compare(table, [s, _scenario((1.0, 2.0), (1.0, 3.0), [])], SIM.replace(max_time=2.0))
    assert fast == ref == [("success", 8), ("timeout", 20)]


def test_fast_path_walls_clip_the_robot():
    # north-east into the corner, then the goal (in the corner) is reached along the walls
    table = np.full((4, 4, 4, 8), 1, dtype=np.int8)
    table[VICTORY] = SUCCESS
    s = _scenario((5.5, 3.3), (5.95, 3.95), [])
    fast, ref = _compare(table, [s])
    assert fast == ref and fast[0][0] == "success"


def test_scenario_arrays_pack_and_pad():
    a = _scenario((1.0, 2.0), (3.0, 4.0), [])
    b = _scenario((1.5, 2.5), (3.5, 0.5), [Obstacle(1, 2, 0.2, vx=0.1), Obstacle(3, 1, 0.4, vy=-0.2)])
    # a closed path of two waypoints at 0.2 m/s; waypoints without a speed are no path (as ObstacleField)
    c = _scenario((1.0, 1.0), (2.0, 2.0), [Obstacle(4, 3, waypoints=((5, 3), (5, 2)), speed=0.2),
                                           Obstacle(2, 3, vx=0.1, waypoints=((1, 1),), speed=0.0)])
    robots, goals, pos, vel, radius, count, paths, path_len, speed = scenario_arrays([a, b, c])
    np.testing.assert_array_equal(robots, [[1.0, 2.0], [1.5, 2.5], [1.0, 1.0]])
    np.testing.assert_array_equal(goals, [[3.0, 4.0], [3.5, 0.5], [2.0, 2.0]])
    assert pos.shape == vel.shape == (3, 2, 2) and radius.shape == (3, 2)
    np.testing.assert_array_equal(pos[1], [[1, 2], [3, 1]])
    np.testing.assert_array_equal(vel[1], [[0.1, 0], [0, -0.2]])
    np.testing.assert_array_equal(vel[2], [[0, 0], [0.1, 0]])
    np.testing.assert_array_equal(radius, [[0, 0], [0.2, 0.4], [0.09, 0.09]])
    assert count.tolist() == [0, 2, 2]
    assert paths.shape == (3, 2, 2, 2) and path_len.dtype == np.int64
    np.testing.assert_array_equal(paths[2, 0], [[5, 3], [5, 2]])
    np.testing.assert_array_equal(paths[2, 1], 0)  # no speed: not packed
    np.testing.assert_array_equal(paths[:2], 0)
    assert path_len.tolist() == [[0, 0], [0, 0], [2, 0]]
    np.testing.assert_array_equal(speed, [[0, 0], [0, 0], [0.2, 0]])
    _, _, pos0, vel0, radius0, count0, paths0, len0, speed0 = scenario_arrays([a])
    assert pos0.shape == vel0.shape == (1, 1, 2) and radius0.shape == (1, 1) and count0.tolist() == [0]
    assert paths0.shape == (1, 1, 1, 2) and len0.tolist() == [[0]] and speed0.tolist() == [[0.0]]


def test_scenario_arrays_reject_what_the_fast_path_cannot_run():
    two = Scenario(6.05, 4.05, (1, 1), (Goal(2, 2), Goal(3, 3)), (), name="two")
    rolling = Scenario(6.05, 4.05, (1, 1), (Goal(2, 2, vy=0.1),), (), name="rolling")
    rolling_x = Scenario(6.05, 4.05, (1, 1), (Goal(2, 2, vx=0.1),), (), name="rolling_x")
    for s in (two, rolling, rolling_x):
        with pytest.raises(ValueError, match=f"^{s.name}: the fast path runs scenarios with one static goal$"):
            scenario_arrays([s])


def test_fast_path_runs_waypoint_obstacles_as_the_simulator_does(kb_table):
    kb, _ = kb_table
    east = np.full((4, 4, 4, 8), 2, dtype=np.int8)
    # a 0.3 m obstacle patrolling north-south across the robot's straight way east (1 m/s, so it
    # crosses several times); a parked one (a path of one point, twice) beside it; one with a
    # single waypoint that it reaches and stays on; one with waypoints but no speed, which bounces
    patrol = [Obstacle(3.0, 3.5, 0.3, waypoints=((3.0, 0.5), (3.0, 3.5)), speed=1.0),
              Obstacle(2.0, 3.0, 0.2, waypoints=((2.0, 3.0), (2.0, 3.0)), speed=1.0),
              Obstacle(5.0, 3.5, 0.15, waypoints=((4.5, 3.0),), speed=0.4),
              Obstacle(1.0, 0.5, 0.09, vx=0.3, vy=0.4, waypoints=((5, 1),), speed=0.0)]
    scenarios = [_scenario((1.0, 2.0), (5.0, 2.0), patrol, "patrol"),
                 _scenario((1.0, 2.0), (5.0, 2.0), patrol[1:], "no_patrol"),
                 _scenario((0.5, 1.0), (5.5, 3.0), patrol, "kb_patrol")]
    fast, ref = _compare(east, scenarios[:2])
    assert fast == ref
    # without the patrol nothing is in the way: 3.9 m at 0.05 m a tick is 78 moves exactly, but
    # the sum of 78 steps of 0.05 leaves d_rg = 0.1 + 9e-15 > rad_vz: reached after the 79th
    assert fast[0][0] == "collision" and fast[1] == ("success", 79)
    fast, ref = _compare(kb, scenarios)
    assert fast == ref


def test_decision_table_holds_the_kbs_rules(kb_table):
    table, kb = kb_table
    assert table.dtype == np.int8 and table.shape == (4, 4, 4, 8)
    assert (table[VICTORY] == SUCCESS).all()
    assert (table[COLLISION] == STOP).all()
    for d in range(8):  # rule 17: the target direction
        assert (table[SAFE, :, :, d] == d).all()
    policy = policy_of(kb.rules)
    for t in range(4):
        for o in range(4):
            assert (table[NOT_SAFE, t, o] == policy[4 * t + o]).all(), (t, o)
    assert (SUCCESS, STOP, len(ACTIONS)) == (8, -1, 8) and STOP == SIM_STOP
    assert OUTCOME_NAMES == ("success", "collision", "timeout")


def test_fast_path_moves_obstacles_with_one_velocity_component_and_clips_at_the_north_wall():
    north = np.zeros((4, 4, 4, 8), dtype=np.int8)  # always north: the robot ends pinned at y = 3.96
    # O0 static (listed first), O1 moving west only along y = 3.85: it reaches the pinned robot
    # (0.11 m below it, contact 0.18 m); a robot not held at the wall would be out of its reach
    s = _scenario((3.0, 3.5), (3.0, 0.5), [Obstacle(5.0, 1.0, 0.09), Obstacle(4.5, 3.85, 0.09, vx=-0.3)])
    fast, ref = _compare(north, [s])
    assert fast == ref and ref[0][0] == "collision"
    # O1 moving west only from x = 0.5: it bounces off the west wall first, then reaches the robot
    s = _scenario((3.0, 3.5), (3.0, 0.5), [Obstacle(5.0, 1.0, 0.09), Obstacle(0.5, 3.85, 0.09, vx=-0.3)])
    fast, ref = _compare(north, [s])
    assert fast == ref and ref[0][0] == "collision" and ref[0][1] > 100
    # always west, pinned at x = 0.09; an obstacle moving south only comes down onto the robot
    west = np.full((4, 4, 4, 8), 6, dtype=np.int8)
    s = _scenario((1.0, 1.0), (5.0, 1.0), [Obstacle(0.2, 3.0, 0.09, vy=-0.3)])
    fast, ref = _compare(west, [s])
    assert fast == ref and ref[0][0] == "collision"


def test_fast_path_without_obstacles_senses_the_obstacle_in_r1():
    # a table that moves only when the (absent) obstacle is reported in R1, like sense() does
    table = np.full((4, 4, 4, 8), STOP, dtype=np.int8)
    table[SAFE, :, 0, :] = 2
    table[VICTORY] = SUCCESS
    fast, ref = _compare(table, [_scenario((1.0, 2.0), (1.5, 2.0), [])])
    assert fast == ref == [("success", 8)]  # 8 moves east, reached by the world at x = 1.4


def test_fast_path_takes_the_first_of_two_equally_close_obstacles():
    # O0 east (R1) and O1 west (R3), both 0.4 m: the first is reported, as sense()'s argmin does
    # north (to the goal 0.3 m away) only when the closest obstacle is in R3, else hold still
    table = np.full((4, 4, 4, 8), STOP, dtype=np.int8)
    table[NOT_SAFE, :, 2, :] = 0
    table[VICTORY] = SUCCESS
    s = _scenario((2.0, 2.0), (2.0, 2.3), [Obstacle(2.4, 2.0, 0.09), Obstacle(1.6, 2.0, 0.09)])
    fast, ref = _compare(table, [s], SIM.replace(max_time=2.0))
    assert fast == ref == [("timeout", 20)]


def test_fast_path_touching_is_not_yet_a_collision():
    p = P.replace(robot_radius=0.125, speed=0.5, dt=0.125, rad_col=0.3, rad_nz=0.6)
    east = np.full((4, 4, 4, 8), 2, dtype=np.int8)
    s = _scenario((1.0, 2.0), (5.0, 2.0), [Obstacle(1.5, 2.0, 0.125)])
    codes, ticks, *_ = simulate_batch(east, scenario_arrays([s]), p, SIM, P.field_length, P.field_width)
    assert (OUTCOME_NAMES[codes[0]], ticks[0]) == ("collision", 5)
    e = run_episode(s, TableController(east), p, SIM)
    assert (e.outcome, e.ticks) == ("collision", 5)


def test_decision_table_of_a_kb_with_rules_for_some_directions_only(tmp_path):
    # rule 17 replaced by a rule for one target direction: the others get no decision (STOP)
    from qlkb.instinctive.engine import engine

    text = KB.read_text()
    start = text.index("rule(rule_17,")
    end = text.index(").\n", start) + 3
    kb_file = tmp_path / "east_only.pl"
    kb_file.write_text(text[:start] + "rule(rule_17, [robot(zone, safe), target(direction, east)],\n"
                       "     robot(action, east), 0.5000).\n" + text[end:])
    kb = engine().load_kb(str(kb_file), name="fast_exact_east_only")
    table = decision_table(kb.name)
    assert (table[SAFE, :, :, 2] == 2).all()
    assert (table[SAFE, :, :, [0, 1, 3, 4, 5, 6, 7]] == STOP).all()
    assert (table[VICTORY] == SUCCESS).all()


def test_fast_path_starting_in_the_victory_zone_succeeds_at_tick_0():
    # the robot 0.0999 m from the goal (just inside rad_vz = 0.1), or 0.05 m: the world has
    # reached it before any decision; the gap is that of the start (centres √5 m apart, radii 0.29)
    table = np.full((4, 4, 4, 8), 2, dtype=np.int8)
    s = [_scenario((1.0, 2.0), (1.0, 2.0999), [Obstacle(3.0, 3.0, 0.2)]), _scenario((1.0, 2.0), (1.05, 2.0), [])]
    fast, ref = _compare(table, s)
    assert fast == ref == [("success", 0), ("success", 0)]
    _, _, path_m, gaps, claims = simulate_batch(table, scenario_arrays(s), P, SIM, P.field_length, P.field_width)
    assert path_m.tolist() == [0.0, 0.0] and claims.tolist() == [0, 0]
    assert gaps[0] == pytest.approx(math.hypot(2.0, 1.0) - 0.29, abs=1e-12) and gaps[1] == math.inf


def test_fast_path_counts_false_claims_and_holds_the_robot_still_on_them():
    # SUCCESS everywhere but the safe zone's east: the KB claims success on every tick it is
    # not safe; the robot goes east until an obstacle's not-safe zone, then claims and stands
    table = np.full((4, 4, 4, 8), SUCCESS, dtype=np.int8)
    table[SAFE, :, :, 2] = 2
    s = _scenario((1.0, 2.0), (5.0, 2.0), [Obstacle(2.5, 2.0, 0.2)])
    fast, ref = _compare(table, [s], SIM.replace(max_time=3.0))
    codes, ticks, path_m, gaps, claims = simulate_batch(table, scenario_arrays([s]), P, SIM.replace(max_time=3.0),
                                                        P.field_length, P.field_width)
    assert fast == ref and fast[0][0] == "timeout" and ticks[0] == 30
    assert claims[0] > 0 and claims[0] + round(path_m[0] / 0.05) == 30  # every tick a move or a claim


def test_fast_path_moves_parked_and_path_obstacles_onto_a_still_robot():
    # the robot holds still at (3, 2); each obstacle (1.5 m/s, 0.15 m a tick) comes towards it
    # for the 10 ticks of the run, so its last position sets the smallest gap:
    #  - a parked path (one point, twice) approached along x, then along y: it must travel there
    #    (the simulator's ObstacleField.step once looped forever on such a path; fixed in e0eca42);
    #  - a two-point path starting on its first point: it moves on in the first tick.
    still = np.full((4, 4, 4, 8), STOP, dtype=np.int8)
    parked = [Obstacle(1.0, 2.0, 0.09, waypoints=((2.5, 2.0), (2.5, 2.0)), speed=1.5),
              Obstacle(3.0, 0.5, 0.09, waypoints=((3.0, 1.5), (3.0, 1.5)), speed=1.5)]
    path = Obstacle(4.5, 2.6, 0.09, waypoints=((4.5, 2.6), (3.0, 2.6)), speed=1.5)
    scenarios = [_scenario((3.0, 2.0), (5.5, 0.5), [o], f"o{j}") for j, o in enumerate([*parked, path])]
    sim = SIM.replace(max_time=1.0)
    fast, ref = _compare(still, scenarios, sim)
    assert fast == ref == [("timeout", 10)] * 3
    codes, ticks, _, gaps, _ = simulate_batch(still, scenario_arrays(scenarios), P, sim, P.field_length,
                                              P.field_width)
    assert codes.tolist() == [2, 2, 2] and ticks.tolist() == [10, 10, 10]
    # parked at (2.5, 2) and (3, 1.5): 0.5 m from the robot's centre; the third at (3.0, 2.6): 0.6 m
    np.testing.assert_allclose(gaps, [0.5 - 0.18, 0.5 - 0.18, 0.6 - 0.18], atol=1e-9)


def test_fast_path_moves_the_obstacles_listed_after_a_parked_one():
    still = np.full((4, 4, 4, 8), STOP, dtype=np.int8)
    s = _scenario((3.0, 2.0), (5.5, 0.5), [Obstacle(1.0, 1.0, 0.09, waypoints=((1.0, 1.0), (1.0, 1.0)), speed=1.0),
                                           Obstacle(4.5, 2.6, 0.09, waypoints=((4.5, 2.6), (3.0, 2.6)), speed=1.5)])
    fast, ref = _compare(still, [s], SIM.replace(max_time=1.0))
    assert fast == ref == [("timeout", 10)]
    gaps = simulate_batch(still, scenario_arrays([s]), P, SIM.replace(max_time=1.0), P.field_length, P.field_width)[3]
    assert gaps[0] == pytest.approx(0.6 - 0.18, abs=1e-9)  # the second reached (3.0, 2.6)


def test_fast_path_reaches_a_goal_exactly_rad_vz_away():
    # exact binary numbers: steps of 0.0625 m, rad_vz 0.125: after 6 moves from x = 1.0 the robot
    # is exactly 0.125 m from the goal at 1.5 (tick 6, not 7); starting there, tick 0
    p = P.replace(speed=0.5, dt=0.125, rad_vz=0.125)
    east = np.full((4, 4, 4, 8), 2, dtype=np.int8)
    s = [_scenario((1.0, 2.0), (1.5, 2.0), []), _scenario((1.375, 2.0), (1.5, 2.0), [])]
    codes, ticks, *_ = simulate_batch(east, scenario_arrays(s), p, SIM, P.field_length, P.field_width)
    assert codes.tolist() == [0, 0] and ticks.tolist() == [6, 0]
    assert [(e.outcome, e.ticks) for e in (run_episode(x, TableController(east), p, SIM) for x in s)] == \
        [("success", 6), ("success", 0)]


@pytest.mark.parametrize("repeat, padded", [(1, False), (2, False), (2, True)],
                         ids=["one_waypoint", "one_point_twice", "one_point_twice_beside_a_longer_path"])
def test_fast_path_moves_an_obstacle_onto_its_one_point_path_as_the_simulator_does(repeat, padded):
    # the robot holds still 0.6 m beside each obstacle's one-point path; the obstacle (1.5 m/s,
    # 0.15 m a tick) starts 1 m away and arrives in the 7th of 10 ticks, so the smallest gap is
    # 0.6 - 0.18. The points and starts share coordinates (x of one = y of the other, e.g. (2, 2)
    # from (1, 2)), so a parked test that compares the wrong coordinates takes a moving obstacle
    # for a parked one. One waypoint alone (repeat 1) also makes the arrays' waypoint axis 1 long;
    # a three-point path in another scenario (padded) makes it 3 long, so the parked paths are
    # padded with zeros after their two waypoints.
    still = np.full((4, 4, 4, 8), STOP, dtype=np.int8)
    cases = [((2.0, 2.0), (1.0, 2.0), (2.0, 2.6)), ((3.0, 2.0), (2.0, 2.0), (3.0, 2.6)),
             ((2.0, 2.0), (2.0, 1.0), (2.6, 2.0)), ((2.0, 1.0), (2.0, 2.0), (2.6, 1.0))]
    scenarios = [_scenario(robot, (5.5, 0.5), [Obstacle(*start, 0.09, waypoints=(point,) * repeat, speed=1.5)],
                           f"c{j}") for j, (point, start, robot) in enumerate(cases)]
    if padded:
        longer = Obstacle(5.0, 3.5, 0.09, waypoints=((5.5, 3.5), (5.5, 3.0), (5.0, 3.0)), speed=0.5)
        scenarios.append(_scenario((1.0, 1.0), (5.5, 0.5), [longer], "longer"))
    sim = SIM.replace(max_time=1.0)
    fast, ref = _compare(still, scenarios, sim)
    assert fast == ref == [("timeout", 10)] * len(scenarios)
    gaps = simulate_batch(still, scenario_arrays(scenarios), P, sim, P.field_length, P.field_width)[3]
    np.testing.assert_allclose(gaps[:4], [0.6 - 0.18] * 4, atol=1e-9)


def test_step_bouncing_touch_is_the_step_then_the_worlds_collision_test():
    """The lockstep batches' one compiled call: the same positions and velocities as the world's
    step_bouncing, and a touch exactly where world.touching finds one."""
    from qlkb.experiments.fast import step_bouncing_touch
    from qlkb.reactive.world import step_bouncing, touching

    rng = np.random.default_rng(5)
    for _ in range(200):
        n = int(rng.integers(0, 6))
        pos = rng.uniform([0, 0], [4, 3], (n, 2))
        vel = rng.uniform(-0.5, 0.5, (n, 2))
        radius = rng.uniform(0.05, 0.4, n)
        mask = rng.random(n) < 0.6
        rx, ry = (float(v) for v in rng.uniform([0, 0], [4, 3]))
        contact = 0.09 + radius
        p1, v1, p2, v2 = pos.copy(), vel.copy(), pos.copy(), vel.copy()
        touch = step_bouncing_touch(p1, v1, radius, mask, 4.0, 3.0, 0.1, rx, ry, contact)
        step_bouncing(p2, v2, radius, mask, 4.0, 3.0, 0.1)
        assert (p1 == p2).all() and (v1 == v2).all()
        assert touch == (touching(p2, rx, ry, contact) >= 0)
    # touching at exactly the contact distance is not a collision (the gap must be below 0)
    assert not step_bouncing_touch(np.array([[1.5, 1.0]]), np.zeros((1, 2)), np.array([0.41]), np.array([False]),
                                   4.0, 3.0, 0.1, 1.0, 1.0, np.array([0.5]))
    assert step_bouncing_touch(np.array([[1.49, 1.0]]), np.zeros((1, 2)), np.array([0.41]), np.array([False]),
                               4.0, 3.0, 0.1, 1.0, 1.0, np.array([0.5]))

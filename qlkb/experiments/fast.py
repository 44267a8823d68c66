"""The evaluation's fast path: memoised KB decisions and a compiled simulator.

A KB does not change during a run and the instinctive level's decision is a function of the
percept alone (zone × target quadrant × obstacle quadrant × target direction: 4 × 4 × 4 × 8 =
512 percepts). :func:`decision_table` asks SWI-Prolog's ``decide/5`` once for every percept and
keeps the answers; :func:`simulate_batch` then runs many scenarios in compiled code (numba),
looking each tick's decision up in that table. Every decision is still the engine's: the table
holds nothing but its answers.

The compiled loop is the simulator of :mod:`qlkb.reactive.simulator` for the omnidirectional
body and the instinctive level alone (``--controllers kb``), on scenarios with one static goal
whose obstacles, of any radii, are static, bounce off the walls or follow closed paths of
waypoints (the random scenarios of the evaluation, and scenario files): the same operations in
the same order, so it gives the same outcomes, tick for tick (``tests/test_fast.py`` checks it,
scenario by scenario). As there, the world decides: the goal is reached when the robot's centre
is within ``rad_vz`` of it; a KB's ``success`` where the world sees no goal reached holds the robot
still (the simulator logs it as a false claim).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from qlkb._jit import njit
from qlkb.learning.abstraction import (
    ACTION_VECTORS,
    ACTIONS,
    N_MOTIONS,
    REGION_NAMES,
    STOP,
    ZONE_NAMES,
    Abstraction,
    abstract_state,
    compass,
    region,
    zone,
)
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import side_feature, state_features

if TYPE_CHECKING:
    from qlkb.instinctive.engine import KnowledgeBase
from qlkb.reactive.world import Scenario, step_bouncing

#: The decision table's code for the KB's "success" (compass moves are 0..7, STOP is abstraction.STOP).
SUCCESS = 8
OUTCOME_NAMES = ("success", "collision", "timeout")


def decision_table(kb: str) -> np.ndarray:
    """The KB's action for every percept, asked of the engine: int8 array (zone, tq, oq, dir).

    Entries are compass indices 0..7, SUCCESS or STOP.
    """
    from qlkb.instinctive.engine import Percept, engine

    e = engine()
    table = np.full((4, 4, 4, 8), STOP, dtype=np.int8)
    for z, zn in enumerate(ZONE_NAMES):
        for t, tn in enumerate(REGION_NAMES):
            for o, on in enumerate(REGION_NAMES):
                for d, dn in enumerate(ACTIONS):
                    decision = e.decide(kb, Percept(zn, tn, on, dn))
                    if decision is None:
                        continue
                    if decision.action in ACTIONS:
                        table[z, t, o, d] = ACTIONS.index(decision.action)
                    elif decision.action == "success":
                        table[z, t, o, d] = SUCCESS
    return table


@dataclass(frozen=True)
class AbstractionTable:
    """The decisions of a KB of another abstraction than the paper's: ``table`` is int8
    (zone, state − 1, direction) over the N not-safe states of ``abstraction`` (the other zones'
    rules test no state feature, so their rows repeat one answer), ``threshold`` the KB's
    motion_threshold. The percept space is finite, 4 × N × 8 percepts, so it is memoised as well."""

    table: np.ndarray
    abstraction: Abstraction
    threshold: float


def abstraction_table(kb: KnowledgeBase) -> AbstractionTable:
    """:func:`decision_table` for a loaded KB of another abstraction than the paper's (the one its
    kb_meta facts record):
    the engine is asked once for each not-safe state and direction, with the state's facts
    (:meth:`qlkb.learning.abstraction.Abstraction.facts`), and once for each other zone and
    direction. When no not-safe rule of the KB tests a fixed target direction or concludes the
    target's direction (as in every learned KB), no not-safe decision can depend on the
    direction, and each state is asked once, for north. A KB that learned its collision band
    (kb_meta(collision_band, learn)) decides the collision zone per state as well: its rows are
    asked in the same way."""
    from qlkb.instinctive.engine import engine

    e = engine()
    params = Params.from_meta(kb.meta)
    a = Abstraction.of(params)
    per_state = ("not_safe", "collision") if params.collision_band == "learn" else ("not_safe",)
    by_direction = any(r.zone in per_state and (r.direction is not None or r.action is None) for r in kb.rules)
    table = np.full((4, a.n_states, 8), STOP, dtype=np.int8)

    def code(facts: list) -> int:
        decision = e.decide_facts(kb.name, facts)
        if decision is None:
            return STOP
        if decision.action in ACTIONS:
            return ACTIONS.index(decision.action)
        return SUCCESS if decision.action == "success" else STOP

    for z, zn in enumerate(ZONE_NAMES):
        for s in range(1, a.n_states + 1) if zn in per_state else (1,):
            facts = [("robot", "zone", zn), *a.facts(s)]
            if zn in per_state and not by_direction:
                table[z, s - 1, :] = code([*facts, ("target", "direction", ACTIONS[0])])
                continue
            for d, dn in enumerate(ACTIONS):
                table[z, s - 1, d] = code([*facts, ("target", "direction", dn)])
        if zn not in per_state:
            table[z, :, :] = table[z, 0, :]
    return AbstractionTable(table, a, params.motion_threshold)


def scenario_arrays(scenarios: Sequence[Scenario]) -> tuple[np.ndarray, ...]:
    """The scenarios as arrays for :func:`simulate_batch`.

    Robots (n, 2), goals (n, 2), obstacle positions/velocities (n, m, 2), radii (n, m), counts
    (n,), and the obstacles' closed paths: waypoints (n, m, k, 2), path lengths (n, m) (0: no
    path, the obstacle is static or bounces) and speeds along them (n, m).
    """
    n = len(scenarios)
    m = max((len(s.obstacles) for s in scenarios), default=0)
    k = max((len(o.waypoints) for s in scenarios for o in s.obstacles), default=0)
    robots = np.zeros((n, 2))
    goals = np.zeros((n, 2))
    pos = np.zeros((n, max(m, 1), 2))
    vel = np.zeros((n, max(m, 1), 2))
    radius = np.zeros((n, max(m, 1)))
    count = np.zeros(n, dtype=np.int64)
    paths = np.zeros((n, max(m, 1), max(k, 1), 2))
    path_len = np.zeros((n, max(m, 1)), dtype=np.int64)
    speed = np.zeros((n, max(m, 1)))
    for i, s in enumerate(scenarios):
        if len(s.goals) != 1 or s.goals[0].vx or s.goals[0].vy:
            raise ValueError(f"{s.name}: the fast path runs scenarios with one static goal")
        robots[i] = s.robot
        goals[i] = (s.goals[0].x, s.goals[0].y)
        count[i] = len(s.obstacles)
        for j, o in enumerate(s.obstacles):
            pos[i, j] = (o.x, o.y)
            vel[i, j] = (o.vx, o.vy)
            radius[i, j] = o.radius
            if o.waypoints and o.speed > 0:  # as ObstacleField: a path only with a speed
                path_len[i, j] = len(o.waypoints)
                paths[i, j, :len(o.waypoints)] = o.waypoints
                speed[i, j] = o.speed
    return robots, goals, pos, vel, radius, count, paths, path_len, speed


@njit(cache=True)
def step_bouncing_touch(pos, vel, radius, bouncing, length, width, dt, rx, ry, contact):
    """:func:`step_bouncing`, then whether an obstacle now touches the robot at (rx, ry): its
    centre closer than ``contact`` (the robot's radius plus its own), as the simulator's
    collision test computes it (``np.hypot(*(pos - robot).T) - contact < 0``)."""
    step_bouncing(pos, vel, radius, bouncing, length, width, dt)
    for j in range(pos.shape[0]):
        if np.hypot(pos[j, 0] - rx, pos[j, 1] - ry) - contact[j] < 0.0:
            return True
    return False


@njit(cache=True)
def _gap(pos, radius, n, rx, ry, robot_r, gap):
    """The smallest surface gap between the robot and an obstacle, or ``gap`` if that is smaller."""
    for j in range(n):
        g = math.hypot(pos[j, 0] - rx, pos[j, 1] - ry) - (robot_r + radius[j])
        if g < gap:
            gap = g
    return gap


@njit(cache=True)
def _execute(a, rx, ry, step, robot_r, length, width, path, claims):
    """The robot after executing action ``a`` (OmniBody / move_robot): (x, y, path, claims); SUCCESS
    (a false claim: the world decides) and STOP hold still."""
    if a == SUCCESS:
        claims += 1
    elif a != STOP:
        nx = min(max(rx + step * ACTION_VECTORS[a, 0], robot_r), length - robot_r)
        ny = min(max(ry + step * ACTION_VECTORS[a, 1], robot_r), width - robot_r)
        path += math.hypot(nx - rx, ny - ry)
        rx, ry = nx, ny
    return rx, ry, path, claims


@njit(cache=True)
def _verdict(pos, radius, n, rx, ry, robot_r, gap, gx, gy, rad_vz):
    """After a tick's step: (outcome, least gap so far); outcome 1 on contact, 0 when the world says
    the goal is reached (qlkb.reactive.simulator.goal_reached), -1 to go on."""
    gap = _gap(pos, radius, n, rx, ry, robot_r, gap)
    if gap < 0.0:
        return 1, gap
    if math.hypot(gx - rx, gy - ry) <= rad_vz:
        return 0, gap
    return -1, gap


@njit(cache=True)
def _episode(table, robot0, goal, pos0, vel0, radius, n, paths, path_len, speed, length, width, robot_r, obst_r,
             step, rad_vz, rad_col, rad_nz, dt, max_ticks):
    """(outcome code, ticks, path length, smallest surface gap to an obstacle, false claims of
    success) of one episode."""
    rx, ry = robot0[0], robot0[1]
    gx, gy = goal[0], goal[1]
    pos = pos0[:n].copy()
    vel = vel0[:n].copy()
    bouncing = np.empty(n, dtype=np.bool_)
    parked = np.empty(n, dtype=np.bool_)  # a path that is one point, repeated
    next_wp = np.zeros(n, dtype=np.int64)
    for j in range(n):
        bouncing[j] = path_len[j] == 0 and (vel[j, 0] != 0.0 or vel[j, 1] != 0.0)
        parked[j] = True
        for w in range(path_len[j]):
            parked[j] = parked[j] and paths[j, w, 0] == paths[j, 0, 0] and paths[j, w, 1] == paths[j, 0, 1]
    tick = 0
    path = 0.0
    claims = 0
    gap = _gap(pos, radius, n, rx, ry, robot_r, math.inf)
    if math.hypot(gx - rx, gy - ry) <= rad_vz:
        return 0, tick, path, gap, claims
    while tick < max_ticks:
        # sense (qlkb.reactive.sensing.sense)
        d_rg = math.hypot(gx - rx, gy - ry)
        d_ro = math.inf
        ox, oy = 1.0, 0.0
        for j in range(n):
            dx = pos[j, 0] - rx
            dy = pos[j, 1] - ry
            eff = math.hypot(dx, dy) - radius[j] + obst_r
            if eff < d_ro:
                d_ro, ox, oy = eff, dx, dy
        z = zone(d_rg, d_ro, rad_vz, rad_col, rad_nz)
        a = table[z, region(gx - rx, gy - ry) - 1, region(ox, oy) - 1, compass(gx - rx, gy - ry)]
        rx, ry, path, claims = _execute(a, rx, ry, step, robot_r, length, width, path, claims)
        # obstacles (ObstacleField.step / bounce_walls): along their paths, then the bouncing ones
        for j in range(n):
            m = path_len[j]
            if m == 0:
                continue
            if parked[j] and pos[j, 0] == paths[j, 0, 0] and pos[j, 1] == paths[j, 0, 1]:
                continue
            remaining = speed[j] * dt
            while remaining > 1e-12:
                w = next_wp[j]
                dx = paths[j, w, 0] - pos[j, 0]
                dy = paths[j, w, 1] - pos[j, 1]
                dist = math.hypot(dx, dy)
                if dist <= remaining:
                    pos[j, 0] = paths[j, w, 0]
                    pos[j, 1] = paths[j, w, 1]
                    remaining -= dist
                    next_wp[j] = (w + 1) % m
                    if (m == 1 and dist == 0) or (parked[j] and dist == 0):
                        break
                else:
                    pos[j, 0] += dx / dist * remaining
                    pos[j, 1] += dy / dist * remaining
                    remaining = 0.0
        step_bouncing(pos, vel, radius, bouncing, length, width, dt)
        tick += 1
        outcome, gap = _verdict(pos, radius, n, rx, ry, robot_r, gap, gx, gy, rad_vz)
        if outcome >= 0:
            return outcome, tick, path, gap, claims
    return 2, tick, path, gap, claims


@njit(cache=True)
def _batch(table, robots, goals, pos, vel, radius, count, paths, path_len, speed, length, width, robot_r, obst_r,
           step, rad_vz, rad_col, rad_nz, dt, max_ticks, outcomes, ticks, path_m, gaps, claims):
    for i in range(robots.shape[0]):
        outcomes[i], ticks[i], path_m[i], gaps[i], claims[i] = _episode(
            table, robots[i], goals[i], pos[i], vel[i], radius[i], count[i], paths[i], path_len[i], speed[i],
            length, width, robot_r, obst_r, step, rad_vz, rad_col, rad_nz, dt, max_ticks)


@njit(cache=True)
def _episode_abstraction(table, robot0, goal, pos0, vel0, radius, n, length, width, robot_r, obst_r, step, rad_vz,
                         rad_col, rad_nz, dt, max_ticks, n_sectors, n_rings, with_motion, with_second, threshold,
                         with_side):
    """:func:`_episode` for a KB of another abstraction (static and bouncing obstacles only): the
    same world, the state of the KB's abstraction sensed as :func:`qlkb.reactive.sensing.
    state_features` senses it, the decision looked up by (zone, state, direction)."""
    rx, ry = robot0[0], robot0[1]
    gx, gy = goal[0], goal[1]
    pos = pos0[:n].copy()
    vel = vel0[:n].copy()
    bouncing = np.empty(n, dtype=np.bool_)
    for j in range(n):
        bouncing[j] = vel[j, 0] != 0.0 or vel[j, 1] != 0.0
    n_motion = N_MOTIONS if with_motion else 1
    n_second = n_sectors + 1 if with_second else 1
    n_side = 2 if with_side else 1
    tick = 0
    path = 0.0
    claims = 0
    gap = _gap(pos, radius, n, rx, ry, robot_r, math.inf)
    if math.hypot(gx - rx, gy - ry) <= rad_vz:
        return 0, tick, path, gap, claims
    while tick < max_ticks:
        d_rg = math.hypot(gx - rx, gy - ry)
        d_ro = math.inf
        for j in range(n):
            eff = math.hypot(pos[j, 0] - rx, pos[j, 1] - ry) - radius[j] + obst_r
            if eff < d_ro:
                d_ro = eff
        z = zone(d_rg, d_ro, rad_vz, rad_col, rad_nz)
        g, o, k, m, q = state_features(rx, ry, gx, gy, pos, radius, vel, obst_r, rad_col, rad_nz, n_sectors, n_rings,
                                       with_motion, with_second, threshold)
        d = side_feature(rx, ry, gx, gy, pos, radius, obst_r) if with_side else 1
        s = abstract_state(g, o, k, m, q, n_sectors, n_rings, n_motion, n_second, d, n_side)
        a = table[z, s - 1, compass(gx - rx, gy - ry)]
        rx, ry, path, claims = _execute(a, rx, ry, step, robot_r, length, width, path, claims)
        step_bouncing(pos, vel, radius, bouncing, length, width, dt)
        tick += 1
        outcome, gap = _verdict(pos, radius, n, rx, ry, robot_r, gap, gx, gy, rad_vz)
        if outcome >= 0:
            return outcome, tick, path, gap, claims
    return 2, tick, path, gap, claims


@njit(cache=True)
def _batch_abstraction(table, robots, goals, pos, vel, radius, count, length, width, robot_r, obst_r, step, rad_vz,
                       rad_col, rad_nz, dt, max_ticks, n_sectors, n_rings, with_motion, with_second, threshold,
                       with_side, outcomes, ticks, path_m, gaps, claims):
    for i in range(robots.shape[0]):
        outcomes[i], ticks[i], path_m[i], gaps[i], claims[i] = _episode_abstraction(
            table, robots[i], goals[i], pos[i], vel[i], radius[i], count[i], length, width, robot_r, obst_r, step,
            rad_vz, rad_col, rad_nz, dt, max_ticks, n_sectors, n_rings, with_motion, with_second, threshold,
            with_side)


def simulate_batch(table: np.ndarray | AbstractionTable, arrays: tuple[np.ndarray, ...], params: Params,
                   sim: SimParams, length: float, width: float) -> tuple[np.ndarray, ...]:
    """Outcome codes (0 success, 1 collision, 2 timeout), ticks, path lengths (m), smallest
    surface gaps to an obstacle (m; inf without obstacles) and false claims of success (ticks on
    which the KB concluded ``success`` where the world saw no goal reached) of every scenario.

    ``table`` is :func:`decision_table`'s, or an :class:`AbstractionTable` (static and bouncing
    obstacles only: a scenario with an obstacle on a path is refused with ValueError)."""
    robots, goals, pos, vel, radius, count, paths, path_len, speed = arrays
    outcomes = np.zeros(len(robots), dtype=np.int64)
    ticks = np.zeros(len(robots), dtype=np.int64)
    path_m = np.zeros(len(robots))
    gaps = np.zeros(len(robots))
    claims = np.zeros(len(robots), dtype=np.int64)
    if isinstance(table, AbstractionTable):
        if path_len.any():
            raise ValueError("the fast path of a KB of another abstraction runs static and bouncing obstacles only")
        a = table.abstraction
        _batch_abstraction(table.table, robots, goals, pos, vel, radius, count, length, width, params.robot_radius,
                           params.obstacle_radius, params.step_length, params.rad_vz, params.rad_col, params.rad_nz,
                           params.dt, int(round(sim.max_time / params.dt)), a.sectors, a.rings, a.motion,
                           a.second_obstacle, table.threshold, a.side, outcomes, ticks, path_m, gaps, claims)
        return outcomes, ticks, path_m, gaps, claims
    _batch(table, robots, goals, pos, vel, radius, count, paths, path_len, speed, length, width, params.robot_radius,
           params.obstacle_radius, params.step_length, params.rad_vz, params.rad_col, params.rad_nz, params.dt,
           int(round(sim.max_time / params.dt)), outcomes, ticks, path_m, gaps, claims)
    return outcomes, ticks, path_m, gaps, claims

"""Q-learning of the navigation policy: eq. 4 and the learning process of section 3.4.

Episodes
    Each episode places the robot, the goal and one static obstacle uniformly at random on the
    field (robot and obstacle wholly inside it), rejecting placements that start in the victory or
    collision zone or whose goal lies within rad_col + rad_vz of the obstacle (where no move could
    reach the goal without entering the collision zone). For the ``escape`` task the robot
    starts in the obstacle's not-safe zone and the episode also ends in the safe zone
    (:func:`qlkb.learning.reward.escape_reward` gives its reward). With ``train_obstacles`` > 1
    the episode has that many obstacles, the first ``train_moving`` of them moving in straight
    lines at a speed in [train_speed_min, train_speed_max], bouncing off the walls
    (:func:`sample_scenario`, :func:`move_obstacles`); the closest obstacle decides the zone and
    the reward, so that the motion and second-obstacle features of the state have something to
    learn from. The defaults are the paper's episode, draw for draw.
Moves
    In the safe zone the robot takes the compass move closest to the goal's direction (rule 17)
    and nothing is learned. In the not-safe zone it explores ε-greedily: with probability ε a
    uniformly random move, otherwise the greedy move of the current Q-table (ties to the first
    move in ACTIONS order); the Q-table is updated only for these moves. The field's walls are
    walls: a move is clipped at them.
Episode end
    The victory or collision zone, or ``max_steps`` moves (a timeout).
Update (eq. 4)
    The target of a move from state s by action a is r + γ·max_a' Q(s', a'), or just r when the
    move ends the episode (victory or collision). A move out of the not-safe zone into the safe
    zone is valued by ``exit_update``: with 'carry' (the default) its target is the discounted
    sum of the rewards until the robot is next in the not-safe zone, plus the discounted value
    of the state it re-enters (or until the episode ends): the safe-zone moves are fixed by
    rule 17, so the Q-table steps over them as one action of several moves. With 'end' the
    target is the exit reward alone, as if the episode had ended there; that reading rewards
    stepping out and straight back in, and its greedy policy oscillates on the zone boundary
    (docs/method.md has the figures). ``learning_rate`` = 1 gives the paper's
    update Q(s, a) ← target; a number α in (0, 1) gives Q ← Q + α·(target − Q); '1/n' gives
    α = 1/visits(s, a), the running average of the targets.

All the loops are compiled with numba and draw their random numbers from :mod:`qlkb.learning.rng`,
so the same parameters and seed give the same Q-table, bit for bit.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from qlkb._jit import njit
from qlkb.learning import rng as _rng
from qlkb.learning.abstraction import (
    ACTION_VECTORS,
    COLLISION,
    N_ACTIONS,
    NOT_SAFE,
    SAFE,
    VICTORY,
    Abstraction,
    abstract_state,
    compass,
    distance,
    motion,
    region,
    ring,
    second_sector,
    sector,
    side,
    state_index,
    zone,
)
from qlkb.learning.reward import ESCAPE, band_reward, task_reward
from qlkb.params import TASKS, Params

# counters[] slots
C_VICTORIES, C_COLLISIONS, C_TIMEOUTS, C_NZ_MOVES, C_SZ_MOVES = range(5)
N_COUNTERS = 5


@njit(cache=True)
def q_update(q, visits, s, a, r, s1, terminal, gamma, alpha):
    """Eq. 4: update Q(s, a) with reward r for a move to state s1 (indices 0..15, 0..7).

    target = r if ``terminal`` else r + gamma·max Q(s1, ·). With alpha == 1 the entry becomes the
    target (the paper's form); with 0 < alpha < 1 it moves alpha of the way to it; alpha == 0
    stands for 1/visits(s, a). Counts the visit in ``visits``.
    """
    visits[s, a] += 1
    target = r
    if not terminal:
        best = q[s1, 0]
        for b in range(1, q.shape[1]):
            if q[s1, b] > best:
                best = q[s1, b]
        target = r + gamma * best
    if alpha == 1.0:
        q[s, a] = target
    elif alpha == 0.0:
        q[s, a] += (target - q[s, a]) / visits[s, a]
    else:
        q[s, a] += alpha * (target - q[s, a])


@njit(cache=True)
def greedy_action(q, s):
    """The first action of largest Q-value in state s (index 0..15)."""
    best = 0
    for b in range(1, q.shape[1]):
        if q[s, b] > q[s, best]:
            best = b
    return best


#: Columns of the obstacle array the compiled loops use: centre, velocity.
OX, OY, OVX, OVY = range(4)


@njit(cache=True)
def _observe_paper(rx, ry, gx, gy, ox, oy, rad_vz, rad_col, rad_nz):
    """:func:`_observe` for the paper's abstraction and episode, one static obstacle at (ox, oy):
    eq. 1 itself (what abstract_state gives for it), small enough to be compiled into the loop."""
    d_rg = distance(rx, ry, gx, gy)
    d_ro = distance(rx, ry, ox, oy)
    z = zone(d_rg, d_ro, rad_vz, rad_col, rad_nz)
    s = state_index(region(gx - rx, gy - ry), region(ox - rx, oy - ry)) - 1
    return d_rg, d_ro, z, s


@njit(cache=True)
def _observe(rx, ry, gx, gy, obs, rad_vz, rad_col, rad_nz, n_sectors, n_rings, n_motion, n_second, threshold,
             n_side=1):
    """The robot's distances, zone and state (index 0..N−1) among the obstacles ``obs``.

    The closest obstacle (the first of least distance) gives d_ro, the zone and the obstacle,
    ring, motion and side features; the second-closest (the next of least distance) the
    second-obstacle feature.
    """
    d_rg = distance(rx, ry, gx, gy)
    i1 = 0
    d_ro = distance(rx, ry, obs[0, OX], obs[0, OY])
    i2 = -1
    d2 = math.inf
    for i in range(1, obs.shape[0]):
        d = distance(rx, ry, obs[i, OX], obs[i, OY])
        if d < d_ro:
            i2, d2 = i1, d_ro
            i1, d_ro = i, d
        elif d < d2:
            i2, d2 = i, d
    z = zone(d_rg, d_ro, rad_vz, rad_col, rad_nz)
    ox = obs[i1, OX]
    oy = obs[i1, OY]
    g = sector(gx - rx, gy - ry, n_sectors)
    o = sector(ox - rx, oy - ry, n_sectors)
    k = ring(d_ro, rad_col, rad_nz, n_rings) if n_rings > 1 else 1
    m = motion(rx, ry, ox, oy, obs[i1, OVX], obs[i1, OVY], threshold) if n_motion > 1 else 1
    q = 1
    if n_second > 1:
        q = n_sectors + 1
        if i2 >= 0:
            q = second_sector(obs[i2, OX] - rx, obs[i2, OY] - ry, d2, rad_nz, n_sectors)
    d = side(gx - rx, gy - ry, ox - rx, oy - ry) if n_side > 1 else 1
    s = abstract_state(g, o, k, m, q, n_sectors, n_rings, n_motion, n_second, d, n_side) - 1
    return d_rg, d_ro, z, s


@njit(cache=True)
def _place(g, lo, hi_x, hi_y):
    return lo + (hi_x - lo) * _rng.uniform(g), lo + (hi_y - lo) * _rng.uniform(g)


@njit(cache=True)
def sample_scenario(g, task, length, width, robot_r, obst_r, rad_vz, rad_col, rad_nz, obs, n_moving,
                    speed_min, speed_max):
    """Robot and goal centres for one training episode, drawn from generator g; the obstacles'
    centres and velocities are written into ``obs`` (one row per obstacle).

    The task's episode generator (docs/method.md): robot, goal and the first obstacle are drawn
    uniformly (robot and obstacles wholly inside the field), then the other obstacles the same
    way, then, for each of the first ``n_moving`` obstacles, a heading uniform in [0, 2π) and a
    speed uniform in [speed_min, speed_max]; the others stand still. A placement is drawn again
    if the robot starts in a victory or collision zone, or the goal lies within rad_col + rad_vz
    of an obstacle. With one static obstacle (the defaults) this is the paper's episode, draw for
    draw. For the escape task (one static obstacle) the robot starts in the obstacle's not-safe
    zone (uniform in angle and in distance over (rad_col, rad_nz]) and the goal is the point it
    flees towards.
    """
    n = obs.shape[0]
    while True:
        if task == ESCAPE:
            gx, gy = _place(g, robot_r, length - robot_r, width - robot_r)
            ox, oy = _place(g, obst_r, length - obst_r, width - obst_r)
            angle = 2.0 * math.pi * _rng.uniform(g)
            d = rad_col + (rad_nz - rad_col) * (1.0 - _rng.uniform(g))
            rx = ox + d * math.cos(angle)
            ry = oy + d * math.sin(angle)
            if not (robot_r <= rx <= length - robot_r and robot_r <= ry <= width - robot_r):
                continue
        else:
            rx, ry = _place(g, robot_r, length - robot_r, width - robot_r)
            gx, gy = _place(g, robot_r, length - robot_r, width - robot_r)
            ox, oy = _place(g, obst_r, length - obst_r, width - obst_r)
        obs[0, OX] = ox
        obs[0, OY] = oy
        for i in range(1, n):
            obs[i, OX], obs[i, OY] = _place(g, obst_r, length - obst_r, width - obst_r)
        for i in range(n):
            obs[i, OVX] = 0.0
            obs[i, OVY] = 0.0
        for i in range(n_moving):
            heading = 2.0 * math.pi * _rng.uniform(g)
            v = speed_min + (speed_max - speed_min) * _rng.uniform(g)
            obs[i, OVX] = v * math.cos(heading)
            obs[i, OVY] = v * math.sin(heading)
        ok = distance(rx, ry, gx, gy) > rad_vz
        for i in range(n):
            if not (distance(rx, ry, obs[i, OX], obs[i, OY]) > rad_col
                    and distance(gx, gy, obs[i, OX], obs[i, OY]) > rad_col + rad_vz):
                ok = False
        if ok:
            return rx, ry, gx, gy


@njit(cache=True)
def move_obstacles(obs, n_moving, dt, lo_x, hi_x, lo_y, hi_y):
    """Move the first ``n_moving`` obstacles one time step in a straight line; an obstacle that
    would leave the field [lo, hi] (its centre's range) is reflected off the wall, its velocity's
    component across the wall reversed."""
    for i in range(n_moving):
        x = obs[i, OX] + dt * obs[i, OVX]
        y = obs[i, OY] + dt * obs[i, OVY]
        if x < lo_x:
            x = min(2.0 * lo_x - x, hi_x)
            obs[i, OVX] = -obs[i, OVX]
        elif x > hi_x:
            x = max(2.0 * hi_x - x, lo_x)
            obs[i, OVX] = -obs[i, OVX]
        if y < lo_y:
            y = min(2.0 * lo_y - y, hi_y)
            obs[i, OVY] = -obs[i, OVY]
        elif y > hi_y:
            y = max(2.0 * hi_y - y, lo_y)
            obs[i, OVY] = -obs[i, OVY]
        obs[i, OX] = x
        obs[i, OY] = y


@njit(cache=True)
def run_episodes(
    q, visits, reward_sum, safe_stats, counters, g, n_episodes, policy, learn, task,
    length, width, robot_r, obst_r, step, rad_vz, rad_col, rad_nz, gamma, alpha, epsilon, max_steps, carry,
    obs, n_moving, speed_min, speed_max, dt, n_sectors, n_rings, n_motion, n_second, threshold, band, contact_d,
    n_side=1,
):
    """Run ``n_episodes`` episodes, learning into q/visits/reward_sum when ``learn`` is true.

    When ``learn`` is false the not-safe moves are ``policy[s]`` and nothing is updated: that
    evaluates a fixed policy on the training task. ``safe_stats`` = [moves, reward sum] of the
    safe-zone moves; ``counters`` are indexed by the C_* slots. ``obs`` is the obstacle array
    (one row per training obstacle, :func:`sample_scenario` fills it), the first ``n_moving`` of
    which move each step after the robot (:func:`move_obstacles`); n_sectors .. threshold are
    the abstraction (:func:`_observe`).

    With ``band`` (``collision_band`` = 'learn') the Q-table has 2N rows: row s is not-safe
    state s, row N + s the same state in the collision band; the robot moves ε-greedily in the
    band too, the episode ends on contact (the closest centre within ``contact_d``) instead of
    in the collision zone, and the band's moves are scored by :func:`band_reward`.
    """
    half = q.shape[0] // 2 if band else 0
    lo_x = robot_r
    hi_x = length - robot_r
    lo_y = robot_r
    hi_y = width - robot_r
    # the paper's abstraction and episode, one static obstacle: observed by _observe_paper
    paper = obs.shape[0] == 1 and n_moving == 0 and n_sectors == 4 and n_rings == 1 and n_motion == 1 \
        and n_second == 1 and n_side == 1
    for _ in range(n_episodes):
        rx, ry, gx, gy = sample_scenario(g, task, length, width, robot_r, obst_r, rad_vz, rad_col, rad_nz,
                                         obs, n_moving, speed_min, speed_max)
        ox, oy = obs[0, OX], obs[0, OY]
        if paper:
            d_rg, d_ro, z, s = _observe_paper(rx, ry, gx, gy, ox, oy, rad_vz, rad_col, rad_nz)
        else:
            d_rg, d_ro, z, s = _observe(rx, ry, gx, gy, obs, rad_vz, rad_col, rad_nz, n_sectors, n_rings,
                                        n_motion, n_second, threshold, n_side)
        contact = False
        steps = 0
        pending = False
        p_s = 0
        p_a = 0
        p_ret = 0.0
        p_disc = 1.0
        while z != VICTORY and not (z == COLLISION and (contact or not band)) and not (task == ESCAPE and z == SAFE) \
                and steps < max_steps:
            row = s + half if z == COLLISION else s
            if z == SAFE:
                a = compass(gx - rx, gy - ry)
            elif not learn:
                a = policy[row]
            elif epsilon >= 1.0 or _rng.uniform(g) < epsilon:
                a = _rng.below(g, N_ACTIONS)
            else:
                a = greedy_action(q, row)
            rx = min(max(rx + step * ACTION_VECTORS[a, 0], lo_x), hi_x)
            ry = min(max(ry + step * ACTION_VECTORS[a, 1], lo_y), hi_y)
            if paper:
                d_rg1, d_ro1, z1, s1 = _observe_paper(rx, ry, gx, gy, ox, oy, rad_vz, rad_col, rad_nz)
            else:
                if n_moving > 0:
                    move_obstacles(obs, n_moving, dt, obst_r, length - obst_r, obst_r, width - obst_r)
                d_rg1, d_ro1, z1, s1 = _observe(rx, ry, gx, gy, obs, rad_vz, rad_col, rad_nz, n_sectors, n_rings,
                                                n_motion, n_second, threshold, n_side)
            r = task_reward(task, z, z1, d_ro, d_ro1, d_rg, d_rg1)
            row1 = s1
            going_on = z1 == NOT_SAFE
            if band:
                contact = d_ro1 <= contact_d
                r = band_reward(z, z1, contact, d_ro, d_ro1, r)
                if z1 == COLLISION:
                    row1 = s1 + half
                    going_on = not contact
            if z == NOT_SAFE or z == COLLISION:
                counters[C_NZ_MOVES] += 1
                if learn:
                    reward_sum[row, a] += r
                    if carry and z1 == SAFE and task != ESCAPE:
                        pending = True
                        p_s = row
                        p_a = a
                        p_ret = r
                        p_disc = gamma
                    else:
                        q_update(q, visits, row, a, r, row1, not going_on, gamma, alpha)
            else:
                counters[C_SZ_MOVES] += 1
                safe_stats[0] += 1.0
                safe_stats[1] += r
                if pending:
                    p_ret += p_disc * r
                    if going_on:
                        q_update(q, visits, p_s, p_a, p_ret, row1, False, p_disc, alpha)
                        pending = False
                    elif z1 != SAFE:
                        q_update(q, visits, p_s, p_a, p_ret, s1, True, p_disc, alpha)
                        pending = False
                    else:
                        p_disc *= gamma
            d_rg, d_ro, z, s = d_rg1, d_ro1, z1, s1
            steps += 1
        if z == VICTORY or (task == ESCAPE and z == SAFE):
            counters[C_VICTORIES] += 1
        elif z == COLLISION and (contact or not band):
            counters[C_COLLISIONS] += 1
        else:
            counters[C_TIMEOUTS] += 1


@dataclass(frozen=True)
class TrainingResult:
    """What a training run learned after ``episodes`` episodes.

    ``q`` is the N × 8 Q-table (row s−1 is state s of the abstraction of ``params``, 16 states for
    the paper's; columns in ACTIONS order); ``visits`` counts
    the updates of each entry; ``reward_sum`` sums the rewards received for them; ``safe_moves``
    and ``safe_reward_sum`` do the same for the safe-zone moves of rule 17. ``seconds`` is the
    wall time so far and is never written into a KB.
    """

    params: Params
    episodes: int
    q: np.ndarray
    visits: np.ndarray
    reward_sum: np.ndarray
    safe_moves: int
    safe_reward_sum: float
    victories: int
    collisions: int
    timeouts: int
    not_safe_moves: int
    seconds: float

    def greedy_policy(self) -> np.ndarray:
        """The greedy action (index into ACTIONS) of each state 1..N, ties to the first."""
        return np.array([greedy_action(self.q, s) for s in range(self.q.shape[0])], dtype=np.int64)

    def state_visits(self) -> np.ndarray:
        """The updates of each state 1..N (all its actions): how much training saw it."""
        return self.visits.sum(axis=1)

    def least_visited(self) -> tuple[int, int]:
        """(state 1..N, its visits) of the least-visited state, the first of them on a tie."""
        v = self.state_visits()
        s = int(np.argmin(v))
        return s + 1, int(v[s])


def _physics(p: Params) -> tuple:
    return (p.field_length, p.field_width, p.robot_radius, p.obstacle_radius, p.step_length,
            p.rad_vz, p.rad_col, p.rad_nz)


def _task_world(p: Params) -> tuple:
    """The trailing arguments of :func:`run_episodes`: a fresh obstacle array, the training
    obstacles' motion and the abstraction."""
    _, _, rings, n_motion, n_second, n_side = Abstraction.of(p).radices
    return (np.zeros((p.train_obstacles, 4), dtype=np.float64), p.train_moving, p.train_speed_min,
            p.train_speed_max, p.dt, p.sectors, rings, n_motion, n_second, p.motion_threshold,
            p.collision_band == "learn", p.robot_radius + p.obstacle_radius, n_side)


def q_rows(p: Params) -> int:
    """The rows of the Q-table for ``p``: the N states of its abstraction, twice that when the
    collision band is learned (rows N..2N−1 are the states in the band)."""
    n = Abstraction.of(p).n_states
    return 2 * n if p.collision_band == "learn" else n


def train(
    params: Params,
    checkpoints: Sequence[int] = (),
    progress: Callable[[int], None] | None = None,
    chunk: int = 10_000,
) -> list[TrainingResult]:
    """Learn a Q-table over ``params.episodes`` episodes.

    Returns one result for each checkpoint (an episode count below ``params.episodes``, in
    increasing order) and one for the end. A checkpoint's result is exactly what training with
    that many episodes and the same seed gives. ``progress(n)`` is called with the number of
    episodes just run.
    """
    stops = sorted({int(c) for c in checkpoints if 0 < int(c) < params.episodes} | {params.episodes})
    n_states = q_rows(params)
    q = np.zeros((n_states, N_ACTIONS), dtype=np.float64)
    visits = np.zeros((n_states, N_ACTIONS), dtype=np.int64)
    reward_sum = np.zeros((n_states, N_ACTIONS), dtype=np.float64)
    safe_stats = np.zeros(2, dtype=np.float64)
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    g = _rng.seed_state(params.seed)
    policy = np.zeros(n_states, dtype=np.int64)
    physics = _physics(params)
    world = _task_world(params)
    task = TASKS.index(params.task)
    done = 0
    start = time.perf_counter()
    results = []
    for stop in stops:
        while done < stop:
            n = min(chunk, stop - done)
            run_episodes(q, visits, reward_sum, safe_stats, counters, g, n, policy, True, task, *physics,
                         params.gamma, params.alpha, params.epsilon, params.max_steps,
                         params.exit_update == "carry", *world)
            done += n
            if progress is not None:
                progress(n)
        results.append(TrainingResult(
            params=params.replace(episodes=stop), episodes=stop, q=q.copy(), visits=visits.copy(),
            reward_sum=reward_sum.copy(), safe_moves=int(safe_stats[0]),
            safe_reward_sum=float(safe_stats[1]), victories=int(counters[C_VICTORIES]),
            collisions=int(counters[C_COLLISIONS]), timeouts=int(counters[C_TIMEOUTS]),
            not_safe_moves=int(counters[C_NZ_MOVES]), seconds=time.perf_counter() - start,
        ))
    return results


@dataclass(frozen=True)
class PolicyScore:
    """Outcomes of a fixed policy over ``episodes`` training-task episodes."""

    episodes: int
    victories: int
    collisions: int
    timeouts: int

    @property
    def success_rate(self) -> float:
        return self.victories / self.episodes


def score_policy(policy: np.ndarray, params: Params, episodes: int, seed: int) -> PolicyScore:
    """Run a fixed not-safe policy (N action indices, one per state of the abstraction of
    ``params``) on the training task (one static obstacle with the defaults).

    This is the learner's own check of a policy; the agent's evaluation with many moving
    obstacles is :mod:`qlkb.experiments`.
    """
    n_states = q_rows(params)
    policy = np.asarray(policy, dtype=np.int64)
    if policy.shape != (n_states,) or policy.min() < 0 or policy.max() >= N_ACTIONS:
        raise ValueError(f"a policy is {n_states} action indices in 0..7")
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    dummy_q = np.zeros((n_states, N_ACTIONS))
    dummy_v = np.zeros((n_states, N_ACTIONS), dtype=np.int64)
    run_episodes(dummy_q, dummy_v, np.zeros((n_states, N_ACTIONS)), np.zeros(2), counters,
                 _rng.seed_state(seed), episodes, policy, False, TASKS.index(params.task), *_physics(params),
                 params.gamma, params.alpha, 0.0, params.max_steps, False, *_task_world(params))
    return PolicyScore(episodes, int(counters[C_VICTORIES]), int(counters[C_COLLISIONS]),
                       int(counters[C_TIMEOUTS]))

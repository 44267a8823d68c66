"""The lockstep batches' loop in compiled code: the agents' worlds in arrays, three calls a tick.

:mod:`qlkb.experiments.batch` runs the agent's episodes of a chunk side by side, one call into
Prolog per tick for all of them. Stepping each episode with its own Python objects
(:class:`~qlkb.experiments.batch.EpisodeRun`: sensing, :meth:`KBAgent.inputs`, the percept's and
situation's values, then :meth:`KBAgent.finish`, the body, the obstacles) costs about 25 µs an
agent-tick, as much as the cognitive tick itself. Here the batch's worlds are arrays, one slot an
episode in flight (robot, goal, obstacles' positions, velocities, radii and bouncing flags, the
agent's counters the percept needs), and a tick is:

1. :func:`sense_all`, one compiled call: every in-flight episode senses and writes the arrays
   that :func:`qlkb.instinctive.batchcall.build_batch` makes the batch's terms from, the very
   facts :meth:`KBAgent.inputs` gives (the percept, the situation, the geometry the shield sees,
   the escape percept where it is sent);
2. the one call into Prolog (``batch:tick_all/4``), its answers read into arrays
   (:func:`qlkb.instinctive.batchcall.array_reader`); :func:`classify` picks the few answers
   that need Python (events, a claim of success, an ending mode, a compound mode), which are
   handled as :meth:`EpisodeRun.apply` handles them;
3. :func:`apply_all`, one compiled call: every command is executed on the omnidirectional body,
   the obstacles step and bounce, the world tests contact and the goal, and what the records
   need (path length, least clearance) is kept.

The operations are the per-tick path's, in the same order, with the same functions where they
are compiled already (``_percept``, ``_escape_point``, ``step_bouncing``, ``_move``); where the
per-tick path uses Python's ``math.hypot`` (the distance to the goal, the world's goal test),
this code uses :func:`qlkb.reactive.sensing.py_hypot`, CPython's algorithm, bit for bit (numba's
``math.hypot`` is the C library's, which differs in the last bit now and then). So the records are
the per-tick reference's exactly (``tests/test_batch.py`` and ``tests/test_lockstep.py`` check
it). The loop runs the scenarios with one still goal, whose obstacles stand, bounce or follow
paths of waypoints (the evaluation's random grid, the hard suite), for agents with one KB for
every goal, whose KB and escape KB sense the paper's percept or that of another abstraction
(:func:`percept_spec`); :func:`compiled_ok`, :func:`agent_ok` and :func:`senses_alike` say which,
and :func:`qlkb.experiments.batch.run_lockstep` runs the others (several goals, a rolling ball)
with :class:`EpisodeRun`.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from qlkb._jit import njit
from qlkb.experiments.fast import _gap, step_bouncing_touch
from qlkb.learning.abstraction import ACTION_VECTORS, ACTIONS, REGION_NAMES, SAFE, STOP, ZONE_NAMES, abstract_state
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import _escape_point, _percept, py_hypot, side_feature, state_features
from qlkb.reactive.simulator import abandon_reason, advance_reached, claim_events
from qlkb.reactive.world import ObstacleField, Scenario, _move

if TYPE_CHECKING:
    from qlkb.cognitive.agent import KBAgent

# The atoms and functors the compiled code writes or compares, in the order of the handle array H.
_HANDLE_NAMES: tuple[tuple[str, int], ...] = (
    *((z, 0) for z in ZONE_NAMES), *((r, 0) for r in REGION_NAMES), *((a, 0) for a in ACTIONS),
    ("robot", 2), ("target", 2), ("obstacle", 2), ("zone", 0), ("quadrant", 0), ("direction", 0),
    ("moving", 0), ("static", 0), ("true", 0), ("false", 0), ("stop", 0), ("escape", 0), ("unreachable", 0),
    ("gave_up", 0),
)
H_ZONE, H_REGION, H_ACTION = 0, 4, 8
(H_F_ROBOT, H_F_TARGET, H_F_OBSTACLE, H_ZONE_ATOM, H_QUADRANT, H_DIRECTION, H_MOVING, H_STATIC, H_TRUE, H_FALSE,
 H_STOP, H_ESCAPE, H_UNREACHABLE, H_GAVE_UP) = range(16, 30)

# The constants array C of sense_all and apply_all.
(C_OBSTACLE_RADIUS, C_ROBOT_RADIUS, C_RAD_VZ, C_RAD_COL, C_RAD_NZ, C_STEP, C_DT) = range(7)
# The columns of a slot's reach (the shield's sensing reach, KBAgent.reset).
R_STATIC, R_MOVING, R_HORIZON, R_ANY = range(4)
# apply_all's verdicts for a row.
GO_ON, SUCCESS, COLLISION, TIMEOUT, ABANDONED = range(5)


def handles(pl: Any) -> np.ndarray:
    """The handles of :data:`_HANDLE_NAMES` in this process's Prolog (FastProlog ``pl``)."""
    return np.array([pl._functor(name, arity) if arity else pl.atom(name) for name, arity in _HANDLE_NAMES],
                    dtype=np.uint64)


@njit(cache=True)
def _put_percept(row: np.ndarray, H: np.ndarray, z: int, target_region: int, obstacle_region: int,
                 direction: int) -> None:
    """The paper's percept, [robot(zone, Z), target(quadrant, T), obstacle(quadrant, O),
    target(direction, D)] (Sensed.facts through TickInputs.terms), as 12 handles in ``row``."""
    row[0], row[1], row[2] = H[H_F_ROBOT], H[H_ZONE_ATOM], H[H_ZONE + z]
    row[3], row[4], row[5] = H[H_F_TARGET], H[H_QUADRANT], H[H_REGION + target_region - 1]
    row[6], row[7], row[8] = H[H_F_OBSTACLE], H[H_QUADRANT], H[H_REGION + obstacle_region - 1]
    row[9], row[10], row[11] = H[H_F_TARGET], H[H_DIRECTION], H[H_ACTION + direction]


# The columns of a percept spec's integers (spec_i) and floats (spec_f), see percept_spec.
S_KIND, S_SECTORS, S_RINGS, S_MOTION, S_SECOND, S_RADIX_S, S_RADIX_R, S_RADIX_M, S_RADIX_Q, S_SIDE, S_RADIX_D = range(11)
SF_OBSTACLE_RADIUS, SF_RAD_COL, SF_RAD_NZ, SF_THRESHOLD = range(4)


def percept_spec(pl: Any, params: Params | None, states: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """How :func:`sense_all` lays out a percept: the paper's (``params`` None: kind 0), or that
    of a KB of another abstraction (``params``, the KB's: kind 1): its abstraction's numbers, the
    KB's radii and motion threshold its state is sensed with (:func:`sensing.state_features`),
    and the handles of each state's facts (:meth:`Abstraction.facts`, row = state, up to
    ``states``) with their counts."""
    from qlkb.learning.abstraction import Abstraction

    ints = np.zeros(11, dtype=np.int64)
    floats = np.zeros(4)
    table = np.zeros((states + 1, 15), dtype=np.uint64)
    count = np.zeros(states + 1, dtype=np.int64)
    if params is not None:
        a = Abstraction.of(params)
        ints[:] = (1, a.sectors, a.rings, a.motion, a.second_obstacle, *(a.radices[i] for i in (0, 2, 3, 4)), a.side,
                   a.radices[5])
        floats[:] = (params.obstacle_radius, params.rad_col, params.rad_nz, params.motion_threshold)
        for state in range(1, a.n_states + 1):
            facts = a.facts(state)
            count[state] = len(facts)
            table[state, :3 * len(facts)] = [h for f, at, v in facts for h in (pl._functor(f, 2), pl.atom(at), pl.atom(v))]
    return floats, ints, table, count


def abstraction_states(params: Params | None) -> int:
    """The states of the abstraction of ``params`` (0 for the paper's, None)."""
    from qlkb.learning.abstraction import Abstraction

    return 0 if params is None else Abstraction.of(params).n_states


@njit(cache=True)
def _put_features(row, H, z, direction, rx, ry, gx, gy, P, R, V, f, k, table, count):
    """The percept of a KB of another abstraction (agent.percept_of): robot(zone, Z), the facts of
    the state sensed with the KB's radii and threshold (abstraction_facts), target(direction, D),
    as handles in ``row``; returns its count of facts."""
    g, o, r, m, q = state_features(rx, ry, gx, gy, P, R, V, f[SF_OBSTACLE_RADIUS], f[SF_RAD_COL], f[SF_RAD_NZ],
                                   k[S_SECTORS], k[S_RINGS], k[S_MOTION] != 0, k[S_SECOND] != 0, f[SF_THRESHOLD])
    d = side_feature(rx, ry, gx, gy, P, R, f[SF_OBSTACLE_RADIUS]) if k[S_SIDE] != 0 else 1  # abstraction_values
    state = abstract_state(g, o, r, m, q, k[S_RADIX_S], k[S_RADIX_R], k[S_RADIX_M], k[S_RADIX_Q], d, k[S_RADIX_D])
    row[0], row[1], row[2] = H[H_F_ROBOT], H[H_ZONE_ATOM], H[H_ZONE + z]
    n = count[state]
    for j in range(3 * n):
        row[3 + j] = table[state, j]
    b = 3 + 3 * n
    row[b], row[b + 1], row[b + 2] = H[H_F_TARGET], H[H_DIRECTION], H[H_ACTION + direction]
    return n + 2


@njit(cache=True)
def sense_all(rows, robot, goal, pos, vel, radius, moving, nobs, field, tick, best, escape_mode, has_escape, reach,
              agent_h, H, C, deliberate, spec_f, spec_i, spec_h, spec_n, d_rg, agents, percepts, counts, ints, atoms,
              where, has_where, offsets, near, escapes, escape_counts):
    """Sense for every slot of ``rows`` (in order) and lay out its percept and situation as
    :meth:`BatchBuilder.fill` does for :meth:`KBAgent.inputs`' values: row i of the outputs is
    slot ``rows[i]``'s. Also keeps the slot's distance to its goal (``d_rg``) and its best one so
    far (``best``, for the situation's progress), as the agent does. Returns the sensed obstacles
    written to ``near``. The percept (spec row 0) and the escape percept (row 1) are the paper's
    or those of a KB of another abstraction (:func:`percept_spec`)."""
    obstacle_radius, robot_radius = C[C_OBSTACLE_RADIUS], C[C_ROBOT_RADIUS]
    rad_vz, rad_col, rad_nz = C[C_RAD_VZ], C[C_RAD_COL], C[C_RAD_NZ]
    offsets[0] = 0
    for i in range(rows.shape[0]):
        s = rows[i]
        n = nobs[s]
        P, V, R, Mv = pos[s, :n], vel[s, :n], radius[s, :n], moving[s, :n]
        rx, ry = robot[s, 0], robot[s, 1]
        gx, gy = goal[s, 0], goal[s, 1]
        # sensing.sense: Python's hypot for the distance to the goal, then the compiled percept
        d = py_hypot(gx - rx, gy - ry)
        d_rg[s] = d
        z, target_region, obstacle_region, direction, d_ro, _, obstacle_direction, danger, is_moving, approaching = \
            _percept(d, rx, ry, gx, gy, P, R, V, Mv, obstacle_radius, rad_vz, rad_col, rad_nz)
        # KBAgent.inputs
        progress = d < best[s] - 1e-9
        if d < best[s]:  # min(best, d)
            best[s] = d
        agents[i] = agent_h[s]
        if spec_i[0, S_KIND]:
            counts[i] = _put_features(percepts[i], H, z, direction, rx, ry, gx, gy, P, R, V, spec_f[0], spec_i[0],
                                      spec_h[0], spec_n[0])
        else:
            _put_percept(percepts[i], H, z, target_region, obstacle_region, direction)
            counts[i] = 4
        ints[i, 0] = tick[s]
        ints[i, 1] = danger
        atoms[i, 0] = H[H_MOVING] if is_moving else H[H_STATIC]
        atoms[i, 1] = H[H_TRUE] if approaching else H[H_FALSE]
        atoms[i, 2] = H[H_TRUE] if progress else H[H_FALSE]
        atoms[i, 3] = H[H_ACTION + obstacle_direction]
        count = 0
        has_where[i] = deliberate
        if deliberate:
            where[i, 0], where[i, 1], where[i, 2], where[i, 3] = rx, ry, gx, gy
            if n and d_ro - obstacle_radius - robot_radius <= reach[s, R_ANY]:
                # sensing.near_obstacles, written straight into the batch's rows
                k = offsets[i]
                for j in range(n):
                    gap = np.hypot(P[j, 0] - rx, P[j, 1] - ry) - R[j] - robot_radius
                    speed = np.hypot(V[j, 0], V[j, 1])
                    within = reach[s, R_MOVING] + reach[s, R_HORIZON] * speed if speed > 0 else reach[s, R_STATIC]
                    if gap <= within:
                        near[k + count, 0], near[k + count, 1], near[k + count, 2] = P[j, 0], P[j, 1], R[j]
                        near[k + count, 3], near[k + count, 4] = V[j, 0], V[j, 1]
                        count += 1
        offsets[i + 1] = offsets[i] + count
        escape_counts[i] = 0
        if has_escape[s] and n and (z != SAFE or escape_mode[s]):
            ex, ey = _escape_point(rx, ry, P, R, V, robot_radius, field[s, 0], field[s, 1], 1.0, 1.0, 1.0)
            de = py_hypot(ex - rx, ey - ry)
            ze, te, oe, de_dir, _, _, _, _, _, _ = _percept(de, rx, ry, ex, ey, P, R, V, Mv, obstacle_radius, rad_vz,
                                                            rad_col, rad_nz)
            if spec_i[1, S_KIND]:
                escape_counts[i] = _put_features(escapes[i], H, ze, de_dir, rx, ry, ex, ey, P, R, V, spec_f[1],
                                                 spec_i[1], spec_h[1], spec_n[1])
            else:
                _put_percept(escapes[i], H, ze, te, oe, de_dir)
                escape_counts[i] = 4
    return offsets[rows.shape[0]]


@njit(cache=True)
def classify(rows, atoms, simple, H, action, escape_mode):
    """For each answer (row i of ``atoms``: the handles of Action, Advance, KB, Rule, Mode) of a
    simple command (``simple[i]``) that carries on with a compass move or ``stop``, no claim of
    success and no ending mode: its action index into ``action[i]`` and whether its mode is
    ``escape`` into ``escape_mode`` of slot ``rows[i]`` (what KBAgent.finish keeps). Returns the
    indices of the others, which Python handles."""
    n = rows.shape[0]
    picked = np.empty(n, dtype=np.int64)
    m = 0
    for i in range(n):
        a = -2
        if simple[i] and atoms[i, 1] != H[H_TRUE] and atoms[i, 4] != H[H_UNREACHABLE] \
                and atoms[i, 4] != H[H_GAVE_UP]:
            if atoms[i, 0] == H[H_STOP]:
                a = STOP
            else:
                for k in range(8):
                    if atoms[i, 0] == H[H_ACTION + k]:
                        a = k
                        break
        if a == -2:
            picked[m] = i
            m += 1
        else:
            action[i] = a
            escape_mode[rows[i]] = atoms[i, 4] == H[H_ESCAPE]
    return picked[:m]


@njit(cache=True)
def apply_all(rows, action, skip, robot, goal, pos, vel, radius, bouncing, contact, nobs, field, tick, path, gap,
              waypoints, path_len, speed, next_wp, parked, has_paths, C, max_ticks, status):
    """Execute every row's ``action`` (but those in ``skip``, which ended this tick) for slot
    ``rows[i]``, as EpisodeRun.apply does: the omnidirectional body's move, the obstacles' step
    (along their paths, :func:`step_paths`, then the bouncing ones) and the contact test
    (fast.step_bouncing_touch), the tick, the world's goal test (Python's hypot);
    with the path length and the least surface gap the record computes from the trajectories.
    ``status[i]``: GO_ON, SUCCESS, COLLISION, TIMEOUT (the episode's time is up), or ABANDONED."""
    robot_radius, step, dt, rad_vz = C[C_ROBOT_RADIUS], C[C_STEP], C[C_DT], C[C_RAD_VZ]
    for i in range(rows.shape[0]):
        if skip[i]:
            status[i] = ABANDONED
            continue
        s = rows[i]
        a = action[i]
        rx, ry = robot[s, 0], robot[s, 1]
        length, width = field[s, 0], field[s, 1]
        nx, ny = rx, ry
        if a != STOP:
            nx, ny = _move(rx, ry, ACTION_VECTORS[a, 0], ACTION_VECTORS[a, 1], step, robot_radius, length, width)
        path[s] += np.hypot(nx - rx, ny - ry)
        robot[s, 0], robot[s, 1] = nx, ny
        n = nobs[s]
        touch = False
        if n:
            if has_paths[s]:
                step_paths(pos[s], vel[s], waypoints[s], path_len[s], speed[s], next_wp[s], parked[s], n, dt)
            touch = step_bouncing_touch(pos[s, :n], vel[s, :n], radius[s, :n], bouncing[s, :n], length, width, dt, nx,
                                        ny, contact[s, :n])
            gap[s] = _gap(pos[s], radius[s], n, nx, ny, robot_radius, gap[s])
        tick[s] += 1
        if touch:
            status[i] = COLLISION
        elif py_hypot(goal[s, 0] - nx, goal[s, 1] - ny) <= rad_vz:
            status[i] = SUCCESS
        elif tick[s] >= max_ticks:
            status[i] = TIMEOUT
        else:
            status[i] = GO_ON


@njit(cache=True)
def step_paths(pos, vel, waypoints, path_len, speed, next_wp, parked, n, dt):
    """The obstacles on closed paths of waypoints (``path_len[j]`` > 0) of ObstacleField.step, in
    place, the same operations in the same order: each goes ``speed[j] * dt`` along its path
    towards waypoint ``next_wp[j]`` (one that is a single point, repeated, parks on it: ``parked``),
    and its velocity is then towards its next waypoint (``ObstacleField._towards``); the
    distances are Python's hypot, as there."""
    for j in range(n):
        m = path_len[j]
        if m == 0:
            continue
        if parked[j] and pos[j, 0] == waypoints[j, 0, 0] and pos[j, 1] == waypoints[j, 0, 1]:
            continue  # parked on it
        remaining = speed[j] * dt
        while remaining > 1e-12:
            w = next_wp[j]
            dx = waypoints[j, w, 0] - pos[j, 0]
            dy = waypoints[j, w, 1] - pos[j, 1]
            dist = py_hypot(dx, dy)
            if dist <= remaining:
                pos[j, 0] = waypoints[j, w, 0]
                pos[j, 1] = waypoints[j, w, 1]
                remaining -= dist
                next_wp[j] = (w + 1) % m
                if parked[j] and dist == 0:
                    break
            else:
                pos[j, 0] += dx / dist * remaining
                pos[j, 1] += dy / dist * remaining
                remaining = 0.0
        w = next_wp[j]
        dx = waypoints[j, w, 0] - pos[j, 0]
        dy = waypoints[j, w, 1] - pos[j, 1]
        norm = py_hypot(dx, dy)
        if norm == 0:
            vel[j, 0], vel[j, 1] = 0.0, 0.0
        else:
            vel[j, 0], vel[j, 1] = dx / norm * speed[j], dy / norm * speed[j]


class Finished(NamedTuple):
    """An episode the compiled loop ran, as its record needs it (what EpisodeRun gives)."""

    scenario: Scenario
    agent: KBAgent
    outcome: str
    tick: int
    events: list[tuple[int, str, str]]
    reason: str
    path: float
    gap: float


def agent_ok(agent: KBAgent) -> bool:
    """Whether the compiled loop can run ``agent``: it has one KB for every goal (its KB and
    escape KB may sense the paper's percept or that of another abstraction)."""
    return not agent.goal_kbs


def senses_alike(agents: Sequence[KBAgent]) -> bool:
    """Whether the agents' KBs and escape KBs all sense their percepts alike (one compiled batch
    lays them out with one :func:`percept_spec` each)."""
    return len({(repr(a._percept_params), repr(a._escape_params)) for a in agents}) <= 1


def compiled_ok(scenario: Scenario) -> bool:
    """Whether the compiled loop can run ``scenario``: one goal, which stands still (its obstacles
    may stand, bounce or follow paths of waypoints)."""
    return len(scenario.goals) == 1 and not (scenario.goals[0].vx or scenario.goals[0].vy)


class _Slots:
    """The arrays of a batch's episodes in flight, one slot an episode, and the output buffers."""

    def __init__(self, width: int, obstacles: int, waypoints: int):
        w, m, k = width, max(obstacles, 1), max(waypoints, 1)
        self.robot = np.zeros((w, 2))
        self.goal = np.zeros((w, 2))
        self.pos = np.zeros((w, m, 2))
        self.vel = np.zeros((w, m, 2))
        self.radius = np.zeros((w, m))
        self.moving = np.zeros((w, m), dtype=np.bool_)
        self.bouncing = np.zeros((w, m), dtype=np.bool_)
        self.waypoints = np.zeros((w, m, k, 2))
        self.path_len = np.zeros((w, m), dtype=np.int64)
        self.speed = np.zeros((w, m))
        self.next_wp = np.zeros((w, m), dtype=np.int64)
        self.parked = np.zeros((w, m), dtype=np.bool_)
        self.has_paths = np.zeros(w, dtype=np.bool_)
        self.contact = np.zeros((w, m))
        self.nobs = np.zeros(w, dtype=np.int64)
        self.field = np.zeros((w, 2))
        self.tick = np.zeros(w, dtype=np.int64)
        self.best = np.zeros(w)
        self.escape_mode = np.zeros(w, dtype=np.bool_)
        self.has_escape = np.zeros(w, dtype=np.bool_)
        self.reach = np.zeros((w, 4))
        self.agent_h = np.zeros(w, dtype=np.uint64)
        self.path = np.zeros(w)
        self.gap = np.zeros(w)
        self.d_rg = np.zeros(w)
        # the batch's rows (BatchBuilder.fill's arrays) and the answers' actions and verdicts
        self.agents = np.zeros(w, dtype=np.uint64)
        self.percepts = np.zeros((w, 21), dtype=np.uint64)
        self.counts = np.zeros(w, dtype=np.int64)
        self.ints = np.zeros((w, 2), dtype=np.int64)
        self.atoms = np.zeros((w, 4), dtype=np.uint64)
        self.where = np.zeros((w, 4))
        self.has_where = np.zeros(w, dtype=np.bool_)
        self.offsets = np.zeros(w + 1, dtype=np.int64)
        self.near = np.zeros((w * m, 5))
        self.escapes = np.zeros((w, 21), dtype=np.uint64)
        self.escape_counts = np.zeros(w, dtype=np.int64)
        self.action = np.zeros(w, dtype=np.int64)
        self.skip = np.zeros(w, dtype=np.bool_)
        self.status = np.zeros(w, dtype=np.int64)


def run_compiled(agents: Sequence[KBAgent], jobs: Sequence[tuple[int, Scenario]], params: Params, sim: SimParams,
                 done: Callable[[int, Finished], None], timing: dict[str, float] | None = None) -> int:
    """Run the scenarios of ``jobs`` ((index, scenario), each :func:`compiled_ok`) with the
    agents (each :func:`agent_ok`, all :func:`senses_alike`), ``len(agents)`` at once, in lockstep, as
    :func:`qlkb.experiments.batch.run_lockstep` does (the same arguments and timing keys); each
    ended episode is given to ``done`` as a :class:`Finished`. Returns the calls into Prolog."""
    from time import process_time

    from qlkb.experiments.batch import episode_start
    from qlkb.instinctive.batchcall import array_reader, build_batch, mission_starter, reader_buffers
    from qlkb.instinctive.engine import engine

    clock = process_time if timing is not None else None
    e = engine()
    F, pl = e.batch_handles()
    H = handles(pl)
    starter: Callable[[str, list[tuple[str, str]], dict], None] = mission_starter(e, params, sim)
    if timing is not None:
        starter = _timed(starter, timing, "mission")
    width = min(len(agents), len(jobs))
    if width < 1:
        return 0
    st = _Slots(width, max(len(s.obstacles) for _, s in jobs),
                max((len(o.waypoints) for _, s in jobs for o in s.obstacles), default=0))
    buffers = reader_buffers(width)
    C = np.array([params.obstacle_radius, params.robot_radius, params.rad_vz, params.rad_col, params.rad_nz,
                  params.step_length, params.dt])
    max_ticks = int(round(sim.max_time / params.dt))
    deliberate = bool(sim.deliberate)
    first = agents[0]
    states = max(abstraction_states(first._percept_params), abstraction_states(first._escape_params))
    specs = [percept_spec(pl, first._percept_params, states), percept_spec(pl, first._escape_params, states)]
    spec_f, spec_i, spec_h, spec_n = (np.ascontiguousarray(np.stack([a, b])) for a, b in zip(*specs))
    free_agents = deque(agents[:width])
    free_slots = list(range(width - 1, -1, -1))
    slot_agent: list[Any] = [None] * width
    slot_job: list[Any] = [None] * width
    slot_events: list[list[tuple[int, str, str]]] = [[] for _ in range(width)]
    slot_end: list[tuple[str, str]] = [("", "")] * width
    queue = deque(jobs)
    active: list[int] = []
    calls = 0
    while queue or active:
        t0 = clock() if clock else 0.0
        while queue and free_slots:
            index, scenario = queue.popleft()
            agent = free_agents.popleft()
            obstacles = ObstacleField(scenario)
            start = episode_start(scenario, agent, params, sim, starter, obstacles)
            if start is not None:  # it ended before its first tick
                free_agents.append(agent)
                done(index, Finished(scenario, agent, *start))
                continue
            s = free_slots.pop()
            _join(st, s, scenario, obstacles, agent, params, pl)
            slot_agent[s], slot_job[s], slot_events[s] = agent, (index, scenario), []
            active.append(s)
        if not active:
            continue
        t1 = clock() if clock else 0.0
        n = len(active)
        rows = np.array(active, dtype=np.int64)
        sense_all(rows, st.robot, st.goal, st.pos, st.vel, st.radius, st.moving, st.nobs, st.field, st.tick, st.best,
                  st.escape_mode, st.has_escape, st.reach, st.agent_h, H, C, deliberate, spec_f, spec_i, spec_h, spec_n,
                  st.d_rg, st.agents,
                  st.percepts, st.counts, st.ints, st.atoms, st.where, st.has_where, st.offsets, st.near,
                  st.escapes, st.escape_counts)
        t2 = clock() if clock else 0.0

        def put(t: int, n: int = n) -> None:
            build_batch(t, F, st.agents[:n], st.percepts[:n], st.counts[:n], st.ints[:n], st.atoms[:n], st.where[:n],
                        st.has_where[:n], st.offsets[:n + 1], st.near, st.escapes[:n], st.escape_counts[:n])

        def pick(atoms: np.ndarray, simple: np.ndarray, rows: np.ndarray = rows, n: int = n) -> np.ndarray:
            return classify(rows, atoms, simple, H, st.action[:n], st.escape_mode)

        read = array_reader(pl, n, pick, buffers)
        if timing is not None:
            put, read = _timed(put, timing, "build"), _timed(read, timing, "read")
        (_, picked, commands), inside = e.cognitive_tick_built(n, put, read, timed=timing is not None)
        t3 = clock() if clock else 0.0
        calls += 1
        skip = st.skip[:n]
        skip[:] = False
        for i, c in zip(picked.tolist(), commands):
            s = active[i]
            agent = slot_agent[s]
            cmd = agent.finish(c)  # as EpisodeRun.apply, from here on
            st.escape_mode[s] = cmd.mode == "escape"
            if c.advance:  # the agent's best distance starts again (KBAgent.finish, then inputs)
                st.best[s] = math.inf
                cmd = cmd._replace(events=cmd.events + claim_events(cmd, float(st.d_rg[s]), agent.name))
            if cmd.events:
                slot_events[s].extend((int(st.tick[s]), m, w) for m, w in cmd.events)
            if cmd.outcome:
                slot_end[s] = (cmd.outcome, abandon_reason(cmd))
                st.tick[s] += 1
                skip[i] = True
            else:
                st.action[i] = cmd.action
        apply_all(rows, st.action[:n], skip, st.robot, st.goal, st.pos, st.vel, st.radius, st.bouncing, st.contact,
                  st.nobs, st.field, st.tick, st.path, st.gap, st.waypoints, st.path_len, st.speed, st.next_wp,
                  st.parked, st.has_paths, C, max_ticks, st.status[:n])
        status = st.status[:n]
        if status.any():
            still = []
            for s, verdict in zip(active, status.tolist()):
                if verdict == GO_ON:
                    still.append(s)
                    continue
                index, scenario = slot_job[s]
                events = slot_events[s]
                tick = int(st.tick[s])
                outcome, reason = "", ""
                if verdict == SUCCESS:
                    outcome = "success"
                    robot, goal = st.robot[s].copy(), st.goal[s].copy()
                    if advance_reached(scenario, [goal], 0, robot, params, tick, events) != 1:  # its event
                        raise RuntimeError(f"{scenario.name}: the compiled goal test and the world's disagree")
                elif verdict == COLLISION:
                    outcome = "collision"
                elif verdict == TIMEOUT:
                    outcome = "timeout"
                else:
                    outcome, reason = slot_end[s]
                agent = slot_agent[s]
                slot_agent[s] = slot_job[s] = None
                free_slots.append(s)
                free_agents.append(agent)
                done(index, Finished(scenario, agent, outcome, tick, events, reason, float(st.path[s]),
                                     float(st.gap[s])))
            active = still
        if timing is not None:
            timing["prolog"] = timing.get("prolog", 0.0) + inside
            timing["agent_ticks"] = timing.get("agent_ticks", 0) + n
            if n == width:  # a call of the whole batch
                timing["prolog_full"] = timing.get("prolog_full", 0.0) + inside
                timing["agent_ticks_full"] = timing.get("agent_ticks_full", 0) + n
            t4 = clock()
            for key, seconds in (("start", t1 - t0), ("prepare", t2 - t1), ("call", t3 - t2), ("apply", t4 - t3)):
                timing[key] = timing.get(key, 0.0) + seconds
    return calls


def _timed(f: Callable[..., Any], timing: dict[str, float], key: str) -> Callable[..., Any]:
    """``f``, adding the CPU seconds of each call to ``timing[key]``."""
    from time import process_time

    def timed(*args: Any) -> Any:
        t0 = process_time()
        try:
            return f(*args)
        finally:
            timing[key] = timing.get(key, 0.0) + process_time() - t0

    return timed


def _join(st: _Slots, s: int, scenario: Scenario, obstacles: ObstacleField, agent: KBAgent, params: Params,
          pl: Any) -> None:
    """Put ``scenario``'s world (its obstacles at the start), its mission started
    (:func:`episode_start`), in slot ``s``."""
    n = len(obstacles.pos)
    st.robot[s] = scenario.robot
    st.goal[s] = (scenario.goals[0].x, scenario.goals[0].y)
    st.pos[s, :n] = obstacles.pos
    st.vel[s, :n] = obstacles.vel
    st.radius[s, :n] = obstacles.radius
    st.moving[s, :n] = obstacles.moving
    st.bouncing[s, :n] = obstacles.bouncing
    st.path_len[s], st.next_wp[s], st.parked[s] = 0, 0, False
    st.has_paths[s] = any(obstacles.paths)
    for j, way in enumerate(obstacles.paths):
        if way:
            st.waypoints[s, j, :len(way)] = way
            st.path_len[s, j] = len(way)
            st.speed[s, j] = obstacles.speeds[j]
            st.parked[s, j] = all(tuple(w) == tuple(way[0]) for w in way)
    st.contact[s, :n] = params.robot_radius + obstacles.radius
    st.nobs[s] = n
    st.field[s] = (scenario.field_length, scenario.field_width)
    st.tick[s] = 0
    st.best[s] = math.inf
    st.escape_mode[s] = False
    st.has_escape[s] = agent.escape_kb is not None
    if agent.deliberate:
        st.reach[s] = (agent._reach_static, agent._reach_moving, agent._horizon, agent._reach_any)
    st.agent_h[s] = pl.atom(agent.agent_id)
    st.path[s] = 0.0
    st.gap[s] = _gap(obstacles.pos, obstacles.radius, n, float(st.robot[s, 0]), float(st.robot[s, 1]),
                     params.robot_radius, math.inf)

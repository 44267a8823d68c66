"""IR-SIM as a body: the same KB controllers driving an omnidirectional robot in IR-SIM, headless.

IR-SIM (PyPI ``ir-sim``, import ``irsim``) is a 2-D robot simulator whose worlds are YAML files:
the world's size and time step, robots (kinematics, shape, start, goal) and obstacles (static, or
moving with IR-SIM's own behaviours such as ``dash`` and ``rvo``). This module runs one episode
in such a world with any qlkb controller (the KB agent, the instinctive controller, the
baselines), with the tick of :func:`qlkb.reactive.simulator.run_episode`:

1. read the robot's position and the obstacles' positions, radii and velocities from IR-SIM and
   sense (:func:`qlkb.reactive.sensing.sense`) for the current goal;
2. the controller decides (:class:`qlkb.reactive.simulator.View` → ``Command``);
3. command IR-SIM's robot: a compass move is the world-frame velocity ``speed`` along the move
   (shortened so that the robot stops at the field's walls, as the built-in simulator clips
   it), STOP is zero velocity; IR-SIM steps its world by its own ``step_time``, which must
   equal the KB's ``dt``;
4. the episode ends as a collision when IR-SIM flags the robot as collided (its own geometric
   check); qlkb's circle check is recorded beside it for comparison.

Success, timeout and the returned :class:`Episode` are as in ``run_episode``, with ``body="irsim"``.

Coordinates are the field's: IR-SIM's world ``offset`` is subtracted, so (0, 0) is the field's
south-west corner as everywhere in qlkb. Nothing is drawn or saved: IR-SIM runs with plotting
disabled, its log goes to the episode (``IrsimEpisode.log``), not to the terminal.
"""

from __future__ import annotations

import contextlib
import io
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from qlkb.learning.abstraction import ACTION_VECTORS
from qlkb.params import Params, SimParams
from qlkb.reactive.bodies import STOP
from qlkb.reactive.sensing import sense
from qlkb.reactive.simulator import Controller, Episode, Recorder, View, abandon_reason, advance_reached, claim_events
from qlkb.reactive.world import Goal, Obstacle, Scenario

BODY = "irsim"


@dataclass(frozen=True)
class ObstacleView:
    """The obstacles at one tick, with the attributes controllers read from ``ObstacleField``.

    pos (n, 2) and vel (n, 2) in the field's frame (vel: world-frame velocity of IR-SIM's last
    step), radius (n,), moving (n,): the obstacle has kinematics and a behaviour.
    """

    pos: np.ndarray
    radius: np.ndarray
    vel: np.ndarray
    moving: np.ndarray


@dataclass
class IrsimEpisode(Episode):
    """An :class:`Episode` run in IR-SIM, with what IR-SIM itself reported beside qlkb's checks.

    world_scenario: the world as a qlkb :class:`Scenario` (field, start, goals, obstacles at
    their start; moving obstacles as waypoint paths at their top speed), for the figures.
    irsim_collision_tick: first tick after which IR-SIM flagged the robot as collided (-1: never);
    circle_contact_tick: first tick after which qlkb's circle check found contact (-1: never);
    min_gap: smallest surface-to-surface gap between the robot and an obstacle seen (m);
    irsim_arrived: IR-SIM's own arrival flag at the end (its goal, its ``goal_threshold``);
    log: IR-SIM's log lines.
    """

    world: str = ""
    world_scenario: Scenario | None = None
    irsim_collision_tick: int = -1
    circle_contact_tick: int = -1
    min_gap: float = math.inf
    irsim_arrived: bool = False
    log: list[str] = field(default_factory=list)

    def summary(self) -> dict:
        out = super().summary()
        out["irsim"] = {
            "world": self.world, "collision_tick": self.irsim_collision_tick,
            "circle_contact_tick": self.circle_contact_tick,
            "min_gap": round(self.min_gap, 4) if math.isfinite(self.min_gap) else None,
            "arrived": self.irsim_arrived,
        }
        return out


def _import_irsim() -> Any:
    """``import irsim`` without its side effects on the terminal and on matplotlib.

    On import IR-SIM tries the interactive backends TkAgg and Qt5Agg, printing each failure to
    stdout; the process's backend is put back afterwards and the messages are dropped.
    """
    if "irsim" in sys.modules:
        return sys.modules["irsim"]
    import matplotlib

    backend = matplotlib.get_backend()
    with contextlib.redirect_stdout(io.StringIO()):
        import irsim
    if matplotlib.get_backend() != backend:
        matplotlib.use(backend)
    return irsim


def _check_file(path: Path) -> dict:
    """The world file as a mapping, if it exists and is YAML (IR-SIM itself would fall back to a
    default world for a missing file)."""
    import yaml

    if not path.is_file():
        raise ValueError(f"{path}: no such IR-SIM world file")
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as err:
        raise ValueError(f"{path}: not a YAML world file ({err})") from None
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: not a YAML world file (expected a mapping with world, robot, "
                         f"obstacle, not {type(doc).__name__})")
    return doc.get("irsim", doc) if isinstance(doc.get("irsim"), dict) else doc


def _has_goal(doc: dict) -> bool:
    """The first robot of the world file has a goal (IR-SIM gives it [1, 9] otherwise)."""
    robots = doc.get("robot")
    first = robots[0] if isinstance(robots, list) and robots else robots
    return isinstance(first, dict) and first.get("goal") is not None


class _World:
    """An IR-SIM environment seen through qlkb's eyes: the first robot is ours, the rest obstacles."""

    def __init__(self, path: Path, params: Params, goal: tuple[float, float] | None):
        doc = _check_file(path)
        irsim = _import_irsim()
        self.path, self.params = path, params
        self._log = io.StringIO()
        with contextlib.redirect_stdout(self._log):  # IR-SIM's log sink keeps this stream
            try:
                self.env = irsim.make(str(path), display=False, disable_all_plot=True, save_ani=False,
                                      log_level="WARNING", step_mode="internal")
            except Exception as err:  # IR-SIM raises KeyError, ValueError, TypeError... on bad configs
                raise ValueError(f"{path}: IR-SIM cannot build this world ({type(err).__name__}: {err})") from None
        try:
            self._check(goal, given_goal=_has_goal(doc))
        except ValueError:
            self.close()
            raise

    def _check(self, goal: tuple[float, float] | None, given_goal: bool) -> None:
        env, path = self.env, self.path
        if not env.robot_list:
            raise ValueError(f"{path}: the world has no robot")
        self.robot = env.robot_list[0]
        if self.robot.kinematics != "omni":
            raise ValueError(f"{path}: the robot {self.robot.name} is not omnidirectional (kinematics "
                             f"{self.robot.kinematics!r}); the compass behaviours need kinematics: {{name: omni}}")
        self.others = [o for o in env.objects if o is not self.robot]
        for obj in [self.robot, *self.others]:
            if obj.shape != "circle":
                what = "a grid map (obstacle_map)" if obj.shape == "map" else f"shape {obj.shape!r}"
                raise ValueError(f"{path}: {obj.name} has {what}; qlkb senses circles only")
        if abs(env.step_time - self.params.dt) > 1e-9:
            raise ValueError(f"{path}: the world's step_time ({env.step_time:g} s) is not the KB's time step "
                             f"dt ({self.params.dt:g} s); set world: step_time: {self.params.dt:g}")
        if env.world_param.collision_mode == "contact":
            raise ValueError(f"{path}: collision_mode 'contact' pushes bodies apart instead of reporting a "
                             "collision; use 'stop' or 'unobstructed_obstacles'")
        world = env._world
        self.origin = np.array(world.offset[:2], dtype=np.float64)
        self.length, self.width = float(world.width), float(world.height)
        if goal is not None:
            self.robot.set_goal([goal[0] + self.origin[0], goal[1] + self.origin[1], 0.0])
        if goal is None and not given_goal:
            raise ValueError(f"{path}: the robot has no goal; give it one in the world file or as goal=")
        raw = list(self.robot._goal or [])  # the robot's goals, in order (IR-SIM pops them on arrival)
        self.goals = [np.asarray(g, dtype=np.float64).reshape(-1)[:2] - self.origin for g in raw]
        for g in self.goals:
            if not (0 <= g[0] <= self.length and 0 <= g[1] <= self.width):
                raise ValueError(f"{path}: the goal ({g[0]:g}, {g[1]:g}) is outside the "
                                 f"{self.length:g} x {self.width:g} m field")
        # IR-SIM's radius is the minimum bounding radius of its 64-gon (0.09000000000000001 for 0.09)
        self.robot_radius = round(float(self.robot.radius), 9)
        self.radius = np.array([round(float(o.radius), 9) for o in self.others], dtype=np.float64).reshape(-1)
        self.moving = np.array([not o.static and bool(o.beh_config) for o in self.others], dtype=bool)

    def scenario(self) -> Scenario:
        """The world at its start as a qlkb scenario."""
        goals = tuple(Goal(float(g[0]), float(g[1]), kind="ball" if k == 0 else "point",
                           name="ball" if k == 0 else f"point_{k}") for k, g in enumerate(self.goals))
        obstacles = []
        for o, r, moving, (x, y) in zip(self.others, self.radius, self.moving, self.obstacles().pos):
            if moving and o.goal is not None:
                path = [tuple(np.asarray(g, dtype=float).reshape(-1)[:2] - self.origin) for g in o._goal]
                if len(path) == 1 and o.loop:  # IR-SIM's loop with one goal: back and forth
                    path.append((float(x), float(y)))
                speed = float(np.min(np.abs(o.vel_max[:2])))
                obstacles.append(Obstacle(float(x), float(y), float(r),
                                          waypoints=tuple((float(a), float(b)) for a, b in path), speed=speed))
            else:
                obstacles.append(Obstacle(float(x), float(y), float(r)))
        return Scenario(self.length, self.width, tuple(float(v) for v in self.robot_position()), goals,
                        tuple(obstacles), name=self.path.stem, extra={"world": str(self.path)})

    def robot_position(self) -> np.ndarray:
        return self.robot.state[:2, 0].astype(np.float64) - self.origin

    def obstacles(self) -> ObstacleView:
        n = len(self.others)
        pos = np.array([o.state[:2, 0] for o in self.others], dtype=np.float64).reshape(n, 2) - self.origin
        vel = np.array([o.velocity_xy[:2, 0] for o in self.others], dtype=np.float64).reshape(n, 2)
        return ObstacleView(pos, self.radius, vel, self.moving)

    def step(self, action: int) -> None:
        """Command the robot for one step: ``speed`` along the compass move (stopping at the walls),
        or zero for STOP, as a body-frame [forward, lateral] velocity; then step IR-SIM."""
        velocity = np.zeros(2)
        if action != STOP:
            robot, r, dt = self.robot_position(), self.params.robot_radius, self.params.dt
            target = robot + self.params.step_length * ACTION_VECTORS[action]
            target = np.minimum(np.maximum(target, (r, r)), (self.length - r, self.width - r))
            velocity = (target - robot) / dt
        theta = float(self.robot.state[2, 0])
        c, s = math.cos(theta), math.sin(theta)
        body = np.array([[c * velocity[0] + s * velocity[1]], [-s * velocity[0] + c * velocity[1]]])
        self.env.step(body)

    def collided_with(self) -> list[int]:
        """Indices (into the obstacles) of what IR-SIM says the robot collided with."""
        return [i for i, o in enumerate(self.others) if any(o is c for c in self.robot.collision_obj)]

    def log_lines(self) -> list[str]:
        return [line for line in self._log.getvalue().splitlines() if line]

    def close(self) -> None:
        with contextlib.redirect_stdout(self._log):
            self.env.end(ending_time=0.0)


def world_scenario(world: str | Path, params: Params, goal: tuple[float, float] | None = None) -> Scenario:
    """The IR-SIM world file ``world`` at its start as a qlkb :class:`Scenario`."""
    w = _World(Path(world), params, goal)
    try:
        return w.scenario()
    finally:
        w.close()


def run_irsim_episode(world: str | Path, controller: Controller, params: Params, sim: SimParams,
                      goal: tuple[float, float] | None = None, max_time: float | None = None) -> IrsimEpisode:
    """Run ``controller`` on the omnidirectional robot of the IR-SIM world file ``world``, headless,
    until success (the robot within ``rad_vz`` of its last goal, the world's test), collision (IR-SIM's check) or
    timeout (``max_time``, default ``sim.max_time``).

    The goals are the robot's goals in the world file, or ``goal`` (field coordinates) instead.
    Raises ValueError, naming the file, for a world that is missing, not YAML, that IR-SIM
    cannot build, without a robot or with a robot that is not omnidirectional, with shapes
    other than circles, or whose step_time is not ``params.dt``.
    """
    max_time = sim.max_time if max_time is None else max_time
    if not max_time > 0:
        raise ValueError(f"max_time must be > 0, not {max_time}")
    w = _World(Path(world), params, goal)
    try:
        scenario = w.scenario()
        controller.reset(scenario, params, sim)
        goals = w.goals
        robot, obstacles = w.robot_position(), w.obstacles()
        contact = w.robot_radius + obstacles.radius
        max_ticks = int(round(max_time / params.dt))
        record = Recorder(robot, goals[0], obstacles.pos)
        goal_index, tick, reason = 0, 0, ""
        outcome, contact_with, irsim_tick, circle_tick, min_gap = "timeout", -1, -1, -1, math.inf
        goal_index = advance_reached(scenario, goals, 0, robot, params, tick, record.events)
        while goal_index < len(goals) and tick < max_ticks:
            sensed = sense(robot, goals[goal_index], obstacles.pos, obstacles.radius, obstacles.vel,
                           obstacles.moving, params)
            cmd = controller.act(View(tick, sensed, robot, goals[goal_index], goal_index, obstacles))
            claims = claim_events(cmd, sensed.d_rg, controller.name)
            if claims:
                cmd = cmd._replace(events=cmd.events + claims)
            record.decision(tick, sensed, cmd, goal_index)
            if cmd.outcome:
                outcome, reason = cmd.outcome, abandon_reason(cmd)
                tick += 1
                record.positions(robot, goals[goal_index], obstacles.pos)
                break
            if cmd.velocity is not None:
                raise ValueError(f"the IR-SIM body runs compass moves only, not the continuous velocity of "
                                 f"controller {controller.name}")
            w.step(cmd.action)
            robot, obstacles = w.robot_position(), w.obstacles()
            tick += 1
            goal_index = advance_reached(scenario, goals, goal_index, robot, params, tick, record.events)
            record.positions(robot, goals[min(goal_index, len(goals) - 1)], obstacles.pos)
            if len(contact):
                gaps = np.hypot(*(obstacles.pos - robot).T) - contact
                min_gap = min(min_gap, float(gaps.min()))
                if circle_tick < 0 and (gaps < 0).any():
                    circle_tick = tick
            if w.robot.collision:
                hit = w.collided_with()
                outcome, irsim_tick = "collision", tick
                contact_with = hit[0] if hit else (int(np.argmin(gaps)) if len(contact) else -1)
                break
        if outcome == "timeout" and goal_index == len(goals):
            outcome = "success"
        arrived = bool(w.robot.arrive)
    finally:
        w.close()
    return IrsimEpisode(
        outcome=outcome, ticks=tick, time=tick * params.dt, goals_reached=goal_index,
        **record.fields(), contact_obstacle=contact_with, controller=controller.name,
        scenario=scenario.name, body=BODY, world=str(world), world_scenario=scenario,
        irsim_collision_tick=irsim_tick, circle_contact_tick=circle_tick, min_gap=min_gap,
        irsim_arrived=arrived, log=w.log_lines(), reason=reason,
    )

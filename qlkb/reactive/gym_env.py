"""The reactive simulator as a Gymnasium environment, so that other learners can be tried on it.

:class:`NavigationEnv` is the world of :mod:`qlkb.reactive.simulator` (the F180 field, the robot's
compass moves clipped at the walls, static or bouncing obstacles, contact as a collision) seen
through the abstraction of section 2: the agent observes the state of eq. 1, acts with the eight
compass moves of section 3.1 and is rewarded by eq. 3. With ``safe_autopilot`` (the default) it
plays the paper's learning process of section 3.4: the robot walks to the goal by itself in the
safe zone and the agent is asked only in the not-safe zone.

Importing this module registers the environment as ``qlkb/Navigation-v0`` (:func:`register_envs`);
``gymnasium.make("qlkb.reactive.gym_env:qlkb/Navigation-v0")`` imports it on the way.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from qlkb.learning.abstraction import (
    ACTIONS,
    COLLISION,
    N_ACTIONS,
    REGION_NAMES,
    SAFE,
    VICTORY,
    ZONE_NAMES,
    Abstraction,
)
from qlkb.learning.reward import reward
from qlkb.params import Params, SimParams
from qlkb.reactive.sensing import Sensed, abstraction_values, sense
from qlkb.reactive.world import ObstacleField, Scenario, move_robot, random_scenario

#: The id under which :func:`register_envs` registers :class:`NavigationEnv`.
ENV_ID = "qlkb/Navigation-v0"

#: Outcomes reported in ``info["outcome"]``.
RUNNING, SUCCESS, COLLIDED, TIMEOUT = "running", "success", "collision", "timeout"


def has_display() -> bool:
    """Whether a window can be opened: an X11 or Wayland display is set, or the system is macOS or
    Windows (which always have one)."""
    import os
    import sys

    return sys.platform in ("darwin", "win32") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class NavigationEnv(gymnasium.Env[int, int]):
    """Reach the ball on the F180 field without colliding, seeing only the 16 states of eq. 1.

    ## Description
    The reactive world of qlkb (``qlkb.reactive``): a round omnidirectional robot, the ball and
    ``n_obstacles`` round obstacles on the 6.05 m × 4.05 m field, of which the first ``n_dynamic``
    move at a constant velocity and bounce off the walls. Each tick of ``params.dt`` seconds the
    robot makes one compass move of ``params.speed · params.dt`` metres (clipped at the walls, with
    the robot's radius), then every obstacle moves. The agent sees only the abstraction of the
    paper's section 2: the quadrant of the goal and the quadrant of the closest obstacle.

    With ``safe_autopilot=True`` (the default) the environment plays the learning process of the
    paper's section 3.4: in the safe zone the robot walks towards the goal by itself (the compass
    move closest to the goal's direction, the KB's rule 17) and the agent is asked only in the
    not-safe zone. One ``step(action)`` executes ``action``, then keeps executing these autopilot
    moves while the robot is in the safe zone, until it is in the not-safe zone again or the
    episode ends. With ``safe_autopilot=False`` every tick is an agent step and the agent also
    decides in the safe zone.

    ## Action Space
    ``Discrete(8)``: the compass moves of section 3.1, in the order of
    ``qlkb.learning.abstraction.ACTIONS``, north first, clockwise:

    - 0: north
    - 1: northeast
    - 2: east
    - 3: southeast
    - 4: south
    - 5: southwest
    - 6: west
    - 7: northwest

    ## Observation Space
    ``Discrete(16)``: the state S = (R_g, R_o) of eq. 1 minus one, returned as an ``int``:
    ``4 · (R_g − 1) + (R_o − 1)``, with R_g the quadrant of the goal and R_o the quadrant of the
    closest obstacle around the robot (R1 north-east, R2 north-west, R3 south-west, R4 south-east;
    ``docs/method.md`` gives the boundary rule). Observation 0 is (R1, R1), 15 is (R4, R4).
    With autopilot on, every observation of a running episode is a not-safe-zone state.
    With ``params`` of another abstraction (``sectors``, ``rings``, ``motion``,
    ``second_obstacle``; docs/method.md "Other abstractions") it is ``Discrete(N)``, the state
    1..N of that abstraction minus one, sensed as a KB of it senses it
    (:func:`qlkb.reactive.sensing.state_features`).

    ## Starting State
    A random scenario from ``qlkb.reactive.world.random_scenario`` with the env's
    ``n_obstacles`` and ``n_dynamic``, whose seed is drawn from ``self.np_random`` (so
    ``reset(seed=...)`` fixes it): robot, ball and obstacles uniformly on the field with a gap of
    at least ``sim.clearance`` between them, hence a start in the safe zone. With autopilot on,
    ``reset`` then walks the robot towards the goal until its first not-safe state; those moves
    take simulated time and count in ``info["autopilot_moves"]``.

    If the episode would end before the agent's first decision (the autopilot reaches the goal
    without passing an obstacle, which is the common case with one obstacle, or the start is
    already in the victory or collision zone, possible only with a zero clearance), the scenario
    is discarded and another seed is drawn from ``self.np_random``, at most ``MAX_REDRAWS`` times
    in all; after that ``reset`` raises ``RuntimeError`` (only a world whose obstacles can never
    come near the robot's way does that). ``info["redraws"]`` counts the discarded scenarios.

    ``reset(options={"scenario": scenario})`` runs a given ``Scenario`` instead (its first goal
    is the ball); with autopilot on it raises ``ValueError`` if that scenario's episode ends
    before the agent's first decision.

    ## Rewards
    Eq. 3 (``qlkb.learning.reward.reward``) of every move, computed from the zones (eq. 2) and
    the robot–goal and robot–closest-obstacle distances before and after the move; the reward of
    a step is the undiscounted sum over the agent's move and the autopilot moves that follow it.
    The values of single moves are in ``info["move_rewards"]``. Physical contact counts as the
    collision zone (−4) even when the robot is also in the victory zone.

    ## Episode End
    The episode terminates when the robot is in the victory zone (d_rg ≤ rad_vz: ``success``), in
    the collision zone (d_ro ≤ rad_col, a safety band outside contact: ``collision``) or touches
    an obstacle (``collision``, ``info["contact"]`` true). It is truncated (``timeout``) after
    ``round(sim.max_time / params.dt)`` ticks (900 by default), counting autopilot moves, also
    those made in ``reset``. The time limit is the environment's own, in simulated time; a
    ``max_episode_steps`` passed to ``gymnasium.make`` adds a ``TimeLimit`` on agent steps.

    ## Information
    ``info`` has ``zone`` (``"safe"``, ``"not_safe"``, ``"victory"`` or ``"collision"``),
    ``d_rg`` and ``d_ro`` (m, centre to centre; ``d_ro`` is ``inf`` without obstacles),
    ``goal_direction`` (the compass move towards the goal, an action), ``tick`` (ticks since the
    start), ``autopilot_moves`` (taken in this step, or in ``reset``), ``move_rewards`` (eq. 3 of
    each move of the step; empty after ``reset``), ``outcome`` (``running``, ``success``,
    ``collision`` or ``timeout``) and ``contact``; after ``reset`` also ``scenario_seed`` (``None``
    for a given scenario) and ``redraws``.

    ## Arguments
    ```python
    import gymnasium
    import qlkb.reactive.gym_env  # registers qlkb/Navigation-v0

    env = gymnasium.make("qlkb/Navigation-v0", n_obstacles=5, n_dynamic=2, safe_autopilot=True)
    ```

    - ``n_obstacles``: obstacles on the field (default 1, the paper's training task); at least 1
      with autopilot on (without obstacles the autopilot always reaches the goal).
    - ``n_dynamic``: how many of them move (default 0), at most ``n_obstacles``.
    - ``params``: the robot, field and zone radii (``qlkb.params.Params``, default its defaults).
    - ``sim``: the simulated world (``qlkb.params.SimParams``: obstacle speeds, clearance, time
      limit ``max_time``, ball radius; default its defaults).
    - ``safe_autopilot``: walk to the goal by itself in the safe zone (default ``True``).
    - ``render_mode``: ``None``; ``"ansi"`` (a text map of the field and a status line);
      ``"rgb_array"`` (the field drawn to scale as an RGB image, ``uint8`` of shape (H, W, 3),
      :data:`RENDER_SCALE` pixels a metre: obstacles, their not-safe rings, the ball, the robot
      coloured by its zone and its track; what ``gymnasium.wrappers.RecordVideo`` records); or
      ``"human"`` (that image in a matplotlib window, updated at every step; needs a display).
    """

    #: ``human`` is a render mode only where a window can be opened (:func:`has_display`, at import).
    metadata = {"render_modes": ["ansi", "rgb_array", *(["human"] if has_display() else [])], "render_fps": 10}

    #: The most scenarios ``reset`` draws before giving up.
    MAX_REDRAWS = 1000

    def __init__(self, n_obstacles: int = 1, n_dynamic: int = 0, params: Params | None = None,
                 sim: SimParams | None = None, safe_autopilot: bool = True,
                 render_mode: str | None = None):
        if not 0 <= n_dynamic <= n_obstacles:
            raise ValueError(f"need 0 <= n_dynamic ({n_dynamic}) <= n_obstacles ({n_obstacles})")
        if safe_autopilot and n_obstacles < 1:
            raise ValueError("with safe_autopilot the field needs at least one obstacle:"
                             " without one the robot never leaves the safe zone")
        if render_mode == "human" and not has_display():
            raise ValueError("render_mode='human' opens a window, and there is no display here (DISPLAY and "
                             "WAYLAND_DISPLAY are not set); use render_mode='rgb_array', with "
                             "gymnasium.wrappers.RecordVideo to keep the frames as a video")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']},"
                             f" not {render_mode!r}")
        self._window: Any = None
        self._trail: list[np.ndarray] = []
        self.n_obstacles = int(n_obstacles)
        self.n_dynamic = int(n_dynamic)
        self.params = params if params is not None else Params()
        self.sim = sim if sim is not None else SimParams()
        self.safe_autopilot = bool(safe_autopilot)
        self.render_mode = render_mode
        self.max_ticks = max(1, int(round(self.sim.max_time / self.params.dt)))
        self.action_space = spaces.Discrete(N_ACTIONS)
        self.abstraction = Abstraction.of(self.params)
        self.observation_space = spaces.Discrete(self.abstraction.n_states)
        self.scenario: Scenario | None = None
        self._obstacles: ObstacleField | None = None
        self._robot = np.zeros(2)
        self._goal = np.zeros(2)
        self._sensed: Sensed | None = None
        self._zone = SAFE
        self._contact = False
        self._tick = 0

    @property
    def robot_xy(self) -> np.ndarray:
        """The robot's centre (x, y) in metres (a copy)."""
        return self._robot.copy()

    @property
    def goal_xy(self) -> np.ndarray:
        """The goal's (the ball's) centre (x, y) in metres (a copy)."""
        return self._goal.copy()

    @property
    def obstacles_xy(self) -> np.ndarray:
        """The obstacles' centres, shape (n_obstacles, 2), in metres (a copy)."""
        return self._obstacles.pos.copy() if self._obstacles is not None else np.zeros((0, 2))

    # -- the simulation -----------------------------------------------------------------------

    def _start(self, scenario: Scenario) -> None:
        """Put the world in the start configuration of ``scenario``."""
        self.scenario = scenario
        self._obstacles = ObstacleField(scenario)
        self._robot = np.array(scenario.robot, dtype=np.float64)
        self._goal = np.array([scenario.goals[0].x, scenario.goals[0].y], dtype=np.float64)
        self._tick = 0
        self._trail = [self._robot.copy()]
        self._contact = self._touching()
        self._sensed = self._sense()
        self._zone = COLLISION if self._contact else self._sensed.zone

    def _sense(self) -> Sensed:
        o = self._obstacles
        return sense(self._robot, self._goal, o.pos, o.radius, o.vel, o.moving, self.params)

    def _touching(self) -> bool:
        o = self._obstacles
        if not len(o.pos):
            return False
        gaps = np.hypot(*(o.pos - self._robot).T) - (self.params.robot_radius + o.radius)
        return bool((gaps < 0).any())

    def _terminated(self) -> bool:
        return self._zone in (VICTORY, COLLISION)

    def _ended(self) -> bool:
        return self._terminated() or self._tick >= self.max_ticks

    def _move(self, action: int) -> float:
        """One tick: the robot's compass move (as in the simulator), then the obstacles'; eq. 3."""
        before, z0 = self._sensed, self._zone
        self._robot = move_robot(self._robot, action, self.params, self.scenario.field_length,
                                 self.scenario.field_width)
        self._obstacles.step(self.params.dt)
        self._tick += 1
        self._trail.append(self._robot.copy())
        self._sensed = after = self._sense()
        # contact means d_ro < robot_radius + obstacle_radius < rad_col (Params checks the
        # second inequality), so only a robot in the collision zone can touch an obstacle
        self._contact = after.d_ro <= self.params.rad_col and self._touching()
        self._zone = COLLISION if self._contact else after.zone
        return float(reward(z0, self._zone, before.d_ro, after.d_ro, before.d_rg, after.d_rg))

    def _autopilot(self) -> list[float]:
        """Walk towards the goal while in the safe zone and the episode runs; the moves' rewards."""
        rewards: list[float] = []
        while self._zone == SAFE and not self._ended():
            rewards.append(self._move(self._sensed.direction))
        return rewards

    # -- the Gymnasium interface --------------------------------------------------------------

    def _obs(self) -> int:
        if self.abstraction.is_paper:
            return self._sensed.state - 1
        a, obstacles = self.abstraction, self._obstacles
        return a.encode(abstraction_values(self._robot, self._goal, obstacles.pos, obstacles.radius, obstacles.vel,
                                           self.params)) - 1

    def _outcome(self) -> str:
        if self._zone == VICTORY:
            return SUCCESS
        if self._zone == COLLISION:
            return COLLIDED
        return TIMEOUT if self._tick >= self.max_ticks else RUNNING

    def _info(self, autopilot_moves: int, move_rewards: list[float]) -> dict[str, Any]:
        s = self._sensed
        return {
            "zone": ZONE_NAMES[self._zone], "d_rg": s.d_rg, "d_ro": s.d_ro,
            "goal_direction": s.direction, "tick": self._tick, "autopilot_moves": autopilot_moves,
            "move_rewards": tuple(move_rewards), "outcome": self._outcome(), "contact": self._contact,
        }

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        given = (options or {}).get("scenario")
        if given is not None:
            self._start(given)
            moves = self._autopilot() if self.safe_autopilot else []
            if self._ended():
                raise ValueError(f"scenario {given.name!r}: the episode ends ({self._outcome()})"
                                 " before the agent's first decision")
            info = self._info(len(moves), [])
            info.update(scenario_seed=None, redraws=0)
            self._show()
            return self._obs(), info
        for redraws in range(self.MAX_REDRAWS):
            scenario_seed = int(self.np_random.integers(2**63))
            self._start(random_scenario(self.n_obstacles, self.n_dynamic, scenario_seed, self.params, self.sim))
            moves = self._autopilot() if self.safe_autopilot else []
            if not self._ended():
                info = self._info(len(moves), [])
                info.update(scenario_seed=scenario_seed, redraws=redraws)
                self._show()
                return self._obs(), info
        raise RuntimeError(f"no scenario out of {self.MAX_REDRAWS} lets the agent decide before the"
                           " episode ends; the obstacles never come near the robot's way")

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        if self._sensed is None:
            raise RuntimeError("call reset() before step()")
        if not self.action_space.contains(action):
            raise ValueError(f"action must be an int in 0..{N_ACTIONS - 1}, not {action!r}")
        if self._ended():
            raise RuntimeError("the episode has ended; call reset()")
        rewards = [self._move(int(action))]
        autopilot = self._autopilot() if self.safe_autopilot else []
        rewards += autopilot
        terminated = self._terminated()
        truncated = not terminated and self._tick >= self.max_ticks
        self._show()
        return self._obs(), float(sum(rewards)), terminated, truncated, self._info(len(autopilot), rewards)

    def render(self) -> str | np.ndarray | None:
        """The frame of the ``render_mode``.

        ``"ansi"``: a map of the field (0.25 m a character, north up) and a status line; ``R``
        robot, ``G`` goal, ``o`` obstacle, ``X`` robot on an obstacle's cell. ``"rgb_array"``:
        the image of :func:`render_field` (the field before ``reset``). ``"human"``: that image
        shown in a window (``reset`` and ``step`` do it by themselves); returns None.
        """
        if self.render_mode is None:
            gymnasium.logger.warn("render() without a render_mode; make the env with render_mode='ansi', "
                                  "'rgb_array' or 'human'")
            return None
        if self.render_mode in ("rgb_array", "human"):
            image = self._image()
            if self.render_mode == "rgb_array":
                return image
            self._display(image)
            return None
        if self._sensed is None:
            return "(not reset)\n"
        cell = 0.25
        cols = int(math.ceil(self.params.field_length / cell))
        rows = int(math.ceil(self.params.field_width / cell))
        grid = [["."] * cols for _ in range(rows)]

        def put(xy: np.ndarray, ch: str) -> None:
            c = min(cols - 1, max(0, int(xy[0] / cell)))
            r = min(rows - 1, max(0, rows - 1 - int(xy[1] / cell)))
            grid[r][c] = "X" if ch == "R" and grid[r][c] == "o" else ch

        for xy in self._obstacles.pos:
            put(xy, "o")
        put(self._goal, "G")
        put(self._robot, "R")
        s = self._sensed
        status = (f"tick {self._tick}  zone {ZONE_NAMES[self._zone]}  state {s.state} "
                  f"(goal {REGION_NAMES[s.target_region - 1]}, obstacle {REGION_NAMES[s.obstacle_region - 1]})  "
                  f"d_rg {s.d_rg:.2f} m  d_ro {s.d_ro:.2f} m  goal {ACTIONS[s.direction]}  {self._outcome()}")
        return "\n".join("".join(row) for row in grid) + "\n" + status + "\n"


    def _image(self) -> np.ndarray:
        o = self._obstacles
        if o is None:
            return render_field(self.params)
        return render_field(self.params, self._robot, self._goal, o.pos, o.radius, o.moving, self._zone,
                            np.array(self._trail), self.sim.ball_radius)

    def _show(self) -> None:
        if self.render_mode == "human":
            self._display(self._image())

    def _display(self, image: np.ndarray) -> None:
        """Show ``image`` in this env's matplotlib window (made on first use), at ``render_fps``."""
        import matplotlib.pyplot as plt

        if self._window is None or not plt.fignum_exists(self._window[0].number):
            fig, ax = plt.subplots(figsize=(image.shape[1] / 100, image.shape[0] / 100), dpi=100)
            ax.set_axis_off()
            fig.subplots_adjust(0, 0, 1, 1)
            self._window = (fig, ax.imshow(image))
            plt.show(block=False)
        else:
            self._window[1].set_data(image)
        plt.pause(1.0 / self.metadata["render_fps"])

    def close(self) -> None:
        if self._window is not None:
            import matplotlib.pyplot as plt

            plt.close(self._window[0])
            self._window = None
        super().close()


#: Pixels a metre of :func:`render_field`'s images.
RENDER_SCALE = 100
_RENDER_MARGIN = 0.1  # m of grey around the field
_RGB = {  # the colours of qlkb.experiments.figures (matplotlib's tab10 and named colours)
    "background": (217, 217, 217), "field": (244, 248, 242), "wall": (51, 51, 51),
    "static": (89, 89, 89), "moving": (106, 90, 205), "ring": (255, 127, 14), "ball": (255, 215, 0),
    "outline": (0, 0, 0), "trail": (60, 60, 60),
    "safe": (44, 160, 44), "not_safe": (255, 127, 14), "victory": (31, 119, 180), "collision": (214, 39, 40),
}


def render_field(params: Params, robot: np.ndarray | None = None, goal: np.ndarray | None = None,
                 obstacles: np.ndarray | None = None, radii: np.ndarray | None = None,
                 moving: np.ndarray | None = None, zone: int = SAFE, trail: np.ndarray | None = None,
                 ball_radius: float | None = None) -> np.ndarray:
    """The field to scale as an RGB image (``uint8``, shape (H, W, 3), north up), drawn with numpy.

    :data:`RENDER_SCALE` pixels a metre, a 0.1 m grey margin around the field, both sides padded
    to a multiple of 16 pixels (as video encoders want): the field, each obstacle (grey, or
    slate blue if it moves) inside its faint not-safe ring, the ball (gold, at least 3 pixels),
    the robot's track (dark grey) and the robot, filled with the colour of its zone (green safe,
    orange not safe, blue victory, red collision). Without a robot, the empty field.
    ``ball_radius``: that of :class:`qlkb.params.SimParams` when None.
    """
    if ball_radius is None:
        ball_radius = SimParams().ball_radius
    scale = RENDER_SCALE
    width_m = params.field_length + 2 * _RENDER_MARGIN
    height_m = params.field_width + 2 * _RENDER_MARGIN
    w = int(math.ceil(width_m * scale / 16)) * 16
    h = int(math.ceil(height_m * scale / 16)) * 16
    image = np.empty((h, w, 3), dtype=np.uint8)
    image[:] = _RGB["background"]

    def pixel(x: float, y: float) -> tuple[float, float]:  # column, row of a point in metres
        return (x + _RENDER_MARGIN) * scale, h - (y + _RENDER_MARGIN) * scale

    c0, r1 = pixel(0.0, 0.0)
    c1, r0 = pixel(params.field_length, params.field_width)
    field = (slice(max(0, int(round(r0))), int(round(r1))), slice(max(0, int(round(c0))), int(round(c1))))
    image[field] = _RGB["wall"]
    inner = (slice(field[0].start + 2, field[0].stop - 2), slice(field[1].start + 2, field[1].stop - 2))
    image[inner] = _RGB["field"]
    rows = np.arange(h)[:, None] + 0.5
    cols = np.arange(w)[None, :] + 0.5

    def disc(x: float, y: float, radius: float, colour: tuple[int, int, int], alpha: float = 1.0,
             outline: tuple[int, int, int] | None = None) -> None:
        cx, cy = pixel(x, y)
        r = max(radius * scale, 1.5)
        top, bottom = max(0, int(cy - r - 2)), min(h, int(cy + r + 3))
        left, right = max(0, int(cx - r - 2)), min(w, int(cx + r + 3))
        if top >= bottom or left >= right:
            return
        d = np.hypot(rows[top:bottom] - cy, cols[:, left:right] - cx)
        patch = image[top:bottom, left:right]
        inside = d <= r
        patch[inside] = (alpha * np.array(colour) + (1 - alpha) * patch[inside]).astype(np.uint8)
        if outline is not None:
            patch[(d <= r) & (d > r - 1.5)] = outline

    if obstacles is not None and radii is not None and len(obstacles):
        ring = params.rad_nz - params.obstacle_radius
        flags = moving if moving is not None else np.zeros(len(obstacles), dtype=bool)
        for (x, y), radius in zip(obstacles, radii):
            disc(x, y, radius + ring, _RGB["ring"], alpha=0.12)
        for (x, y), radius, moves in zip(obstacles, radii, flags):
            disc(x, y, radius, _RGB["moving" if moves else "static"], outline=_RGB["outline"])
    if goal is not None:
        disc(goal[0], goal[1], max(ball_radius, 0.03), _RGB["ball"], outline=_RGB["outline"])
    if trail is not None and len(trail) > 1:
        steps = np.hypot(*np.diff(trail, axis=0).T) * scale
        points = [np.linspace(a, b, max(2, int(math.ceil(n)) + 1)) for a, b, n in zip(trail[:-1], trail[1:], steps)]
        xy = np.concatenate(points)
        cc = ((xy[:, 0] + _RENDER_MARGIN) * scale).astype(np.int64)
        rr = (h - (xy[:, 1] + _RENDER_MARGIN) * scale).astype(np.int64)
        for dr in (0, 1):
            for dc in (0, 1):
                r, c = np.clip(rr + dr, 0, h - 1), np.clip(cc + dc, 0, w - 1)
                image[r, c] = _RGB["trail"]
    if robot is not None:
        disc(robot[0], robot[1], params.robot_radius, _RGB[ZONE_NAMES[zone]], outline=_RGB["outline"])
    return image


def register_envs() -> None:
    """Register :class:`NavigationEnv` as ``qlkb/Navigation-v0``; calling it again does nothing.

    No ``max_episode_steps``: the environment truncates itself at ``sim.max_time`` of simulated
    time, which with the autopilot is not a number of agent steps.
    """
    if ENV_ID in gymnasium.registry:
        return
    gymnasium.register(id=ENV_ID, entry_point="qlkb.reactive.gym_env:NavigationEnv",
                       max_episode_steps=None, nondeterministic=False)


register_envs()

"""Every parameter of qlkb, with its one default, in one frozen dataclass.

The command line builds its options from these fields (``qlkb train --help`` lists them all) and
every knowledge base records them as ``kb_meta/2`` facts, so a KB says how it was made.

Units are SI: metres, seconds, metres per second. The field's origin is its south-west corner,
x grows to the east and y to the north.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

#: Tasks the learner knows. A task is the goal g_i whose knowledge base KB_i the learner writes.
TASKS = ("goto_ball", "escape")

#: The state abstraction's choices (section 2 generalised, docs/method.md "Other abstractions"):
#: sectors per full turn for the goal and the obstacles, and the most distance rings.
SECTOR_CHOICES = (4, 8)
MAX_RINGS = 3
#: What the robot does in the collision zone (the band rad_col): "stop" (the paper: rule 19,
#: training episodes end there) or "learn" (training episodes end on contact; the band's states
#: are learned and written as rules, docs/method.md "Learning the collision band").
COLLISION_BAND_CHOICES = ("stop", "learn")
#: The most obstacles a training episode places (``train_obstacles``).
MAX_TRAIN_OBSTACLES = 32

#: Metadata flag of the fields that a KB (kb_meta), its header and its Q-table record only when
#: they differ from the default: the paper's abstraction and training task, so that every KB
#: made before these fields existed, and every KB made with their defaults, keeps its bytes.
OPTIONAL = "recorded_when_not_default"


@dataclass(frozen=True)
class Params:
    """The world, the abstraction and the learner's parameters (paper sections 2 and 3)."""

    # -- the world (section 3.1: RoboCup F180 field, omnidirectional robot) --
    field_length: float = field(default=6.05, metadata={"doc": "field length along x (m), F180 field"})
    field_width: float = field(default=4.05, metadata={"doc": "field width along y (m), F180 field"})
    robot_radius: float = field(default=0.09, metadata={"doc": "robot radius (m): fits a 0.18 m circle"})
    obstacle_radius: float = field(default=0.09, metadata={"doc": "obstacle radius (m)"})
    speed: float = field(default=0.5, metadata={"doc": "robot speed (m/s) of every compass move"})
    dt: float = field(default=0.1, metadata={"doc": "time step (s); one move covers speed*dt"})
    # -- the zones of eq. 2 (distances between centres) --
    rad_vz: float = field(default=0.10, metadata={"doc": "victory-zone radius around the goal (m)"})
    rad_col: float = field(default=0.25, metadata={"doc": "collision-zone radius around the closest obstacle (m)"})
    rad_nz: float = field(default=0.50, metadata={"doc": "not-safe-zone radius around the closest obstacle (m)"})
    # -- the learner (eq. 4 and section 3.4) --
    task: str = field(default="goto_ball", metadata={"doc": "the goal whose KB is learned", "choices": TASKS})
    gamma: float = field(default=0.9, metadata={"doc": "discount factor of eq. 4, in [0, 1]"})
    learning_rate: str = field(
        default="1/n",
        metadata={"doc": "'1/n' (average of targets, 1/visits) or a number in (0, 1]; 1 is the paper's eq. 4"},
    )
    exit_update: str = field(
        default="carry",
        metadata={"doc": "value of a move from the not-safe into the safe zone: 'carry' on to the next"
                  " not-safe state (or episode end) through the safe-zone moves, or 'end' with its reward",
                  "choices": ("carry", "end")},
    )
    epsilon: float = field(
        default=1.0,
        metadata={"doc": "exploration in the not-safe zone: probability of a uniformly random move, else greedy"},
    )
    max_steps: int = field(default=600, metadata={"doc": "episode step cap"})
    # -- the state abstraction (section 2; the defaults are the paper's 16 states) --
    sectors: int = field(
        default=4,
        metadata={"doc": "sectors of the goal's and obstacles' directions: 4 quadrants (the paper) or 8 sectors"
                  " of 45 degrees", OPTIONAL: True},
    )
    rings: int = field(
        default=1,
        metadata={"doc": f"equal distance rings of the closest obstacle inside the not-safe band, 1..{MAX_RINGS}"
                  " (1: the paper, no ring condition)", OPTIONAL: True},
    )
    motion: bool = field(
        default=False,
        metadata={"doc": "the state tells whether the closest obstacle is approaching, receding or static",
                  OPTIONAL: True},
    )
    motion_threshold: float = field(
        default=0.05,
        metadata={"doc": "radial speed (m/s) of the closest obstacle towards or away from the robot above which"
                  " it is approaching or receding (else static)", OPTIONAL: True},
    )
    second_obstacle: bool = field(
        default=False,
        metadata={"doc": "the state holds the sector of the second-closest obstacle within rad_nz, or none",
                  OPTIONAL: True},
    )
    side: bool = field(
        default=False,
        metadata={"doc": "the state tells on which side of the goal's direction the closest obstacle lies: left"
                  " (counter-clockwise of it, or on its line) or right", OPTIONAL: True},
    )
    # -- the training task's episodes (the defaults are the paper's: one static obstacle) --
    train_obstacles: int = field(
        default=1,
        metadata={"doc": f"obstacles in each training episode, 1..{MAX_TRAIN_OBSTACLES}", OPTIONAL: True},
    )
    train_moving: int = field(
        default=0,
        metadata={"doc": "how many of the training obstacles move (straight, bouncing off the walls)",
                  OPTIONAL: True},
    )
    train_speed_min: float = field(
        default=0.1, metadata={"doc": "slowest moving training obstacle (m/s)", OPTIONAL: True},
    )
    train_speed_max: float = field(
        default=0.3, metadata={"doc": "fastest moving training obstacle (m/s)", OPTIONAL: True},
    )
    collision_band: str = field(
        default="stop",
        metadata={"doc": "the collision zone: 'stop' (rule 19, training episodes end there: the paper) or"
                  " 'learn' (episodes end on contact, the band's states are learned as rules)",
                  "choices": COLLISION_BAND_CHOICES, OPTIONAL: True},
    )
    episodes: int = field(default=500_000, metadata={"doc": "training episodes"})
    seed: int = field(default=1, metadata={"doc": "random seed; same seed, same bytes"})

    @classmethod
    def from_meta(cls, meta: dict[str, Any]) -> Params:
        """The parameters a KB records in its kb_meta/2 facts (missing ones take the defaults)."""
        values: dict[str, Any] = {}
        for f in fields(cls):
            if f.name in meta:
                kind = type(getattr(DEFAULTS, f.name))
                values[f.name] = meta_bool(meta[f.name]) if kind is bool else kind(meta[f.name])
        return cls(**values)

    def __post_init__(self) -> None:
        problems = validate(self)
        if problems:
            raise ValueError("; ".join(problems))

    @property
    def step_length(self) -> float:
        """Distance covered by one compass move (m)."""
        return self.speed * self.dt

    @property
    def alpha(self) -> float:
        """The learning rate as a number; 0.0 stands for 1/visits."""
        return 0.0 if self.learning_rate == "1/n" else float(self.learning_rate)

    def replace(self, **changes: Any) -> Params:
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, Any]:
        """The recorded parameters (:func:`recorded_fields`) by name."""
        return {f.name: getattr(self, f.name) for f in recorded_fields(self)}

    @property
    def paper_abstraction(self) -> bool:
        """Whether the state abstraction is the paper's 16 states (eq. 1)."""
        return (self.sectors, self.rings, self.motion, self.second_obstacle, self.side) == (4, 1, False, False, False)


def recorded_fields(p: Params) -> list[Any]:
    """The fields a KB, its header and its Q-table record for ``p``: every field, except the
    :data:`OPTIONAL` ones that have their default value (so the paper's KBs keep their bytes)."""
    return [f for f in fields(p) if not (f.metadata.get(OPTIONAL) and getattr(p, f.name) == getattr(DEFAULTS, f.name))]


def meta_bool(value: Any) -> bool:
    """A kb_meta boolean: the atom ``true`` or ``false`` (a Python bool passes); ValueError otherwise."""
    if isinstance(value, bool):
        return value
    if value in ("true", "false"):
        return value == "true"
    raise ValueError(f"not a boolean (true or false): {value!r}")


#: Bounds of :func:`validate` beyond positivity (SI units; docs/kb-format.md lists them).
MAX_FIELD = 100.0   # m, field length and width
MAX_SPEED = 10.0    # m/s
MIN_DT, MAX_DT = 0.001, 1.0  # s


def validate(p: Params) -> list[str]:
    """Return the reasons ``p`` is not a usable parameter set (empty when it is)."""
    out: list[str] = []
    for f in fields(p):
        v = getattr(p, f.name)
        if isinstance(v, float) and not math.isfinite(v):
            out.append(f"{f.name} must be finite, not {v}")
    if out:
        return out
    for name in ("field_length", "field_width", "robot_radius", "obstacle_radius", "speed", "dt", "rad_vz"):
        if getattr(p, name) <= 0:
            out.append(f"{name} must be > 0, not {getattr(p, name)}")
    # Upper (and the time step's lower) bounds keep the world one a robot can be simulated in,
    # in a bounded number of ticks: a field the size of a sports hall at most, a time step of
    # 1 ms to 1 s, a robot no faster than 10 m/s. The defaults are well inside them.
    for name, most in (("field_length", MAX_FIELD), ("field_width", MAX_FIELD), ("speed", MAX_SPEED)):
        if getattr(p, name) > most:
            out.append(f"{name} must be at most {most:g}, not {getattr(p, name)}")
    if p.dt > 0 and not MIN_DT <= p.dt <= MAX_DT:
        out.append(f"dt must be in [{MIN_DT:g}, {MAX_DT:g}] s, not {p.dt}")
    contact = p.robot_radius + p.obstacle_radius
    if not contact < p.rad_col < p.rad_nz:
        out.append(
            f"need robot_radius + obstacle_radius ({contact:g}) < rad_col ({p.rad_col:g}) < rad_nz ({p.rad_nz:g}):"
            " the collision zone is a safety band outside physical contact, inside the not-safe zone"
        )
    if p.step_length >= p.rad_nz - p.rad_col:
        out.append(
            f"one move (speed*dt = {p.step_length:g} m) must be shorter than the not-safe band"
            f" (rad_nz - rad_col = {p.rad_nz - p.rad_col:g} m), or the robot could jump over it"
        )
    room = 2 * max(p.robot_radius, p.obstacle_radius) + p.rad_nz
    if min(p.field_length, p.field_width) <= room:
        out.append(f"the field ({p.field_length:g} x {p.field_width:g} m) is too small for the radii"
                   f" (2 x max(robot_radius, obstacle_radius) + rad_nz = {room:g} m)")
    if p.rad_vz + p.rad_col >= min(p.field_length, p.field_width) / 2:  # else training cannot place a goal
        out.append(f"rad_vz + rad_col ({p.rad_vz + p.rad_col:g} m) must be below half the field's width "
                   f"({min(p.field_length, p.field_width) / 2:g} m)")
    if p.task not in TASKS:
        out.append(f"task must be one of {', '.join(TASKS)}, not {p.task!r}")
    if not 0.0 <= p.gamma <= 1.0:
        out.append(f"gamma must be in [0, 1], not {p.gamma}")
    if p.learning_rate != "1/n":
        try:
            a = float(p.learning_rate)
        except ValueError:
            a = math.nan
        if not (0.0 < a <= 1.0):
            out.append(f"learning_rate must be '1/n' or a number in (0, 1], not {p.learning_rate!r}")
    if p.exit_update not in ("carry", "end"):
        out.append(f"exit_update must be 'carry' or 'end', not {p.exit_update!r}")
    if not 0.0 <= p.epsilon <= 1.0:
        out.append(f"epsilon must be in [0, 1], not {p.epsilon}")
    if p.max_steps < 1:
        out.append(f"max_steps must be >= 1, not {p.max_steps}")
    if p.episodes < 1:
        out.append(f"episodes must be >= 1, not {p.episodes}")
    if not 0 <= p.seed < 2**63:
        out.append(f"seed must be in [0, 2**63), not {p.seed}")
    if p.sectors not in SECTOR_CHOICES:
        out.append(f"sectors must be 4 or 8, not {p.sectors}")
    if not 1 <= p.rings <= MAX_RINGS:
        out.append(f"rings must be 1..{MAX_RINGS}, not {p.rings}")
    if not p.motion_threshold >= 0:
        out.append(f"motion_threshold must be >= 0, not {p.motion_threshold}")
    if not 1 <= p.train_obstacles <= MAX_TRAIN_OBSTACLES:
        out.append(f"train_obstacles must be 1..{MAX_TRAIN_OBSTACLES}, not {p.train_obstacles}")
    if not 0 <= p.train_moving <= p.train_obstacles:
        out.append(f"train_moving must be 0..train_obstacles ({p.train_obstacles}), not {p.train_moving}")
    if not 0 <= p.train_speed_min <= p.train_speed_max <= MAX_SPEED:
        out.append(f"need 0 <= train_speed_min ({p.train_speed_min:g}) <= train_speed_max"
                   f" ({p.train_speed_max:g}) <= {MAX_SPEED:g} m/s")
    if p.motion and p.train_moving < 1:
        out.append("motion needs moving obstacles in training to learn from: set train_moving >= 1"
                   " (qlkb train --train-obstacles N --train-moving M)")
    if p.second_obstacle and p.train_obstacles < 2:
        out.append("second_obstacle needs at least 2 obstacles in training: set train_obstacles >= 2")
    if p.side and p.rings > 1 and p.motion and p.second_obstacle:
        out.append("side cannot be combined with rings, motion and second_obstacle all at once: a percept holds at"
                   " most 7 facts (the zone, the target direction and five state features)")
    if p.collision_band not in COLLISION_BAND_CHOICES:
        out.append(f"collision_band must be one of {', '.join(COLLISION_BAND_CHOICES)}, not {p.collision_band!r}")
    elif p.collision_band == "learn" and (p.task != "goto_ball" or p.paper_abstraction):
        out.append("collision_band 'learn' needs the goto_ball task and another abstraction than the paper's"
                   " (e.g. --sectors 8): its KB is written as merged rules")
    if (p.train_obstacles > 1 or p.train_moving > 0) and p.task == "escape":
        out.append("the escape task trains with one static obstacle: train_obstacles 1, train_moving 0")
    return out


DEFAULTS = Params()


#: The longest episode (s) a simulation runs: its ticks must stay countable.
MAX_EPISODE_TIME = 86_400.0


@dataclass(frozen=True)
class SimParams:
    """The simulated world of section 4 and the agent's cognitive level.

    The robot itself (radius, speed, time step, zone radii) is described by the :class:`Params`
    recorded in the KB that drives it, so a KB always runs in the world it was trained for.
    """

    ball_radius: float = field(default=0.0215, metadata={"doc": "ball radius (m), a golf ball as in F180", "group": "world"})
    clearance: float = field(
        default=0.35,
        metadata={"doc": "minimum gap (m) between the surfaces of robot, ball and obstacles at the start",
                  "group": "world"},
    )
    obstacle_speed_min: float = field(default=0.1, metadata={"doc": "slowest moving obstacle (m/s)", "group": "world"})
    obstacle_speed_max: float = field(default=0.3, metadata={"doc": "fastest moving obstacle (m/s)", "group": "world"})
    max_time: float = field(default=90.0, metadata={"doc": "time limit of an episode (s); then a timeout", "group": "episode"})
    surround_quadrants: int = field(
        default=3,
        metadata={"doc": "surrounded: obstacles in the not-safe zone in at least this many quadrants"},
    )
    stop_patience: int = field(
        default=15,
        metadata={"doc": "ticks of stop in the collision zone after which the agent escapes instead of waiting"},
    )
    oscillation_window: int = field(
        default=24,
        metadata={"doc": "ticks without getting closer to the goal, with safe/not-safe flips, that count as oscillation"},
    )
    detour_ticks: int = field(default=40, metadata={"doc": "longest detour around an obstacle (ticks)"})
    deliberate: bool = field(
        default=True,
        metadata={"doc": "the cognitive level deliberates with the geometry it senses: shield, planned subgoals,"
                  " final approach, reachability (False: the meta-rules on the percept only)"},
    )
    shield_horizon: float = field(
        default=0.6, metadata={"doc": "how far ahead (s) the shield predicts the moving obstacles it senses"},
    )
    shield_margin: float = field(
        default=0.03,
        metadata={"doc": "least surface gap (m) between robot and obstacle the shield allows in its prediction"},
    )
    plan_resolution: float = field(default=0.1, metadata={"doc": "cell size (m) of the planner's A* grid"})
    plan_margin: float = field(
        default=0.08, metadata={"doc": "surface gap (m) a planned route keeps from static obstacles"},
    )
    waypoint_reach: float = field(
        default=0.15, metadata={"doc": "a planned subgoal counts as reached within this distance (m)"},
    )
    plan_budget: int = field(
        default=4, metadata={"doc": "plans per goal; a stall after that many ends the episode as gave_up"},
    )
    progress_efficiency: float = field(
        default=0.65,
        metadata={"doc": "slow progress: over an oscillation window the robot got closer to the goal by less than"
                  " this fraction of the way it moved could have made (0 turns the watch off)"},
    )
    plan_ahead: bool = field(
        default=True,
        metadata={"doc": "plan a route on a goal's first tick when the straight way passes a static obstacle's"
                  " collision band, or a not-safe zone the robot is not in (else only when progress stalls)"},
    )
    give_up_time: float = field(
        default=45.0,
        metadata={"doc": "seconds without getting closer to the goal than ever before, after which the agent"
                  " gives up (gave_up)"},
    )
    about_turn: float = field(
        default=135.0,
        metadata={"doc": "steady: among movers, a move turning at least this many degrees from last tick's move is an"
                  " about-turn, replaced by holding still (or last tick's move again); 180 keeps only reversals"},
    )
    final_step_spare: float = field(
        default=0.005,
        metadata={"doc": "final step: the step into the victory zone must end this far (m) inside it, to spare for a"
                  " rolling ball"},
    )

    def __post_init__(self) -> None:
        problems = [f"{f.name} must be finite, not {getattr(self, f.name)}" for f in fields(self)
                    if isinstance(getattr(self, f.name), float) and not math.isfinite(getattr(self, f.name))]
        if problems:
            raise ValueError("; ".join(problems))
        if self.max_time > MAX_EPISODE_TIME:
            problems.append(f"max_time must be at most {MAX_EPISODE_TIME:g} s (a day), not {self.max_time:g}")
        for name in ("ball_radius", "max_time"):
            if not getattr(self, name) > 0:
                problems.append(f"{name} must be > 0")
        if self.clearance < 0:
            problems.append("clearance must be >= 0")
        if not 0 <= self.obstacle_speed_min <= self.obstacle_speed_max:
            problems.append("need 0 <= obstacle_speed_min <= obstacle_speed_max")
        if not 1 <= self.surround_quadrants <= 4:
            problems.append("surround_quadrants must be 1..4")
        for name in ("stop_patience", "oscillation_window", "detour_ticks", "plan_budget"):
            if getattr(self, name) < 1:
                problems.append(f"{name} must be >= 1")
        for name in ("shield_horizon", "plan_resolution", "waypoint_reach", "give_up_time"):
            if not getattr(self, name) > 0:
                problems.append(f"{name} must be > 0")
        if not 0 <= self.progress_efficiency <= 1:
            problems.append("progress_efficiency must be in [0, 1]")
        if not 0 < self.about_turn <= 180:
            problems.append("about_turn must be in (0, 180] degrees")
        if not self.final_step_spare >= 0:
            problems.append("final_step_spare must be >= 0")
        for name in ("shield_margin", "plan_margin"):
            if not getattr(self, name) >= 0:
                problems.append(f"{name} must be >= 0")
        for name in ("shield_horizon", "shield_margin", "plan_resolution", "plan_margin", "waypoint_reach",
                     "give_up_time"):
            if not math.isfinite(getattr(self, name)):
                problems.append(f"{name} must be finite")
        if problems:
            raise ValueError("; ".join(problems))

    def replace(self, **changes: Any) -> SimParams:
        return dataclasses.replace(self, **changes)


SIM_DEFAULTS = SimParams()


@dataclass(frozen=True)
class SuiteParams:
    """The benchmark suites of hard scenario families (qlkb.reactive.families, docs/scenarios.md).

    An instance of a solvable family is kept only if a plan of compass moves on a lattice keeps
    the robot's centre ``margin`` beyond every obstacle's collision band at every tick and
    reaches the goal within ``horizon`` seconds.
    """

    margin: float = field(default=0.05, metadata={"doc": "safety margin (m) beyond the collision band a solvable instance keeps"})
    horizon: float = field(default=60.0, metadata={"doc": "time (s) within which the plan must reach the goal"})
    seeds: int = field(default=50, metadata={"doc": "instances per family in the shipped suite"})

    def __post_init__(self) -> None:
        if not self.margin >= 0:
            raise ValueError("margin must be >= 0")
        if not self.horizon > 0:
            raise ValueError("horizon must be > 0")
        if self.seeds < 1:
            raise ValueError("seeds must be >= 1")


SUITE_DEFAULTS = SuiteParams()


#: A random scenario's default obstacle count and how many of them move (``qlkb simulate``,
#: ``qlkb scenario``, :func:`qlkb.simulate`); with fewer obstacles than ``RANDOM_DYNAMIC`` all of
#: them move.
RANDOM_OBSTACLES = 8
RANDOM_DYNAMIC = 3

#: The shipped escape KB, the cognitive level's default for leaving a collision zone (``--escape-kb``).
ESCAPE_KB = str(Path(__file__).resolve().parent.parent / "kbs" / "escape_500000.pl")

#: The evaluation's defaults (``qlkb evaluate``, :func:`qlkb.evaluate`): scenarios per obstacle
#: count, the obstacle counts (paper, section 4), the fraction of them that move, the baselines.
EVALUATE_SCENARIOS = 500
EVALUATE_OBSTACLES = "3-9"
EVALUATE_DYNAMIC_FRACTION = 0.5
EVALUATE_BASELINES = ("greedy", "potential_field")

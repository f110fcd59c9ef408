"""A real robot's faults for the simulation: servo delays, gear play and torque falling with speed,
model errors (link masses and centres of mass, joint zeros), sensor errors (pressure cells, IMU), a
soft ground with its own friction and ball deceleration.

Three levels (KidSim(realism=...), `roslaunch dynamic_kick sim.launch realism:=... seed:=N`):
- "ideal": none of them (the simulation as it was).
- "robot": fixed values typical of a Dynamixel kid-size robot (the sources beside each value); the
  per-link and per-cell errors are drawn once from a fixed seed, so every run is the same robot.
- "randomized": every reset draws all of them within their ranges from the reset's seed.

Plain Python and numpy: `draw` turns ranges into one robot's faults, the small classes apply them to
commands and readings; sim.py calls them.
"""
import math
from collections import deque
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Dict, Tuple

import numpy as np

Range = Tuple[float, float]


@dataclass(frozen=True)
class FaultRanges:
    """Each fault as a (low, high) range; a robot's value is drawn uniformly within it."""
    # servos. A Dynamixel bus at 1-4 Mbit/s polled in a 1 kHz loop plus the firmware's own 1-2 ms
    # cycle: 5-20 ms from the goal to the motion; its positions reach the computer 2-8 ms old.
    command_delay: Range = (0.0, 0.0)       # s
    state_delay: Range = (0.0, 0.0)         # s
    backlash: Range = (0.0, 0.0)            # rad of gear play (MX-series: about 0.5-1 deg)
    torque_speed: bool = False              # torque from stall at rest down to 0 at the no-load speed
    compliance: Range = (1.0, 1.0)          # the servo's position gain is divided by this (softer)
    # model errors: the URDF's numbers are a CAD model's; cables, screws and batteries differ
    mass_error: Range = (0.0, 0.0)          # relative, per link
    com_error: Range = (0.0, 0.0)           # m, per link and axis
    joint_offset: Range = (0.0, 0.0)        # rad, per joint: the encoder's zero is off
    # sensors: strain gauges drift and differ cell to cell; now and then a cell dies
    pressure_noise: Range = (0.0, 0.0)      # N, standard deviation per reading
    pressure_gain: Range = (0.0, 0.0)       # relative error per cell
    pressure_bias: Range = (0.0, 0.0)       # N per cell
    dead_cell_chance: float = 0.0           # probability that a cell reads 0
    imu_noise_scale: Range = (1.0, 1.0)     # times the simulation's MPU-6500-like noise
    gyro_bias: Range = (0.0, 0.0)           # rad/s per axis
    # ground: artificial grass gives (soft contact) and grips differently from field to field
    ground_stiffness: Range = (0.0, 0.0)    # N/m; 0 = rigid
    ground_damping: Range = (0.0, 0.0)      # N s/m
    ground_friction: Range = (0.0, 0.0)     # 0 = the simulation's own setting
    ball_deceleration: Range = (0.0, 0.0)   # m/s^2; 0 = the simulation's own 0.3


IDEAL = FaultRanges()
RANDOMIZED = FaultRanges(
    command_delay=(0.005, 0.020), state_delay=(0.002, 0.008), backlash=(math.radians(0.5), math.radians(1.0)),
    torque_speed=True, compliance=(1.0, 1.6),
    mass_error=(-0.15, 0.15), com_error=(-0.01, 0.01), joint_offset=(math.radians(-1.5), math.radians(1.5)),
    pressure_noise=(0.2, 1.0), pressure_gain=(-0.2, 0.2), pressure_bias=(-1.0, 1.0), dead_cell_chance=0.05,
    imu_noise_scale=(1.0, 3.0), gyro_bias=(-0.02, 0.02),
    ground_stiffness=(3e4, 1e5), ground_damping=(300.0, 1000.0), ground_friction=(0.6, 1.2),
    ball_deceleration=(0.2, 0.5))
# one typical robot: the middle of each range; its per-link, per-joint and per-cell errors are drawn
# within the ranges once, from ROBOT_SEED, so it is always the same robot
ROBOT = FaultRanges(
    command_delay=(0.012, 0.012), state_delay=(0.005, 0.005), backlash=(math.radians(0.75),) * 2,
    torque_speed=True, compliance=(1.3, 1.3),
    mass_error=(-0.15, 0.15), com_error=(-0.01, 0.01), joint_offset=(math.radians(-1.5), math.radians(1.5)),
    pressure_noise=(0.5, 0.5), pressure_gain=(-0.2, 0.2), pressure_bias=(-1.0, 1.0), dead_cell_chance=0.0,
    imu_noise_scale=(2.0, 2.0), gyro_bias=(-0.02, 0.02),
    ground_stiffness=(5e4, 5e4), ground_damping=(600.0, 600.0), ground_friction=(0.9, 0.9),
    ball_deceleration=(0.35, 0.35))
ROBOT_SEED = 20261216
LEVELS = {"ideal": IDEAL, "robot": ROBOT, "randomized": RANDOMIZED}

# the faults by kind (Faults' fields), to switch each on or off alone (FaultSelection)
GROUPS = {
    "command_delay": ("command_delay",), "state_delay": ("state_delay",), "backlash": ("backlash",),
    "torque_speed": ("torque_speed",), "compliance": ("compliance",), "masses": ("link_mass",),
    "coms": ("link_com",), "joint_offset": ("joint_offset",),
    "pressure": ("pressure_noise", "cell_gain", "cell_bias", "dead_cells"),
    "imu": ("imu_noise_scale", "gyro_bias"), "ground": ("ground_stiffness", "ground_damping"),
    "friction": ("ground_friction",), "ball_deceleration": ("ball_deceleration",),
}


@dataclass(frozen=True)
class FaultSelection:
    """A level's faults with some kinds (GROUPS) switched off, or only some on: the same robot otherwise
    (the level's whole draw from the seed, then the others set ideal), to tell which fault fells a
    kick. KidSim(realism=FaultSelection("randomized", off=("backlash",)))."""
    level: str = "randomized"
    off: Tuple[str, ...] = ()
    only: Tuple[str, ...] = ()

    def __post_init__(self):
        unknown = set(self.off) | set(self.only)
        unknown -= set(GROUPS)
        if unknown or self.level not in LEVELS:
            raise ValueError("FaultSelection: level %r (one of %s), kinds %s (of %s)" % (
                self.level, ", ".join(LEVELS), ", ".join(sorted(unknown)) or "-", ", ".join(GROUPS)))

    def apply(self, faults: "Faults") -> "Faults":
        ideal = Faults()
        keep = set(self.only) if self.only else set(GROUPS)
        names = [n for g, ns in GROUPS.items() if g not in keep or g in self.off for n in ns]
        return replace(faults, **{n: getattr(ideal, n) for n in names})


@dataclass
class Faults:
    """One robot's faults, drawn from FaultRanges."""
    command_delay: float = 0.0
    state_delay: float = 0.0
    backlash: float = 0.0
    torque_speed: bool = False
    compliance: float = 1.0
    link_mass: Dict[str, float] = field(default_factory=dict)     # link -> relative error
    link_com: Dict[str, tuple] = field(default_factory=dict)      # link -> (dx, dy, dz) m
    joint_offset: Dict[str, float] = field(default_factory=dict)  # joint -> rad
    pressure_noise: float = 0.0
    cell_gain: np.ndarray = field(default_factory=lambda: np.ones(8))   # left FL FR BL BR, right ...
    cell_bias: np.ndarray = field(default_factory=lambda: np.zeros(8))
    dead_cells: np.ndarray = field(default_factory=lambda: np.zeros(8, bool))
    imu_noise_scale: float = 1.0
    gyro_bias: np.ndarray = field(default_factory=lambda: np.zeros(3))
    ground_stiffness: float = 0.0
    ground_damping: float = 0.0
    ground_friction: float = 0.0
    ball_deceleration: float = 0.0

    @property
    def ideal(self):
        return self == Faults()

    def summary(self) -> dict:
        """The drawn values, for a log or a benchmark's JSON."""
        d = asdict(self)
        for k in ("cell_gain", "cell_bias", "dead_cells", "gyro_bias"):
            d[k] = np.asarray(d[k]).tolist()
        return d

    def __eq__(self, other):
        return isinstance(other, Faults) and all(
            np.array_equal(np.asarray(getattr(self, f.name)), np.asarray(getattr(other, f.name)))
            if not isinstance(getattr(self, f.name), dict) else getattr(self, f.name) == getattr(other, f.name)
            for f in fields(Faults))


def draw(ranges: FaultRanges, rng: np.random.Generator, links, joints) -> Faults:
    """One robot's faults within the ranges, for these links (with mass) and joints."""
    def u(r, size=None):
        return rng.uniform(r[0], r[1], size) if r[1] > r[0] else (np.full(size, r[0]) if size else r[0])
    return Faults(
        command_delay=float(u(ranges.command_delay)), state_delay=float(u(ranges.state_delay)),
        backlash=float(u(ranges.backlash)), torque_speed=ranges.torque_speed,
        compliance=float(u(ranges.compliance)),
        link_mass={l: float(u(ranges.mass_error)) for l in links} if ranges.mass_error != (0.0, 0.0) else {},
        link_com={l: tuple(float(v) for v in u(ranges.com_error, 3)) for l in links}
        if ranges.com_error != (0.0, 0.0) else {},
        joint_offset={j: float(u(ranges.joint_offset)) for j in joints} if ranges.joint_offset != (0.0, 0.0) else {},
        pressure_noise=float(u(ranges.pressure_noise)),
        cell_gain=1.0 + np.asarray(u(ranges.pressure_gain, 8), float),
        cell_bias=np.asarray(u(ranges.pressure_bias, 8), float),
        dead_cells=rng.random(8) < ranges.dead_cell_chance,
        imu_noise_scale=float(u(ranges.imu_noise_scale)), gyro_bias=np.asarray(u(ranges.gyro_bias, 3), float),
        ground_stiffness=float(u(ranges.ground_stiffness)), ground_damping=float(u(ranges.ground_damping)),
        ground_friction=float(u(ranges.ground_friction)), ball_deceleration=float(u(ranges.ball_deceleration)))


def faults_for(level, seed: int, links, joints) -> Faults:
    """The faults of a level ("ideal", "robot", "randomized", FaultRanges of one's own, drawn like
    "randomized", or a FaultSelection of a level's) for a reset with this seed ("robot" ignores the
    seed: always one robot)."""
    if isinstance(level, FaultSelection):
        return level.apply(faults_for(level.level, seed, links, joints))
    if isinstance(level, FaultRanges):
        ranges = level
    elif level in LEVELS:
        ranges = LEVELS[level]
    else:
        raise ValueError("realism %r is not one of %s" % (level, ", ".join(LEVELS)))
    if ranges == IDEAL:
        return Faults()
    rng = np.random.default_rng([ROBOT_SEED if level == "robot" else int(seed), 7])
    return draw(ranges, rng, sorted(links), sorted(joints))


class DelayLine:
    """Values that come out `delay` seconds after they went in (a servo bus, a sensor's latency), at
    the simulation's ticks; with no delay, what goes in comes out."""

    def __init__(self, delay: float, time_step: float):
        self.ticks = int(round(delay / time_step))
        self.queue = deque()

    def push(self, value):
        self.queue.append(value)

    def pop(self):
        """The value of `ticks` ticks ago (the oldest there is before that many have passed)."""
        while len(self.queue) > self.ticks + 1:
            self.queue.popleft()
        return self.queue[0] if self.queue else None


def backlash_target(goal: float, last_target: float, play: float) -> float:
    """Gear play: the output follows the motor only once the motor has taken up the play, so a goal
    within play/2 of where the output was driven moves it nowhere, and a farther one stops play/2 short."""
    half = 0.5 * play
    if goal > last_target + half:
        return goal - half
    if goal < last_target - half:
        return goal + half
    return last_target


def pressure_reading(loads: np.ndarray, f: Faults, unit_noise: np.ndarray) -> np.ndarray:
    """The 8 cells' readings (left FL FR BL BR, right ...) from their true loads; unit_noise: 8 standard
    normal numbers of this tick."""
    out = loads * f.cell_gain + f.cell_bias + f.pressure_noise * unit_noise
    out[f.dead_cells] = 0.0
    return out

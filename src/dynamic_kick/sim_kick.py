"""Kicks in the pybullet simulation, in-process: the same controller, stabilizer and IK library (through
its binding) as the ROS nodes, without ROS transport, so hundreds of kicks take minutes. The simulation
steps in lockstep with the controller, so the outcome does not depend on the machine's load."""
import math
from dataclasses import asdict, dataclass, field
from typing import List

import numpy as np

from .controller import KickController, Sensors
from .engine import GoalRejected, GoalUnreachable, KickGoal
from .geometry import wrap_angle
from .kinematics import IKError

UPRIGHT_LIMIT = math.radians(20.0)   # torso tilt that counts as still standing


@dataclass
class KickOutcome:
    goal: dict
    status: str                      # "kicked", "rejected", "unreachable"
    reason: str = ""
    kicking_foot: str = ""
    duration: float = 0.0            # planned kick duration (s)
    ball_hit: bool = False
    ball_speed: float = 0.0          # peak ball speed after contact (m/s)
    ball_direction: float = float("nan")   # direction the ball rolled, base_footprint yaw (rad)
    direction_error: float = float("nan")  # |achieved - requested| (deg)
    ball_distance: float = 0.0       # how far the ball rolled by the end of the run (m)
    max_tilt: float = 0.0            # largest torso tilt until the run ended (deg)
    fell: bool = False
    ik_failures: int = 0
    frames: List[str] = field(default_factory=list)

    @property
    def success(self):
        return (self.status == "kicked" and self.ball_hit and not self.fell
                and self.direction_error <= 15.0)

    def as_dict(self):
        d = asdict(self)
        d["success"] = self.success
        return d


def sensors_of(sim):
    names, pos, _vel, _eff = sim.joint_states()
    left, right = sim.foot_pressure()
    q, gyro, _acc = sim.imu()
    return Sensors(t=sim.time, joints=dict(zip(names, pos)), pressure={"left": left, "right": right},
                   pressure_stamp=sim.time, imu_orientation=q, imu_angular_velocity=gyro)


def stand(sim, seconds):
    for _ in range(int(round(seconds / sim.time_step))):
        sim.step()


class DynamicKick:
    """The dynamic kick as a simulation run drives it: controller (engine + stabilizer) and the IK."""

    def __init__(self, controller: KickController):
        self.controller = controller
        self.ik_failures = 0

    def start(self, goal: KickGoal, sensors: Sensors):
        """(kicking foot, duration); raises GoalRejected / GoalUnreachable."""
        self.ik_failures = 0
        plan = self.controller.start(goal, sensors)
        return plan.kicking_foot, plan.end_time - plan.start_time

    def joint_goals(self, sensors: Sensors):
        """The leg joint goals for this tick, or None (nothing to send)."""
        cmd = self.controller.step(sensors)
        if cmd is None:
            return None
        try:
            return self.controller.kinematics.solve(cmd.support, cmd.trunk, cmd.flying_foot)
        except IKError:
            self.ik_failures += 1   # the servos hold their last goals
            return None


def run_kick(sim, kick, goal: KickGoal, settle_before=0.5, after=2.0,
             ball_offset=(0.0, 0.0), push=None, render_every=None, render_prefix=None,
             roll_until=None) -> KickOutcome:
    """Reset the sim with the ball at the goal's position (plus ball_offset: the goal is wrong by that
    much), stand, kick, and watch `after` seconds past the kick's end (longer while the ball still rolls
    and roll_until metres are not reached). push = (time after start, force xyz, duration).
    `kick`: a KickController (the dynamic kick), or anything with start(goal, sensors) and
    joint_goals(sensors) such as DynamicKick or animation.AnimationKick."""
    if isinstance(kick, KickController):
        kick = DynamicKick(kick)
    sim.reset(ball_position=(goal.ball_x + ball_offset[0], goal.ball_y + ball_offset[1]))
    stand(sim, settle_before)
    outcome = KickOutcome(goal=asdict(goal), status="kicked")
    ball0 = np.array(sim.ball_state()[0])
    fp_x, fp_y, fp_yaw = sim.base_footprint()
    try:
        outcome.kicking_foot, outcome.duration = kick.start(goal, sensors_of(sim))
    except GoalRejected as e:
        outcome.status, outcome.reason = "rejected", str(e)
        return outcome
    except GoalUnreachable as e:
        outcome.status, outcome.reason = "unreachable", str(e)
        return outcome
    t_start = sim.time
    t_end = t_start + outcome.duration + after
    frame = 0
    peak_speed = 0.0
    while True:
        goals = kick.joint_goals(sensors_of(sim))
        if goals is not None:
            sim.set_joint_goals(goals)
        if push is not None and abs(sim.time - t_start - push[0]) < sim.time_step / 2:
            sim.push(push[1], push[2])
        sim.step()
        tilt = sim.torso_tilt()
        outcome.max_tilt = max(outcome.max_tilt, math.degrees(tilt))
        if tilt > UPRIGHT_LIMIT:
            outcome.fell = True
        pos, vel = sim.ball_state()
        speed = math.hypot(vel[0], vel[1])
        peak_speed = max(peak_speed, speed)
        moved = np.array(pos) - ball0
        if render_every and frame % render_every == 0:
            path = "%s%04d.png" % (render_prefix, frame // render_every)
            sim.render(path)
            outcome.frames.append(path)
        frame += 1
        rolling = roll_until is not None and speed > 0.05 and math.hypot(*moved[:2]) < roll_until
        if sim.time >= t_end and not (rolling and sim.time < t_end + 10.0):
            break
        if outcome.fell and sim.time > t_start + outcome.duration:
            break
    outcome.ik_failures = getattr(kick, "ik_failures", 0)
    dist = math.hypot(moved[0], moved[1])
    outcome.ball_distance = dist
    outcome.ball_speed = peak_speed
    outcome.ball_hit = dist > 0.05
    if outcome.ball_hit:
        outcome.ball_direction = wrap_angle(math.atan2(moved[1], moved[0]) - fp_yaw)
        outcome.direction_error = abs(math.degrees(wrap_angle(outcome.ball_direction - goal.kick_yaw)))
    return outcome

"""Kicks in the pybullet simulation, in-process: the same controller, stabilizer and IK library (through
its binding) as the ROS nodes, without ROS transport, so hundreds of kicks take minutes. The simulation
steps in lockstep with the controller, so the outcome does not depend on the machine's load."""
import math
from dataclasses import asdict, dataclass, field, replace
from typing import List, Optional

import numpy as np

from .controller import KickController, Sensors
from .engine import GoalRejected, GoalUnreachable, KickGoal
from .geometry import wrap_angle
from .kick_session import UNREACHABLE, KickSession
from .kinematics import IKError

UPRIGHT_LIMIT = math.radians(20.0)   # torso tilt that counts as still standing
# a fall is dated (KickOutcome.fall_phase, fall_time, fall_side) where the tilt first passed this on
# its way to UPRIGHT_LIMIT: where the robot started to go over, not where it lay
TIPPING_TILT = math.radians(10.0)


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
    leg_contacts: int = 0            # simulation ticks in which the two legs touched
    leg_contact_links: List[str] = field(default_factory=list)   # "l_foot/r_foot": which links touched
    frames: List[str] = field(default_factory=list)
    contact_time: Optional[float] = None   # a rolling ball: when its velocity jumped (s after the kick's start)
    result: str = ""                 # how the goal ended: "succeeded", "aborted", ... ("" not yet)
    result_reason: str = ""
    # m: the largest excess of the closed loop's capture point past the support sole's edge (capture.py)
    # over the kick's single support; None: not watched (another mode, no IMU)
    capture_excess: Optional[float] = None
    capture_side: str = ""
    # a fall: the kick's phase and the time after its start when the tilt last passed TIPPING_TILT
    # before it fell, and the side the torso went over to (of the support foot: "front", "back",
    # "outer side", "flying foot's side")
    fall_phase: str = ""
    fall_time: Optional[float] = None
    fall_side: str = ""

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


class HoldingIK:
    """The IK stage as the IK node runs it: the support leg and the flying leg from the command; when
    a pose cannot be solved, the last good joint goals again (the servos hold)."""

    def __init__(self, kinematics):
        self.kinematics = kinematics
        self.failures = 0

    def start(self):
        """A new kick: the warm start is forgotten (the IK node resets it while no kick runs)."""
        self.failures = 0
        self.kinematics.ik.reset_warm_start()

    def joint_goals(self, cmd):
        try:
            return self.kinematics.solve(cmd.support, cmd.trunk, cmd.flying_foot)
        except IKError:
            self.failures += 1
            return None


class DynamicKick:
    """The dynamic kick as a simulation run drives it: the same KickSession (sensors, goal life cycle,
    control steps) as the ROS kick node, and the IK stage as the IK node runs it."""

    def __init__(self, controller: KickController):
        self.session = KickSession(controller)
        self.ik = HoldingIK(controller.kinematics)
        self.kicks = 0
        self.ended = None            # the running goal's last event (GoalEvent): how it ended

    @property
    def ik_failures(self):
        return self.ik.failures

    def _feed(self, s: Sensors):
        session = self.session
        session.on_joints(list(s.joints), list(s.joints.values()), s.t)
        if s.pressure is not None:
            session.on_pressure(s.pressure["left"], s.pressure["right"], s.pressure_stamp)
        if s.imu_orientation is not None:
            session.on_imu(s.imu_orientation, s.imu_angular_velocity or (0.0, 0.0, 0.0), s.t)

    def start(self, goal: KickGoal, sensors: Sensors):
        """(kicking foot, duration); raises GoalRejected / GoalUnreachable."""
        self._feed(sensors)
        self.ik.start()
        self.kicks += 1
        self.ended = None
        event = self.session.submit("kick-%d" % self.kicks, goal, sensors.t)[0]
        if event.status == "rejected":
            raise (GoalUnreachable if event.code == UNREACHABLE else GoalRejected)(event.reason)
        plan = self.session.controller.plan
        return plan.kicking_foot, plan.end_time - plan.start_time

    def joint_goals(self, sensors: Sensors):
        """The leg joint goals for this tick, or None (nothing to send)."""
        self._feed(sensors)
        out = self.session.step(sensors.t)
        for event in out.events:
            if event.status != "accepted":
                self.ended = event
        cmd = out.command
        return None if cmd is None else self.ik.joint_goals(cmd)


def _running_phase(kick):
    """The running kick's phase (its last command's), "" for a kick without one (an animation)."""
    cmd = getattr(getattr(getattr(kick, "session", None), "controller", None), "last_command", None)
    return cmd.phase if cmd is not None else ""


def _lean_side(sim, yaw, kicking_foot):
    """Which way the torso leans, of the support foot (the one not kicking): front, back, outer side or
    the flying foot's side (base_link's z axis over the ground, in the kick's base_footprint)."""
    _, (x, y, z, w) = sim.robot_state()[0]
    ux, uy = 2 * (x * z + w * y), 2 * (y * z - w * x)        # R[0, 2], R[1, 2]
    c, s = math.cos(yaw), math.sin(yaw)
    fwd, left = c * ux + s * uy, -s * ux + c * uy
    if abs(fwd) >= abs(left):
        return "front" if fwd > 0 else "back"
    outer_left = kicking_foot == "right"          # the left foot supports: its outer side is +y
    return "outer side" if (left > 0) == outer_left else "flying foot's side"


def ball_in_footprint(sim):
    """(position xy, velocity xy) of the ball in base_footprint (what a perfect ball estimate says)."""
    (px, py, _), (vx, vy, _) = sim.ball_state()
    fx, fy, fyaw = sim.base_footprint()
    c, s = math.cos(fyaw), math.sin(fyaw)
    dx, dy = px - fx, py - fy
    return (c * dx + s * dy, -s * dx + c * dy), (c * vx + s * vy, -s * vx + c * vy)


def run_kick(sim, kick, goal: KickGoal, settle_before=0.5, after=2.0,
             ball_offset=(0.0, 0.0), push=None, render_every=None, render_prefix=None,
             roll_until=None, seed=None, ball_velocity=None) -> KickOutcome:
    """Reset the sim with the ball at the goal's position (plus ball_offset: the goal is wrong by that
    much), stand, kick, and watch `after` seconds past the kick's end (longer while the ball still rolls
    and roll_until metres are not reached). push = (time after start, force xyz, duration).
    `kick`: a KickController (the dynamic kick), or anything with start(goal, sensors) and
    joint_goals(sensors) such as DynamicKick or animation.AnimationKick. seed: the sensor noise's seed
    for this run (None: the simulation's stream goes on).
    ball_velocity (vx, vy) in base_footprint: a rolling ball, set rolling from the goal's position
    when the robot has stood settle_before; the goal then carries the ball's position and velocity
    in base_footprint then, and the ball's direction, speed and distance count from the contact."""
    if isinstance(kick, KickController):
        kick = DynamicKick(kick)
    moving_ball = ball_velocity is not None and math.hypot(*ball_velocity) > 0
    sim.reset(ball_position=(goal.ball_x + ball_offset[0], goal.ball_y + ball_offset[1]), seed=seed)
    stand(sim, settle_before)
    if moving_ball:
        sim.roll_ball(ball_velocity)
        (bx, by), (vx, vy) = ball_in_footprint(sim)
        goal = replace(goal, ball_x=bx - ball_offset[0], ball_y=by - ball_offset[1], ball_vx=vx, ball_vy=vy,
                       stamp=sim.time)
    outcome = KickOutcome(goal=asdict(goal), status="kicked")
    ball0 = np.array(sim.ball_state()[0])
    last_velocity = np.array(sim.ball_state()[1][:2])
    fp_x, fp_y, fp_yaw = sim.base_footprint()
    try:
        outcome.kicking_foot, outcome.duration = kick.start(goal, sensors_of(sim))
    except GoalRejected as e:
        outcome.status, outcome.reason = "rejected", str(e)
        return outcome
    except GoalUnreachable as e:
        outcome.status, outcome.reason = "unreachable", str(e)
        return outcome
    # over ROS the goal arrives between two ticks: the plan is made from the last tick's sensors and
    # its first control step answers the next tick; the same here
    sim.step()
    t_start = sim.time
    t_end = t_start + outcome.duration + after
    frame = 0
    peak_speed = 0.0
    tipping = None     # (phase, time, side) where the tilt last passed TIPPING_TILT
    while True:
        goals = kick.joint_goals(sensors_of(sim))
        if goals is not None:
            sim.set_joint_goals(goals)
        if push is not None and abs(sim.time - t_start - push[0]) < sim.time_step / 2:
            sim.push(push[1], push[2])
        sim.step()
        touching = sim.leg_contacts()
        if touching:
            outcome.leg_contacts += 1
            for a, b in touching:
                if "%s/%s" % (a, b) not in outcome.leg_contact_links:
                    outcome.leg_contact_links.append("%s/%s" % (a, b))
        tilt = sim.torso_tilt()
        outcome.max_tilt = max(outcome.max_tilt, math.degrees(tilt))
        if tilt <= TIPPING_TILT:
            tipping = None
        elif tipping is None and not outcome.fell:
            tipping = (_running_phase(kick), sim.time - t_start, _lean_side(sim, fp_yaw, outcome.kicking_foot))
        if tilt > UPRIGHT_LIMIT and not outcome.fell:
            outcome.fell = True
            outcome.fall_phase, outcome.fall_time, outcome.fall_side = tipping
        pos, vel = sim.ball_state()
        speed = math.hypot(vel[0], vel[1])
        if moving_ball and outcome.contact_time is None:
            # the rolling ball loses 0.3 m/s^2 x 2 ms a tick: a jump in its velocity is the contact
            if np.linalg.norm(np.array(vel[:2]) - last_velocity) > 0.02:
                outcome.contact_time = sim.time - t_start
                ball0 = np.array(pos)
            last_velocity = np.array(vel[:2])
        if not moving_ball or outcome.contact_time is not None:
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
    ended = getattr(kick, "ended", None)
    if ended is not None:
        outcome.result, outcome.result_reason = ended.status, ended.reason
    watch = getattr(getattr(getattr(kick, "session", None), "controller", None), "stabilizer", None)
    watch = getattr(watch, "watch", None)
    if watch is not None and math.isfinite(watch.max_excess):
        outcome.capture_excess, outcome.capture_side = float(watch.max_excess), watch.max_side
    dist = math.hypot(moved[0], moved[1])
    outcome.ball_distance = dist
    outcome.ball_speed = peak_speed
    outcome.ball_hit = dist > 0.05 and (not moving_ball or outcome.contact_time is not None)
    if outcome.ball_hit:
        outcome.ball_direction = wrap_angle(math.atan2(moved[1], moved[0]) - fp_yaw)
        outcome.direction_error = abs(math.degrees(wrap_angle(outcome.ball_direction - goal.kick_yaw)))
    return outcome

"""One control step of the kick: engine sample -> stabilizer -> the poses for the IK.

Shared by the ROS kick node and the in-process simulation runs (benchmarks, tests), so both run the
same code. Plain Python; the kinematics object is dynamic_kick.kinematics.Kinematics or a stand-in
with the same methods.
"""
import math
from dataclasses import dataclass, replace
from typing import Dict, Optional

import numpy as np

from .engine import GoalRejected, KickEngine, KickGoal, KickParams, KickPlan, stop_plan
from .geometry import inverse, tilt_of_quaternion
from .pressure import centre_of_pressure
from .robot_config import GRAVITY, RobotConfig
from .stabilizer import Stabilizer, StabilizerInput, StabilizerParams, trunk_in_sole_roll_pitch
from .settle import Settle
from .sole_flattening import SoleFlattening
from .support_yaw import SupportYaw
from .touchdown import Touchdown

SINGLE_SUPPORT_PHASES = ("raise_foot", "windup", "kick", "move_back", "lower_foot")


@dataclass
class Sensors:
    t: float
    joints: Dict[str, float]
    pressure: Optional[Dict[str, list]] = None     # side -> 4 cleat loads (N), FootPressure order
    pressure_stamp: Optional[float] = None
    imu_orientation: Optional[tuple] = None         # (x, y, z, w) in the world
    imu_angular_velocity: Optional[tuple] = None    # (x, y, z) rad/s in the IMU frame


@dataclass
class Command:
    t: float
    phase: str
    support: str
    trunk: np.ndarray            # stabilized base_link pose in the support sole frame
    flying_foot: np.ndarray
    planned_trunk: np.ndarray
    com: np.ndarray
    cop: Optional[np.ndarray]
    stabilizer_target: np.ndarray
    stabilizer_mode: str
    done: bool
    fell: bool = False           # the torso tilted past fall_tilt: the kick was given up
    # the closed loop found the balance lost (capture.py): why; the kick was given up at this step and
    # the flying foot is being put down (stop_plan hurry)
    balance_lost: Optional[str] = None
    touchdown: Optional[str] = None   # how lower_foot ended (touchdown.py), once it has
    support_yaw: float = 0.0     # rad the flying foot was turned back by (the support sole's turn)


def roll_pitch_of_quaternion(x, y, z, w):
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    return roll, pitch


class KickController:
    def __init__(self, robot: RobotConfig, kinematics, engine_params: KickParams = None,
                 stabilizer_params: StabilizerParams = None, reachability=None):
        self.robot = robot
        self.kinematics = kinematics
        # with the in-process robot model the engine checks every plan it returns in full (IK, limits,
        # the legs' self-collision at min_leg_distance, the same LegTrajectoryChecker as the IK node):
        # a further reachability check then only when one is given (the IK node's service); without
        # that model, the kinematics' check
        servos = kinematics if hasattr(kinematics, "trajectory_angles") else None
        if reachability is None and servos is None:
            reachability = getattr(kinematics, "check", None)
        self.engine = KickEngine(robot, engine_params, reachability=reachability,
                                 com_model=getattr(kinematics, "com_for_poses", None), servos=servos)
        self.stabilizer = Stabilizer(stabilizer_params or StabilizerParams.from_dict(robot.kick_defaults),
                                     plates={side: robot.plate(side) for side in ("left", "right")})
        self.cleats = {side: robot.cleat_positions(side) for side in ("left", "right")}
        # the support foot turning on the ground: the flying foot held on its direction in the world;
        # per kick (begin), pivoting on the support plate's centre while no CoP is measured
        self.support_yaw: Optional[SupportYaw] = None
        self.plan: Optional[KickPlan] = None
        self.next_plan: Optional[KickPlan] = None   # a replanned kick, taking over at its start time
        self.starting = False                        # begin() was called, no step since
        self.last_command: Optional[Command] = None  # the running kick's last command
        self.held_time = 0.0                         # s the running plans were moved later by holds
        # lower_foot ends on the flying foot's load; without a mass model (a stand-in), on the clock
        mass = kinematics.total_mass() if hasattr(kinematics, "total_mass") else None
        self.weight = mass * GRAVITY if mass else None
        self.touchdown: Optional[Touchdown] = None   # per kick (begin), with the kick's parameters
        self.last_step_t: Optional[float] = None
        self.settle: Optional[Settle] = None         # after the plan's end: balancing on until quiet
        self.log: Optional[list] = None              # a list: every command is appended (balance plots)
        self.balance_lost: Optional[str] = None      # the running kick was given up: balance lost (why)
        # the support sole flat before it carries the robot alone (closed loop, both feet down)
        self.flattening = SoleFlattening(self.stabilizer.params, robot, self.weight) if self.weight else None

    @property
    def active(self):
        return self.plan is not None

    @property
    def first_command_due(self) -> bool:
        """A kick from standing has begun and has given no command yet: its first step is due now (a
        transport steps at once when its plan is committed, not at its next tick)."""
        return self.plan is not None and self.starting

    def plan_kick(self, goal: KickGoal, sensors: Sensors) -> KickPlan:
        """A kick from the robot's measured stance, not started yet (raises GoalRejected /
        GoalUnreachable). Reads no controller state: it may run beside the control loop."""
        left, right = self.kinematics.soles_in_base(sensors.joints)
        # CoM relative to base_link, in the soles' axes (they are parallel when standing): the plan
        # puts the CoM over the stabilizing point, the stabilizer corrects what this estimate misses
        bias = (self.kinematics.com_in_support("left", sensors.joints)[:2]
                - inverse(left)[:2, 3])
        return self.engine.plan(goal, left, right, t0=sensors.t, com_bias=bias)

    def begin(self, plan: KickPlan):
        """Start a kick planned from standing: it begins at the next control step (the robot stood
        still while it was planned, even if the clock ran on meanwhile)."""
        self.plan, self.next_plan = plan, None
        self.starting = True
        self.last_command = None
        self.stabilizer.reset()
        self.last_step_t = None
        self.settle = None
        self.balance_lost = None
        if self.flattening is not None:
            self.flattening.reset()
        if self.weight:
            self.touchdown = Touchdown(self.engine.params, self.weight)   # the kick's own parameters
        plate = self.robot.plate(plan.support)
        self.support_yaw = SupportYaw(self.stabilizer.params, (plate.x, plate.y))

    def start(self, goal: KickGoal, sensors: Sensors) -> KickPlan:
        """Plan a kick and start it."""
        self.begin(self.plan_kick(goal, sensors))
        return self.plan

    def retarget(self, goal: KickGoal, t: float) -> KickPlan:
        """Re-aim the running kick at a new goal from time t (raises when it is too late or out of
        reach). t may lie ahead: the running plan goes on until then, so the replanning can run
        beside the control loop (see switch_at)."""
        plan = self.engine.replan(goal, self.plan, t)
        self.switch_at(plan, self.plan)
        return plan

    def switch_at(self, plan: KickPlan, replanned_from: KickPlan):
        """Take `plan` (replanned from `replanned_from`) over at its start time."""
        if self.plan is not replanned_from:
            raise GoalRejected("the kick changed while the new goal was planned; send it again")
        self.next_plan = plan

    def cancel(self, t: float):
        """Bring the flying foot down and the trunk back, smoothly, from wherever the kick is."""
        if self.plan is not None:
            self.plan, self.next_plan = stop_plan(self.engine, self.plan, t + self.lead), None
            self.settle = None

    def hold(self, t: float) -> Optional[Command]:
        """The kick waits where it is (no fresh joint readings to control with): the plans move later
        by the time since the last step and the last command is given again; None before the kick's
        first step (it then starts later)."""
        last = self.last_command
        if self.plan is None or last is None or self.starting:
            return None
        dt = t - last.t
        if dt > 0:
            self.plan.shift(dt)
            if self.next_plan is not None:
                self.next_plan.shift(dt)
            self.held_time += dt
        self.last_command = replace(last, t=t)
        return self.last_command

    def step(self, s: Sensors) -> Optional[Command]:
        if self.next_plan is not None and s.t >= self.next_plan.start_time:
            self.plan, self.next_plan = self.next_plan, None
        plan = self.plan
        if plan is None:
            return None
        if self.starting:
            self.starting = False
            delay = plan.first_step_delay(s.t)
            if delay > 0:
                plan.shift(delay)
        # (once the plan has ended the foot stays as its touchdown left it)
        if self.settle is None:
            touch = self._touchdown(plan, s)
        else:
            touch = self.touchdown.state if self.touchdown is not None else None
        self.last_step_t = s.t
        sample = self._sample(plan, s.t)
        support = plan.support
        flying = sample.flying_foot
        if touch is not None:
            if touch.waiting:          # the clock waits at lower_foot's end, the foot goes on down
                sample.phase, sample.done = "lower_foot", False
            if touch.dz:
                flying = flying.copy()
                flying[2, 3] += touch.dz
        if sample.done and self.settle is None:
            self.settle = Settle(self.stabilizer.params, s.t)
        sole = self.kinematics.sole_in_base(support, s.joints)     # once a step: the CoM and the IMU use it
        com = self.kinematics.com_in_support(support, s.joints, sole)
        cop = None
        if s.pressure is not None:
            cop = centre_of_pressure(s.pressure[support], self.cleats[support])
        rpy = rates = None
        if s.imu_orientation is not None:
            rpy = np.array(roll_pitch_of_quaternion(*s.imu_orientation))
            w = s.imu_angular_velocity or (0.0, 0.0, 0.0)
            rates = np.array([w[0], w[1]])
        measured = StabilizerInput(t=s.t, com=com, single_support=sample.phase in SINGLE_SUPPORT_PHASES,
                                   cop=cop, cop_stamp=s.pressure_stamp, trunk_rpy=rpy, trunk_rates=rates,
                                   trunk_model_rpy=None if rpy is None else trunk_in_sole_roll_pitch(sole),
                                   flying_y=float(flying[1, 3]))
        fade = 1.0
        if self.settle is not None:
            # the plan has ended: balancing on until the robot is quiet, then the corrections fade out
            fade = self.settle.update(s.t, rates, self._both_feet_cop(s, plan, flying))
            sample.phase, sample.done = "settle", self.settle.done(s.t)
        trunk = self.stabilizer.update(sample.trunk, measured, fade=fade, com_bias=plan.com_bias_at(s.t))
        if self.flattening is not None and self.stabilizer.params.stabilizer == "closed_loop":
            self.flattening.params = self.stabilizer.params
            flat = self.flattening.update(s.t, support, not measured.single_support,
                                          None if s.pressure is None else s.pressure[support], com,
                                          s.pressure_stamp,
                                          None if s.pressure is None else s.pressure[plan.kicking_foot])
            if flat[0] or flat[1]:
                # the support foot turned by its ankle: the rest of the robot the other way
                rest = inverse(self.kinematics.ankle_turn(support, s.joints, fade * flat[0], fade * flat[1], sole))
                trunk, flying = rest @ trunk, rest @ flying
        # then the support sole's turn on the ground taken back from the flying foot (its yaw)
        turn = self._support_turn(plan, sample.phase, s, sole, cop)
        if turn:
            flying = self.support_yaw.held(flying)
        if not np.all(np.isfinite(trunk)):
            # a reading the sensor checks let through made the correction NaN: the plan's trunk, and
            # the stabilizer starts over (a NaN pose would freeze the leg at the IK)
            trunk = sample.trunk
            self.stabilizer.reset()
        cmd = Command(t=s.t, phase=sample.phase, support=support, trunk=trunk,
                      flying_foot=flying, planned_trunk=sample.trunk, com=com, cop=cop,
                      stabilizer_target=self.stabilizer.target, stabilizer_mode=self.stabilizer.mode_in_use,
                      done=sample.done, touchdown=touch.touched if touch is not None else None,
                      support_yaw=turn)
        if self.log is not None:
            self.log.append(cmd)
        if s.imu_orientation is not None and tilt_of_quaternion(*s.imu_orientation) > self.engine.params.fall_tilt:
            # nothing the kick can still do: give it up and say so (the behaviour gets up)
            cmd.fell, cmd.done = True, True
            self.plan = self.next_plan = self.last_command = self.settle = None
            return cmd
        self.last_command = cmd
        if sample.done:
            self.plan = self.last_command = self.settle = None
        elif self.stabilizer.balance_lost and self.balance_lost is None and self.settle is None:
            # the ankle and the trunk cannot bring the robot back over its sole: give the kick up and
            # put the flying foot down at once, where it is (stop_plan hurry); the trunk then goes back
            self.balance_lost = cmd.balance_lost = "balance lost in %s (%s)" % (sample.phase,
                                                                              self.stabilizer.balance_lost)
            self.plan, self.next_plan = stop_plan(self.engine, plan, s.t + self.lead, hurry=True), None
        return cmd

    @property
    def lead(self) -> float:
        """s the joint goals lead the plan by: the servos' lag (servo_lag), so the legs are where the plan
        puts them at the plan's time (the foot meets the ball when and as fast as planned)."""
        return max(float(self.engine.params.servo_lag), 0.0)

    def _sample(self, plan: KickPlan, t: float):
        """The plan's poses `lead` ahead of t, its phase (what the robot is doing: the sensors' view) and
        its end at t."""
        sample = plan.sample(t + self.lead)
        sample.t, sample.phase, sample.done = t, plan.phase_at(t), t >= plan.end_time
        return sample

    def _support_turn(self, plan: KickPlan, phase: str, s: Sensors, sole: np.ndarray, cop) -> float:
        """The support sole's turn on the ground to take back from the flying foot (support_yaw.py)."""
        if self.support_yaw is None:
            return 0.0
        self.support_yaw.params = self.stabilizer.params    # tuned live: at once
        span = plan.phase_times(phase)
        progress = 0.0 if span is None or span[1] <= span[0] else (s.t - span[0]) / (span[1] - span[0])
        return self.support_yaw.update(s.t, phase, progress, s.imu_orientation, sole, cop, s.imu_angular_velocity)

    def _touchdown(self, plan: KickPlan, s: Sensors):
        """lower_foot's end from the flying foot's load (touchdown.py); may move the plan."""
        if self.touchdown is None:
            return None
        dt = 0.0 if self.last_step_t is None else max(s.t - self.last_step_t, 0.0)
        load = stamp = None
        if s.pressure is not None:
            load, stamp = float(sum(s.pressure[plan.kicking_foot])), s.pressure_stamp
        fresh = stamp is not None and s.t - stamp <= self.stabilizer.params.pressure_timeout
        return self.touchdown.update(plan, s.t, dt, load, stamp, fresh)

    def _both_feet_cop(self, s: Sensors, plan: KickPlan, flying: np.ndarray):
        """The centre of pressure of both feet (x, y) in the support sole's frame, or None."""
        if s.pressure is None:
            return None
        total, moment = 0.0, np.zeros(2)
        for side, pose in ((plan.support, None), (plan.kicking_foot, flying)):
            cop = centre_of_pressure(s.pressure[side], self.cleats[side], min_load=1e-6)
            if cop is None:
                continue
            load = sum(max(float(v), 0.0) for v in s.pressure[side])
            if pose is not None:
                cop = (pose @ np.array([cop[0], cop[1], 0.0, 1.0]))[:2]
            total += load
            moment += load * cop
        return moment / total if total > 0.0 else None

    def feedback(self, t: float):
        """(phase, percent done, kicking foot, time to contact) of the running kick."""
        plan = self.plan
        if plan is None:
            return ("done", 100.0, "", 0.0)
        total = plan.end_time - plan.start_time
        return ("settle" if self.settle is not None else plan.phase_at(t), 100.0 * min(1.0, (t - plan.start_time) / total), plan.kicking_foot,
                max(0.0, plan.t_contact - t))


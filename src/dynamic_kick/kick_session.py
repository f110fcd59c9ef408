"""The kick between its transport and the robot: sensor assembly and validation, the goal's life cycle
(accepted, replaced, canceled, finished, fell) and the control steps. Plain Python, no ROS.

The ROS kick node and the in-process simulation runs (demo, benchmarks, tests) drive this one class,
so a difference between the two can only come from the transport itself. A transport feeds it sensor
readings (`on_joints`, `on_pressure`, `on_imu`), goals (`submit`, or `snapshot` / `prepare` /
`commit` when planning runs beside the control loop) and cancels, calls `step` once per control
period, and tells its clients the `GoalEvent`s these return.
"""
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

from .controller import Command, KickController, Sensors
from .engine import GoalRejected, GoalUnreachable, KickGoal, KickParams, KickPlan

# result codes, numbered as in action/Kick.action
SUCCESS, UNREACHABLE, ABORTED, REJECTED = 0, 1, 2, 3


@dataclass
class GoalEvent:
    goal_id: str
    status: str          # "accepted", "rejected", "succeeded", "aborted" or "canceled"
    code: int = SUCCESS  # the result code (not used for "accepted")
    reason: str = ""


@dataclass
class Snapshot:
    """What planning a goal reads, taken at one instant (so planning may run beside the loop)."""
    t: float
    sensors: Sensors
    running: Optional[KickPlan]        # the kick a new goal would re-aim, or None


@dataclass
class Prepared:
    goal_id: str
    goal: KickGoal
    plan: KickPlan
    replaces: Optional[KickPlan]       # the running plan it re-aims, or None (a kick from standing)


@dataclass
class StepResult:
    command: Optional[Command] = None
    events: List[GoalEvent] = field(default_factory=list)
    notices: List[str] = field(default_factory=list)    # for the log: the stabilizer's mode changes


class KickSession:
    def __init__(self, controller: KickController):
        self.controller = controller
        self.robot = controller.robot
        self.leg_joints = [n for leg in self.robot.legs.values() for n in leg.joints]
        self.joints: Dict[str, float] = {}
        self.joints_stamp: Optional[float] = None
        self.pressure = None            # {"left": [4], "right": [4]}
        self.pressure_stamp: Optional[float] = None
        self.imu_orientation = self.imu_rates = None
        self.goal_id: Optional[str] = None      # the goal the running kick belongs to
        self.foot = ""
        self.canceling = False
        self.cancel_requested = set()           # ids canceled before their plan was committed
        self.pending_params: Optional[KickParams] = None
        self.last_t: Optional[float] = None     # the time of the last control step
        self.said_stale = False

    # ------------------------------------------------------------------ sensors
    def on_joints(self, names: Sequence[str], positions: Sequence[float], stamp: float) -> Optional[str]:
        """Merge one joint-state reading (a robot may publish its joints from several sources). A joint
        whose value is not finite keeps its last value; returns a warning then, else None."""
        bad = []
        for name, value in zip(names, positions):
            value = float(value)
            if math.isfinite(value):
                self.joints[name] = value
            else:
                bad.append(name)
        self.joints_stamp = stamp
        if bad:
            return "joint_states: %s not finite; keeping the last value" % ", ".join(bad)
        return None

    def on_pressure(self, left: Sequence[float], right: Sequence[float], stamp: float) -> Optional[str]:
        """A foot-pressure reading (4 loads per foot, FootPressure order). One with a value that is not
        finite is dropped: the pressure then ages, and the stabilizer drops the CoP loop."""
        values = [float(v) for v in list(left) + list(right)]
        if len(values) != 8 or not all(math.isfinite(v) for v in values):
            return "foot_pressure: a reading that is not 4 finite loads per foot was dropped"
        self.pressure = {"left": values[:4], "right": values[4:]}
        self.pressure_stamp = stamp
        return None

    def on_imu(self, orientation: Sequence[float], angular_velocity: Sequence[float],
               stamp: float) -> Optional[str]:
        """An IMU reading: orientation (x, y, z, w) in the world, angular velocity in the IMU frame."""
        values = [float(v) for v in list(orientation) + list(angular_velocity)]
        norm = math.sqrt(sum(v * v for v in values[:4])) if len(values) == 7 else float("nan")
        if not all(math.isfinite(v) for v in values) or not norm > 0.5:
            return "imu/data: a reading with numbers that are not finite (or no orientation) was dropped"
        self.imu_orientation = tuple(v / norm for v in values[:4])
        self.imu_rates = tuple(values[4:])
        return None

    def missing_leg_joints(self) -> List[str]:
        return [n for n in self.leg_joints if n not in self.joints]

    def sensors(self, t: float) -> Sensors:
        return Sensors(t=t, joints=dict(self.joints), pressure=self.pressure,
                       pressure_stamp=self.pressure_stamp, imu_orientation=self.imu_orientation,
                       imu_angular_velocity=self.imu_rates)

    # ------------------------------------------------------------------ goals
    @property
    def active(self) -> bool:
        return self.controller.active

    def snapshot(self, t: float) -> Snapshot:
        """Planning's inputs at time t (raises GoalRejected when no goal can be planned now)."""
        missing = self.missing_leg_joints()
        if missing:
            raise GoalRejected("no joint_states received yet for %s" % ", ".join(missing))
        if self.controller.active and self.canceling:
            raise GoalRejected("the last kick is being canceled; send the goal again once it has ended")
        return Snapshot(t=t, sensors=self.sensors(t),
                        running=self.controller.plan if self.controller.active else None)

    def prepare(self, goal_id: str, goal: KickGoal, snap: Snapshot, lead: float = 0.0) -> Prepared:
        """Plan the goal from the snapshot (raises GoalRejected / GoalUnreachable). Changes nothing, so
        it may run beside the control loop; a re-aimed kick then takes over `lead` s after the
        snapshot, and the control loop runs the old plan until then."""
        if snap.running is not None:
            plan = self.controller.engine.replan(goal, snap.running, snap.t + lead)
        else:
            plan = self.controller.plan_kick(goal, snap.sensors)
        return Prepared(goal_id=goal_id, goal=goal, plan=plan, replaces=snap.running)

    def commit(self, prepared: Prepared, now: Optional[float] = None) -> List[GoalEvent]:
        """Start the prepared plan (the first control step starts a kick from standing; a re-aimed
        one takes over at its start time). `now`: the control loop's time, when planning ran beside
        it (a plan whose take-over time has passed is refused)."""
        gid = prepared.goal_id
        if gid in self.cancel_requested:
            self.cancel_requested.discard(gid)
            return [GoalEvent(gid, "canceled", ABORTED, "canceled before the kick started; nothing moved")]
        try:
            if prepared.replaces is not None:
                if now is not None and now >= prepared.plan.start_time:
                    raise GoalRejected("re-planning took longer than the kick could wait; the kick goes "
                                       "on toward the old goal")
                self.controller.switch_at(prepared.plan, prepared.replaces)
            elif self.controller.active:
                raise GoalRejected("another kick started while this goal was planned; send it again")
            else:
                self.controller.begin(prepared.plan)
        except GoalRejected as e:
            return [GoalEvent(gid, "rejected", REJECTED, str(e))]
        events = [GoalEvent(gid, "accepted", reason="kicking with the %s foot" % prepared.plan.kicking_foot)]
        if self.goal_id is not None and self.goal_id != gid:
            events.append(GoalEvent(self.goal_id, "aborted", ABORTED, "replaced by a newer goal"))
        self.goal_id, self.foot = gid, prepared.plan.kicking_foot
        return events

    def submit(self, goal_id: str, goal: KickGoal, t: float) -> List[GoalEvent]:
        """Plan and start a goal at once (lockstep simulation, in-process runs)."""
        try:
            return self.commit(self.prepare(goal_id, goal, self.snapshot(t)))
        except GoalRejected as e:
            return [GoalEvent(goal_id, "rejected", REJECTED, str(e))]
        except GoalUnreachable as e:
            return [GoalEvent(goal_id, "rejected", UNREACHABLE, str(e))]

    def cancel(self, goal_id: str) -> List[GoalEvent]:
        """Cancel a goal: the running kick brings its foot down and the trunk back (its result comes
        when it has), a goal still being planned never starts."""
        if goal_id != self.goal_id or not self.controller.active:
            self.cancel_requested.add(goal_id)
            return []
        self.canceling = True
        t = self.last_t if self.last_t is not None else self.joints_stamp
        self.controller.cancel(t)
        return []

    def set_engine_params(self, params: KickParams):
        """Engine parameters apply from the next kick (a running kick keeps its plan)."""
        if self.controller.active:
            self.pending_params = params
        else:
            self.controller.engine.params = params

    # ------------------------------------------------------------------ control
    def step(self, t: float) -> StepResult:
        """One control step at time t (the sensors' time in lockstep, the clock's on a timer)."""
        self.last_t = t
        out = StepResult()
        if not self.controller.active:
            return out
        cmd = self.controller.step(self.sensors(t))
        out.command = cmd
        stale = self.controller.stabilizer.pressure_stale
        if stale != self.said_stale:
            out.notices.append("foot_pressure is older than pressure_timeout; the stabilizer runs without "
                               "the CoP loop (%s)" % cmd.stabilizer_mode if stale else
                               "foot_pressure is fresh again; closed loop")
            self.said_stale = stale
        if cmd.fell:
            out.events.append(self._finish(ABORTED, "aborted", "the robot fell during the kick (torso tilted "
                                                                "more than fall_tilt)"))
        elif cmd.done:
            if self.canceling:
                out.events.append(self._finish(ABORTED, "canceled", "canceled: the foot was brought down, "
                                                                     "the robot stands"))
            else:
                out.events.append(self._finish(SUCCESS, "succeeded", "kicked with the %s foot" % self.foot))
        return out

    def _finish(self, code, status, reason) -> GoalEvent:
        event = GoalEvent(self.goal_id or "", status, code, reason)
        self.goal_id, self.canceling = None, False
        if self.pending_params is not None:
            self.controller.engine.params, self.pending_params = self.pending_params, None
        return event

    def feedback(self, t: float):
        """(phase, percent done, kicking foot, time to contact) of the running kick."""
        return self.controller.feedback(t)

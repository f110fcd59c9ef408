"""The kick between its transport and the robot: sensor assembly and validation, the goal's life cycle
(accepted, replaced, canceled, finished, fell) and the control steps. Plain Python, no ROS.

The ROS kick node and the in-process simulation runs (demo, benchmarks, tests) drive this one class,
so a difference between the two can only come from the transport itself. A transport feeds it sensor
readings (`on_joints`, `on_pressure`, `on_imu`), goals (`submit`, or `snapshot` / `prepare` /
`commit` when planning runs beside the control loop) and cancels, calls `step` once per control
period, and tells its clients the `GoalEvent`s these return.

Sensor readings are checked as they come (sensor_inputs.py: a bad reading is dropped and counted,
never used; each joint keeps its own stamp). During a kick, a control step whose leg joints
are older than `joint_timeout` holds (the command and the plan's clock stay where they are, said
once); leg joints or an IMU without a good reading for `sensor_timeout` end the kick safely (foot
down, trunk back), ABORTED with the reason. Foot pressure is optional: stale, the stabilizer runs
without its CoP loop.
"""
import math
from dataclasses import dataclass, field, fields
from typing import List, Optional, Sequence

from .controller import Command, KickController
from .engine import GoalRejected, GoalUnreachable, KickGoal, KickParams
from .geometry import tilt_of_quaternion, wrap_angle, yaw_of_quaternion
from .pressure import MIN_LOAD
from .planner import PlannerDied, Prepared, Snapshot, prepare
from .replan_lead import ReplanLead
from .sensor_inputs import SensorInputs, names_of

# result codes, numbered as in action/Kick.action
SUCCESS, UNREACHABLE, ABORTED, REJECTED = 0, 1, 2, 3

STALE_NOTICE_AFTER = 0.1          # s: the pressure is said stale once it has been so this long (a reading
                                  # missing for a tick or two would flood the log every 2 ms)


@dataclass
class SensorParams:
    """How long the kick waits for its sensors (the dynamic_reconfigure `sensors` group)."""
    joint_timeout: float = 0.05   # s: a control step whose leg joints are older holds the kick
    sensor_timeout: float = 0.25  # s: leg joints or IMU without a good reading this long end it safely

    @classmethod
    def from_dict(cls, values):
        names = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in values.items() if k in names})


def direction_in_base(goal_q, frame_q) -> float:
    """The kick direction in the base frame, wrapped to -pi..pi, for a goal direction `goal_q` (x, y,
    z, w) given in a frame whose rotation in the base frame is `frame_q`: the goal's yaw (only its
    yaw counts) as a rotation about the goal frame's z, composed with the frame's rotation (a
    quaternion product), then the heading of the composed x axis on the ground. Raises GoalRejected
    when that axis is vertical (a frame lying on its side)."""
    yaw = yaw_of_quaternion(*goal_q)
    g = (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
    fx, fy, fz, fw = frame_q
    gx, gy, gz, gw = g
    # q = frame * goal
    x = fw * gx + fx * gw + fy * gz - fz * gy
    y = fw * gy - fx * gz + fy * gw + fz * gx
    z = fw * gz + fx * gy - fy * gx + fz * gw
    w = fw * gw - fx * gx - fy * gy - fz * gz
    # the composed rotation's x axis (its first column), on the ground
    ax, ay = 1 - 2 * (y * y + z * z), 2 * (x * y + z * w)
    if math.hypot(ax, ay) < 1e-6:
        raise GoalRejected("the kick direction points vertically in the base frame (the goal's frame "
                           "lies on its side)")
    return wrap_angle(math.atan2(ay, ax))


@dataclass
class GoalEvent:
    goal_id: str
    status: str          # "accepted", "rejected", "succeeded", "aborted", "canceled" (or "late": plan again)
    code: int = SUCCESS  # the result code (not used for "accepted")
    reason: str = ""
    same: bool = False   # "accepted": the same goal as the running kick's, which goes on unchanged


@dataclass
class StepResult:
    command: Optional[Command] = None
    events: List[GoalEvent] = field(default_factory=list)
    notices: List[str] = field(default_factory=list)    # for the log: the stabilizer's mode changes


class KickSession:
    def __init__(self, controller: KickController, params: SensorParams = None, planner=None):
        """planner: where goals are planned (a planner.PlannerProcess), or None: in the caller's thread."""
        self.controller = controller
        self.planner = planner
        self.last_planning = None      # (wall, CPU, wait for a core) s of the last goal's planning where it ran
        self.replan_lead = ReplanLead()  # how far ahead a replan beside the running loop takes over
        self.notices: List[str] = []    # for the next step's StepResult (said outside a step)
        self.robot = controller.robot
        self.params = params or SensorParams.from_dict(self.robot.kick_defaults)
        self.inputs = SensorInputs(controller.robot, controller.kinematics, lambda: self.controller.active)
        self.goal_id: Optional[str] = None      # the goal the running kick belongs to
        self.goal: Optional[KickGoal] = None    # and that goal (as planned)
        self.foot = ""
        self.canceling = False
        self.ending_reason: Optional[str] = None   # why the running kick is being brought to an end
        self.holding = False
        self.cancel_requested = set()           # ids canceled before their plan was committed
        self.pending_params: Optional[KickParams] = None
        self.last_t: Optional[float] = None     # the time of the last control step
        self.said_stale = False
        self.stale_since: Optional[float] = None

    # ------------------------------------------------------------------ sensors
    def on_joints(self, names: Sequence[str], positions: Sequence[float], stamp: float) -> Optional[str]:
        return self.inputs.on_joints(names, positions, stamp)

    def on_pressure(self, left: Sequence[float], right: Sequence[float], stamp: float) -> Optional[str]:
        return self.inputs.on_pressure(left, right, stamp)

    def on_imu(self, orientation: Sequence[float], angular_velocity: Sequence[float],
               stamp: float, frame: str = "") -> Optional[str]:
        return self.inputs.on_imu(orientation, angular_velocity, stamp, frame)

    # ------------------------------------------------------------------ goals
    @property
    def active(self) -> bool:
        return self.controller.active

    def snapshot(self, t: float) -> Snapshot:
        """Planning's inputs at time t (raises GoalRejected when no goal can be planned now)."""
        missing = self.inputs.missing_leg_joints()
        if missing:
            raise GoalRejected("no joint_states received yet for %s" % ", ".join(missing))
        if self.inputs.imu_stamp is None:
            raise GoalRejected("no imu/data received yet")
        problem = self.inputs.problem(t, self.params.sensor_timeout)
        if problem:
            raise GoalRejected("%s; the kick needs fresh sensors to start" % problem)
        tilt = tilt_of_quaternion(*self.inputs.imu_orientation)
        if not self.controller.active and tilt > self.controller.engine.params.fall_tilt:
            raise GoalRejected("the robot is not upright (torso tilted %.0f deg, fall_tilt %.0f deg): get up "
                               "first" % (math.degrees(tilt), math.degrees(self.controller.engine.params.fall_tilt)))
        if self.controller.active and self.canceling:
            raise GoalRejected("the last kick is being canceled; send the goal again once it has ended")
        return Snapshot(t=t, sensors=self.inputs.sensors(t),
                        running=self.controller.plan if self.controller.active else None,
                        held_time=self.controller.held_time,
                        running_goal=self.goal if self.controller.active else None,
                        running_id=self.goal_id if self.controller.active else None,
                        params=self.controller.engine.params)

    def prepare(self, goal_id: str, goal: KickGoal, snap: Snapshot, lead: float = 0.0) -> Prepared:
        """Plan the goal from the snapshot (planner.prepare: raises GoalRejected / GoalUnreachable).
        Changes nothing, so it may run beside the control loop; a re-aimed kick then takes over `lead`
        s after the snapshot, and the control loop runs the old plan until then. With a planner
        process (planner.PlannerProcess) the plan is made there."""
        try:
            if self.planner is not None:
                try:
                    prepared = self.planner.prepare(goal_id, goal, snap, lead)
                except PlannerDied as e:
                    # the kick goes on without it: planned here from now on, and said so once
                    self.planner = None
                    self.notices.append("%s: goals are planned in the kick node's own process from now on" % e)
                else:
                    self.last_planning = prepared.planning
                    return prepared
            prepared = prepare(self.controller, goal_id, goal, snap, lead)
        except (GoalRejected, GoalUnreachable) as e:
            self.last_planning = getattr(e, "planning", None)
            raise
        self.last_planning = prepared.planning
        return prepared

    def commit(self, prepared: Prepared, now: Optional[float] = None, retry_late: bool = False) -> List[GoalEvent]:
        """Start the prepared plan (the first control step starts a kick from standing; a re-aimed
        one takes over at its start time). `now`: the control loop's time, when planning ran beside
        it (a plan whose take-over time has passed is refused; with `retry_late` the answer is a
        "late" event instead: plan it again, from a new snapshot, `replan_lead.lead` ahead, which has
        learned how long this one took)."""
        gid = prepared.goal_id
        if now is not None and prepared.plan is not None and prepared.replaces is not None \
                and prepared.snapshot_t is not None:
            # replans only: the same goal re-sent is answered at once and says nothing of planning's time
            self.replan_lead.record(now - prepared.snapshot_t)
        if gid in self.cancel_requested:
            self.cancel_requested.discard(gid)
            return [GoalEvent(gid, "canceled", ABORTED, "canceled before the kick started; nothing moved")]
        if prepared.plan is None:
            return self._adopt(prepared)
        try:
            if prepared.replaces is not None:
                held = self.controller.held_time - prepared.held_time
                if held > 0:
                    # the running kick held (stale joint_states) while this was planned: the new plan
                    # takes over from the same state, that much later
                    prepared.plan.shift(held)
                    prepared.held_time = self.controller.held_time
                if self.canceling:
                    raise GoalRejected("the kick is being brought to an end; send the goal again once it has "
                                       "ended")
                if now is not None and now >= prepared.plan.start_time:
                    if retry_late:
                        return [GoalEvent(gid, "late", REJECTED, "re-planned %.0f ms too late to take over"
                                          % ((now - prepared.plan.start_time) * 1e3))]
                    raise GoalRejected("re-planning took longer than the kick could wait (%.0f ms from the "
                                       "snapshot, the kick could wait %.0f); the kick goes on toward the old "
                                       "goal" % ((now - prepared.snapshot_t) * 1e3 if prepared.snapshot_t is not None
                                                 else float("nan"),
                                                 (prepared.plan.start_time - prepared.snapshot_t) * 1e3
                                                 if prepared.snapshot_t is not None else float("nan")))
                self.controller.switch_at(prepared.plan, prepared.replaces)
            elif self.controller.active:
                raise GoalRejected("another kick started while this goal was planned; send it again")
            else:
                self.controller.begin(prepared.plan)
                self.inputs.kick_dropped.clear()
        except GoalRejected as e:
            return [GoalEvent(gid, "rejected", REJECTED, str(e))]
        events = [GoalEvent(gid, "accepted", reason="kicking with the %s foot" % prepared.plan.kicking_foot)]
        if self.goal_id is not None and self.goal_id != gid:
            events.append(GoalEvent(self.goal_id, "aborted", ABORTED, "replaced by a newer goal"))
        self.goal_id, self.goal, self.foot = gid, prepared.goal, prepared.plan.kicking_foot
        return events

    def _adopt(self, prepared: Prepared) -> List[GoalEvent]:
        """The same goal again: the running kick goes on, now for the newer goal id."""
        gid = prepared.goal_id
        if not self.controller.active or self.goal_id != prepared.same_as:
            return [GoalEvent(gid, "rejected", REJECTED, "the kick changed while this goal was planned; send it "
                                                         "again")]
        if self.canceling:
            return [GoalEvent(gid, "rejected", REJECTED, "the kick is being brought to an end; send the goal "
                                                         "again once it has ended")]
        events = [GoalEvent(gid, "accepted", reason="the same goal as the running kick: it goes on, with the %s "
                                                    "foot" % self.foot, same=True)]
        if self.goal_id != gid:
            events.append(GoalEvent(self.goal_id, "aborted", ABORTED,
                                    "replaced by a newer goal (the same one: the kick goes on for it)"))
        self.goal_id = gid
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
        if not self.canceling:
            self.canceling = True
            t = self.last_t if self.last_t is not None else self.inputs.joints_stamp
            self.controller.cancel(t)
        return []

    def is_cancel_requested(self, goal_id: str) -> bool:
        return goal_id in self.cancel_requested

    def forget(self, goal_id: str):
        """A goal that was answered without a plan (its cancel request is moot)."""
        self.cancel_requested.discard(goal_id)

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
        out = StepResult(notices=self.notices)
        self.notices = []
        if not self.controller.active:
            self.holding = False
            return out
        problem = self.inputs.problem(t, self.params.sensor_timeout)
        if problem and self.ending_reason is None:
            # good data did not come back: bring the kick to its safe end (foot down, trunk back)
            self.ending_reason = problem
            out.notices.append("%s: the kick is brought to a safe end (foot down, trunk back)" % problem)
            if not self.canceling:
                self.canceling = True
                self.controller.cancel(t)
        stale = self.inputs.stale_leg_joints(t, self.params.joint_timeout)
        if stale and self.ending_reason is None:
            if not self.holding:
                out.notices.append("joint_states of %s older than joint_timeout (%.3f s): the kick holds"
                                   % (names_of(stale), self.params.joint_timeout))
                self.holding = True
            out.command = self.controller.hold(t)
            return out
        if self.holding:
            self.holding = False
            out.notices.append("joint_states fresh again: the kick goes on")
        imu_ok = self.inputs.imu_stamp is not None and t - self.inputs.imu_stamp <= self.params.sensor_timeout
        cmd = self.controller.step(self.inputs.sensors(t, imu=imu_ok))
        out.command = cmd
        if cmd is None:
            return out
        stale = self.controller.stabilizer.pressure_stale
        self.stale_since = (self.stale_since if self.stale_since is not None else t) if stale else None
        if stale and not self.said_stale and t - self.stale_since >= STALE_NOTICE_AFTER:
            out.notices.append("foot_pressure of the support foot is missing, older than pressure_timeout "
                               "or under %.0f N; the stabilizer runs without the CoP loop (%s)"
                               % (MIN_LOAD, cmd.stabilizer_mode))
            self.said_stale = True
        elif not stale and self.said_stale:
            out.notices.append("foot_pressure is fresh again; closed loop")
            self.said_stale = False
        if cmd.balance_lost and self.ending_reason is None:
            # the controller gave the kick up and is putting the foot down (the closed loop's balance
            # watch): the goal ends ABORTED with the reason once the foot is down and the trunk back
            self.ending_reason = cmd.balance_lost
            self.canceling = True
            out.notices.append("%s: the kick is given up, the flying foot put down at once" % cmd.balance_lost)
        if cmd.fell:
            lost = self.controller.balance_lost
            out.events.append(self._finish(ABORTED, "aborted", "the robot fell during the kick (torso tilted "
                                                                "more than fall_tilt)%s"
                                           % ("" if not lost else " after " + lost + " and the foot put down")))
        elif cmd.done:
            if self.ending_reason is not None and self.ending_reason == self.controller.balance_lost:
                out.events.append(self._finish(ABORTED, "aborted", "%s: the kick was given up, the foot put "
                                               "down, the robot stands" % self.ending_reason))
            elif self.ending_reason is not None:
                out.events.append(self._finish(ABORTED, "aborted", "%s: the kick was brought to a safe end, "
                                               "the foot is down, the robot stands" % self.ending_reason))
            elif self.canceling:
                out.events.append(self._finish(ABORTED, "canceled", "canceled: the foot was brought down, "
                                                                     "the robot stands"))
            else:
                out.events.append(self._finish(SUCCESS, "succeeded", "kicked with the %s foot" % self.foot))
        return out

    def _finish(self, code, status, reason) -> GoalEvent:
        if self.inputs.kick_dropped:
            reason += " (sensor readings dropped during the kick: %s)" % ", ".join(
                "%s %s %d" % (source, kind, n) for (source, kind), n in sorted(self.inputs.kick_dropped.items()))
        event = GoalEvent(self.goal_id or "", status, code, reason)
        self.goal_id, self.goal, self.canceling, self.ending_reason, self.holding = None, None, False, None, False
        self.inputs.kick_dropped.clear()
        if self.pending_params is not None:
            self.controller.engine.params, self.pending_params = self.pending_params, None
        return event

    def feedback(self, t: float):
        """(phase, percent done, kicking foot, time to contact) of the running kick."""
        return self.controller.feedback(t)

"""The kick node's goal path without a ROS graph: the node's own code (scripts/kick_node's KickNode with
GoalHandling and GoalTimelines) with its publishers and actionlib's goal handles replaced by recorders,
planning in the goal's thread (no planner process). The robot stands still (the standing pose's
sensors).

- Timer drive: no timer runs here at all, so a kick's first command can only come from the goal path
  itself: it is published as soon as the plan is committed, before the goal is answered.
- Lockstep (joint_states drive): the tick that arrives while a goal is planned is held (not answered)
  and then answered with the kick's first command, stamped with that tick; a refused goal's held tick
  gets the idle answer.
- Every goal's timeline (kick/goal_timing) has its stages in the path's order."""
import collections
import importlib.util
import os
import threading
from dataclasses import replace
from importlib.machinery import SourceFileLoader

import pytest

rospy = pytest.importorskip("rospy")
from sensor_msgs.msg import Imu, JointState  # noqa: E402

from dynamic_kick.controller import KickController  # noqa: E402
from dynamic_kick.goal_timing import STAGES, stamps_from_key_values  # noqa: E402
from dynamic_kick.kick_session import UNREACHABLE, KickSession, SensorParams  # noqa: E402
from dynamic_kick.msg import FootPressure, KickGoal as KickGoalMsg  # noqa: E402
from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_yaml  # noqa: E402
from dynamic_kick.stabilizer import StabilizerParams  # noqa: E402

_loader = SourceFileLoader("kick_node", os.path.join(PACKAGE_ROOT, "scripts", "kick_node"))
kick_node = importlib.util.module_from_spec(importlib.util.spec_from_loader("kick_node", _loader))
_loader.exec_module(kick_node)      # the node's module; its main() does not run

ROBOT = load_robot_yaml()
# in front of the right foot (as test_kick_session's), and one no leg reaches (29 cm past the toes)
KICK = (ROBOT.sole_length / 2 + 0.11, -ROBOT.foot_distance / 2, 1.0)
FAR = (0.38, -0.05, 1.0)


class Recorder:
    """A publisher: what was published, in one list shared by everything the test watches."""

    def __init__(self, log, name):
        self.log, self.name = log, name

    def publish(self, msg):
        self.log.append((self.name, msg))


class GoalHandle:
    """actionlib's ServerGoalHandle as the node uses it: the answers go to the shared log."""

    def __init__(self, log, gid, x, y, speed):
        self.log, self.gid = log, gid
        self.goal = KickGoalMsg()
        self.goal.header.frame_id = ROBOT.base_footprint
        self.goal.ball_position.x, self.goal.ball_position.y = x, y
        self.goal.kick_direction.w = 1.0
        self.goal.kick_speed = speed

    def get_goal_id(self):
        return type("GoalID", (), {"id": self.gid})()

    def get_goal(self):
        return self.goal

    def set_accepted(self, reason=""):
        self.log.append(("accepted", self.gid))

    def _end(self, status, result, reason=""):
        self.log.append((status, self.gid, result.code, reason))

    def set_rejected(self, result=None, reason=""):
        self._end("rejected", result, reason)

    def set_succeeded(self, result=None, reason=""):
        self._end("succeeded", result, reason)

    def set_aborted(self, result=None, reason=""):
        self._end("aborted", result, reason)

    def set_canceled(self, result=None, reason=""):
        self._end("canceled", result, reason)

    def publish_feedback(self, feedback):
        self.log.append(("feedback", self.gid))


def make_node(kinematics, drive):
    """A KickNode with the attributes its __init__ would give it, its outputs recorded in node.log."""
    rospy.rostime.set_rostime_initialized(True)     # rospy.Time.now(): the wall clock, no master
    node = kick_node.KickNode.__new__(kick_node.KickNode)
    node.log = []
    node.robot, node.kinematics, node.drive = ROBOT, kinematics, drive
    node.lock = threading.RLock()
    node.final_check, node.planner_mode = "in_process", "thread"
    # standing still, the CoM never comes over the support foot: the balance watch is off (as in
    # test_kick_session)
    node.controller = KickController(ROBOT, kinematics, stabilizer_params=replace(
        StabilizerParams.from_dict(ROBOT.kick_defaults), capture_abort=False))
    # a plan made on a loaded machine may take longer than joint_timeout: the sensors fed before it
    # stay fresh here (test_kick_session tests the timeouts)
    node.session = KickSession(node.controller, SensorParams(joint_timeout=10.0, sensor_timeout=10.0))
    node.handles, node.timelines, node.tick_held = {}, {}, False
    node.waiting, node.waiting_cv = collections.deque(), threading.Condition()
    node.pressure_msg = node.imu_msg = node.joints_stamp = node.last_step_stamp = None
    node.last_feedback = node.last_markers = -1e9
    node.sole_of = {side: leg.sole for side, leg in ROBOT.legs.items()}
    for name in ("poses_pub", "support_pub", "debug_pub", "plan_marker_pub", "marker_pub", "fallen_pub",
                 "timing_pub"):
        setattr(node, name, Recorder(node.log, name))
    node.fallen = False
    node.sync_sensors = drive == "joint_states"
    node.timer = node.timer_rate = None
    return node


def feed(node, stamp):
    """One tick of the robot's sensors (the standing pose, upright, loaded feet), stamped `stamp`."""
    joints = {n: 0.0 for leg in ROBOT.legs.values() for n in leg.joints}
    joints.update(ROBOT.standing_joints)
    js = JointState(name=list(joints), position=list(joints.values()))
    js.header.stamp = stamp
    fp = FootPressure(left=[9.0] * 4, right=[9.0] * 4)
    fp.header.stamp = stamp
    imu = Imu()
    imu.orientation.w = 1.0
    imu.header.stamp = stamp
    node.on_joint_states(js)
    node.on_pressure(fp)
    node.on_imu(imu)


def send(node, gid, x, y, speed):
    gh = GoalHandle(node.log, gid, x, y, speed)
    node.on_goal(gh)
    node.waiting.clear()            # the planner thread's queue: the test is that thread
    node.handle_goal(gh, received=0.0)
    node.close_timeline(gid)
    return gh


def commands(log, start=0):
    """(index in the log, LegPoses) of the kick commands (a sole frame) published from `start` on."""
    return [(i, e[1]) for i, e in enumerate(log) if i >= start and e[0] == "poses_pub" and e[1].header.frame_id]


def first(log, key):
    return next(i for i, entry in enumerate(log) if entry[:len(key)] == key)


def timeline_of(log, gid):
    """(stages in the message's order, {stage: stamp, "result": ...}) of the goal's kick/goal_timing."""
    msgs = [status for e in log if e[0] == "timing_pub" for status in e[1].status if status.hardware_id == gid]
    assert len(msgs) == 1, "one kick/goal_timing status per goal"
    pairs = [(kv.key, kv.value) for kv in msgs[0].values]
    goal_id, stamps = stamps_from_key_values(pairs)
    assert goal_id == gid and msgs[0].message == stamps["result"]
    return [k for k, _ in pairs if k in STAGES], stamps


def assert_in_path_order(timeline):
    stages, at = timeline
    assert stages == [s for s in STAGES if s in stages]
    for a, b in (("received", "picked"), ("picked", "checked"), ("checked", "snapshot"),
                 ("snapshot", "plan_start"), ("plan_start", "plan_end"), ("plan_end", "prepared"),
                 ("prepared", "answered")):
        assert at[a] <= at[b], (a, b)


def test_timer_drive_gives_the_first_command_on_commit_without_a_tick(kinematics):
    node = make_node(kinematics, "timer")
    feed(node, rospy.Time.now())            # no control step: the timer drive steps on its timer only
    assert not commands(node.log)
    send(node, "a", *KICK)
    out = commands(node.log)
    assert len(out) == 1, "the kick's first command, from the goal path (no timer runs here)"
    index, cmd = out[0]
    assert cmd.header.frame_id == ROBOT.legs["left"].sole      # kicking with the right foot
    assert index < first(node.log, ("accepted", "a")), "first the command, then the answer"
    assert not node.controller.first_command_due and node.session.goal_id == "a"
    stages, at = timeline = timeline_of(node.log, "a")
    assert at["result"] == "accepted" and "first_command" in stages and "committed" in stages
    assert_in_path_order(timeline)
    assert at["committed"] <= at["first_command"] <= at["answered"]


def test_timer_drive_unreachable_goal_gives_no_command(kinematics):
    node = make_node(kinematics, "timer")
    feed(node, rospy.Time.now())
    send(node, "far", *FAR)
    assert not commands(node.log) and not node.session.active
    assert any(e[:3] == ("rejected", "far", UNREACHABLE) for e in node.log)
    stages, at = timeline = timeline_of(node.log, "far")
    assert at["result"] == "unreachable" and "first_command" not in stages and "committed" not in stages
    assert_in_path_order(timeline)


def tick_during_planning(node, stamp):
    """session.prepare wrapped: the next tick arrives while the goal is planned; what the node published
    meanwhile is returned in the list."""
    during = []
    prepare = node.session.prepare

    def prepare_with_a_tick(*a, **k):
        before = len(node.log)
        feed(node, stamp)
        during.extend(node.log[before:])
        return prepare(*a, **k)
    node.session.prepare = prepare_with_a_tick
    return during


def test_lockstep_holds_the_tick_while_planning_and_answers_it_with_the_first_command(kinematics):
    node = make_node(kinematics, "joint_states")
    feed(node, rospy.Time(1.0))
    idle = [e[1] for e in node.log if e[0] == "poses_pub"]
    assert len(idle) == 1 and idle[0].header.frame_id == "", "the tick answered: no kick runs"
    during = tick_during_planning(node, rospy.Time(1.002))
    start = len(node.log)
    send(node, "a", *KICK)
    assert not [e for e in during if e[0] == "poses_pub"], "the tick waits while the goal is planned"
    out = commands(node.log, start)
    assert len(out) == 1 and out[0][1].header.stamp == rospy.Time(1.002), "the held tick, with the first command"
    assert out[0][0] < first(node.log, ("accepted", "a"))
    assert node.last_step_stamp == rospy.Time(1.002) and not node.tick_held
    assert_in_path_order(timeline_of(node.log, "a"))
    # the kick goes on tick by tick
    feed(node, rospy.Time(1.004))
    assert commands(node.log)[-1][1].header.stamp == rospy.Time(1.004)


def test_lockstep_answers_the_held_tick_of_a_refused_goal(kinematics):
    node = make_node(kinematics, "joint_states")
    feed(node, rospy.Time(1.0))
    tick_during_planning(node, rospy.Time(1.002))
    start = len(node.log)
    send(node, "far", *FAR)
    answers = [e[1] for e in node.log[start:] if e[0] == "poses_pub"]
    assert [(m.header.stamp, m.header.frame_id) for m in answers] == [(rospy.Time(1.002), "")]
    assert any(e[:3] == ("rejected", "far", UNREACHABLE) for e in node.log) and not node.tick_held
    assert timeline_of(node.log, "far")[1]["result"] == "unreachable"


def test_a_cancel_while_the_goal_is_planned_moves_nothing(kinematics):
    node = make_node(kinematics, "timer")
    feed(node, rospy.Time.now())
    prepare = node.session.prepare

    def prepare_and_cancel(gid, *a, **k):
        node.on_cancel(GoalHandle(node.log, gid, *KICK))    # arrives while the plan is being made
        return prepare(gid, *a, **k)
    node.session.prepare = prepare_and_cancel
    send(node, "a", *KICK)
    assert not commands(node.log) and not node.session.active
    assert any(entry[:2] == ("canceled", "a") for entry in node.log)

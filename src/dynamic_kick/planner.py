"""Planning a goal from a snapshot of the robot, in this thread or in a process of its own. Plain Python.

`prepare` is the whole of it: the goal against the snapshot (a kick from standing, a re-aimed running
kick, or the running kick's own goal again). It reads only the snapshot and the controller's robot
model, so it can run anywhere. `PlannerProcess` runs it in a child Python process with its own robot
model: on a robot the kick node's control loop runs at 500 Hz in the same Python process, and a plan
made in a thread beside it shares one interpreter lock with the loop and its sensor callbacks (the
plan took 1.3-2.3x its CPU time in wall time there, and the loop's periods stretched while it ran).
The child plans on its own core, a kick from standing PLANNER_NICE steps of niceness above the node where
the system lets it (raise_priority), a goal beside a running kick at the node's niceness (the control
loop first); the plan comes back pickled (~0.3 ms each way).

Run as `python3 -m dynamic_kick.planner`, the module is that child: it reads pickled requests on stdin
and writes pickled answers on stdout.
"""
import math
import os
import pickle
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, replace
from typing import Optional

from .controller import KickController, Sensors
from .engine import GoalRejected, GoalUnreachable, KickGoal, KickParams, KickPlan
from .geometry import wrap_angle
from .intercept import is_rolling, motion_of

# a goal within these of the running kick's is the same goal (a behaviour re-sending its decision): the
# kick goes on for it unchanged instead of being re-planned at every re-send
SAME_BALL, SAME_YAW, SAME_SPEED = 0.005, math.radians(1.0), 0.02
SAME_VELOCITY = 0.03   # m/s: a rolling ball's velocity estimate within this is the same (its place: where
                       # the two predict it at the running kick's contact, within SAME_BALL)
PROTOCOL = pickle.HIGHEST_PROTOCOL
# the planner process's niceness against the node's: a goal's plan is ~10 ms of CPU on the goal's way
# to its first command, and on a busy machine it waited as long again for a core (run_queue_wait: 9-56
# ms of waiting in 12-73 ms plans at load 2.6-3.8 on two cores); idle between goals, it takes nothing.
# Beside a running kick it plans at the node's niceness (serve)
PLANNER_NICE = -10


@dataclass
class Snapshot:
    """What planning a goal reads, taken at one instant (so planning may run beside the loop)."""
    t: float
    sensors: Sensors
    running: Optional[KickPlan]        # the kick a new goal would re-aim, or None
    held_time: float = 0.0             # the controller's held time then (a hold moves the plans later)
    running_goal: Optional[KickGoal] = None   # the goal the running kick kicks, and its id
    running_id: Optional[str] = None
    params: Optional[KickParams] = None       # the engine's parameters then (None: the planner's own)


@dataclass
class Prepared:
    goal_id: str
    goal: KickGoal
    plan: Optional[KickPlan]           # None: the same goal as the running kick's, which goes on for it
    replaces: Optional[KickPlan]       # the running plan it re-aims, or None (a kick from standing)
    held_time: float = 0.0
    same_as: Optional[str] = None      # the running goal's id when plan is None
    planning: tuple = (0.0, 0.0, None)  # (wall, CPU, waiting for a core or None) s prepare() took where it ran
    stamps: tuple = ()                 # (start, end) of it there, time.monotonic (goal_timing.py)
    snapshot_t: Optional[float] = None  # the time of the snapshot it was planned from


def same_goal(a: KickGoal, b: KickGoal, at: Optional[float] = None, params: Optional[KickParams] = None) -> bool:
    """The same kick asked again: direction, strength and ball alike; a rolling ball's where both
    predict it at time `at` (the running kick's contact), and its velocity alike."""
    if not (abs(wrap_angle(a.kick_yaw - b.kick_yaw)) <= SAME_YAW and abs(a.kick_speed - b.kick_speed) <= SAME_SPEED
            and abs(a.kick_distance - b.kick_distance) <= SAME_BALL):
        return False
    if not (is_rolling(a) or is_rolling(b)) or at is None or params is None:
        return (math.hypot(a.ball_x - b.ball_x, a.ball_y - b.ball_y) <= SAME_BALL
                and not (is_rolling(a) or is_rolling(b)))
    (pa, va), (pb, vb) = motion_of(a, params, at).state_at(at), motion_of(b, params, at).state_at(at)
    return math.hypot(*(pa - pb)) <= SAME_BALL and math.hypot(*(va - vb)) <= SAME_VELOCITY


def run_queue_wait() -> Optional[float]:
    """s this thread has waited, runnable, for a core since it started (Linux's schedstat), or None
    where the kernel does not say: a plan neither sleeps nor reads, so its wall time is its CPU time
    and this wait (on a busy machine most of the difference: the planner's core was given to others)."""
    try:
        with open("/proc/thread-self/schedstat") as f:
            return int(f.read().split()[1]) * 1e-9
    except (OSError, IndexError, ValueError):
        return None


def _waited(before: Optional[float]) -> Optional[float]:
    after = run_queue_wait() if before is not None else None
    return None if after is None else after - before


def prepare(controller: KickController, goal_id: str, goal: KickGoal, snap: Snapshot, lead: float = 0.0) -> Prepared:
    """Plan the goal from the snapshot (raises GoalRejected / GoalUnreachable); changes nothing but the
    controller's engine parameters (set to the snapshot's). A re-aimed kick takes over `lead` s after
    the snapshot. The kick direction is wrapped to -pi..pi first (345 deg is -15 deg). The same goal
    as the running kick's (within SAME_BALL, SAME_YAW, SAME_SPEED) is not re-planned. The answer (or
    the exception, as its `planning`) carries the wall and CPU time it took where it ran and how long
    it waited there for a core (run_queue_wait; None where unknown), and its start and end there
    (`stamps`, time.monotonic: comparable between processes)."""
    start, cpu, began, waited = time.perf_counter(), time.thread_time(), time.monotonic(), run_queue_wait()
    try:
        prepared = _prepare(controller, goal_id, goal, snap, lead)
    except (GoalRejected, GoalUnreachable) as e:
        e.planning = (time.perf_counter() - start, time.thread_time() - cpu, _waited(waited))
        e.stamps = (began, time.monotonic())
        raise
    prepared.planning = (time.perf_counter() - start, time.thread_time() - cpu, _waited(waited))
    prepared.stamps = (began, time.monotonic())
    return prepared


def _prepare(controller, goal_id, goal, snap, lead):
    engine = controller.engine
    if snap.params is not None:
        engine.params = snap.params
    goal = replace(goal, kick_yaw=wrap_angle(goal.kick_yaw)) if math.isfinite(goal.kick_yaw) else goal
    if goal.stamp is None and is_rolling(goal):
        goal = replace(goal, stamp=snap.t)      # a rolling ball is where the goal says now
    if snap.running is not None and snap.running_goal is not None and same_goal(
            goal, snap.running_goal, snap.running.t_contact, engine.params):
        return Prepared(goal_id=goal_id, goal=goal, plan=None, replaces=snap.running,
                        held_time=snap.held_time, same_as=snap.running_id, snapshot_t=snap.t)
    if snap.running is not None:
        plan = engine.replan(goal, snap.running, snap.t + lead)
    else:
        plan = controller.plan_kick(goal, snap.sensors)
    return Prepared(goal_id=goal_id, goal=goal, plan=plan, replaces=snap.running, held_time=snap.held_time,
                    snapshot_t=snap.t)


def may_lower_niceness(nice: int) -> bool:
    """Whether this process may give a child `nice` (< 0) steps of niceness below its own: root or
    CAP_SYS_NICE, or an RLIMIT_NICE that reaches it (its ceiling is 20 - the limit). Where not, the
    planner stays in the node's session too (a session of its own would change its CPU share alone)."""
    want = os.getpriority(os.PRIO_PROCESS, 0) + nice
    if os.geteuid() == 0:
        return True
    try:
        with open("/proc/self/status") as f:
            caps = next((int(line.split()[1], 16) for line in f if line.startswith("CapEff:")), 0)
        if caps & (1 << 23):       # CAP_SYS_NICE
            return True
    except (OSError, ValueError):
        pass
    import resource
    soft = resource.getrlimit(resource.RLIMIT_NICE)[0]
    return soft == resource.RLIM_INFINITY or want >= 20 - soft


def raise_priority(pid: int, nice: int):
    """Give process pid `nice` steps of niceness against this process's (negative: a larger share of a
    busy core; its threads made later inherit it), and its autogroup (Linux, when pid leads a session
    of its own: the share its session gets against the others) the same: (what was done, for the log;
    (this process's niceness, pid's) when pid may go between them, else None). Lowering niceness needs
    CAP_SYS_NICE or an RLIMIT_NICE (limits.conf `nice`); without them it stays at this process's."""
    mine = os.getpriority(os.PRIO_PROCESS, 0)
    want = max(-20, min(19, mine + nice))
    if nice == 0 or want == mine:
        return "at the node's niceness %d" % mine, None
    try:
        os.setpriority(os.PRIO_PROCESS, pid, want)
    except OSError as e:
        return "at the node's niceness %d (niceness %d refused: %s; it needs CAP_SYS_NICE or a nice limit)" % (
            mine, want, e.strerror), None
    done = "at niceness %d (the node's %d) while it plans a kick from standing, at the node's while a kick runs" % (
        want, mine)
    if not set_niceness(want, pid):
        done += " (its autogroup's niceness refused)"
    return done, (mine, want)


def set_niceness(level: int, pid: int = 0) -> bool:
    """Process pid (0: this one) and, when it leads a session of its own, its autogroup at niceness
    `level`; False when refused (nothing raised)."""
    try:
        os.setpriority(os.PRIO_PROCESS, pid, level)
        me = pid or os.getpid()
        group = "/proc/%d/autogroup" % me
        if os.getsid(me) == me and os.path.exists(group):
            with open(group, "w") as f:
                f.write("%d" % level)
    except OSError:
        return False
    return True


class PlannerDied(RuntimeError):
    """The planner process is gone (it crashed or was killed); its stderr went to the node's."""


class PlannerProcess:
    """`prepare` in a child process with its own robot model (same robot, same URDF). One request at a
    time (a lock keeps callers in turn). The child ends when this process closes the pipe or ends."""

    def __init__(self, robot, urdf_xml: str, python: str = sys.executable, nice: int = PLANNER_NICE):
        # the child finds this package as this process did: the sourced workspace's PYTHONPATH
        # a session of its own when it is to run above the node: Linux's autogroups share the CPU
        # between sessions first, so its niceness counts against every session's load, not only the
        # node's (it ignores SIGINT and ends with the pipe either way)
        self.proc = subprocess.Popen([python, "-m", "dynamic_kick.planner"], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, start_new_session=nice < 0 and may_lower_niceness(nice))
        self.priority, levels = raise_priority(self.proc.pid, nice)
        self.lock = threading.Lock()
        self._send((robot, urdf_xml, levels))
        answer = self._receive()
        if answer != "ready":
            raise PlannerDied("the planner process did not start: %r" % (answer,))

    def _send(self, obj):
        try:
            pickle.dump(obj, self.proc.stdin, protocol=PROTOCOL)
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError) as e:
            raise PlannerDied("the planner process is gone (%s)" % e)

    def _receive(self):
        try:
            return pickle.load(self.proc.stdout)
        except (EOFError, pickle.UnpicklingError, OSError) as e:
            raise PlannerDied("the planner process is gone (exit code %s: %s)" % (self.proc.poll(), e))

    def prepare(self, goal_id: str, goal: KickGoal, snap: Snapshot, lead: float = 0.0) -> Prepared:
        """As `prepare` (raises GoalRejected / GoalUnreachable, or PlannerDied). The Prepared refers to
        the snapshot's own running plan (not a copy), so the session knows the plan it re-aims."""
        with self.lock:
            self._send((goal_id, goal, snap, lead))
            ok, value = self._receive()
        if not ok:
            raise value
        value.replaces = snap.running
        return value

    def close(self):
        if self.proc.poll() is None:
            try:
                self.proc.stdin.close()
                self.proc.wait(timeout=2.0)
            except (OSError, subprocess.TimeoutExpired):
                self.proc.kill()


def serve(inp, out):
    """The child's loop: (robot, urdf_xml, levels) first, then (goal_id, goal, snapshot, lead) requests,
    each answered (True, Prepared) or (False, the exception); ends at the end of its input. levels:
    (the node's niceness, the planner's) from raise_priority, or None: a kick from standing is planned
    at the planner's (the robot stands still: the node's loop has nothing to command), a goal beside a
    running kick at the node's (its control loop must not wait for the planner)."""
    from .kinematics import Kinematics
    robot, urdf_xml, levels = pickle.load(inp)
    level = levels[1] if levels else None
    controller = KickController(robot, Kinematics(robot, urdf_xml),
                                KickParams.from_dict(robot.kick_defaults))
    pickle.dump("ready", out, protocol=PROTOCOL)
    out.flush()
    while True:
        try:
            goal_id, goal, snap, lead = pickle.load(inp)
        except EOFError:
            return
        if levels and levels[snap.running is None] != level:
            level = levels[snap.running is None]
            set_niceness(level)
        try:
            answer = (True, prepare(controller, goal_id, goal, snap, lead))
        except (GoalRejected, GoalUnreachable) as e:
            answer = (False, e)
        except Exception as e:      # a bug: the node reports it for this goal, the child plans on
            answer = (False, RuntimeError("planning failed: %r" % e))
        pickle.dump(answer, out, protocol=PROTOCOL)
        out.flush()


if __name__ == "__main__":
    # the node's Ctrl-C (roslaunch signals the whole process group) is the parent's to handle: the
    # child ends when the parent closes the pipe, or ends
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # the pipe on stdout is the protocol: anything else printed (Python or C++) goes to stderr
    protocol_out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    # the module's own classes, not __main__'s copies: the answers unpickle as dynamic_kick.planner's
    from dynamic_kick import planner
    planner.serve(sys.stdin.buffer, protocol_out)

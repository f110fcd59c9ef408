"""The planner process (planner.PlannerProcess, the kick node's default): it plans what the session's own
thread would, answers refusals with the same reasons, uses the snapshot's parameters, re-aims the
session's own running plan, and when it dies the session plans on by itself and says so."""
import math
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.controller import KickController
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.kick_session import KickSession
from dynamic_kick.planner import PlannerDied, PlannerProcess, prepare
from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml
from dynamic_kick.stabilizer import StabilizerParams

ROBOT = load_robot_yaml()
DT = 0.002
# placed from the robot's stance and sole: in front of the right foot; far past the toes (no leg reaches)
GOAL = KickGoal(ROBOT.sole_length / 2 + 0.11, -ROBOT.foot_distance / 2, 0.0, 1.0)
FAR = KickGoal(ROBOT.sole_length / 2 + 0.29, -ROBOT.foot_distance / 2, 0.0, 1.0)


@pytest.fixture(scope="module")
def planner():
    with open(DEFAULT_URDF) as f:
        p = PlannerProcess(ROBOT, f.read())
    yield p
    p.close()


def session(kinematics, planner=None):
    # the robot stands still (the standing pose's sensors): no balance watch (see test_kick_session)
    s = KickSession(KickController(ROBOT, kinematics, stabilizer_params=replace(
        StabilizerParams.from_dict(ROBOT.kick_defaults), capture_abort=False)), planner=planner)
    feed(s, 0.0)
    return s


def feed(s, t):
    joints = {n: 0.0 for leg in ROBOT.legs.values() for n in leg.joints}
    joints.update(ROBOT.standing_joints)
    s.on_joints(list(joints), list(joints.values()), t)
    s.on_pressure([9.0] * 4, [9.0] * 4, t)
    s.on_imu((0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0), t)


def same_plan(a, b):
    assert a.kicking_foot == b.kicking_foot and a.phases == b.phases
    ts = np.linspace(a.start_time, a.end_time, 50)
    assert np.allclose(a.foot.sample_array(ts), b.foot.sample_array(ts), atol=1e-12)
    assert np.allclose(a.trunk.sample_array(ts), b.trunk.sample_array(ts), atol=1e-12)


def test_the_process_plans_what_the_thread_plans(kinematics, planner):
    here = session(kinematics)
    for goal in (GOAL, replace(GOAL, kick_yaw=math.radians(20)), replace(GOAL, ball_y=-GOAL.ball_y)):
        snap = here.snapshot(0.0)
        same_plan(planner.prepare("a", goal, snap).plan, prepare(here.controller, "a", goal, snap).plan)


def test_the_answer_says_the_plans_wall_cpu_and_wait_for_a_core_there(kinematics, planner):
    here = session(kinematics)
    wall, cpu, wait = planner.prepare("t", GOAL, here.snapshot(0.0)).planning
    assert 0.0 < cpu <= wall + 0.001       # (the two clocks' reads and their accounting differ a little)
    if wait is not None:       # Linux: the plan's wall is its CPU and its wait, within the clocks' reads
        assert 0.0 <= wait <= wall and cpu + wait == pytest.approx(wall, abs=max(0.002, 0.2 * wall))


def test_the_planner_process_runs_at_the_niceness_asked_or_says_why_not(kinematics):
    """Higher niceness is always allowed, lower only with the privilege: either way it plans."""
    import os
    mine = os.getpriority(os.PRIO_PROCESS, 0)
    with open(DEFAULT_URDF) as f:
        urdf = f.read()
    for nice in (3, -5):
        p = PlannerProcess(ROBOT, urdf, nice=nice)
        try:
            got = os.getpriority(os.PRIO_PROCESS, p.proc.pid)
            if nice > 0 or "refused" not in p.priority:
                assert got == max(-20, min(19, mine + nice)) and ("niceness %d" % got) in p.priority
            else:
                assert got == mine and "CAP_SYS_NICE" in p.priority
            assert p.prepare("n", GOAL, session(kinematics).snapshot(0.0)).plan is not None
            assert os.getpriority(os.PRIO_PROCESS, p.proc.pid) == got
        finally:
            p.close()


def test_without_the_privilege_the_planner_stays_in_the_node_s_session(kinematics, monkeypatch):
    """A session of its own changes the planner's CPU share by itself (Linux's autogroups): where the
    node may not lower the planner's niceness (an unprivileged user here), it keeps the node's session."""
    import os
    import shutil
    import subprocess
    import sys
    from dynamic_kick import planner as planner_module
    if os.geteuid() == 0:
        assert planner_module.may_lower_niceness(-5)
    if os.geteuid() == 0 and shutil.which("setpriv"):
        probe = "from dynamic_kick.planner import may_lower_niceness; print(may_lower_niceness(-5))"
        out = subprocess.run(["setpriv", "--reuid", "65534", "--regid", "65534", "--clear-groups",
                              sys.executable, "-c", probe], capture_output=True, text=True, check=True,
                             env=dict(os.environ, HOME="/tmp"))
        assert out.stdout.strip() == "False", out.stderr
    monkeypatch.setattr(planner_module, "may_lower_niceness", lambda nice: False)
    with open(DEFAULT_URDF) as f:
        p = PlannerProcess(ROBOT, f.read(), nice=-5)
    try:
        assert os.getsid(p.proc.pid) == os.getsid(0)
        assert p.prepare("n", GOAL, session(kinematics).snapshot(0.0)).plan is not None
    finally:
        p.close()


def test_beside_a_running_kick_the_planner_plans_at_the_node_s_niceness(kinematics):
    """A kick from standing at the planner's niceness, a re-aim beside the running kick (its control loop
    must not wait for the planner) at the node's, then a kick from standing at the planner's again."""
    import os
    mine = os.getpriority(os.PRIO_PROCESS, 0)
    with open(DEFAULT_URDF) as f:
        p = PlannerProcess(ROBOT, f.read(), nice=-5)
    if "refused" in p.priority:
        p.close()
        pytest.skip("lowering niceness needs CAP_SYS_NICE or a nice limit here: %s" % p.priority)
    try:
        assert os.getsid(p.proc.pid) == p.proc.pid, "a session (and so an autogroup) of its own"
        s = session(kinematics, p)
        s.commit(s.prepare("a", GOAL, s.snapshot(0.0)))
        assert os.getpriority(os.PRIO_PROCESS, p.proc.pid) == mine - 5
        t = 0.0
        while s.controller.plan.phase_at(t) != "raise_foot":
            t += DT
            feed(s, t)
            s.step(t)
        assert s.prepare("b", replace(GOAL, kick_yaw=math.radians(15)), s.snapshot(t), lead=0.1).plan is not None
        assert os.getpriority(os.PRIO_PROCESS, p.proc.pid) == mine
        assert p.prepare("c", GOAL, session(kinematics).snapshot(0.0)).plan is not None
        assert os.getpriority(os.PRIO_PROCESS, p.proc.pid) == mine - 5
    finally:
        p.close()


def test_a_refusal_comes_back_with_its_reason(kinematics, planner):
    snap = session(kinematics).snapshot(0.0)
    with pytest.raises(GoalUnreachable) as there:
        planner.prepare("far", FAR, snap)
    with pytest.raises(GoalUnreachable) as here:
        prepare(session(kinematics).controller, "far", FAR, snap)
    assert str(there.value) == str(here.value) and "left foot" in str(there.value)


def test_the_snapshot_s_parameters_are_the_ones_planned_with(kinematics, planner):
    s = session(kinematics, planner)
    normal = s.prepare("a", GOAL, s.snapshot(0.0)).plan
    s.set_engine_params(replace(s.controller.engine.params, foot_speed=s.controller.engine.params.foot_speed / 2))
    slow = s.prepare("b", GOAL, s.snapshot(0.0)).plan
    assert slow.end_time - slow.start_time > normal.end_time - normal.start_time + 0.1
    s.set_engine_params(replace(s.controller.engine.params, foot_speed=2 * s.controller.engine.params.foot_speed))
    again = s.prepare("c", GOAL, s.snapshot(0.0)).plan
    assert again.end_time - again.start_time == pytest.approx(normal.end_time - normal.start_time)


def test_a_re_aimed_kick_replaces_the_session_s_own_running_plan(kinematics, planner):
    s = session(kinematics, planner)
    s.commit(s.prepare("a", GOAL, s.snapshot(0.0)))
    t = 0.0
    while s.controller.plan.phase_at(t) != "raise_foot":
        t += DT
        feed(s, t)
        s.step(t)
    running = s.controller.plan
    prepared = s.prepare("b", replace(GOAL, kick_yaw=math.radians(15)), s.snapshot(t), lead=0.1)
    assert prepared.replaces is running and prepared.plan is not None
    events = s.commit(prepared, now=t)
    assert [(e.goal_id, e.status) for e in events] == [("b", "accepted"), ("a", "aborted")]


def test_when_the_process_dies_the_session_plans_on_and_says_so(kinematics):
    with open(DEFAULT_URDF) as f:
        doomed = PlannerProcess(ROBOT, f.read())
    s = session(kinematics, doomed)
    doomed.proc.kill()
    doomed.proc.wait()
    with pytest.raises(PlannerDied):
        doomed.prepare("a", GOAL, s.snapshot(0.0))
    prepared = s.prepare("a", GOAL, s.snapshot(0.0))
    assert prepared.plan is not None and prepared.plan.kicking_foot == "right" and s.planner is None
    notices = s.step(0.0).notices
    assert len(notices) == 1 and "planner process is gone" in notices[0]
    assert s.step(0.0).notices == []

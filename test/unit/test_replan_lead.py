"""A goal re-aimed beside the running loop (the timer drive) whose replan comes too late to take over:
the running kick goes on untouched, the replan is made again with the lead the robot has shown it
needs, and that one takes over smoothly (replan_lead.py, KickSession.commit)."""
import math
from dataclasses import replace

import pytest

from dynamic_kick.replan_lead import MAX_LEAD, MIN_LEAD, ReplanLead
from test_kick_session import (DT, GOAL, assert_no_jump, fed, feed, kinematics,  # noqa: F401  (the fixture)
                                run_commands_until_done)


def test_the_lead_follows_the_slowest_recent_replan_within_its_bounds():
    lead = ReplanLead(margin=1.5, memory=3)
    assert lead.lead == MIN_LEAD                  # nothing measured: the quiet machine's lead
    lead.record(0.02)
    assert lead.lead == MIN_LEAD                  # a fast replan does not shorten it
    lead.record(0.2)
    assert lead.lead == pytest.approx(0.3)
    for _ in range(3):                            # it forgets a slow replan once faster ones follow
        lead.record(0.03)
    assert lead.lead == MIN_LEAD
    lead.record(5.0)
    assert lead.lead == MAX_LEAD


def step_for(s, t, seconds, cmds):
    end = t + seconds
    while t < end - 1e-9:
        t += DT
        feed(s, t)
        cmds.append(s.step(t).command)
    return t


def shifting(kinematics):
    """A kick whose trunk is moving over the support foot (there is time for a slow replan)."""
    s = fed(kinematics)
    s.submit("a", GOAL, 0.0)
    s.step(0.0)
    t0, t1 = next((a, b) for name, a, b in s.controller.plan.phases if name == "trunk_to_support")
    cmds, t = [], 0.0
    t = step_for(s, t, t0 + 0.5 * (t1 - t0), cmds)
    return s, t, cmds


def test_a_replan_too_late_is_made_again_with_a_longer_lead_and_kicks_the_new_goal(kinematics):
    s, t, cmds = shifting(kinematics)
    new_goal = replace(GOAL, kick_yaw=math.radians(15))
    running = s.controller.plan
    lead = s.replan_lead.lead
    prepared = s.prepare("b", new_goal, s.snapshot(t), lead=lead)
    slow = lead + 0.1                            # the planner took longer than the lead it had
    t = step_for(s, t, slow, cmds)
    events = s.commit(prepared, now=t, retry_late=True)
    assert [(e.goal_id, e.status) for e in events] == [("b", "late")]
    assert s.controller.plan is running and s.goal_id == "a"      # nothing changed
    assert s.replan_lead.lead >= 1.5 * slow - 1e-9                  # it learned what this robot takes
    again = s.prepare("b", new_goal, s.snapshot(t), lead=s.replan_lead.lead)
    t = step_for(s, t, slow, cmds)                # as slow again: within the learned lead now
    events = s.commit(again, now=t, retry_late=False)
    assert [(e.goal_id, e.status) for e in events] == [("b", "accepted"), ("a", "aborted")]
    t = step_for(s, t, again.plan.start_time - t + DT, cmds)
    assert s.controller.plan is again.plan         # the new goal's plan took over
    done = run_commands_until_done(s, t, cmds)
    assert [(e.goal_id, e.status) for e in done] == [("b", "succeeded")]
    assert_no_jump(cmds)


def test_a_replan_too_late_without_a_retry_is_rejected_and_the_kick_goes_on(kinematics):
    s, t, cmds = shifting(kinematics)
    running = s.controller.plan
    lead = s.replan_lead.lead
    prepared = s.prepare("b", replace(GOAL, kick_yaw=math.radians(15)), s.snapshot(t), lead=lead)
    t = step_for(s, t, lead + 0.05, cmds)
    events = s.commit(prepared, now=t)
    assert [(e.goal_id, e.status) for e in events] == [("b", "rejected")]
    assert "took longer than the kick could wait" in events[0].reason
    assert s.controller.plan is running and s.goal_id == "a"


def test_the_same_goal_re_sent_does_not_shorten_the_lead(kinematics):
    """A behaviour re-sending its goal: those answers are immediate (nothing is planned), so they are
    not replans' times; the lead a slow replan taught stays."""
    s, t, cmds = shifting(kinematics)
    new_goal = replace(GOAL, kick_yaw=math.radians(15))
    prepared = s.prepare("b", new_goal, s.snapshot(t), lead=s.replan_lead.lead)
    slow = s.replan_lead.lead + 0.1
    t = step_for(s, t, slow, cmds)
    assert [e.status for e in s.commit(prepared, now=t, retry_late=True)] == ["late"]
    learned = s.replan_lead.lead
    assert learned > MIN_LEAD
    for i in range(10):                           # the running goal "a" re-sent, more than the memory holds
        same = s.prepare("a%d" % i, GOAL, s.snapshot(t), lead=learned)
        assert same.plan is None
        t = step_for(s, t, 0.002, cmds)
        assert s.commit(same, now=t)[0].status == "accepted"
    assert s.replan_lead.lead == learned

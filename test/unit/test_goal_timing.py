"""goal_timing: a goal's stages, their durations from the stage each follows from, and the spline's
pickled form the plan crosses the planner process's pipe in (the goal's way to its first command)."""
import pickle

import numpy as np
import pytest

from dynamic_kick.goal_timing import (CAUSE, GoalTimeline, breakdown, format_breakdown, medians, not_planning_ms,
                                      stamps_from_key_values)
from dynamic_kick.spline import PoseSpline


def stamps(**ms):
    return {k: v / 1e3 for k, v in ms.items()}


def test_each_stage_counts_from_the_stage_it_follows_from():
    s = stamps(sent=0, received=1, picked=1.5, checked=1.6, snapshot=1.7, plan_start=2, plan_end=9,
               prepared=10, committed=10.5, first_command=11, answered=12, client_poses=11.5,
               client_joint_goal=12.5)
    b = breakdown(s)
    assert b["plan_end"] == pytest.approx(7.0)
    # the answer and the first command both follow from the commit, side by side
    assert b["answered"] == pytest.approx(1.5) and b["first_command"] == pytest.approx(0.5)
    assert b["client_joint_goal"] == pytest.approx(1.0)
    assert not_planning_ms(s, "client_joint_goal") == pytest.approx(12.5 - 7.0)
    assert "reported" not in b        # not stamped


def test_medians_over_goals_and_the_report():
    goals = [stamps(sent=0, received=1, plan_start=2, plan_end=2 + p, prepared=3 + p) for p in (5, 7, 30)]
    m = medians(goals)
    assert m["plan_end"] == (pytest.approx(7.0), 3) and m["received"] == (pytest.approx(1.0), 3)
    lines = format_breakdown(goals, "prepared")
    assert any(line.startswith("plan_end") and "7.00 ms" in line for line in lines)
    assert any("of it not the plan" in line and "3.00 ms" in line for line in lines)


def test_a_timeline_is_complete_when_the_goal_thread_is_done_and_a_kick_has_its_first_command():
    t = GoalTimeline("g", received=1.0)
    t.mark("received", 5.0)               # the first stamp of a stage counts
    assert t.stamps["received"] == 1.0
    t.expects_command = True
    t.closed = True
    assert not t.complete
    t.mark("first_command", 2.0)
    assert t.complete
    assert t.ordered() == (["received", "first_command"], [1.0, 2.0])
    with pytest.raises(ValueError):
        t.mark("no_such_stage")
    assert all(c in CAUSE or c == "sent" for cs in CAUSE.values() for c in cs)


def test_a_refused_goal_is_answered_from_its_plan():
    s = stamps(sent=0, received=1, picked=1.5, checked=1.6, snapshot=1.7, plan_start=2, plan_end=52,
               prepared=53, answered=54, client_result=55)
    b = breakdown(s)
    assert b["answered"] == pytest.approx(1.0) and b["client_result"] == pytest.approx(1.0)
    assert breakdown(stamps(received=0, picked=1, checked=2, answered=4))["answered"] == pytest.approx(2.0)


def test_a_pose_spline_pickles_without_its_sampling_cache_and_samples_the_same():
    rng = np.random.default_rng(3)
    frames = [(t, rng.normal(size=6), rng.normal(size=6), rng.normal(size=6)) for t in (0.0, 0.2, 0.5, 0.9)]
    spline = PoseSpline(frames)
    ts = np.linspace(-0.1, 1.0, 57)
    before = spline.sample_array(ts)          # builds the cache
    data = pickle.dumps(spline, protocol=pickle.HIGHEST_PROTOCOL)
    copy = pickle.loads(data)
    assert "_arrays" not in copy.__dict__
    assert np.array_equal(copy.sample_array(ts), before)
    assert all(np.array_equal(copy.sample(t, d), spline.sample(t, d)) for t in ts for d in (0, 1, 2))
    assert all(type(c[0]) is float for s in copy.splines for c in s.coeffs)
    assert all(type(k.t) is float and type(k.pos) is float for s in copy.splines for k in s.keyframes)
    assert [s.coeffs for s in copy.splines] == [s.coeffs for s in spline.splines]   # as computed, exactly
    held = pickle.loads(pickle.dumps(PoseSpline([(0.5, np.arange(6.0))]), protocol=pickle.HIGHEST_PROTOCOL))
    assert np.array_equal(held.sample(0.9), np.arange(6.0)) and held.start_time == held.end_time == 0.5


def test_a_timeline_goes_out_as_diagnostic_key_values_and_comes_back_whole():
    t = GoalTimeline("g7", received=10.0)
    for stage, at in (("picked", 10.0001), ("checked", 10.0002), ("plan_start", 10.001), ("plan_end", 10.0085)):
        t.mark(stage, at)
    t.result = "unreachable"
    pairs = t.key_values()
    assert pairs[:2] == [("goal_id", "g7"), ("result", "unreachable")]
    assert all(isinstance(v, str) for _, v in pairs), "diagnostic_msgs/KeyValue carries strings"
    goal_id, stamps = stamps_from_key_values(pairs + [("unrelated", "x")])
    assert goal_id == "g7" and stamps.pop("result") == "unreachable"
    assert stamps == pytest.approx(t.stamps, abs=1e-6)


def test_the_plans_cpu_time_goes_out_with_the_timeline_and_into_the_report():
    t = GoalTimeline("g8", received=10.0)
    t.mark("plan_start", 10.001)
    t.mark("plan_end", 10.009)
    t.plan_cpu = 0.0061
    goal_id, back = stamps_from_key_values(t.key_values())
    assert back["plan_cpu"] == pytest.approx(0.0061)
    lines = format_breakdown([dict(back, sent=9.999), dict(back, sent=9.999, plan_cpu=0.0071)], "plan_end")
    cpu = [line for line in lines if line.startswith("the plan's CPU")]
    assert cpu and "6.60 ms" in cpu[0] and "n=2" in cpu[0] and "8.00 ms" in cpu[0]
    assert "plan_cpu" not in stamps_from_key_values(GoalTimeline("g9", received=1.0).key_values())[1]


def test_the_plans_wait_for_a_core_goes_out_with_the_timeline_and_into_the_report():
    t = GoalTimeline("g10", received=10.0)
    t.mark("plan_start", 10.001)
    t.mark("plan_end", 10.013)
    t.plan_cpu, t.plan_wait = 0.007, 0.0048
    goal_id, back = stamps_from_key_values(t.key_values())
    assert back["plan_wait"] == pytest.approx(0.0048)
    lines = format_breakdown([dict(back, sent=9.999), dict(back, sent=9.999, plan_wait=0.0012)], "plan_end")
    wait = [line for line in lines if line.startswith("the plan's wait for a core")]
    assert wait and "3.00 ms" in wait[0] and "n=2" in wait[0]
    plain = GoalTimeline("g11", received=1.0)
    plain.plan_cpu = 0.006
    back = stamps_from_key_values(plain.key_values())[1]
    assert "plan_wait" not in back, "unknown (not Linux): not reported as 0"
    assert not [line for line in format_breakdown([dict(back, sent=0.9)], "received") if "wait" in line]

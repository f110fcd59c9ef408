"""The search: the default finds the kicks the exhaustive search finds, quickly, in a sensible order, and
an UNREACHABLE answer names each foot's closest candidate."""
import math

import numpy as np
import pytest

from dynamic_kick.engine import GoalUnreachable, KickEngine, KickGoal
from dynamic_kick.geometry import footprint_from_soles, inverse, matrix_pose
from dynamic_kick.kick_params import KickParams
from dynamic_kick.reach import LegReach
from dynamic_kick.robot_config import load_robot_yaml
from dynamic_kick.search import SEARCHES, FootSearch, Start

ROBOT = load_robot_yaml()


def engine(kin, search="default"):
    return KickEngine(ROBOT, reachability=kin.check, com_model=kin.com_for_poses, servos=kin, search=search)


def start(kin, kicking):
    joints = dict(ROBOT.standing_joints)
    left, right = kin.soles_in_base(joints)
    bias = kin.com_in_support("left", joints)[:2] - inverse(left)[:2, 3]
    support, flying = (right, left) if kicking == "left" else (left, right)
    to = inverse(support)
    return Start(footprint=to @ footprint_from_soles(left, right), t0=0.0, trunk=[(0.0, matrix_pose(to))],
                 foot=[(0.0, matrix_pose(to @ flying))], first_phase=0, com_bias=bias)


def test_leg_span_comes_from_the_kinematics(kinematics):
    reach = LegReach.from_kinematics(kinematics, ROBOT)
    # the kid humanoid: hips 0.055 m either side, 0.072 m below base_link; ankles 0.039 m above the sole;
    # thigh + shank 0.339 m
    assert reach.hip["left"] == pytest.approx([0.0, 0.055, -0.072], abs=1e-4)
    assert reach.hip["right"] == pytest.approx([0.0, -0.055, -0.072], abs=1e-4)
    assert reach.ankle["left"] == pytest.approx([0.0, 0.0, 0.039], abs=1e-4)
    assert 0.330 < reach.span_max <= 0.339


def test_an_easy_kick_costs_one_whole_plan(kinematics):
    s = FootSearch(engine(kinematics), KickGoal(0.2, -0.09, 0.0, 1.0), "right", start(kinematics, "right"))
    plan, reason = s.run()
    assert plan is not None, reason
    assert s.full_checks == 1 and s.kick_checks == 1
    # the configured windup and the toe's middle come first
    assert plan.kick_ready_point == pytest.approx(plan.ball - ROBOT.kick_defaults["windup_distance"]
                                                  * plan.direction)


@pytest.mark.parametrize("bx,by,deg,foot", [
    (0.26, -0.05, 0, "right"),      # far ahead: only a long windup (the trunk leans in) gives the servos speed
    (0.17, 0.10, 45, "right"),      # 45 deg: the side of the foot, not its front
    (0.17, -0.15, -60, "left"),     # a side kick found among few candidates
])
def test_default_finds_what_the_exhaustive_search_finds(kinematics, bx, by, deg, foot):
    goal = KickGoal(bx, by, math.radians(deg), 1.0)
    full, _ = FootSearch(engine(kinematics, "exhaustive"), goal, foot, start(kinematics, foot), "exhaustive").run()
    assert full is not None
    s = FootSearch(engine(kinematics), goal, foot, start(kinematics, foot))
    plan, reason = s.run()
    assert plan is not None, reason
    assert s.kick_checks <= SEARCHES["default"]["kick_checks"]


def test_unreachable_names_the_closest_candidate_of_each_foot(kinematics):
    e = engine(kinematics)
    joints = dict(ROBOT.standing_joints)
    left, right = kinematics.soles_in_base(joints)
    with pytest.raises(GoalUnreachable) as info:
        e.plan(KickGoal(0.20, 0.15, math.radians(-90), 1.0), left, right)
    reason = str(info.value)
    for foot in ("left", "right"):
        part = [p for p in reason.split("; ") if p.startswith(foot + " foot:")]
        assert part and "(closest: windup" in part[0] and "contact" in part[0], reason
    # the closest of the left foot's candidates: it stretches the leg least beyond its span
    s = FootSearch(e, KickGoal(0.20, 0.15, math.radians(-90), 1.0), "left", start(kinematics, "left"))
    s.run()
    misses = [s.best[2]]
    assert misses[0].kind in ("reach", "ik", "collision", "limits")


def test_exhaustive_is_denser_and_unpruned():
    d, x = SEARCHES["default"], SEARCHES["exhaustive"]
    assert x["windups"]["count"] > d["windups"]["count"] and x["offsets"] > d["offsets"]
    assert x["tilts"] >= d["tilts"] and x["heights"] >= d["heights"]
    assert not x["reach_prune"] and x["full_checks"] is None and x["kick_checks"] is None
    with pytest.raises(ValueError):
        KickEngine(ROBOT, search="fastest")


def test_candidate_order_spreads_out(kinematics):
    s = FootSearch(engine(kinematics), KickGoal(0.17, -0.15, math.radians(-60), 1.0), "left",
                   start(kinematics, "left"))
    order = []
    for c in s.ranked_kicks():
        order.append(c)
        if len(order) == 6:
            break
    # the first six kicks do not all share one windup or one contact point
    assert len({c.windup for c in order}) > 2 and len({(c.along, c.tilt, c.face) for c in order}) > 2
    assert KickParams.from_dict(ROBOT.kick_defaults).windup_distance in {c.windup for c in order}


@pytest.mark.parametrize("x,y,deg", [(0.23, -0.10, 45), (0.26, -0.05, 60), (0.17, 0.10, -30), (0.20, 0.05, 0)])
def test_no_planned_kick_asks_more_than_the_torque_gives(kinematics, x, y, deg):
    """Far and diagonal 1.4 m/s kicks (some of which the legs' torque cannot run up to speed): whatever
    the search returns passes the torque check on the plan's own samples (the stage-2 screen saw the
    same run-up), and a goal it refuses names what stopped each foot."""
    from dynamic_kick.leg_dynamics import torque_pace
    e = engine(kinematics)
    check = e.feasibility()
    try:
        left, right = kinematics.soles_in_base(dict(ROBOT.standing_joints))
        plan = e.plan(KickGoal(x, y, math.radians(deg), 1.4), left, right)
    except GoalUnreachable as err:
        assert "left foot:" in str(err) and "right foot:" in str(err)
        return
    ts, samples, angles = check._run_up_window(plan, 0.004)
    first = 0 if plan.kicking_foot == "left" else 6
    pace, _joint = torque_pace(kinematics.dynamics, plan.kicking_foot, angles[:, first:first + 6],
                               [s.trunk for s in samples], 0.004)
    assert pace >= e.params.min_torque_pace


@pytest.mark.parametrize("bx,by,deg,kicking", [(0.20, -0.09, 0, "right"), (0.20, -0.09, 20, "right"),
                                               (0.17, -0.15, -60, "left"), (0.26, -0.05, 0, "right"),
                                               (0.30, 0.02, 45, "left")])
def test_the_first_kick_is_the_least_stretched_of_all_and_none_comes_twice(kinematics, bx, by, deg, kicking):
    """The order's first kick is tried before the other kicks' spans are computed (when it stretches
    the leg comfortably): it is still the first of the least stretched over all of them."""
    from dynamic_kick.candidates import kicks as candidate_kicks
    from dynamic_kick.kick_order import COMFORTABLE_STRETCH, REACH_TOLERANCE
    goal = KickGoal(bx, by, math.radians(deg), 1.0)
    s = FootSearch(engine(kinematics), goal, kicking, start(kinematics, kicking))
    every = candidate_kicks(goal, kicking, ROBOT, s.params, s.windup_candidates(), s.mode["offsets"],
                            s.mode["tilts"], s.mode["approaches"])
    reach = s.engine.reach
    ratio = FootSearch(engine(kinematics), goal, kicking, start(kinematics, kicking)).kick_spans(every).max(
        axis=1) / reach.span_max
    kept = ratio <= (reach.span_max + REACH_TOLERANCE) / reach.span_max
    excess = np.where(kept, np.maximum(ratio - COMFORTABLE_STRETCH, 0.0), np.inf)
    order = []
    for c in s.ranked_kicks():
        order.append(c)
        if len(order) == 12:
            break
    assert order, "no kick within the leg's span"
    assert order[0] == every[int(np.argmax(excess == excess.min()))]
    keys = [(c.face, c.windup, c.along, c.tilt, c.approach) for c in order]
    assert len(set(keys)) == len(keys)


def test_the_first_kick_of_a_two_faced_goal_is_the_least_stretched(kinematics):
    """A goal whose foot may kick with either face (both in the candidates; the lazy first kick looks
    only at the order's first face): the first kick is still the configured order's first least
    stretched one over both faces."""
    from dynamic_kick.candidates import kicks as candidate_kicks
    from dynamic_kick.kick_order import COMFORTABLE_STRETCH, REACH_TOLERANCE
    for bx, by, deg in ((0.14, 0.10, -45), (0.14, -0.15, 30), (0.17, -0.15, 30), (0.14, -0.10, 45)):
        goal = KickGoal(bx, by, math.radians(deg), 1.4)
        for kicking in ("left", "right"):
            s = FootSearch(engine(kinematics), goal, kicking, start(kinematics, kicking))
            every = candidate_kicks(goal, kicking, ROBOT, s.params, s.windup_candidates(), s.mode["offsets"],
                                    s.mode["tilts"], s.mode["approaches"])
            assert {c.face for c in every} == {"front", "side"}, (goal, kicking)
            fresh = FootSearch(engine(kinematics), goal, kicking, start(kinematics, kicking))
            ratio = fresh.kick_spans(every).max(axis=1) / s.engine.reach.span_max
            kept = ratio <= (s.engine.reach.span_max + REACH_TOLERANCE) / s.engine.reach.span_max
            excess = np.where(kept, np.maximum(ratio - COMFORTABLE_STRETCH, 0.0), np.inf)
            assert np.isfinite(excess).any(), ("no kick within the leg's span", goal, kicking)
            assert next(s.ranked_kicks(), None) == every[int(np.argmax(excess == excess.min()))], (goal, kicking)


def test_a_pass_caches_its_own_family_geometry_and_ankles(kinematics):
    """The family caches (KickFamilies.family_geometry, KickOrder.kick_spans' ankles) are the search's
    own: the shorter stretch's pass (its contact_margin shorter) and a search of another goal, asked
    after a search has filled its caches with the same families, answer with their own parameters and
    goal: the hip-to-ankle spans of the contact poses and the kick's geometry as computed afresh."""
    from dynamic_kick.candidates import kicks as candidate_kicks
    from dynamic_kick.geometry import pose_matrices, pose_matrix
    from dynamic_kick.keyframes import KickGeometry

    def kicks_of(search):
        return candidate_kicks(search.goal, search.kicking, ROBOT, search.params, search.windup_candidates(),
                               search.mode["offsets"], search.mode["tilts"], search.mode["approaches"])

    def contact_spans(search, kicks):
        """The contact poses' hip-to-ankle spans (kick_spans' columns 1-3) computed here, nothing cached."""
        reach, p = search.engine.reach, search.params
        base, gain, raised = search.trunk_model()
        trunk = pose_matrix(base)
        out = []
        for c in kicks:
            g = KickGeometry.of(search.goal, c, search.start.footprint, ROBOT, p)
            poses = g.kick_poses(c.windup, p, c.approach)
            ankles = reach.ankles(search.kicking, pose_matrices([poses[k] for k in ("contact_in", "contact_out",
                                                                                    "end")]))
            hip = trunk[:3, :3] @ reach.hip[search.kicking] + trunk[:3, 3]
            hip[:2] += gain @ (poses["ready"][:2] - raised[:2])
            out.append(np.linalg.norm(ankles - hip[None], axis=1))
        return np.array(out)

    kicking = "right"
    s = FootSearch(engine(kinematics), KickGoal(0.20, -0.09, 0.0, 1.0), kicking, start(kinematics, kicking))
    every = kicks_of(s)
    s.kick_spans(every)
    shorter = s.stretched()
    assert shorter.params.contact_margin < s.params.contact_margin - 1e-3
    other = FootSearch(engine(kinematics), KickGoal(0.24, -0.12, math.radians(20), 1.0), kicking,
                       start(kinematics, kicking))
    for search, kicks in ((s, every), (shorter, [shorter.shortened(c) for c in every]), (other, kicks_of(other))):
        kicks = kicks[::7]
        np.testing.assert_allclose(search.kick_spans(kicks)[:, 1:], contact_spans(search, kicks), atol=1e-9)
        for c in (kicks[0], kicks[-1]):
            mine = search.geometry(c)
            theirs = KickGeometry.of(search.goal, c, search.start.footprint, ROBOT, search.params)
            for field in ("ball", "direction", "contact_point", "contact_offset", "ready_point"):
                np.testing.assert_allclose(getattr(mine, field), getattr(theirs, field), atol=1e-12)

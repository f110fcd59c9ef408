"""A foot plate off its sole frame (REP 120: the sole frame under the ankle, the plate reaching ahead and
outward; sole.centre_x/y): the maker measures it, and the kick's contact, the ball and ground checks, a
ball overlapping a foot, goal placement and the pressure sensors take the plate where it is. The
package's robots have it centred (0, 0)."""
import dataclasses
import math
import os
import sys

import numpy as np
import pytest
import yaml

from dynamic_kick.ball import foot_ball_gap
from dynamic_kick.feasibility import plate_bottom
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.intercept import touches_feet
from dynamic_kick.kick_params import KickParams
from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_config, load_robot_yaml
from robot_checks import in_process

sys.path.insert(0, os.path.join(PACKAGE_ROOT, "urdf"))
import gen_cad_humanoid  # noqa: E402

KID = load_robot_yaml()
P = KickParams.from_dict(KID.kick_defaults)
AHEAD, OUT = 0.03, 0.01
SHIFTED = dataclasses.replace(KID, sole_centre_x=AHEAD, sole_centre_y=OUT)


@pytest.fixture(scope="module")
def cad_at_ankle():
    """(xml, RobotConfig of the maker's YAML) of cad_humanoid with its sole frames under the ankles."""
    from dynamic_kick.robot_yaml import make_robot_yaml
    xml = gen_cad_humanoid.build(sole_at_ankle=True).xml()
    text = make_robot_yaml(xml)
    return xml, text, load_robot_config(yaml.safe_load(text))


def test_the_maker_measures_the_plate_off_the_sole_frame(cad_at_ankle):
    _xml, text, robot = cad_at_ankle
    assert robot.sole_centre_x == pytest.approx(gen_cad_humanoid.FOOT_X, abs=1e-4)
    assert robot.sole_centre_y == pytest.approx(gen_cad_humanoid.FOOT_Y, abs=1e-4)
    assert "NOTE: the left sole's box" not in text and "mirror images" not in text
    # the kickable area's back edge counts from the plate's centre too, not from the sole frame
    kickable_x = yaml.safe_load(text)["kick"]["kickable_x"]
    assert kickable_x[0] == pytest.approx(gen_cad_humanoid.FOOT_X - 0.28 * robot.sole_length, abs=1e-4)
    for name in ("kid", "small", "teen", "cad"):    # the package's robots: centred
        r = load_robot_yaml(os.path.join(PACKAGE_ROOT, "urdf", name + "_humanoid.yaml"))
        assert (r.sole_centre_x, r.sole_centre_y) == (0.0, 0.0), name


def test_the_plate_and_the_cleats_mirror_per_foot():
    left, right = SHIFTED.plate("left"), SHIFTED.plate("right")
    assert tuple(left.centre) == (AHEAD, OUT) and tuple(right.centre) == (AHEAD, -OUT)
    fl, fr, bl, br = SHIFTED.cleat_positions("right")
    assert fl == pytest.approx((AHEAD + KID.cleat_x, -OUT + KID.cleat_y))
    assert br == pytest.approx((AHEAD - KID.cleat_x, -OUT - KID.cleat_y))
    assert KID.cleat_positions("left") == [(KID.cleat_x, KID.cleat_y), (KID.cleat_x, -KID.cleat_y),
                                           (-KID.cleat_x, KID.cleat_y), (-KID.cleat_x, -KID.cleat_y)]


def test_the_ball_gap_sees_the_shifted_plate():
    """The ball's centre at its radius above the ground, the plate's top lower: the gap is to the top edge."""
    foot = pose_matrix([0.0, 0.0, 0.0, 0, 0, 0])[None]
    R, down = P.ball_radius, P.ball_radius - KID.sole_height

    def gap(horizontal):
        return math.hypot(horizontal, down) - R
    ball = (KID.sole_length / 2 + R + 0.05, 0.0)
    assert foot_ball_gap(foot, ball, KID, P, "left")[0] == pytest.approx(gap(R + 0.05), abs=1e-9)
    assert foot_ball_gap(foot, ball, SHIFTED, P, "left")[0] == pytest.approx(gap(R + 0.05 - AHEAD), abs=1e-9)
    # beside the foot, at +y: the left plate reaches further out there, the right one less far
    beside = (0.0, KID.sole_width / 2 + R + 0.03)
    assert foot_ball_gap(foot, beside, SHIFTED, P, "left")[0] == pytest.approx(gap(R + 0.03 - OUT), abs=1e-9)
    assert foot_ball_gap(foot, beside, SHIFTED, P, "right")[0] == pytest.approx(gap(R + 0.03 + OUT), abs=1e-9)


def test_the_ground_check_sees_the_shifted_plate():
    rolled = pose_matrix([0.0, 0.0, 0.05, 0.2, 0.0, 0.0])[None]      # rolled left side up
    centred = plate_bottom(rolled, KID, "left")[0]
    assert plate_bottom(rolled, SHIFTED, "left")[0] == pytest.approx(centred + OUT * math.sin(0.2), abs=1e-9)
    assert plate_bottom(rolled, SHIFTED, "right")[0] == pytest.approx(centred - OUT * math.sin(0.2), abs=1e-9)


def test_a_ball_on_the_shifted_plate_overlaps_the_foot():
    # just in front of the centred toe, on the plate that reaches AHEAD further
    xy = (KID.sole_length / 2 + P.ball_radius + 0.01, KID.foot_distance / 2)
    assert not touches_feet(KID, P, xy) and touches_feet(SHIFTED, P, xy)
    places = GoalPlaces.of(SHIFTED)
    assert places.reach == pytest.approx(GoalPlaces.of(KID).reach + AHEAD)
    assert places.half_stance == pytest.approx(GoalPlaces.of(KID).half_stance + OUT)


@pytest.mark.parametrize("aside,deg", [(-1.125, 0.0), (1.125, -20.0)])
def test_the_planned_contact_puts_the_urdf_toe_at_the_ball(cad_at_ankle, aside, deg):
    """On cad_humanoid with sole frames under the ankles: at the contact the middle of the URDF box's
    toe face (FOOT_X + half its length ahead of the sole frame, FOOT_Y outward) is where the plan meets
    the ball, contact_radius behind its centre along the kick (a centred plate would put it 22 mm into
    the ball)."""
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.kinematics import Kinematics
    xml, _text, robot = cad_at_ankle
    kin = Kinematics(robot, xml)
    engine, left, right, bias = in_process(robot, kin)
    plan = engine.plan(KickGoal(*GoalPlaces.of(robot).goal(1.25, aside, deg, 0.6)), left, right, com_bias=bias)
    sy = 1.0 if plan.kicking_foot == "left" else -1.0
    sole = pose_matrix(plan.foot.sample(plan.t_contact)[:6])
    toe = sole @ np.array([gen_cad_humanoid.FOOT_X + gen_cad_humanoid.FOOT[0] / 2, sy * gen_cad_humanoid.FOOT_Y,
                           0.0, 1.0])
    contact = plan.ball - engine.params.contact_radius * plan.direction
    # the toe face's plane passes through the contact point (along the face the point may be moved:
    # a flat face pushes along its normal wherever it touches)
    normal = sole[:2, 0] / np.linalg.norm(sole[:2, 0])
    assert np.dot(toe[:2] - contact, normal) == pytest.approx(0.0, abs=1e-3)

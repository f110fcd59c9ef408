"""Feasibility of one candidate trajectory, with the robot's own kinematics: each check says what
stopped it (the ball, two links, a joint, a servo)."""
import math

import numpy as np
import pytest

from dynamic_kick.feasibility import STAGES, Feasibility, Verdict
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.kick_params import KickParams
from dynamic_kick.kick_plan import KickSample
from dynamic_kick.robot_config import load_robot_yaml

ROBOT = load_robot_yaml()


def params(**kw):
    return KickParams.from_dict({**ROBOT.kick_defaults, **kw})


def sample(foot, trunk=(0.0, 0.0, 0.39), phase="windup", support="right"):
    return KickSample(t=0.0, phase=phase, support=support, trunk=pose_matrix(list(trunk) + [0, 0, 0]),
                      flying_foot=pose_matrix(foot), done=False)


BALL = np.array([0.20, 0.08])     # right sole frame: ahead of the left foot's place


@pytest.mark.parametrize("foot,touches", [
    ([0.20 - 0.09 - 0.02, 0.08, 0.05, 0, 0, 0], True),    # toe 2 cm into the ball's bulge at mid height
    ([0.20 - 0.09 - 0.08, 0.08, 0.05, 0, 0, 0], False),   # 1 cm clear of the sphere
    ([0.20, 0.08, 0.16, 0, 0, 0], False),                 # right above the ball, above its top
    ([0.20, 0.08 + 0.053 + 0.085, 0.03, 0, 0, 0], False),  # beside it
])
def test_ball_is_a_sphere(foot, touches):
    f = Feasibility(ROBOT, params())
    start = sample([0.0, 0.16, 0.0, 0, 0, 0])
    v = f.ball_clearance(BALL, [start, sample(foot)], "left")
    assert v.ok != touches
    if touches:
        assert v.kind == "ball" and "ball" in v.reason and "windup" in v.reason


@pytest.mark.parametrize("phase,tilt,ok", [
    ("kick", 0.0, True),          # flat at the kick's height
    ("kick", 0.6, False),         # tilted 0.6 rad about its width: the toe or heel near the ground
    ("windup", -0.6, False),
    ("lower_foot", 0.6, True),    # not swinging: the foot comes down to the ground there
])
def test_swinging_foot_keeps_its_plate_off_the_ground(phase, tilt, ok):
    p = params()
    low = p.kick_height - ROBOT.sole_length / 2 * math.sin(abs(tilt))
    assert (low >= p.ground_clearance) == (tilt == 0.0)
    v = Feasibility(ROBOT, p).ground_clearance([sample([0.0, 0.16, 0.0, 0, 0, 0], phase="trunk_to_support"),
                                                sample([0.05, 0.12, p.kick_height, 0, tilt, 0], phase=phase)])
    assert v.ok == ok
    if not ok:
        assert v.kind == "ground" and "ground" in v.reason and phase in v.reason


def test_legs_crossing_name_the_two_links(kinematics):
    f = Feasibility(ROBOT, params(), servos=kinematics)
    # the flying (left) foot placed right through the support (right) leg
    v = f.poses([sample([0.0, 0.16, 0.0, 0, 0, 0], trunk=(0.0, 0.08, 0.39), phase="trunk_to_support"),
                 sample([0.02, 0.03, 0.06, 0, 0, 0], trunk=(0.0, 0.04, 0.39))])
    assert not v.ok and v.kind == "collision"
    assert "l_" in v.reason and "r_" in v.reason and "windup" in v.reason


def test_joint_without_room_for_the_stabilizer_is_named(kinematics):
    standing = sample([0.0, 0.16, 0.0, 0, 0, 0], trunk=(0.0, 0.08, 0.40), phase="trunk_to_support")
    assert Feasibility(ROBOT, params(), servos=kinematics).poses([standing]).ok
    # standing, the hip roll has the least room (0.58 rad to its limit): asked for 0.6 rad, it is named
    v = Feasibility(ROBOT, params(joint_limit_margin=0.6), servos=kinematics).poses([standing])
    assert not v.ok and v.kind == "limits" and "LHipRoll" in v.reason


def test_contact_too_fast_for_the_servos_names_the_joint(kinematics):
    f = Feasibility(ROBOT, params(), servos=kinematics)
    trunk = pose_matrix([0.0, 0.0, 0.39, 0, 0, 0])
    # the left foot far ahead, knee nearly straight: the knee cannot follow 1.4 m/s there
    fraction, joint = f.contact_speed("right", trunk, [0.10, 0.16, 0.058, 0, 0, 0],
                                      [0.18, 0.16, 0.058, 0, 0, 0], 1.4)
    assert fraction < 0.8 and joint == "LKnee"
    v = f.contact_verdict(fraction, joint, 1.4)
    assert not v.ok and joint in v.reason and "1.40 m/s" in v.reason
    # close to the hip the same stretch is easy
    fraction, _ = f.contact_speed("right", trunk, [-0.04, 0.16, 0.058, 0, 0, 0], [0.04, 0.16, 0.058, 0, 0, 0], 1.0)
    assert fraction >= 0.8


def test_closeness_orders_the_stages():
    assert Verdict(False, kind="reach", progress=0.99).closeness < Verdict(False, kind="ik").closeness
    assert Verdict(False, kind="collision", progress=0.2).closeness < Verdict(False, kind="collision",
                                                                              progress=0.7).closeness
    assert STAGES.index("contact_speed") > STAGES.index("limits") > STAGES.index("ik")



class OneJointLeg:
    """A stand-in robot model whose flying foot's x is its one joint's angle (m), speed limit 1 m/s."""
    joint_names = ["slide"]
    speed_limits = [1.0]

    def trajectory_angles(self, samples):
        return np.array([[s.flying_foot[0, 3]] for s in samples])

    def flying_in_support(self, support, angles):
        return pose_matrix([angles[0], 0.0, 0.0, 0, 0, 0])


class RunUpPlan:
    """A stand-in plan: the foot runs at `run_up` m/s for 0.3 s, then at `contact` m/s through the
    contact stretch (contact_margin either side of t_contact)."""

    def __init__(self, run_up, contact, margin):
        self.run_up, self.foot_velocity, self.support, self.kicking_foot = run_up, contact, "right", "left"
        self.half = margin / contact
        self.t_contact = 0.3 + self.half

    def phase_times(self, name):
        return (0.0, self.t_contact + 2 * self.half) if name == "kick" else None

    def samples(self, ts):
        x = np.where(ts < 0.3, self.run_up * ts, self.run_up * 0.3 + self.foot_velocity * (ts - 0.3))
        return [sample([float(v), 0.0, 0.0, 0, 0, 0], phase="kick") for v in x]


@pytest.mark.parametrize("run_up,contact,ok,words", [
    (0.8, 0.8, True, ""),                 # within the servo's speed: the foot gets the planned speed
    (1.6, 0.8, False, "catch up"),        # behind on the run-up, it catches up through the contact
    (0.8, 1.6, False, "only"),            # too fast for the servo at the contact itself
])
def test_servo_behind_on_the_run_up(run_up, contact, ok, words):
    """The servos on the run-up: a joint driven beyond its speed limit before the contact falls behind
    and catches up through the contact, so the ball would go faster than asked (the teen humanoid's hip
    pitch did that in simulation); the check refuses it and names the joint, as it refuses a contact
    the servo cannot drive fast enough."""
    f = Feasibility(ROBOT, params(min_contact_speed_fraction=0.8), servos=OneJointLeg())
    plan = RunUpPlan(run_up, contact, f.params.contact_margin)
    fraction, joint = f.tracked_contact_fraction(plan)
    v = f.run_up_verdict(plan)
    assert v.ok == ok, (fraction, v.reason)
    if ok:
        assert fraction == pytest.approx(1.0, abs=0.02)
    else:
        assert v.kind == "contact_speed" and "slide" in v.reason and words in v.reason
        assert (fraction > 1.1) if words == "catch up" else (fraction < 0.8)


class AcceleratingRunUp:
    """A stand-in plan: the left foot (support right) starts from rest at x0 at kick height and speeds
    up uniformly to `speed` m/s in `run_up` s, then runs on at that speed through the contact."""

    def __init__(self, speed, run_up, margin, x0=-0.06):
        self.foot_velocity, self.run_up, self.x0 = speed, run_up, x0
        self.support, self.kicking_foot = "right", "left"
        self.t_contact = run_up + margin / speed + 0.01
        self.half = margin / speed

    def phase_times(self, name):
        return (0.0, self.t_contact + 2 * self.half) if name == "kick" else None

    def samples(self, ts):
        v, T = self.foot_velocity, self.run_up
        x = np.where(ts < T, 0.5 * v / T * ts ** 2, 0.5 * v * T + v * (ts - T)) + self.x0
        return [sample([float(p), 0.16, 0.058, 0, 0, 0], phase="kick") for p in x]


def test_run_up_faster_than_the_torque_allows_is_refused(kinematics):
    """The leg's torque (the URDF's effort against the inertia and gravity below each joint): a foot
    that must reach the kick's speed from rest within a few centimetres needs more acceleration than
    the hip's servo can give the leg and would meet the ball late and slow, so it is refused with the
    joint named; the same kick with a longer run-up is planned."""
    f = Feasibility(ROBOT, params(), servos=kinematics)
    slow = f.run_up_verdict(AcceleratingRunUp(1.0, 0.15, f.params.contact_margin))
    assert slow.ok, slow.reason
    abrupt = f.run_up_verdict(AcceleratingRunUp(1.0, 0.008, f.params.contact_margin))
    assert not abrupt.ok and abrupt.kind == "contact_speed"
    assert "torque" in abrupt.reason and "LHip" in abrupt.reason and "1.00 m/s" in abrupt.reason
    # a stronger servo (effort x 10) gives the same abrupt run-up what it needs
    strong = Feasibility(ROBOT, params(min_torque_pace=f.params.min_torque_pace / math.sqrt(10.0)),
                         servos=kinematics)
    assert strong.run_up_verdict(AcceleratingRunUp(1.0, 0.008, f.params.contact_margin)).ok


@pytest.mark.parametrize("bx,by,deg", [(0.20, -0.09, 0), (0.20, 0.09, -20), (0.17, 0.10, 90)])
def test_kick_window_is_the_plans_kick_phase(kinematics, bx, by, deg):
    """The search judges the servos on the kick phase before any plan exists (kick_verdict, from the
    kick's poses) and the whole plan's check then leaves them out: that holds only if the window it
    builds is the plan's kick phase, sample for sample, trunk held."""
    import robot_checks
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.servo_checks import kick_window
    e, left, right, bias = robot_checks.in_process(ROBOT, kinematics)
    plan = e.plan(KickGoal(bx, by, math.radians(deg), 1.0), left, right, com_bias=bias)
    k0, k1 = plan.phase_times("kick")
    stretch = 2 * e.params.contact_margin / plan.foot_velocity
    accelerate = plan.t_contact - k0 - stretch / 2
    at = lambda t: plan.foot.sample(t)      # noqa: E731
    poses = {"ready": at(k0), "contact_in": at(k0 + accelerate), "contact_out": at(k0 + accelerate + stretch),
             "end": at(k1)}
    velocity = plan.foot.sample(plan.t_contact, 1)
    trunk = plan.sample(k0).trunk
    ts, window = kick_window(plan.support, trunk, poses, velocity, (accelerate, stretch, k1 - k0 - accelerate - stretch))
    assert ts[-1] >= accelerate + stretch - 1e-9 and len(window) > 10
    planned = plan.samples(ts=ts + k0)
    for w, p in zip(window, planned):
        np.testing.assert_allclose(w.flying_foot, p.flying_foot, atol=1e-9)
        np.testing.assert_allclose(w.trunk, p.trunk, atol=1e-9)


def test_the_legs_apart_on_the_path_the_servos_take(kinematics, monkeypatch):
    """A fast inward kick whose joints fall behind at their speed limits: the servos carry the foot on
    past the command where it turns back. Its commanded path keeps the legs min_leg_distance apart,
    the servos' path does not (the simulation's legs touched there), and the check names both links
    and move_back; a plan the engine returns keeps them apart on both paths."""
    from dynamic_kick.controller import KickController, Sensors
    from dynamic_kick.engine import GoalUnreachable, KickGoal
    from dynamic_kick.servo_checks import ServoChecks

    sensors = Sensors(t=0.0, joints=dict(ROBOT.standing_joints))
    goal = KickGoal(0.17, -0.05, math.radians(45), 1.4)
    with monkeypatch.context() as m:       # planned as before the check
        m.setattr(ServoChecks, "servo_path_verdict", lambda self, samples, angles: Verdict(True))
        plan = KickController(ROBOT, kinematics).plan_kick(goal, sensors)
    samples = plan.samples()
    f = Feasibility(ROBOT, params(), servos=kinematics)
    commanded = f.poses(samples)
    assert commanded.ok
    behind = f.servo_path_verdict(samples, commanded.angles)
    assert not behind.ok and behind.kind == "collision" and behind.phase == "move_back"
    assert "servos" in behind.reason and "foot" in behind.reason
    checked = 0
    for g in (goal, KickGoal(0.2, 0.0, 0.0, 1.4), KickGoal(0.17, 0.05, math.radians(-30), 1.4)):
        try:
            p = KickController(ROBOT, kinematics).plan_kick(g, sensors)
        except GoalUnreachable:
            continue
        s = p.samples()
        v = f.poses(s)
        assert v.ok and f.servo_path_verdict(s, v.angles).ok
        checked += 1
    assert checked >= 1           # the straight kick plans

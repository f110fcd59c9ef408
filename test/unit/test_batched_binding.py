"""The binding's batched calls give the per-sample path's answers: check_arrays as solve_trajectory (on a
planned kick, a collision, an IK failure), leg_distances as leg_distance pose by pose,
centre_of_mass_at as solve then centre_of_mass, Kinematics.validate_poses as validate; the servo path check with one call of the model as
with one call per pose, and servo_path as the plain step-by-step clamp."""
from dataclasses import dataclass

import numpy as np
import pytest

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import KickGoal
from dynamic_kick.feasibility import Feasibility
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.kick_params import KickParams
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml
from dynamic_kick.servo_checks import servo_path

ROBOT = load_robot_yaml()
with open(DEFAULT_URDF) as _f:
    URDF = _f.read()


@dataclass
class Sample:
    t: float
    phase: str
    support: str
    trunk: np.ndarray
    flying_foot: np.ndarray


@pytest.fixture(scope="module")
def kin():
    return Kinematics(ROBOT, URDF)


@pytest.fixture(scope="module")
def plan(kin):
    """A straight kick with the left foot from the YAML's standing pose."""
    controller = KickController(ROBOT, kin)
    return controller.plan_kick(KickGoal(0.20, 0.09, 0.0, 0.8), Sensors(t=0.0, joints=dict(ROBOT.standing_joints)))


def crossing(n=20):
    """The right foot slides in beside the left one and on into it: 0.16 m to 0.07 m between the soles."""
    return [Sample(0.01 * i, "kick", "left", pose_matrix([0.0, -0.08 + 0.045 * i / (n - 1), 0.40, 0, 0, 0]),
                   pose_matrix([0.0, -0.16 + 0.09 * i / (n - 1), 0.0, 0, 0, 0])) for i in range(n)]


def both(ik, samples, min_leg_distance):
    """(solve_trajectory's answer, check_arrays' answer) for the samples."""
    per_sample = ik.solve_trajectory([(s.support, s.trunk, s.flying_foot) for s in samples], min_leg_distance)
    arrays = ik.check_arrays(samples[0].support, np.array([s.trunk for s in samples]),
                             np.array([s.flying_foot for s in samples]), min_leg_distance)
    return per_sample, arrays


def assert_same(a, b):
    assert a[0] == b[0] and a[1] == b[1] and a[2] == b[2] and a[4] == b[4] and a[5] == b[5], (a, b)
    np.testing.assert_array_equal(a[3], b[3])     # the angles, NaN where not solved


def test_check_arrays_answers_as_solve_trajectory(kin, plan):
    ik = kin._planning_ik
    samples = plan.samples()
    for min_leg_distance in (None, 0.0, 0.01):
        a, b = both(ik, samples, min_leg_distance)
        assert a[0], a[2]                      # the plan passed its checks: every sample solved
        assert_same(a, b)
    a, b = both(ik, crossing(), 0.01)
    assert not a[0] and a[4] == "collision" and a[1] > 0
    assert_same(a, b)
    far = crossing()
    far[7].flying_foot[0, 3] = 1.0             # 1 m ahead: out of reach
    a, b = both(ik, far, 0.01)
    assert not a[0] and a[4] == "ik" and a[1] == 7
    assert_same(a, b)


def test_kinematics_answers_alike_through_either_call(kin, plan):
    samples = plan.samples()
    v = kin.validate(samples)
    assert v.ok
    mixed = [Sample(s.t, s.phase, s.support, s.trunk, s.flying_foot) for s in samples]
    last = samples[-1]                         # the same stance seen from the other foot
    other = "left" if last.support == "right" else "right"
    mixed.append(Sample(last.t + 0.02, "done", other, np.linalg.inv(last.flying_foot) @ last.trunk,
                        np.linalg.inv(last.flying_foot)))
    w = kin.validate(mixed)                    # two supports: solve_trajectory, one tuple a sample
    assert w.ok
    np.testing.assert_array_equal(w.angles[:-1], v.angles)


def test_validate_poses_answers_as_validate(kin, plan):
    """The screens' call (poses of one phase at one instant as two arrays) gives validate's verdict on
    the same poses as samples at t=0: a kick's poses, two soles crossing, a foot out of reach."""
    far = crossing()
    far[7].flying_foot[0, 3] = 1.0
    cases = [plan.samples()[::12], crossing(), far, crossing()[:3]]
    seen = set()
    for poses in cases:
        for min_leg_distance in (0.0, 0.01):
            at_once = [Sample(0.0, "kick", poses[0].support, s.trunk, s.flying_foot) for s in poses]
            a = kin.validate(at_once, min_leg_distance)
            b = kin.validate_poses(poses[0].support, np.array([s.trunk for s in poses]),
                                   np.array([s.flying_foot for s in poses]), "kick", min_leg_distance)
            assert (a.ok, a.index, a.kind, a.reason, a.links, a.distance) == \
                (b.ok, b.index, b.kind, b.reason, b.links, b.distance)
            if a.ok:
                np.testing.assert_array_equal(a.angles, b.angles)
            seen.add(a.kind)
    assert seen == {"", "collision", "ik"}     # every kind of answer was compared


def test_check_arrays_refuses_bad_arrays(kin):
    ik = kin._planning_ik
    eye = np.eye(4)[None].repeat(3, axis=0)
    with pytest.raises(ValueError):
        ik.check_arrays("left", eye[:, :3], eye, 0.01)
    with pytest.raises(ValueError):
        ik.check_arrays("left", eye, eye[:2], 0.01)
    skewed = eye.copy()
    skewed[1, 0, 1] = 0.5
    with pytest.raises(ValueError):
        ik.check_arrays("left", skewed, eye, 0.01)
    with pytest.raises(ValueError):
        ik.check_arrays("middle", eye, eye, 0.01)


def test_leg_distances_as_leg_distance_pose_by_pose(kin, plan):
    ik = kin._planning_ik
    angles = kin.trajectory_angles(crossing())
    crossed = np.array([ROBOT.standing_joints.get(n, 0.0) for n in kin.joint_names])
    crossed[1], crossed[5] = -0.35, 0.35       # the left hip rolls in: the shins cross
    angles = np.vstack([angles, kin.validate(plan.samples()).angles[::10], crossed])
    distances, left, right = kin.leg_distances(angles)
    assert len(distances) == len(angles) == len(left) == len(right)
    for q, d, a, b in zip(angles, distances, left, right):
        assert (d, a, b) == ik.leg_distance(q)
    assert distances[-1] < 0 and distances.min() < 0.01 < distances.max()
    with pytest.raises(ValueError):
        ik.leg_distances(np.zeros((2, 11)))


def test_centre_of_mass_at_as_solve_then_centre_of_mass(kin, plan):
    ik = kin._planning_ik
    for s in plan.samples()[::15]:
        ok, left, right, _reason = ik.solve(s.support, s.trunk, s.flying_foot)
        assert ok
        expected = ik.centre_of_mass(dict(zip(kin.joint_names, list(left) + list(right))))
        assert ik.centre_of_mass_at(s.support, s.trunk, s.flying_foot) == expected
    s = crossing()[0]
    far = s.flying_foot.copy()
    far[0, 3] = 1.0
    assert ik.centre_of_mass_at(s.support, s.trunk, far) is None
    assert kin.com_for_poses(s.support, s.trunk, far) is None


class SlowServos:
    """The robot model with its servos `slow` times their speed, so that they lag on the kick; with
    leg_distances (one call of the model for all lagging poses) or, batched=False, leg_distance only (a
    stand-in's way: one call per pose)."""

    def __init__(self, kin, slow, batched):
        self.kin = kin
        for name in ("joint_names", "lower_limits", "upper_limits"):
            setattr(self, name, getattr(kin, name))
        self.speed_limits = kin.speed_limits * slow
        self.leg_distance = kin.leg_distance
        if batched:
            self.leg_distances = kin.leg_distances


def test_servo_path_check_in_one_call_as_per_pose(kin, plan):
    samples = plan.samples()
    angles = kin.validate(samples).angles
    verdicts = []
    for min_leg_distance in (0.01, 0.05, 0.2):     # passes, then refused where the servos lag
        p = KickParams.from_dict(dict(ROBOT.kick_defaults, min_leg_distance=min_leg_distance))
        one = Feasibility(ROBOT, p, SlowServos(kin, 0.3, True)).servo_path_verdict(samples, angles)
        each = Feasibility(ROBOT, p, SlowServos(kin, 0.3, False)).servo_path_verdict(samples, angles)
        assert (one.ok, one.reason, one.kind, one.progress, one.phase, one.badness) == \
            (each.ok, each.reason, each.kind, each.progress, each.phase, each.badness)
        verdicts.append(one)
    assert verdicts[0].ok and not verdicts[-1].ok and "behind the plan" in verdicts[-1].reason


def test_servo_path_is_the_step_by_step_clamp():
    rng = np.random.default_rng(3)
    angles = np.cumsum(rng.normal(0.0, 0.05, (40, 12)), axis=0)
    angles[:10] = angles[0] + np.linspace(0.0, 0.01, 10)[:, None]      # slow at first: the servos keep up
    steps = np.full(12, 0.04)
    tracked = np.array(angles)
    for k in range(1, len(tracked)):
        tracked[k] = tracked[k - 1] + np.clip(angles[k] - tracked[k - 1], -steps, steps)
    np.testing.assert_allclose(servo_path(angles, steps), tracked, rtol=0, atol=1e-12)
    assert np.abs(tracked - angles).max() > 0.01          # the servos did fall behind
    slow = angles[:10]
    np.testing.assert_array_equal(servo_path(slow, steps), slow)

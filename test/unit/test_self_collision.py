"""The legs' self-collision through the built binding (dynamic_kick._leg_ik): Kinematics.validate and
check name the phase and the two links, trajectory_angles stays IK only, the CheckTrajectory request
carries min_leg_distance."""
import threading
from dataclasses import dataclass

import numpy as np
import pytest

from dynamic_kick.geometry import pose_matrix
from dynamic_kick.kinematics import Kinematics, TrajectoryCheck
from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml

ROBOT = load_robot_yaml()
with open(DEFAULT_URDF) as _f:
    URDF = _f.read()
FOOT_WIDTH = ROBOT.sole_width  # 0.106 m


@dataclass
class Sample:  # the fields of the engine's samples that the checks read
    t: float
    phase: str
    support: str
    trunk: np.ndarray
    flying_foot: np.ndarray


def side_by_side(flying_y, t=0.0, phase="kick", support="left"):
    """base_link midway between the soles, 0.40 m up; the flying sole flying_y beside the support one."""
    return Sample(t, phase, support, pose_matrix([0.0, flying_y / 2, 0.40, 0, 0, 0]),
                  pose_matrix([0.0, flying_y, 0.0, 0, 0, 0]))


@pytest.fixture(scope="module")
def kin():
    try:
        return Kinematics(ROBOT, URDF)
    except ImportError as e:
        pytest.fail("the binding dynamic_kick._leg_ik is not built (make build; source "
                    "build/ws/devel/setup.bash): %s" % e)


def crossing():
    """The right foot slides in beside the left one and on into it: 0.16 m to 0.07 m between the soles."""
    phases = ["raise_foot"] * 10 + ["kick"] * 10
    return [side_by_side(-0.16 + 0.09 * i / 19, t=0.5 + 0.01 * i, phase=phases[i]) for i in range(20)]


def test_validate_names_the_links_and_the_phase(kin):
    samples = crossing()
    v = kin.validate(samples)
    assert isinstance(v, TrajectoryCheck)
    assert not v.ok and v.kind == "collision" and v.angles is None
    # the first sample whose feet come within min_leg_distance (0.01 m)
    gaps = [-s.flying_foot[1, 3] - FOOT_WIDTH for s in samples]
    assert v.index == next(i for i, g in enumerate(gaps) if g < kin.min_leg_distance)
    assert v.links == ("l_foot", "r_foot")
    assert v.distance < kin.min_leg_distance
    phase = samples[v.index].phase
    assert "in phase %s (t=%.2f s)" % (phase, samples[v.index].t - samples[0].t) in v.reason, v.reason
    assert "l_foot and r_foot" in v.reason and "min_leg_distance 0.010 m" in v.reason, v.reason
    assert kin.check(samples) == (False, v.reason)
    # trajectory_angles is IK only: the crossing is reachable
    angles = kin.trajectory_angles(samples)
    assert angles is not None and angles.shape == (20, 12)


def test_valid_trajectory_and_min_leg_distance(kin):
    five_mm = [side_by_side(-(FOOT_WIDTH + 0.005))]
    v = kin.validate(five_mm)
    assert not v.ok and v.kind == "collision" and v.index == 0
    assert abs(v.distance - 0.005) < 5e-4
    kin.min_leg_distance = 0.004
    try:
        v = kin.validate(five_mm)
        assert v.ok and v.kind == "" and v.reason == "" and v.index == -1
        assert v.angles.shape == (1, 12)
        assert kin.check(five_mm) == (True, "")
    finally:
        kin.min_leg_distance = 0.01
    standing = [side_by_side(-ROBOT.foot_distance, t=0.01 * i) for i in range(5)]
    v = kin.validate(standing)
    assert v.ok and v.angles.shape == (5, 12)
    np.testing.assert_allclose(v.angles, kin.trajectory_angles(standing))


def test_ik_failure_keeps_its_reason(kin):
    samples = [side_by_side(-0.16, t=0.1 * i, phase=p) for i, p in enumerate(["trunk_shift", "windup"])]
    samples[1].flying_foot[0, 3] = 1.0  # 1 m ahead
    v = kin.validate(samples)
    assert not v.ok and v.kind == "ik" and v.index == 1 and v.links == ()
    assert v.reason.startswith("the legs cannot reach the planned pose in phase windup (t=0.10 s): sample 1:")


def test_binding_results(kin):
    ik = kin._planning_ik
    d, left, right = ik.leg_distance(ROBOT.standing_joints)
    assert 0.04 < d < 0.06 and left.startswith("l_") and right.startswith("r_")
    q = [ROBOT.standing_joints.get(n, 0.0) for n in kin.joint_names]
    assert ik.leg_distance(q) == (d, left, right)
    q[1], q[5] = -0.35, 0.35  # the left hip rolls in: the shins cross
    d, left, right = ik.leg_distance(np.array(q))
    assert d < 0 and (left, right) == ("l_lower_leg", "r_lower_leg")
    with pytest.raises(ValueError):
        ik.leg_distance([0.0] * 11)
    assert "l_cleat_fl" in ik.collision_links("left") and "r_foot" in ik.collision_links("right")
    assert ik.excluded_pairs() == []  # nothing of this robot's legs touches when standing
    raw = [(s.support, s.trunk, s.flying_foot) for s in crossing()]
    ok, index, reason, angles, kind, collision = ik.solve_trajectory(raw, 0.01)
    assert not ok and kind == "collision" and collision[1:] == ("l_foot", "r_foot")
    assert np.isfinite(angles[:index + 1]).all() and np.isnan(angles[index + 1:]).all()
    ok, index, reason, angles, kind, collision = ik.solve_trajectory(raw, None)  # IK only
    assert ok and index == -1 and kind == "" and collision is None and np.isfinite(angles).all()
    ok, *_ = ik.solve_trajectory(raw)  # default 0.0: the feet intersect at the end
    assert not ok


def test_solve_trajectory_from_threads(kin):
    # the check releases the GIL; its warm start is shared per object and kept apart by a lock
    raw = [(s.support, s.trunk, s.flying_foot) for s in crossing()]
    expected = kin._planning_ik.solve_trajectory(raw, 0.01)[:3]
    results = []
    def run():
        for _ in range(20):
            results.append(kin._planning_ik.solve_trajectory(raw, 0.01)[:3])
    threads = [threading.Thread(target=run) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 60 and all(r == expected for r in results)


def test_check_request_carries_min_leg_distance():
    pytest.importorskip("genpy")
    from dynamic_kick.ros.conversions import check_request
    sole_of = {"left": "l_sole", "right": "r_sole"}
    assert check_request(crossing(), sole_of).min_leg_distance == 0.01
    req = check_request(crossing(), sole_of, min_leg_distance=0.02)
    assert req.min_leg_distance == 0.02 and len(req.trunk) == 12 * 20


def test_a_leg_against_the_trunk_is_checked():
    """A box fixed to the trunk ahead of the hips (a pelvis shell, a belly; random humanoid seed 8 had its
    trunk box round the hip axes) is clear of the standing legs and in the way of a thigh swung forward.
    The checks saw only the legs against each other: the planner sent the thigh through it and the
    simulated thigh stopped there, the ball missed. Now the pair is checked and named."""
    belly = ('<joint name="belly_joint" type="fixed"><parent link="torso"/><child link="belly"/>'
             '<origin xyz="0.09 0 -0.09"/></joint><link name="belly"><collision><geometry>'
             '<box size="0.03 0.3 0.04"/></geometry></collision></link>')
    kin = Kinematics(ROBOT, URDF.replace("</robot>", belly + "</robot>"))
    ik = kin._planning_ik
    assert "belly" not in " ".join(ik.collision_links("left") + ik.collision_links("right"))
    q = dict(ROBOT.standing_joints)
    d, _left, _right = ik.leg_distance(q)
    assert d > 0.01                              # standing: clear, so the pair is not excluded
    q["LHipPitch"] = -1.0                        # the left thigh swung forward into the belly
    d, left, right = ik.leg_distance(q)
    assert d < 0 and (left, right) == ("l_upper_leg", "belly")
    trunk = pose_matrix([0.0, -0.055, 0.40, 0, 0, 0])
    v = kin.validate([Sample(0.0, "kick", "right", trunk, pose_matrix([0.06, 0.11, 0.12, 0, 0, 0]))])
    assert not v.ok and v.kind == "collision" and v.links == ("l_upper_leg", "belly")
    assert "a leg and the trunk would intersect" in v.reason

"""The robot's kinematics in Python, through the binding of the C++ IK library (one solver, not two):
sole poses from joint angles, the centre of mass from the URDF's masses, leg IK and trajectory checks
(reach, joint limits and the legs' self-collision from the URDF's collision geometry)."""
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Dict, Optional, Sequence, Tuple

import numpy as np

from .geometry import inverse
from .imu_mount import ImuMount
from .leg_dynamics import LegDynamics
from .robot_config import RobotConfig


class IKError(RuntimeError):
    pass


@dataclass
class TrajectoryCheck:
    """The verdict on planned samples: IK, joint limits and the legs' self-collision in one pass."""
    ok: bool
    index: int                   # the first failing sample, -1 when ok
    kind: str                    # "" when ok, "ik" (out of reach or joint limits) or "collision"
    reason: str                  # names the phase, the time and, for a collision, the two links
    angles: Optional[np.ndarray]  # (N, 12) leg angles (joint_names order) when ok, else None
    links: Tuple[str, ...] = ()  # (left link, right link) of a collision
    distance: Optional[float] = None  # m between those links (negative: intersecting)


ANKLE_STEP = 1e-4   # rad: the ankle joints' step that finds their axes (ankle_turn)


class Kinematics:
    # m: how far apart the legs must stay in check() and validate(); leg parts nearer than this in the
    # standing pose are never checked against each other (the collision model's exclusion distance)
    min_leg_distance = 0.01

    def __init__(self, robot: RobotConfig, urdf_xml: str):
        from ._leg_ik import LegIK  # built by catkin into the devel space's dynamic_kick package
        self.robot = robot
        def solver():
            return LegIK(urdf_xml, robot.base_link, robot.legs["left"].sole, robot.legs["right"].sole,
                         robot.legs["left"].joints, robot.legs["right"].joints,
                         standing_joints=robot.standing_joints, exclusion_distance=self.min_leg_distance)
        self.ik = solver()
        self.joint_names = robot.legs["left"].joints + robot.legs["right"].joints
        limits = {j.get("name"): float(j.find("limit").get("velocity", "inf"))
                  for j in ET.fromstring(urdf_xml).iter("joint") if j.find("limit") is not None}
        self.dynamics = LegDynamics.from_urdf(urdf_xml, robot)   # the legs' torque against their inertia
        self.imu_mount = ImuMount.from_urdf(urdf_xml, robot)      # the IMU's readings as the trunk's (None: as read)
        self.speed_limits = np.array([limits.get(n, float("inf")) for n in self.joint_names])
        lower_upper = [self.ik.joint_limits(side) for side in ("left", "right")]
        self.lower_limits = np.array(list(lower_upper[0][0]) + list(lower_upper[1][0]))
        self.upper_limits = np.array(list(lower_upper[0][1]) + list(lower_upper[1][1]))
        # planning solves poses far from the running kick's: its own solver keeps their warm starts apart
        self._planning_ik = solver()
        self._standing_soles = {}    # each sole in base_link at the standing pose (support_leg_angles)

    def leg_angles(self, side: str, joints: Dict[str, float]):
        return [joints.get(n, 0.0) for n in self.robot.legs[side].joints]

    def sole_in_base(self, side: str, joints: Dict[str, float]) -> np.ndarray:
        return np.asarray(self.ik.forward(side, self.leg_angles(side, joints)))

    def soles_in_base(self, joints: Dict[str, float]):
        return self.sole_in_base("left", joints), self.sole_in_base("right", joints)

    def ankle_turn(self, side: str, joints: Dict[str, float], roll: float, pitch: float,
                   sole: Optional[np.ndarray] = None) -> np.ndarray:
        """The sole's motion (4x4, in its own frame) when the leg's ankle joints (its last two) turn it
        by roll and pitch about its x and y axes, the leg at joints: the support foot turned against
        the rest of the robot by its ankle alone, every link above it in its place (the joints' axes
        from the chain itself, whatever their order or sign). sole: the sole in base_link at joints
        when the caller has it already (sole_in_base). In the control loop: three FK calls."""
        q = np.array(self.leg_angles(side, joints), float)
        if sole is None:
            sole = np.asarray(self.ik.forward(side, list(q)))
        back = sole[:3, :3].T
        axes = []                 # each ankle joint's axis (x, y in the sole frame), per rad
        for k in (4, 5):
            turned = q.copy()
            turned[k] += ANKLE_STEP
            R = back @ np.asarray(self.ik.forward(side, list(turned)))[:3, :3]
            axes.append(((R[2, 1] - R[1, 2]) / (2 * ANKLE_STEP), (R[0, 2] - R[2, 0]) / (2 * ANKLE_STEP)))
        (ax, ay), (bx, by) = axes
        det = ax * by - bx * ay
        if abs(det) > 1e-9:       # the joint turns that make (roll, pitch), the 2x2 system solved
            q[4] += (roll * by - bx * pitch) / det
            q[5] += (ax * pitch - ay * roll) / det
        else:                     # axes in line (no such ankle): the nearest turn
            q[4:6] += np.linalg.lstsq(np.array(axes).T, np.array([roll, pitch]), rcond=None)[0]
        return inverse(sole) @ np.asarray(self.ik.forward(side, list(q)))

    def com_in_support(self, support: str, joints: Dict[str, float], sole: Optional[np.ndarray] = None) -> np.ndarray:
        """Centre of mass in the support sole's frame (x, y, z); sole: the support sole in base_link when
        the caller has it already (sole_in_base)."""
        com, _mass = self.ik.centre_of_mass(joints)
        sole = self.sole_in_base(support, joints) if sole is None else sole
        return sole[:3, :3].T @ (np.asarray(com) - sole[:3, 3])

    def total_mass(self) -> float:
        return self.ik.centre_of_mass({})[1]

    def solve(self, support: str, trunk: np.ndarray, flying: np.ndarray) -> Dict[str, float]:
        """All 12 leg joints for the trunk and flying foot poses (support sole frame)."""
        ok, left, right, reason = self.ik.solve(support, np.ascontiguousarray(trunk),
                                                np.ascontiguousarray(flying))
        if not ok:
            raise IKError(reason)
        return dict(zip(self.joint_names, list(left) + list(right)))

    def _solve_trajectory(self, samples: Sequence, min_leg_distance: Optional[float]):
        """The binding's (ok, index, reason, angles, kind, collision) with the planning solver's own warm
        start; min_leg_distance None: IK only. Samples of one support foot go in as two (N, 4, 4) arrays
        (check_arrays: the same check, no Python object per sample)."""
        if samples and getattr(samples, "trunks", None) is not None:    # kick_plan.Samples: one support foot
            return self._planning_ik.check_arrays(samples[0].support, samples.trunks, samples.feet, min_leg_distance)
        if samples and len({s.support for s in samples}) == 1:
            return self._planning_ik.check_arrays(samples[0].support, np.array([s.trunk for s in samples], float),
                                                  np.array([s.flying_foot for s in samples], float), min_leg_distance)
        return self._planning_ik.solve_trajectory(
            [(s.support, np.ascontiguousarray(s.trunk), np.ascontiguousarray(s.flying_foot))
             for s in samples], min_leg_distance)

    def trajectory_angles(self, samples: Sequence):
        """(N, 12) leg angles (joint_names order) of planned samples, or None if one is out of reach
        (IK and joint limits only, no self-collision)."""
        ok, _index, _reason, angles, _kind, _collision = self._solve_trajectory(samples, None)
        return np.asarray(angles) if ok else None

    def pose_angles(self, support: str, trunks: np.ndarray, feet: np.ndarray):
        """trajectory_angles of poses of one support foot given as two (N, 4, 4) arrays (trunk and
        flying sole in the support sole's frame)."""
        ok, _index, _reason, angles, _kind, _collision = self._planning_ik.check_arrays(support, trunks, feet, None)
        return np.asarray(angles) if ok else None


    def leg_distances(self, angles):
        """leg_distance for M poses (M, 12) in one call of the binding: (distances (M,), left links,
        right links)."""
        return self._planning_ik.leg_distances(np.asarray(angles, float).reshape(-1, 12))

    def flying_in_support(self, support: str, angles) -> np.ndarray:
        """The flying sole in the support sole's frame for 12 leg angles (joint_names order)."""
        left, right = list(angles[:6]), list(angles[6:])
        sole = {"left": np.asarray(self.ik.forward("left", left)),
                "right": np.asarray(self.ik.forward("right", right))}
        return inverse(sole[support]) @ sole["right" if support == "left" else "left"]

    def com_for_poses(self, support: str, trunk: np.ndarray, flying: np.ndarray):
        """The CoM (x, y, z) in the support sole frame with the legs at these poses (support sole
        frame), or None when the legs cannot reach them."""
        at = self._planning_ik.centre_of_mass_at(support, np.ascontiguousarray(trunk), np.ascontiguousarray(flying))
        if at is None:
            return None
        com, _mass = at
        return (trunk @ np.array([com[0], com[1], com[2], 1.0]))[:3]

    def support_leg_angles(self, support: str, trunk: np.ndarray) -> Optional[np.ndarray]:
        """The support leg's 6 angles (hip to ankle) holding the trunk (4x4, support sole frame), or None
        when it cannot within its joint limits; the other leg is put at its standing pose under the trunk,
        so only the support leg is judged (IK only, the check's own warm start)."""
        flying = "left" if support == "right" else "right"
        if flying not in self._standing_soles:
            self._standing_soles[flying] = self.sole_in_base(flying, self.robot.standing_joints)
        ok, _index, _reason, angles, _kind, _collision = self._planning_ik.solve_trajectory(
            [(support, trunk, trunk @ self._standing_soles[flying])], None)
        if not ok:
            return None
        return np.asarray(angles)[0, :6] if support == "left" else np.asarray(angles)[0, 6:]

    def validate(self, samples: Sequence, min_leg_distance: Optional[float] = None) -> TrajectoryCheck:
        """Planned samples checked in one pass with their own warm start: IK, joint limits, then the legs
        at least min_leg_distance apart (default: the class's). Stops at the first failing sample."""
        result = self._solve_trajectory(samples, self.min_leg_distance if min_leg_distance is None else min_leg_distance)
        return self._verdict(result, lambda i: (samples[i].phase, samples[i].t - samples[0].t))

    def validate_rows(self, samples: Sequence, rows, min_leg_distance: Optional[float] = None) -> TrajectoryCheck:
        """validate() of samples[rows] for a plan's samples (kick_plan.Samples: one support foot, their
        poses as arrays): the same check and verdict, the poses taken from the arrays."""
        rows = np.asarray(rows, int)
        first = samples[int(rows[0])]
        result = self._planning_ik.check_arrays(first.support, samples.trunks[rows], samples.feet[rows], self.min_leg_distance
                                                if min_leg_distance is None else min_leg_distance)
        return self._verdict(result, lambda i: (samples[int(rows[i])].phase, samples[int(rows[i])].t - first.t))

    def validate_poses(self, support: str, trunks: np.ndarray, feet: np.ndarray, phase: str,
                       min_leg_distance: Optional[float] = None) -> TrajectoryCheck:
        """validate() for poses given as two (N, 4, 4) arrays (trunk and flying sole in the support sole's
        frame) of one phase at one instant: the same check and verdict, without a sample object each
        (the search's screens check a few poses per call, thousands of calls per UNREACHABLE answer)."""
        return self.pose_verdict(self.check_poses(support, trunks, feet, min_leg_distance), phase)

    def check_poses(self, support: str, trunks, feet, min_leg_distance: Optional[float] = None) -> tuple:
        """validate_poses' answer as the binding gives it (check_arrays: ok, index, reason, angles, kind,
        collision), for pose_verdict."""
        return self._planning_ik.check_arrays(support, trunks, feet, self.min_leg_distance
                                              if min_leg_distance is None else min_leg_distance)

    def check_groups(self, support: str, trunks, feet, min_leg_distance: Optional[float] = None) -> list:
        """check_poses of the flying sole poses `feet` (M, 4, 4) held with each trunk of `trunks` (K, 4, 4)
        in turn, in order, until one passes, in one call of the binding (check_groups): the answers of the
        trunks checked (no angles), the last the first that passes if one does."""
        return [(ok, index, reason, None, kind, collision) for ok, index, reason, kind, collision in
                self._planning_ik.check_groups(support, trunks, feet, self.min_leg_distance
                                               if min_leg_distance is None else min_leg_distance)]

    def pose_verdict(self, result, phase: str) -> TrajectoryCheck:
        """The TrajectoryCheck of a check_poses (or check_groups) answer for poses of one phase."""
        return self._verdict(result, lambda i: (phase, 0.0))

    def _verdict(self, result, when_of) -> TrajectoryCheck:
        ok, index, reason, angles, kind, collision = result
        if ok:
            return TrajectoryCheck(True, -1, "", "", None if angles is None else np.asarray(angles))
        when = "in phase %s (t=%.2f s)" % when_of(index)
        if kind == "collision":
            distance, left_link, right_link = collision
            return TrajectoryCheck(False, index, kind, "the legs would collide %s: %s" % (when, reason), None,
                                   (left_link, right_link), distance)
        return TrajectoryCheck(False, index, kind,
                               "the legs cannot reach the planned pose %s: %s" % (when, reason), None)

    def check(self, samples: Sequence) -> tuple:
        """(ok, reason) for a planned trajectory: validate() without the angles."""
        verdict = self.validate(samples)
        return verdict.ok, verdict.reason

    def leg_distance(self, joints) -> tuple:
        """(distance m, left link, right link): the legs' closest pair for a {joint: angle} dict or 12
        leg angles (joint_names order); negative when they intersect."""
        return self._planning_ik.leg_distance(joints)

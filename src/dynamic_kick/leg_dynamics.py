"""How fast a leg's servos can speed its joints up, from the URDF: each leg joint's torque (`effort`),
the inertia of everything below it about its axis and the torque gravity puts on it, at a pose. A joint
that must accelerate the stretched leg from rest to its speed limit in a short run-up is held back by
its torque long before its speed limit matters (the kid humanoid's hip pitch: 8.4 N m against about
0.1 kg m^2, some 70 rad/s^2: 80 ms to 5.5 rad/s).

`LegDynamics.from_urdf(xml, robot)`; `accelerations(side, q, gravity)` -> the largest |acceleration|
(rad/s^2) of each of the leg's six joints, with the other joints held (the diagonal of the joint-space
inertia, the coupling left out), for N poses at once. Plain numpy, no ROS."""
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Dict, List

import numpy as np

from .geometry import pose_matrix
from .robot_config import GRAVITY


def _origin(el):
    o = el.find("origin") if el is not None else None
    xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
    rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
    return pose_matrix(xyz + rpy)


@dataclass
class _Body:
    """A link's mass, centre of mass and inertia (at the CoM) in the frame of the leg joint it moves
    with, for the joint's angle at 0 (the fixed chain from that joint's child folded in)."""
    joint: int            # index in the leg's six joints of the last moving joint above it
    mass: float
    com: np.ndarray       # (3,) in the joint's child frame
    inertia: np.ndarray   # (3, 3) in the joint's child frame


class LegDynamics:
    def __init__(self, legs: Dict[str, dict], efforts: Dict[str, np.ndarray]):
        self.legs, self.efforts = legs, efforts

    @classmethod
    def from_urdf(cls, urdf_xml: str, robot):
        root = ET.fromstring(urdf_xml)
        joints = {j.get("name"): j for j in root.iter("joint")}
        child_of = {j.find("child").get("link"): j for j in root.iter("joint")}
        children = {}
        for j in root.iter("joint"):
            children.setdefault(j.find("parent").get("link"), []).append(j)
        links = {l.get("name"): l for l in root.iter("link")}
        legs, efforts = {}, {}
        for side in ("left", "right"):
            names = robot.legs[side].joints
            chain = [joints[n] for n in names]
            # each joint's frame at angle 0 in the previous joint's child frame (base_link for the first)
            offsets = [_origin(chain[0])]
            for k in range(1, 6):
                T = np.eye(4)
                link, path = chain[k].find("parent").get("link"), [chain[k]]
                while link != chain[k - 1].find("child").get("link"):
                    j = child_of[link]
                    path.append(j)
                    link = j.find("parent").get("link")
                for j in reversed(path):
                    T = T @ _origin(j)
                offsets.append(T)
            axes = [np.array([float(v) for v in (j.find("axis").get("xyz") if j.find("axis") is not None
                                                 else "1 0 0").split()]) for j in chain]
            axes = [a / np.linalg.norm(a) for a in axes]
            bodies: List[_Body] = []
            moving = {n: k for k, n in enumerate(names)}

            def walk(link_name, k, T):
                inertial = links[link_name].find("inertial") if link_name in links else None
                if inertial is not None and inertial.find("mass") is not None:
                    m = float(inertial.find("mass").get("value"))
                    To = T @ _origin(inertial)
                    i = inertial.find("inertia")
                    I = np.zeros((3, 3)) if i is None else np.array(
                        [[float(i.get("ixx", 0)), float(i.get("ixy", 0)), float(i.get("ixz", 0))],
                         [float(i.get("ixy", 0)), float(i.get("iyy", 0)), float(i.get("iyz", 0))],
                         [float(i.get("ixz", 0)), float(i.get("iyz", 0)), float(i.get("izz", 0))]])
                    if m > 0:
                        bodies.append(_Body(k, m, To[:3, 3].copy(), To[:3, :3] @ I @ To[:3, :3].T))
                for j in children.get(link_name, []):
                    if j.get("name") in moving:
                        if moving[j.get("name")] == k + 1:
                            walk(j.find("child").get("link"), k + 1, np.eye(4))
                        continue
                    walk(j.find("child").get("link"), k, T @ _origin(j))
            walk(chain[0].find("child").get("link"), 0, np.eye(4))
            legs[side] = dict(offsets=offsets, axes=axes, bodies=bodies)
            efforts[side] = np.array([float(j.find("limit").get("effort", "inf")) if j.find("limit") is not None
                                      else np.inf for j in chain])
        return cls(legs, efforts)

    def accelerations(self, side: str, q, gravity=(0.0, 0.0, -GRAVITY)):
        """(N, 6) the largest |acceleration| of each joint of the leg at each of the poses q (N, 6), from
        rest, against gravity (a vector in base_link, or (N, 3)): (effort - |gravity torque|) / inertia
        about the axis of everything below the joint; 0 where gravity alone takes the whole effort.
        All bodies at once: each joint k sums over the bodies that move with joints k..5."""
        leg = self._packed(side)
        q = np.atleast_2d(np.asarray(q, float))
        n = len(q)
        g = np.broadcast_to(np.asarray(gravity, float), (n, 3))
        R, p = np.broadcast_to(np.eye(3), (n, 3, 3)), np.zeros((n, 3))
        points, axes, turned = np.empty((n, 6, 3)), np.empty((n, 6, 3)), np.empty((n, 6, 3, 3))
        K, KK = leg["screws"]            # Rodrigues: each joint's turn about its axis, all at once
        s, c = np.sin(q)[:, :, None, None], np.cos(q)[:, :, None, None]
        turns = np.eye(3) + s * K + (1 - c) * KK                         # (N, 6, 3, 3)
        for k in range(6):           # the chain in rotations and points (3x3 and 3-vectors, not 4x4)
            offset = leg["offsets"][k]
            p = p + R @ offset[:3, 3]
            R = R @ offset[:3, :3]
            points[:, k] = p
            axes[:, k] = R @ leg["axes"][k]
            R = R @ turns[:, k]
            turned[:, k] = R
        moves_with = leg["moves_with"]                                   # (B,) the joint each body moves with
        R = turned[:, moves_with]                                        # (N, B, 3, 3)
        # each body's CoM in base_link: its joint's child frame (rotation R, origin at that joint's point)
        coms = (R @ leg["com_all"][None, :, :, None])[..., 0] + points[:, moves_with]     # (N, B, 3)
        r = coms[:, None, :, :] - points[:, :, None, :]                  # (N, 6, B, 3)
        along = (r @ axes[:, :, :, None])[..., 0]                        # (N, 6, B)
        # each body's own inertia about each axis, a . W a = sum_ij a_i a_j W_ij (W: in base_link)
        world = (R @ leg["inertia_all"][None] @ np.swapaxes(R, 2, 3)).reshape(n, -1, 9)
        own = (axes[:, :, :, None] * axes[:, :, None, :]).reshape(n, 6, 9) @ np.swapaxes(world, 1, 2)   # (N, 6, B)
        below = leg["below"]                                             # (6, B): body moves with joint >= k
        m = leg["mass_all"]
        square = (r[..., None, :] @ r[..., :, None])[..., 0, 0]
        inertia = ((m * (square - along ** 2) + own) * below).sum(axis=2)
        # torque of m g at r about a: m r . (g x a)
        gx, gy, gz = g[:, None, 0], g[:, None, 1], g[:, None, 2]
        ax, ay, az = axes[..., 0], axes[..., 1], axes[..., 2]
        w = np.stack([gy * az - gz * ay, gz * ax - gx * az, gx * ay - gy * ax], axis=2)
        torque = ((r @ w[:, :, :, None])[..., 0] * (m * below)).sum(axis=2)
        room = np.maximum(self.efforts[side][None, :] - np.abs(torque), 0.0)
        return room / np.maximum(inertia, 1e-9)

    def _packed(self, side):
        """The leg's bodies as arrays: mass, CoM and inertia (in the frame of the joint they move
        with), that joint, and which joints each body lies below."""
        leg = self.legs[side]
        if "mass_all" not in leg:
            bodies = leg["bodies"]
            leg["mass_all"] = np.array([b.mass for b in bodies])
            leg["com_all"] = np.array([b.com for b in bodies]).reshape(-1, 3)
            leg["inertia_all"] = np.array([b.inertia for b in bodies]).reshape(-1, 3, 3)
            leg["moves_with"] = np.array([b.joint for b in bodies], int)
            leg["below"] = (leg["moves_with"][None, :] >= np.arange(6)[:, None]).astype(float)
            screws = [_screw(axis) for axis in leg["axes"]]
            leg["screws"] = (np.array([k for k, _ in screws]), np.array([kk for _, kk in screws]))   # (6, 3, 3) each
        return leg


def _screw(axis):
    """(K, K @ K) of a unit axis: its rotations are I + sin K + (1 - cos) K K (Rodrigues)."""
    x, y, z = axis
    K = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return K, K @ K


def torque_pace(dynamics: LegDynamics, side: str, q, trunks, step: float):
    """How much of the plan's pace the leg's torque allows over a stretch of planned joint angles
    q (N, 6) sampled every `step` s with the trunk (N, 4, 4, base_link in the support sole's frame, its
    sole flat on the ground: gravity along the frame's -z): the smallest sqrt(available / planned
    acceleration) over the joints and samples (a plan run slower by that factor would need no more
    than the torque gives), and the joint's index. (inf, -1) when the plan needs no acceleration."""
    q = np.asarray(q, float)
    if len(q) < 3:
        return float("inf"), -1
    qdd = np.abs(np.diff(q, 2, axis=0)) / step ** 2
    g = np.einsum("nji,j->ni", np.asarray(trunks)[1:-1, :3, :3], np.array([0.0, 0.0, -GRAVITY]))
    available = dynamics.accelerations(side, q[1:-1], g)
    ratio = qdd / np.maximum(available, 1e-9)
    worst = float(ratio.max())
    if worst <= 0.0:
        return float("inf"), -1
    return 1.0 / np.sqrt(worst), int(np.argmax(ratio.max(axis=0)))

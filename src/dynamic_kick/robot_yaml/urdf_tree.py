"""The URDF as the robot YAML maker reads it: links (mass, collision shapes), joints (origin, axis, limits)
and forward kinematics of any link. Plain Python (numpy; no ROS)."""
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np

from ..geometry import rpy_matrix

MOVABLE = ("revolute", "continuous", "prismatic")


class RobotYamlError(ValueError):
    """The URDF cannot give a robot YAML; the message names what is missing."""


@dataclass
class Joint:
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray            # 4x4 parent -> joint frame
    axis: np.ndarray
    lower: float = -math.inf
    upper: float = math.inf
    velocity: float = math.inf
    effort: float = math.inf

    @property
    def movable(self):
        return self.type in MOVABLE


@dataclass
class Collision:
    kind: str                     # box, cylinder, sphere, mesh
    size: Tuple[float, ...]       # box (x, y, z), cylinder (radius, length), sphere (radius,), mesh ()
    origin: np.ndarray            # 4x4 in the link frame


@dataclass
class Link:
    name: str
    mass: float = 0.0
    has_inertial: bool = False
    com: Tuple[float, float, float] = (0.0, 0.0, 0.0)   # the inertial origin in the link frame
    collisions: List[Collision] = field(default_factory=list)


def _origin(element):
    T = np.eye(4)
    if element is None:
        return T
    xyz = [float(v) for v in (element.get("xyz") or "0 0 0").split()]
    rpy = [float(v) for v in (element.get("rpy") or "0 0 0").split()]
    T[:3, :3] = rpy_matrix(*rpy)
    T[:3, 3] = xyz
    return T


def _rotation(axis, angle):
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def _link(l) -> Link:
    link = Link(l.get("name"))
    inertial = l.find("inertial")
    if inertial is not None:
        link.has_inertial = True
        m = inertial.find("mass")
        link.mass = float(m.get("value", 0.0)) if m is not None else 0.0
        link.com = tuple(_origin(inertial.find("origin"))[:3, 3])
    for c in l.findall("collision"):
        g = c.find("geometry")
        if g is None or len(g) == 0:
            continue
        shape = g[0]
        if shape.tag == "box":
            size = tuple(float(v) for v in shape.get("size").split())
        elif shape.tag == "cylinder":
            size = (float(shape.get("radius")), float(shape.get("length")))
        elif shape.tag == "sphere":
            size = (float(shape.get("radius")),)
        else:
            size = ()
        link.collisions.append(Collision(shape.tag, size, _origin(c.find("origin"))))
    return link


def _joint(j) -> Joint:
    axis = j.find("axis")
    lim = j.find("limit")
    joint = Joint(j.get("name"), j.get("type"), j.find("parent").get("link"), j.find("child").get("link"),
                  _origin(j.find("origin")),
                  np.array([float(v) for v in (axis.get("xyz") if axis is not None else "1 0 0").split()]))
    if lim is not None:
        for key in ("lower", "upper", "velocity", "effort"):
            if lim.get(key) is not None:
                setattr(joint, key, float(lim.get(key)))
    return joint


def _imu_sensors(root) -> List[str]:
    """The links the URDF's <gazebo> elements put an IMU on: <gazebo reference="LINK"> holding a
    <sensor type="imu"> or an IMU plugin, or an IMU plugin's <bodyName>/<frameName> (gazebo_ros_imu)."""
    out = []
    for g in root.iter("gazebo"):
        plugins = [p for p in g.iter("plugin") if "imu" in (p.get("filename", "") + p.get("name", "")).lower()]
        if g.get("reference") and (any(s.get("type") == "imu" for s in g.iter("sensor")) or plugins):
            out.append(g.get("reference"))
        for p in plugins:
            out += [e.text.strip() for e in list(p.iter("bodyName")) + list(p.iter("frameName")) if e.text]
    return list(dict.fromkeys(out))


class UrdfTree:
    """The URDF's links and joints with forward kinematics of any link (joints at given angles)."""

    def __init__(self, urdf_xml: str):
        try:
            root = ET.fromstring(urdf_xml)
        except ET.ParseError as e:
            raise RobotYamlError("the URDF is not valid XML: %s" % e) from None
        self.name = root.get("name", "")
        self.links: Dict[str, Link] = {}
        for l in root.iter("link"):
            link = _link(l)
            self.links[link.name] = link
        self.joints: Dict[str, Joint] = {}
        self.parent_joint: Dict[str, Joint] = {}
        self.child_joints: Dict[str, List[Joint]] = {n: [] for n in self.links}
        for j in root.iter("joint"):
            joint = _joint(j)
            self.joints[joint.name] = joint
            self.parent_joint[joint.child] = joint
            self.child_joints.setdefault(joint.parent, []).append(joint)
        self.imu_sensors = _imu_sensors(root)
        roots = [n for n in self.links if n not in self.parent_joint]
        if len(roots) != 1:
            raise RobotYamlError("the URDF must have one root link, it has %d (%s)" % (len(roots), ", ".join(roots)))
        self.root = roots[0]

    def path(self, link: str, base: Optional[str] = None) -> List[Joint]:
        """The joints from base (default the root) down to link."""
        base = base or self.root
        out = []
        while link != base:
            if link not in self.parent_joint:
                raise RobotYamlError("link %r is not below %r in the URDF" % (link, base))
            j = self.parent_joint[link]
            out.append(j)
            link = j.parent
        return out[::-1]

    def pose(self, link: str, q: Optional[Dict[str, float]] = None, base: Optional[str] = None) -> np.ndarray:
        """4x4 pose of the link in base (default the root) with the joints at q (missing: 0)."""
        q = q or {}
        T = np.eye(4)
        for j in self.path(link, base):
            T = T @ j.origin
            angle = q.get(j.name, 0.0)
            if j.type in ("revolute", "continuous") and angle:
                M = np.eye(4)
                M[:3, :3] = _rotation(j.axis, angle)
                T = T @ M
        return T

    def _below(self, link: str, fixed_only: bool) -> List[str]:
        """link and the links below it (through fixed joints only, if fixed_only), depth first."""
        out, todo = [], [link]
        while todo:
            name = todo.pop()
            out.append(name)
            todo += [j.child for j in self.child_joints.get(name, []) if not fixed_only or j.type == "fixed"]
        return out

    def fixed_subtree(self, link: str) -> List[str]:
        """link and every link attached to it through fixed joints only."""
        return self._below(link, fixed_only=True)

    def leaves(self, below: str) -> List[str]:
        return sorted(n for n in self._below(below, fixed_only=False) if not self.child_joints.get(n))

    def total_mass(self) -> float:
        return sum(l.mass for l in self.links.values())

"""A starting robot YAML for a new humanoid, from its URDF (`rosrun dynamic_kick make_robot_yaml URDF`).

Plain Python (numpy and the IK binding; no ROS). What it finds and how:
- the legs: the two chains of six movable joints from base_link (the URDF's root unless named) to the
  fixed links under an ankle -- or the chains to the sole frames named on the command line; left is the
  one at +y (REP 103);
- the sole frame: of the links fixed to the foot, the one at the bottom of the foot's collision
  geometry nearest below the ankle; the toe: such a frame at the front edge on the foot's centre line;
  the pressure sensors: four such frames in the four corners (the kid humanoid's cleats), else a
  rectangle inset in the sole;
- the sole's size from the foot's largest collision box;
- leg length (hip pitch axis to sole, straight leg), hip distance, the servos' speed limits;
- the standing pose from the IK (dynamic_kick.kinematics.Kinematics, the C++ library's binding): the
  hips a crouch ratio of the leg length above the soles, the soles at a stance derived from the hip
  distance and the sole's width;
- the kick defaults scaled from leg length, sole size, stance, ball radius and servo speed.

Every value of the YAML is commented with where it came from. The rules' ratios are rules of thumb
(they give the kid humanoid's hand-tuned YAML back within a few per cent); a new robot's YAML is a start
to tune from, not a tuned one.
"""
import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, fields
from typing import Dict, List, Optional, Tuple

import numpy as np

from .geometry import rpy_matrix
from .robot_config import GRAVITY, SIDES, Leg, RobotConfig
MOVABLE = ("revolute", "continuous", "prismatic")
# ---- the rules (ratios of the robot's own sizes) ----
STANDING_CROUCH = 0.92     # standing: hip pitch axis this fraction of the leg length above the soles
KICK_CROUCH = 0.84         # kicking: lower, the support knee bent more (reach for the flying foot)
SENSOR_INSET = (0.06, 0.15)  # pressure sensors without frames in the URDF: inset by these fractions of
                           # the sole's length and width from its edges
DEFAULT_BALL_RADIUS = 0.07  # m: RoboCup KidSize ball (size 1 FIFA ball's radius is about 0.07 m too)


class RobotYamlError(ValueError):
    """The URDF cannot give a robot YAML; the message names what is missing."""


# ------------------------------------------------------------------------------------------ the URDF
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
            link = Link(l.get("name"))
            inertial = l.find("inertial")
            if inertial is not None:
                link.has_inertial = True
                m = inertial.find("mass")
                link.mass = float(m.get("value", 0.0)) if m is not None else 0.0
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
            self.links[link.name] = link
        self.joints: Dict[str, Joint] = {}
        self.parent_joint: Dict[str, Joint] = {}
        self.child_joints: Dict[str, List[Joint]] = {n: [] for n in self.links}
        for j in root.iter("joint"):
            axis = j.find("axis")
            lim = j.find("limit")
            joint = Joint(j.get("name"), j.get("type"), j.find("parent").get("link"), j.find("child").get("link"),
                          _origin(j.find("origin")),
                          np.array([float(v) for v in (axis.get("xyz") if axis is not None else "1 0 0").split()]))
            if lim is not None:
                for key in ("lower", "upper", "velocity", "effort"):
                    if lim.get(key) is not None:
                        setattr(joint, key, float(lim.get(key)))
            self.joints[joint.name] = joint
            self.parent_joint[joint.child] = joint
            self.child_joints.setdefault(joint.parent, []).append(joint)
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

    def fixed_subtree(self, link: str) -> List[str]:
        """link and every link attached to it through fixed joints only."""
        out, todo = [], [link]
        while todo:
            name = todo.pop()
            out.append(name)
            todo += [j.child for j in self.child_joints.get(name, []) if j.type == "fixed"]
        return out

    def leaves(self, below: str) -> List[str]:
        out, todo = [], [below]
        while todo:
            name = todo.pop()
            kids = self.child_joints.get(name, [])
            if not kids:
                out.append(name)
            todo += [j.child for j in kids]
        return sorted(out)

    def total_mass(self) -> float:
        return sum(l.mass for l in self.links.values())


# ------------------------------------------------------------------------------------------ the facts
@dataclass
class FootFacts:
    sole: str
    toe: str
    sensors: List[str]            # four frames FL, FR, BL, BR, or [] (an inset rectangle)
    ankle_joint: str
    length: float
    width: float
    height: float                 # top of the sole's box above the sole plane
    box_link: str
    box_centre: Tuple[float, float, float]   # in the sole frame
    sensor_x: float
    sensor_y: float
    sensors_from: str             # where sensor_x/y came from


@dataclass
class LegFacts:
    side: str
    joints: List[str]
    foot: FootFacts
    hip: np.ndarray               # hip pitch axis point in base_link, zero pose
    sole: np.ndarray              # sole frame origin in base_link, zero pose
    axes: List[str]               # per joint "x" / "y" / "z": its axis in base_link at the zero pose


@dataclass
class RobotFacts:
    urdf_name: str
    base_link: str
    imu: str
    torso: str
    torso_mass: float
    urdf_mass: float
    legs: Dict[str, LegFacts]
    leg_length: float             # hip pitch axis to the sole, straight leg (m)
    hip_drop: float               # base_link above the hip pitch axis (m)
    hip_distance: float           # between the hip pitch axes (m)
    notes: List[str] = field(default_factory=list)


def _axis_name(v):
    i = int(np.argmax(np.abs(v)))
    return "xyz"[i] if abs(v[i]) > 0.95 * np.linalg.norm(v) else "oblique"


def _leg_chain(tree: UrdfTree, base: str, sole: str) -> List[Joint]:
    if sole not in tree.links:
        raise RobotYamlError("no link %r in the URDF" % sole)
    chain = [j for j in tree.path(sole, base) if j.movable]
    if len(chain) != 6:
        raise RobotYamlError("the chain %s -> %s has %d movable joints (%s); a leg needs 6 (hip yaw, roll, pitch, "
                             "knee, ankle pitch, roll)" % (base, sole, len(chain), ", ".join(j.name for j in chain)))
    if any(j.type == "prismatic" for j in chain):
        raise RobotYamlError("the chain %s -> %s has a prismatic joint; the IK needs revolute joints" % (base, sole))
    return chain


def _find_legs(tree: UrdfTree, base: str) -> List[Tuple[str, List[Joint]]]:
    """(ankle child link, chain) of every chain of exactly six movable joints from base to a leaf."""
    if base not in tree.links:
        raise RobotYamlError("no link %r in the URDF (the base link; links: %s)" % (base, ", ".join(sorted(tree.links))))
    groups, longest = {}, []
    for leaf in tree.leaves(base):
        chain = [j for j in tree.path(leaf, base) if j.movable]
        if len(chain) > len(longest):
            longest = chain
        if len(chain) == 6:
            groups[chain[-1].child] = chain
    if len(groups) < 2:
        found = ", ".join("%s (%s)" % (c[-1].child, " -> ".join(j.name for j in c)) for c in groups.values())
        raise RobotYamlError(
            "the URDF %r has %s below %s: no two legs (chains of six movable joints, hip to ankle, from %s to the "
            "links of a foot); the longest chain has %d movable joints (%s). Name the sole frames with --left-sole "
            "and --right-sole, or the base with --base-link"
            % (tree.name, ("one chain of six movable joints, to %s," % found) if groups else "no chain of six movable "
               "joints", base, base, len(longest), " -> ".join(j.name for j in longest) or "none"))
    if len(groups) > 2:   # six-DoF arms too: the legs are the two chains reaching lowest
        groups = dict(sorted(groups.items(), key=lambda kv: tree.pose(kv[0], base=base)[2, 3])[:2])
    return list(groups.items())


def _collision_boxes(tree: UrdfTree, links: List[str], frame: str):
    """[(link, min xyz, max xyz, kind)] of the links' collision shapes, axis-aligned in `frame`."""
    out = []
    for name in links:
        T_link = np.linalg.inv(tree.pose(frame)) @ tree.pose(name)
        for c in tree.links[name].collisions:
            T = T_link @ c.origin
            if c.kind == "box":
                half = np.array(c.size) / 2
            elif c.kind == "cylinder":
                half = np.array([c.size[0], c.size[0], c.size[1] / 2])
            elif c.kind == "sphere":
                half = np.array([c.size[0]] * 3)
            else:
                continue
            corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
            pts = (T[:3, :3] @ corners.T).T + T[:3, 3]
            out.append((name, pts.min(axis=0), pts.max(axis=0), c.kind))
    return out


def _foot(tree: UrdfTree, ankle: Joint, sole: Optional[str], side: str) -> FootFacts:
    """The sole frame, toe, sensor frames and sole box of the foot below the ankle joint."""
    foot_links = tree.fixed_subtree(ankle.child)
    if sole is None:
        shapes = _collision_boxes(tree, foot_links, ankle.child)
        if not shapes:
            raise RobotYamlError("the %s foot (%s, below %s) has no collision geometry: the sole's size comes from "
                                 "its collision box" % (side, ", ".join(foot_links), ankle.name))
        bottom = min(s[1][2] for s in shapes)
        frames = [(n, tree.pose(n, base=ankle.child)[:3, 3]) for n in foot_links]
        lowest = min(p[2] for _n, p in frames)
        if lowest - bottom > 0.005:
            raise RobotYamlError(
                "no frame at the bottom of the %s foot: its lowest link frame (%s) is %.3f m above the foot's "
                "collision geometry; add a fixed sole frame on the ground contact plane (REP 120) or name it with "
                "--%s-sole" % (side, min(frames, key=lambda f: f[1][2])[0], lowest - bottom, side))
        at_bottom = [(n, p) for n, p in frames if p[2] < lowest + 0.002]
        sole = min(at_bottom, key=lambda f: (math.hypot(f[1][0], f[1][1]), f[0]))[0]
    shapes = _collision_boxes(tree, foot_links, sole)
    boxes = [s for s in shapes if s[3] == "box"]
    if not boxes:
        raise RobotYamlError("the %s foot (%s) has no collision <box>: the sole's length and width come from the "
                             "foot's largest box" % (side, ", ".join(foot_links)))
    link, lo, hi, _kind = max(boxes, key=lambda s: (s[2][0] - s[1][0]) * (s[2][1] - s[1][1]))
    length, width = float(hi[0] - lo[0]), float(hi[1] - lo[1])
    centre = tuple(float(v) for v in (lo + hi) / 2)
    # the frames on the sole plane, in the sole's frame: the toe and the pressure sensors
    T_sole_inv = np.linalg.inv(tree.pose(sole))
    plane = []
    for n in foot_links:
        if n == sole:
            continue
        p = (T_sole_inv @ tree.pose(n))[:3, 3]
        if abs(p[2]) < 0.002:
            plane.append((n, p))
    toe = next((n for n, p in plane if abs(p[1]) < 0.1 * width and abs(p[0] - (centre[0] + length / 2)) < 0.1 * length),
               "")
    corners = {}
    for n, p in plane:
        if abs(p[0]) > 0.2 * length and abs(p[1]) > 0.2 * width:
            corners.setdefault(("F" if p[0] > 0 else "B") + ("L" if p[1] > 0 else "R"), []).append((n, p))
    if sorted(corners) == ["BL", "BR", "FL", "FR"] and all(len(v) == 1 for v in corners.values()):
        sensors = [corners[k][0][0] for k in ("FL", "FR", "BL", "BR")]
        pts = [corners[k][0][1] for k in ("FL", "FR", "BL", "BR")]
        sx, sy = float(np.mean([abs(p[0]) for p in pts])), float(np.mean([abs(p[1]) for p in pts]))
        sensors_from = "the mean corner of the frames %s" % ", ".join(sensors)
    else:
        sensors = []
        sx = length / 2 - SENSOR_INSET[0] * length
        sy = width / 2 - SENSOR_INSET[1] * width
        sensors_from = "no sensor frames in the URDF: a rectangle inset %g of the sole's length and %g of its width" \
                       % SENSOR_INSET
    return FootFacts(sole=sole, toe=toe, sensors=sensors, ankle_joint=ankle.name, length=length, width=width,
                     height=float(hi[2]), box_link=link, box_centre=centre, sensor_x=sx, sensor_y=sy,
                     sensors_from=sensors_from)


def robot_facts(urdf_xml: str, base_link: Optional[str] = None, left_sole: Optional[str] = None,
                right_sole: Optional[str] = None) -> RobotFacts:
    """Everything the YAML needs that the URDF says, or RobotYamlError naming what is missing."""
    tree = UrdfTree(urdf_xml)
    base = base_link or tree.root
    if base not in tree.links:
        raise RobotYamlError("no link %r in the URDF (--base-link)" % base)
    named = {"left": left_sole, "right": right_sole}
    if left_sole and right_sole:
        found = [(None, _leg_chain(tree, base, left_sole), "left"), (None, _leg_chain(tree, base, right_sole), "right")]
    else:
        legs = _find_legs(tree, base)
        found = []
        for ankle_child, chain in legs:
            y = tree.pose(ankle_child, base=base)[1, 3]
            found.append((ankle_child, chain, "left" if y > 0 else "right"))
        sides = sorted(s for _a, _c, s in found)
        if sides != ["left", "right"]:
            raise RobotYamlError("both legs found lie on the %s (y of their ankles in %s); name the sole frames with "
                                 "--left-sole and --right-sole" % (found[0][2], base))
        for side in SIDES:   # a sole named on the command line replaces the found one
            if named[side]:
                found = [(a, _leg_chain(tree, base, named[side]), s) if s == side else (a, c, s) for a, c, s in found]
    legs = {}
    for _a, chain, side in found:
        foot = _foot(tree, chain[-1], named[side], side)
        axes = []
        for j in chain:
            T = tree.pose(j.child, base=base)
            axes.append(_axis_name(T[:3, :3] @ j.axis))
        hip = tree.pose(chain[2].child, base=base)[:3, 3]
        sole = tree.pose(foot.sole, base=base)[:3, 3]
        legs[side] = LegFacts(side, [j.name for j in chain], foot, hip, sole, axes)
    notes = []
    for side, leg in legs.items():
        if leg.axes != ["z", "x", "y", "y", "y", "x"]:
            notes.append("the %s leg's joint axes are %s at the zero pose, not hip yaw z, roll x, pitch y, knee y, "
                         "ankle pitch y, roll x: check the joint order" % (side, " ".join(leg.axes)))
        if abs(leg.foot.box_centre[0]) > 0.005 or abs(leg.foot.box_centre[1]) > 0.005:
            notes.append("the %s sole's box is centred at (%.3f, %.3f) m of the sole frame, not under it; the YAML's "
                         "sole is centred on the sole frame" % ((side,) + leg.foot.box_centre[:2]))
    L, R = legs["left"], legs["right"]
    leg_length = float(np.mean([lg.hip[2] - lg.sole[2] for lg in (L, R)]))
    hip_drop = float(-np.mean([L.hip[2], R.hip[2]]))
    hip_distance = float(L.hip[1] - R.hip[1])
    imu = next((n for n in sorted(tree.links) if "imu" in n.lower()), base)
    torso = max(tree.links.values(), key=lambda l: (l.mass, l.name))
    return RobotFacts(urdf_name=tree.name, base_link=base, imu=imu, torso=torso.name, torso_mass=torso.mass,
                      urdf_mass=tree.total_mass(), legs=legs, leg_length=leg_length, hip_drop=hip_drop,
                      hip_distance=hip_distance, notes=notes)


# ------------------------------------------------------------------------------------------ the YAML
@dataclass
class Entry:
    key: str
    value: object
    comment: str


def _num(x, digits=4):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return x
    v = round(float(x), digits)
    return 0.0 if v == 0 else v


def _text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_text(x) for x in v) + "]"
    if isinstance(v, float):
        return repr(v)
    if v == "":
        return '""'
    return str(v)


def standing_config(facts: RobotFacts, stance: float, trunk_height: float) -> RobotConfig:
    legs = {s: Leg(side=s, sole=lg.foot.sole, toe=lg.foot.toe, joints=list(lg.joints), cleats=list(lg.foot.sensors))
            for s, lg in facts.legs.items()}
    foot = facts.legs["left"].foot
    return RobotConfig(base_link=facts.base_link, base_footprint="base_footprint", imu_frame=facts.imu, legs=legs,
                       sole_length=foot.length, sole_width=foot.width, sole_height=foot.height,
                       cleat_x=foot.sensor_x, cleat_y=foot.sensor_y, trunk_height=trunk_height,
                       foot_distance=stance, standing_joints={}, torso=facts.torso)


def standing_pose(facts: RobotFacts, urdf_xml: str, stance: float, trunk_height: float):
    """(joint angles, CoM (x, y, z) relative to the soles' midpoint, total mass from the IK library):
    both soles flat at +-stance/2, base_link trunk_height above them and upright."""
    from .kinematics import IKError, Kinematics
    kin = Kinematics(standing_config(facts, stance, trunk_height), urdf_xml)
    trunk, flying = np.eye(4), np.eye(4)
    trunk[:3, 3] = (0.0, -stance / 2, trunk_height)      # base_link in the left sole's frame
    flying[1, 3] = -stance
    try:
        joints = kin.solve("left", trunk, flying)
    except IKError as e:
        raise RobotYamlError("the IK cannot stand the robot with base_link %.3f m above soles %.3f m apart: %s"
                             % (trunk_height, stance, e)) from None
    com, mass = kin.ik.centre_of_mass(joints)
    return joints, np.array(com) - np.array([0.0, 0.0, -trunk_height]), mass


SERVO_SPEED_FRACTION = 0.9   # KickParams.servo_speed_fraction: the plans use this much of each joint's limit


def servo_foot_speed(facts: RobotFacts, urdf_xml: str, stance: float, trunk_height: float, kick_height: float):
    """(m/s, joint): how fast the servos move the flying foot forward at the kick pose -- support foot
    flat under an upright trunk at trunk_height, the flying sole level beside it (stance) at kick_height --
    with no joint above SERVO_SPEED_FRACTION of its URDF velocity limit; and the joint that limits it."""
    from .kinematics import IKError, Kinematics
    kin = Kinematics(standing_config(facts, stance, trunk_height), urdf_xml)
    limits = dict(zip(kin.joint_names, kin.speed_limits))
    trunk = np.eye(4)
    trunk[2, 3] = trunk_height

    def flying_joints(x):
        flying = np.eye(4)
        flying[:3, 3] = (x, -stance, kick_height)
        return kin.solve("left", trunk, flying)
    h = 1e-4
    try:
        a, b = flying_joints(-h), flying_joints(h)
    except IKError as e:
        raise RobotYamlError("the IK cannot reach the kick pose (trunk %.3f m up, flying sole %.3f m up, %.3f m "
                             "aside): %s" % (trunk_height, kick_height, stance, e)) from None
    best, joint = math.inf, ""
    for name in facts.legs["right"].joints:
        rate = abs(b[name] - a[name]) / (2 * h)          # rad per m of foot travel
        if rate > 1e-6 and SERVO_SPEED_FRACTION * limits[name] / rate < best:
            best, joint = SERVO_SPEED_FRACTION * limits[name] / rate, name
    if not math.isfinite(best):
        raise RobotYamlError("the right leg's joints have no <limit velocity=...>: the servos' speed scales the "
                             "kick's speeds")
    return best, joint


def kick_trunk_height(facts: RobotFacts) -> float:
    return facts.hip_drop + KICK_CROUCH * facts.leg_length


def kick_height(facts: RobotFacts, ball_radius: float) -> float:
    """The sole's height when the foot box's middle meets the ball's equator."""
    return ball_radius - facts.legs["left"].foot.box_centre[2]


def kick_entries(facts: RobotFacts, stance: float, ball_radius: float, v_servo: float, servo_joint: str) -> List[Entry]:
    """The kick section: every engine and stabilizer default, scaled from the robot, with its source.
    v_servo: servo_foot_speed's m/s, limited by servo_joint."""
    L, foot = facts.leg_length, facts.legs["left"].foot
    S = foot.length
    T = math.sqrt(L / GRAVITY)     # the leg's pendulum time: the robot's natural time scale
    face = foot.box_centre[2]
    e = []

    def add(key, value, comment):
        e.append(Entry(key, value, comment))
    add("engine_rate", 500, "Hz: the control rate on a robot")
    add("foot_rise", _num(0.13 * L), "0.13 x leg length %.3f m" % L)
    add("max_foot_rise", _num(0.21 * L), "0.21 x leg length: the highest the lifted foot may go")
    add("max_foot_tilt", 0.2, "rad the kicking foot may tilt about its contact face's normal")
    add("max_foot_turn", 1.05, "rad the foot may turn to kick with the other face than the 45 degree rule's")
    add("max_run_up_turn", 0.6, "rad the run-up to the ball may turn from the kick direction")
    add("max_trunk_drop", _num(0.08 * L), "0.08 x leg length: the trunk may go this far below trunk_height "
        "for a kick out of reach otherwise")
    add("max_trunk_turn", 0.3, "rad the support hip's yaw may turn the pelvis for such a kick")
    add("foot_distance", _num(stance), "the standing stance (below)")
    add("windup_distance", _num(ball_radius + S / 3), "contact radius %.3f + a third of the sole length %.3f m"
        % (ball_radius, S))
    add("follow_through", _num(S / 6), "a sixth of the sole length")
    add("corridor_width", _num(1.25 * stance), "1.25 x the stance")
    add("trunk_height", _num(kick_trunk_height(facts)), "base_link above the support sole: hips %.2f x leg "
        "length above it (%.3f m hip drop + %.2f x %.3f m)" % (KICK_CROUCH, facts.hip_drop, KICK_CROUCH, L))
    add("trunk_pitch", 0.0, "rad: upright")
    add("trunk_speed", _num(0.165 * v_servo, 3), "0.165 x the servos' foot speed at the kick pose %.3f m/s" % v_servo)
    add("foot_speed", _num(0.5 * v_servo, 3), "0.5 x the servos' foot speed at the kick pose")
    add("min_phase_time", _num(0.4 * T, 3), "s: 0.4 x the leg's pendulum time sqrt(L/g) = %.3f s" % T)
    add("settle_time", _num(1.0 * T, 3), "s: the leg's pendulum time sqrt(L/g)")
    add("kick_speed_gain", 1.0, "ball speed per foot speed at contact (measure it: kick_benchmark's v got/asked)")
    add("max_kick_speed", _num(1.25 * v_servo, 2), "m/s: 1.25 x the servos' foot speed at the kick pose (the kick "
        "also turns the foot and moves the trunk); measure it with kick_benchmark")
    add("max_foot_speed", _num(1.65 * v_servo, 3), "m/s: 1.65 x %.3f m/s, the flying foot's forward speed at the kick "
        "pose with no joint above %g of its URDF <limit velocity> (%s limits it)"
        % (v_servo, SERVO_SPEED_FRACTION, servo_joint))
    add("ball_deceleration", 0.3, "m/s^2 a rolling ball slows down on the field (the simulation's grass; measure "
        "it on yours)")
    add("ball_roll_gain", 0.46, "a kicked ball rolls on at ball_roll_gain x its kick speed + ball_roll_offset (the "
        "kid humanoid's kicks in the simulation; measure yours: kick_benchmark --rolling's rolled/asked)")
    add("ball_roll_offset", 0.24, "m/s")
    add("kick_height", _num(kick_height(facts, ball_radius)), "ball radius %.3f - height %.4f m of the foot box's centre above the "
        "sole: the toe's face meets the ball's equator" % (ball_radius, face))
    add("ball_radius", _num(ball_radius), "m: the ball (--ball-radius)")
    add("contact_radius", _num(ball_radius), "the ball radius: the foot's edge meets the ball's equator")
    add("contact_margin", _num(0.22 * S), "0.22 x the sole length: constant foot speed this far either side of the "
        "contact")
    add("min_leg_distance", 0.01, "m the legs' collision geometry keeps apart")
    add("ball_clearance", 0.01, "m the lifted foot keeps from the ball before the kick")
    add("servo_speed_fraction", SERVO_SPEED_FRACTION, "of each joint's URDF velocity limit the plans may use")
    add("min_contact_speed_fraction", 0.8, "a kick whose foot the servos slow below this at contact is not planned")
    add("joint_limit_margin", 0.05, "rad from the URDF's joint limits")
    add("fall_tilt", 0.6, "rad of torso tilt: the kick is given up as fallen")
    add("kickable_x", [_num(-0.28 * S), _num(1.06 * L)], "m: from 0.28 sole lengths behind the sole centre to 1.06 "
        "leg lengths ahead")
    add("kickable_y", _num(0.8 * L), "m either side: 0.8 x leg length")
    add("stabilizer", "closed_loop", "none, open_loop or closed_loop")
    add("stabilizing_point_x", 0.0, "m: CoM target in the support sole frame")
    add("stabilizing_point_y", 0.0, "m")
    add("com_rate", 1.5, "1/s: open loop, the CoM error decays at this rate")
    for axis in ("x", "y"):
        add("cop_%s_p" % axis, 0.02, "CoP PID %s: m of trunk per m of CoP error" % axis)
        add("cop_%s_i" % axis, 0.05, "")
        add("cop_%s_d" % axis, 0.0, "")
    add("pid_limit", _num(0.08 * L), "m: 0.08 x leg length")
    add("max_com_offset", _num(0.16 * L), "m: 0.16 x leg length, the open loop's largest trunk shift")
    add("cop_filter_hz", _num(0.4 / T, 2), "Hz: 0.4 / the leg's pendulum time")
    add("pressure_timeout", 0.05, "s")
    add("use_imu", True, "")
    add("imu_angle_gain", _num(0.13 * L), "m/rad: 0.13 x leg length")
    add("imu_rate_gain", _num(0.013 * L), "m s/rad: 0.013 x leg length")
    add("imu_ankle_gain", 0.6, "fraction of the measured lean the support ankle turns back")
    add("feedback_ramp", 0.05, "s")
    return e


def known_kick_keys():
    """The kick parameters the package knows (the engine's and the stabilizer's, and the control rate)."""
    from .kick_params import KickParams
    from .stabilizer import StabilizerParams
    return {f.name for cls in (KickParams, StabilizerParams) for f in fields(cls)} | {"engine_rate"}


def make_robot_yaml(urdf_xml: str, urdf_name: str = "", base_link: Optional[str] = None,
                    left_sole: Optional[str] = None, right_sole: Optional[str] = None,
                    ball_radius: float = DEFAULT_BALL_RADIUS) -> str:
    """The robot YAML's text, every value commented with where it came from."""
    f = robot_facts(urdf_xml, base_link, left_sole, right_sole)
    L, foot = f.leg_length, f.legs["left"].foot
    stance = max(f.hip_distance + foot.width / 2, 1.25 * foot.width)
    trunk_height = f.hip_drop + STANDING_CROUCH * L
    joints, com, ik_mass = standing_pose(f, urdf_xml, stance, trunk_height)
    out = []
    w = out.append
    w("# The robot %r of %s: frames, leg joints, sole, standing pose and kick defaults." % (f.urdf_name, urdf_name or "its URDF"))
    w("# Generated by `rosrun dynamic_kick make_robot_yaml %s`: a starting point to tune from (docs in" % (urdf_name or "URDF"))
    w("# cfg/DynamicKick.cfg); every value says where it came from.")
    w("# Measured: leg length (hip pitch axis to sole, straight) %.4f m, base_link %.4f m above the hip pitch" % (L, f.hip_drop))
    w("# axes, hips %.4f m apart, mass %.3f kg (URDF; the IK library's CoM model: %.3f kg)." % (f.hip_distance, f.urdf_mass, ik_mass))
    for note in f.notes:
        w("# NOTE: " + note)
    w("frames:")
    w("  base_link: %s%s# the URDF's root%s" % (f.base_link, " " * max(1, 22 - len(f.base_link)),
                                                 "" if f.base_link == UrdfTree(urdf_xml).root else " (--base-link)"))
    w("  base_footprint: base_footprint  # published by base_footprint_publisher, not in the URDF")
    w("  imu: %s%s# %s" % (f.imu, " " * max(1, 28 - len(f.imu)),
                             "the link named like an IMU" if f.imu != f.base_link else "no IMU link found: base_link"))
    w("  torso: %s%s# the URDF's heaviest link (%.3f kg): pushes and extra mass in the simulation" % (
        f.torso, " " * max(1, 26 - len(f.torso)), f.torso_mass))
    w("")
    w("# Leg joints from hip to ankle (the chain %s -> sole): hip yaw, hip roll, hip pitch, knee, ankle pitch," % f.base_link)
    w("# ankle roll.")
    w("legs:")
    for side in SIDES:
        lg = f.legs[side]
        ft = lg.foot
        w("  %s:" % side)
        w("    sole: %s  # %s" % (ft.sole, "named on the command line" if (left_sole if side == "left" else right_sole)
                                 else "the frame at the bottom of the foot below %s" % ft.ankle_joint))
        if ft.toe:
            w("    toe: %s  # the frame at the sole's front edge" % ft.toe)
        w("    joints: [%s]  # axes at zero: %s" % (", ".join(lg.joints), " ".join(lg.axes)))
        if ft.sensors:
            w("    # pressure sensors, in FootPressure order: front-left, front-right, back-left, back-right")
            w("    cleats: [%s]" % ", ".join(ft.sensors))
    w("")
    w("# The sole: the foot's collision box (%s) and the four pressure sensors at (+-cleat_x, +-cleat_y)." % foot.box_link)
    w("sole:")
    w("  length: %s  # the box's x extent" % _text(_num(foot.length)))
    w("  width: %s  # the box's y extent" % _text(_num(foot.width)))
    w("  height: %s  # the box's top above the sole plane" % _text(_num(foot.height)))
    w("  cleat_x: %s  # %s" % (_text(_num(foot.sensor_x)), foot.sensors_from))
    w("  cleat_y: %s" % _text(_num(foot.sensor_y)))
    w("")
    w("# Default standing pose from the IK: soles flat, base_link upright over their midpoint; joints not listed")
    w("# stand at 0. CoM %.4f m ahead of and %.4f m left of the soles' midpoint, %.3f m above them." % tuple(com))
    w("standing:")
    w("  trunk_height: %s  # hips %.2f x leg length above the soles (%.4f + %.2f x %.4f m)" % (
        _text(_num(trunk_height)), STANDING_CROUCH, f.hip_drop, STANDING_CROUCH, L))
    w("  foot_distance: %s  # %s" % (_text(_num(stance)), "hip distance %.4f + half the sole width %.4f m" % (
        f.hip_distance, foot.width / 2) if stance > 1.25 * foot.width else "1.25 x the sole width (the feet apart)"))
    w("  joints:")
    for name in f.legs["left"].joints + f.legs["right"].joints:
        if abs(joints[name]) > 5e-5:
            w("    %s: %s" % (name, _text(_num(joints[name]))))
    w("")
    w("# Kick defaults: every engine and stabilizer parameter (cfg/DynamicKick.cfg documents each one);")
    w("# dynamic_reconfigure starts from these.")
    w("kick:")
    known = known_kick_keys()
    v_servo, servo_joint = servo_foot_speed(f, urdf_xml, stance, kick_trunk_height(f), kick_height(f, ball_radius))
    for entry in kick_entries(f, stance, ball_radius, v_servo, servo_joint):
        if entry.key not in known:
            continue
        line = "  %s: %s" % (entry.key, _text(entry.value))
        w(line + ("%s# %s" % (" " * max(2, 30 - len(line)), entry.comment) if entry.comment else ""))
    return "\n".join(out) + "\n"


def make_robot_yaml_file(urdf_path: str, **kw) -> str:
    with open(urdf_path) as fh:
        return make_robot_yaml(fh.read(), urdf_name=kw.pop("urdf_name", os.path.basename(urdf_path)), **kw)

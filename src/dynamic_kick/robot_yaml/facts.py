"""What the robot YAML needs that the URDF says (RobotFacts): the two legs (chains of six movable joints
from base_link to a foot; left is the one at +y, REP 103), each foot's sole frame, toe, pressure sensor
frames and sole box, the leg length, the hips' height and distance, the IMU and torso links.

- the sole frame: of the links fixed to the foot, the one at the bottom of the foot's collision geometry
  nearest below the ankle; the toe: such a frame at the front edge on the foot's centre line; the
  pressure sensors: four such frames in the four corners (the kid humanoid's cleats), else a rectangle
  inset in the sole;
- the sole's size from the foot's largest collision box and the boxes whose bottoms lie on its bottom
  (a plate in pieces).
"""
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np

from ..robot_config import SIDES
from .urdf_tree import Joint, RobotYamlError, UrdfTree

SENSOR_INSET = (0.06, 0.15)  # pressure sensors without frames in the URDF: inset by these fractions of
                           # the sole's length and width from its edges
PLATE_PIECE_TOLERANCE = 0.003  # m: boxes whose bottoms lie this near the largest box's make one sole with it
TILT_TOLERANCE_DEG = 1.0   # the foot's box may be tilted this much against the sole frame
FOOTPRINT = "base_footprint"          # the kick's frame between the soles ...
FOOTPRINT_RENAMED = "kick_footprint"  # ... where the URDF has a link of that name already
SOLE_YAW_NOTE_DEG = 5.0    # a sole frame turned this far about z against base_link (legs at zero): a note
SOLE_YAW_ERROR_DEG = 45.0  # ... this far: its x is not forward, an error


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
    footprint: str                # the kick's frame between the soles (base_footprint unless the URDF has one)
    imu: str
    imu_from: str                 # how the IMU link was found (the YAML's comment)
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
    """[(link, min xyz, max xyz, kind, rotation)] of the links' collision shapes, axis-aligned in `frame`
    (rotation: the shape's axes in `frame`)."""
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
            out.append((name, pts.min(axis=0), pts.max(axis=0), c.kind, T[:3, :3]))
    return out


def _foot(tree: UrdfTree, base: str, ankle: Joint, sole: Optional[str], side: str) -> FootFacts:
    """The sole frame, toe, sensor frames and sole box of the foot below the ankle joint. "Bottom" and
    "below" are along base_link's z at the zero pose (the ankle's own frame may be turned any way)."""
    foot_links = tree.fixed_subtree(ankle.child)
    if sole is None:
        shapes = _collision_boxes(tree, foot_links, base)
        if not shapes:
            raise RobotYamlError("the %s foot (%s, below %s) has no collision geometry: the sole's size comes from "
                                 "its collision box" % (side, ", ".join(foot_links), ankle.name))
        ankle_at = tree.pose(ankle.child, base=base)[:3, 3]
        bottom = min(s[1][2] for s in shapes) - ankle_at[2]
        frames = [(n, tree.pose(n, base=base)[:3, 3] - ankle_at) for n in foot_links]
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
    link, lo, hi, _kind, turn = max(boxes, key=lambda s: (s[2][0] - s[1][0]) * (s[2][1] - s[1][1]))
    tilt = math.degrees(math.acos(min(1.0, float(np.max(np.abs(turn[2, :]))))))
    if tilt > TILT_TOLERANCE_DEG:
        raise RobotYamlError("the %s foot's collision box (%s) is tilted %.1f deg against the sole frame %s: a sole "
                             "frame's z is the normal of the foot's ground plane (REP 120); add a level one or name "
                             "it with --%s-sole" % (side, link, tilt, sole, side))
    # a plate in pieces (heel and toe boxes, or a plate and side strips): every box whose bottom lies
    # on the largest one's is part of the sole
    plate = [b for b in boxes if abs(b[1][2] - lo[2]) <= PLATE_PIECE_TOLERANCE]
    lo, hi = np.min([b[1] for b in plate], axis=0), np.max([b[2] for b in plate], axis=0)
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
    corners = {}    # the sensors about the box's centre (the sole frame may lie off it)
    for n, p in plane:
        p = p - np.array(centre)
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


def _servo_limits(joints: List[Joint]):
    """The leg joints' <limit velocity> and effort must be positive (a CAD exporter writes 0 for both):
    the kick's speeds, the servo checks and the run-up's torque check come from them."""
    zero = ["%s (%s)" % (j.name, ", ".join(k for k in ("velocity", "effort") if getattr(j, k) <= 0.0))
            for j in joints if j.velocity <= 0.0 or j.effort <= 0.0]
    if zero:
        raise RobotYamlError("leg joints whose <limit> gives 0: %s. The kick's speeds come from the servos' speed "
                             "and its run-up check from their torque: write your servos' no-load speed (rad/s) "
                             "and stall torque (N m) there" % ", ".join(zero))


def _branch(tree: UrdfTree, base: str, hips: List[Joint]) -> str:
    """The link below base where the legs' chains part (both hips hang from it or below it)."""
    paths = [[base] + [j.child for j in tree.path(hip.parent, base)] for hip in hips]
    common = [a for a, b in zip(*paths) if a == b]
    return common[-1]


def _fixed_to(tree: UrdfTree, link: str, base: str) -> bool:
    """Whether no movable joint lies between the two links."""
    a, b = tree.path(link), tree.path(base)
    return not any(j.movable and (j in a) != (j in b) for j in a + b)


def _sole_turn(tree: UrdfTree, base: str, sole: str, side: str) -> List[str]:
    """The sole frame against base_link with the legs at zero: its x must point forward (an error when it is
    turned SOLE_YAW_ERROR_DEG or more about the vertical, a note from SOLE_YAW_NOTE_DEG) and its z up (a note:
    the legs at zero do not stand the foot flat)."""
    R = tree.pose(sole, base=base)[:3, :3]
    yaw = math.degrees(math.atan2(R[1, 0], R[0, 0]))
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, float(R[2, 2])))))
    if abs(yaw) >= SOLE_YAW_ERROR_DEG or tilt >= 90.0:
        raise RobotYamlError("the %s sole frame %s is turned %.0f deg about z (tilted %.0f deg) against %s with the "
                             "legs at zero: a sole frame's x points forward and its z up (REP 120); add such a frame "
                             "or name it with --%s-sole" % (side, sole, yaw, tilt, base, side))
    notes = []
    if abs(yaw) >= SOLE_YAW_NOTE_DEG:
        notes.append("the %s sole frame %s points %.1f deg off base_link's x with the legs at zero: the standing pose "
                     "turns the foot straight" % (side, sole, yaw))
    if tilt >= TILT_TOLERANCE_DEG:
        notes.append("the %s sole frame %s is tilted %.1f deg against base_link with the legs at zero: the standing "
                     "pose sets the foot flat" % (side, sole, tilt))
    return notes


IMU_WORDS = ("imu", "gyro", "ahrs")   # a link named with one of these (any case) is taken for the IMU's


def _imu(tree: UrdfTree, base: str) -> Tuple[str, str, List[str]]:
    """(the IMU's link, how it was found, notes): the link the URDF's <gazebo> elements put an IMU sensor
    on, else a link named like an IMU (IMU_WORDS), fixed to base; else base itself, with a note (the kick
    turns each IMU reading by the IMU frame's mount in base: a board mounted turned needs its link)."""
    declared = [n for n in tree.imu_sensors if n in tree.links]
    named = [n for n in sorted(tree.links) if any(w in n.lower() for w in IMU_WORDS) and n not in declared]
    for found, how in ((declared, "the URDF's <gazebo> IMU sensor"), (named, "the link named like an IMU")):
        fixed = [n for n in found if _fixed_to(tree, n, base)]
        if fixed:
            return fixed[0], how, []
    found = declared + named
    if found:
        return base, "the IMU link %s moves against it: base_link" % found[0], [
            "the IMU link%s %s move%s against %s (the kick's IMU feedback is the trunk's): imu is %s"
            % ("s" if len(found) > 1 else "", ", ".join(found), "" if len(found) > 1 else "s", base, base)]
    return base, "no IMU link found: base_link", [
        "no IMU link in the URDF (no <gazebo> IMU sensor, no link named with %s): imu is %s, so the kick takes "
        "imu/data as %s's own orientation and rates; if the IMU board is mounted turned against it, set "
        "frames.imu to the board's link (a fixed link with the board's axes)" % ("/".join(IMU_WORDS), base, base)]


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
    _servo_limits([j for _a, chain, _s in found for j in chain])
    notes = []
    if not base_link:
        branch = _branch(tree, base, [chain[0] for _a, chain, _s in found])
        if branch != base:
            notes.append("base_link is %s, where the legs branch off, not the URDF's root %s" % (branch, base))
            base = branch
    legs = {}
    for _a, chain, side in found:
        foot = _foot(tree, base, chain[-1], named[side], side)
        notes += _sole_turn(tree, base, foot.sole, side)
        axes = []
        for j in chain:
            T = tree.pose(j.child, base=base)
            axes.append(_axis_name(T[:3, :3] @ j.axis))
        hip = tree.pose(chain[2].child, base=base)[:3, 3]
        sole = tree.pose(foot.sole, base=base)[:3, 3]
        legs[side] = LegFacts(side, [j.name for j in chain], foot, hip, sole, axes)
    for side, leg in legs.items():
        if leg.axes != ["z", "x", "y", "y", "y", "x"]:
            notes.append("the %s leg's joint axes are %s at the zero pose, not hip yaw z, roll x, pitch y, knee y, "
                         "ankle pitch y, roll x: check the joint order" % (side, " ".join(leg.axes)))
    lc, rc = legs["left"].foot.box_centre, legs["right"].foot.box_centre
    if abs(lc[0] - rc[0]) > 0.005 or abs(lc[1] + rc[1]) > 0.005:
        notes.append("the feet's boxes are not mirror images about their sole frames (centred at (%.3f, %.3f) and "
                     "(%.3f, %.3f) m): sole.centre_x/y are the mean of the two" % (lc[0], lc[1], rc[0], rc[1]))
    L, R = legs["left"], legs["right"]
    leg_length = float(np.mean([lg.hip[2] - lg.sole[2] for lg in (L, R)]))
    hip_drop = float(-np.mean([L.hip[2], R.hip[2]]))
    hip_distance = float(L.hip[1] - R.hip[1])
    imu, imu_from, imu_notes = _imu(tree, base)
    notes += imu_notes
    torso = max(tree.links.values(), key=lambda l: (l.mass, l.name))
    footprint = FOOTPRINT
    if footprint in tree.links:
        footprint = FOOTPRINT_RENAMED
        notes.append("the URDF has a link %s: the kick's frame between the soles is %s (base_footprint_publisher "
                     "publishes it)" % (FOOTPRINT, footprint))
    return RobotFacts(urdf_name=tree.name, base_link=base, footprint=footprint, imu=imu, imu_from=imu_from,
                      torso=torso.name,
                      torso_mass=torso.mass,
                      urdf_mass=tree.total_mass(), legs=legs, leg_length=leg_length, hip_drop=hip_drop,
                      hip_distance=hip_distance, notes=notes)

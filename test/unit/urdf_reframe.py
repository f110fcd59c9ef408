"""The same robot written in other frames, for tests: `reframe(urdf_xml, {link: rpy})` turns each named
link's frame by the rotation (rpy, applied in the link's own frame) without moving anything physical --
the joint into the link gets the turn in its origin and its axis written in the turned frame, the link's
inertial, visual and collision origins and the origins of the joints out of it are written in the turned
frame too -- as a CAD exporter's URDF of the same robot would. `reframe_legs` turns every link of both
legs. A package that reads the URDF's kinematics properly gives the same answers on either."""
import xml.etree.ElementTree as ET

import numpy as np

from dynamic_kick.geometry import matrix_rpy, rpy_matrix


def _get(element):
    if element is None:
        return np.zeros(3), np.eye(3)
    xyz = np.array([float(v) for v in (element.get("xyz") or "0 0 0").split()])
    rpy = [float(v) for v in (element.get("rpy") or "0 0 0").split()]
    return xyz, rpy_matrix(*rpy)


def _set(parent, element, xyz, R):
    if element is None:
        element = ET.SubElement(parent, "origin")
    element.set("xyz", " ".join("%.12g" % v for v in xyz))
    element.set("rpy", " ".join("%.12g" % v for v in matrix_rpy(R)))


def _full_inertia(inertial, R):
    """Rotate an inertial's tensor (given in its origin's frame) by R^T: the tensor in the turned frame with
    the origin's own rotation folded in (origin rpy 0, off-diagonal terms written out)."""
    i = inertial.find("inertia")
    g = lambda k: float(i.get(k, 0.0))
    I = np.array([[g("ixx"), g("ixy"), g("ixz")], [g("ixy"), g("iyy"), g("iyz")], [g("ixz"), g("iyz"), g("izz")]])
    I = R @ I @ R.T
    for key, (a, b) in (("ixx", (0, 0)), ("ixy", (0, 1)), ("ixz", (0, 2)), ("iyy", (1, 1)), ("iyz", (1, 2)),
                        ("izz", (2, 2))):
        i.set(key, "%.12g" % I[a, b])


def reframe(urdf_xml: str, turns) -> str:
    """The URDF with each link of `turns` ({link: (roll, pitch, yaw)}) in a turned frame."""
    root = ET.fromstring(urdf_xml)
    links = {l.get("name"): l for l in root.iter("link")}
    for name, rpy in turns.items():
        Q = rpy_matrix(*rpy)            # new frame = old frame * Q
        for j in root.iter("joint"):
            if j.find("child").get("link") == name:
                o = j.find("origin")
                xyz, R = _get(o)
                _set(j, o, xyz, R @ Q)
                axis = j.find("axis")
                if axis is not None:
                    a = np.array([float(v) for v in axis.get("xyz").split()])
                    axis.set("xyz", " ".join("%.12g" % v for v in Q.T @ a))
            if j.find("parent").get("link") == name:
                o = j.find("origin")
                xyz, R = _get(o)
                _set(j, o, Q.T @ xyz, Q.T @ R)
        link = links[name]
        for tag in ("visual", "collision"):
            for el in link.findall(tag):
                o = el.find("origin")
                xyz, R = _get(o)
                _set(el, o, Q.T @ xyz, Q.T @ R)
        inertial = link.find("inertial")
        if inertial is not None:
            o = inertial.find("origin")
            xyz, R = _get(o)
            if inertial.find("inertia") is not None:
                _full_inertia(inertial, Q.T @ R)
            _set(inertial, o, Q.T @ xyz, np.eye(3))
    return ET.tostring(root, encoding="unicode")


# quarter turns and odd angles, a different one for each link of a leg (hip down to the foot's links)
TURNS = [(0.0, 0.0, 1.5708), (0.0, 1.5708, 1.5708), (1.5708, 0.0, 0.0), (1.5708, 0.0, 0.35),
         (-1.5708, 0.0, 3.1416), (0.0, -1.5708, 1.5708)]


def reframe_legs(urdf_xml: str, robot) -> str:
    """Every link from each hip down to the ankle's child (the foot) turned, TURNS in chain order."""
    root = ET.fromstring(urdf_xml)
    child = {j.get("name"): j.find("child").get("link") for j in root.iter("joint")}
    turns = {}
    for side in ("left", "right"):
        leg = robot.legs[side]
        for k, joint in enumerate(leg.joints):
            turns[child[joint]] = TURNS[k]
    return reframe(urdf_xml, turns)

"""The pybullet copy of a robot's URDF: a massless root given a tiny inertial (pybullet would make it
1 kg), a mass added to the torso for disturbance benchmarks, the realism model's mass and centre-of-mass
errors applied to the links; and what the simulation reads from a URDF (its heaviest link, its root).
Plain Python (xml + numpy)."""
import os
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

from .urdf_text import absolute_mesh_paths

ROOT_MASS = 1e-3          # kg: the massless URDF root gets this (pybullet would make it 1 kg)


def _inertial_xml(mass, ixx=1e-7, iyy=1e-7, izz=1e-7):
    e = ET.Element("inertial")
    ET.SubElement(e, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(e, "mass", value="%.9g" % mass)
    ET.SubElement(e, "inertia", ixx="%.9g" % ixx, ixy="0", ixz="0", iyy="%.9g" % iyy, iyz="0",
                  izz="%.9g" % izz)
    return e


def _root_link(root):
    children = {j.find("child").get("link") for j in root.iter("joint")}
    return next(l for l in root.iter("link") if l.get("name") not in children)


def heaviest_link(urdf_path):
    """The URDF's heaviest link: the torso, where a robot's YAML does not name it."""
    best, mass = None, -1.0
    for link in ET.parse(urdf_path).getroot().iter("link"):
        m = link.find("inertial/mass")
        if m is not None and float(m.get("value", 0.0)) > mass:
            best, mass = link.get("name"), float(m.get("value"))
    return best


def massless_root(urdf_path):
    """Whether the URDF's root link has no <inertial> (REP 120's base_link; pybullet would give it 1 kg)."""
    return _root_link(ET.parse(urdf_path).getroot()).find("inertial") is None


def links_with_mass(urdf_path):
    return [l.get("name") for l in ET.parse(urdf_path).getroot().iter("link") if l.find("inertial") is not None]


def prepare_urdf(urdf_path, torso_link, torso_mass_offset=None, faults=None, merge=False, keep=()):
    """Write the pybullet copy of a URDF to a temp file and return its path: the massless root gets a
    tiny inertial (pybullet would give it 1 kg and warn), `torso_mass_offset` = (kg, (x, y, z)) adds
    that mass to `torso_link` at that point of its frame (disturbance benchmarks), and the faults'
    mass and centre-of-mass errors change the links (the robot differs from its model); `merge`: the
    links on fixed joints merged into their parents (merge_fixed_links; not those in `keep`).
    Returns (path, the merged frames: link name -> (the link carrying it, its 4x4 pose there))."""
    tree = ET.parse(urdf_path)
    root = tree.getroot()
    absolute_mesh_paths(root, os.path.dirname(os.path.abspath(urdf_path)))   # the copy lives elsewhere
    base = _root_link(root)
    if base.find("inertial") is None:
        base.insert(0, _inertial_xml(ROOT_MASS))
    if faults is not None and (faults.link_mass or faults.link_com):
        for link in root.iter("link"):
            inert = link.find("inertial")
            name = link.get("name")
            if inert is None or (name not in faults.link_mass and name not in faults.link_com):
                continue
            scale = 1.0 + faults.link_mass.get(name, 0.0)
            m = inert.find("mass")
            m.set("value", "%.9g" % (float(m.get("value")) * scale))
            i = inert.find("inertia")
            for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
                if i is not None and i.get(k) is not None:
                    i.set(k, "%.9g" % (float(i.get(k)) * scale))
            o = inert.find("origin")
            if o is None:
                o = ET.SubElement(inert, "origin", xyz="0 0 0", rpy="0 0 0")
            xyz = [float(v) for v in (o.get("xyz") or "0 0 0").split()]
            d = faults.link_com.get(name, (0.0, 0.0, 0.0))
            o.set("xyz", "%.9g %.9g %.9g" % tuple(a + b for a, b in zip(xyz, d)))
    if torso_mass_offset is not None:
        mass, offset = float(torso_mass_offset[0]), torso_mass_offset[1]
        link = next((l for l in root.iter("link") if l.get("name") == torso_link), None)
        if link is None or link.find("inertial") is None:
            raise ValueError("torso link %r (for torso_mass_offset) is not a link with an <inertial> in %s"
                             % (torso_link, urdf_path))
        inert = link.find("inertial")
        m0 = float(inert.find("mass").get("value"))
        c0 = np.array([float(v) for v in inert.find("origin").get("xyz").split()])
        i = inert.find("inertia")
        I0 = np.array([[float(i.get("ixx")), float(i.get("ixy")), float(i.get("ixz"))],
                       [float(i.get("ixy")), float(i.get("iyy")), float(i.get("iyz"))],
                       [float(i.get("ixz")), float(i.get("iyz")), float(i.get("izz"))]])
        d = np.array(offset, dtype=float)
        m = m0 + mass
        c = (m0 * c0 + mass * d) / m

        def shift(I, mm, r):  # parallel axis theorem: inertia about a point r away from the CoM
            return I + mm * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
        I = shift(I0, m0, c0 - c) + shift(np.zeros((3, 3)), mass, d - c)
        inert.find("mass").set("value", "%.9g" % m)
        inert.find("origin").set("xyz", "%.9g %.9g %.9g" % tuple(c))
        for k, (a, b) in {"ixx": (0, 0), "ixy": (0, 1), "ixz": (0, 2), "iyy": (1, 1), "iyz": (1, 2),
                          "izz": (2, 2)}.items():
            i.set(k, "%.9g" % I[a, b])
    frames = merge_fixed_links(root, keep) if merge else {}
    fd, path = tempfile.mkstemp(prefix="kidsim_", suffix=".urdf")
    with os.fdopen(fd, "wb") as fh:
        tree.write(fh)
    return path, frames


# ---------------------------------------------------------------------------- merging fixed links
def _rpy_matrix(rpy):
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _matrix_rpy(R):
    p = np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0]))
    if abs(np.cos(p)) < 1e-9:       # gimbal lock: the yaw carries it
        return 0.0, p, np.arctan2(-R[0, 1], R[1, 1])
    return np.arctan2(R[2, 1], R[2, 2]), p, np.arctan2(R[1, 0], R[0, 0])


def _origin(elem):
    """The 4x4 transform of an element's <origin> (identity without one)."""
    o = elem.find("origin") if elem is not None else None
    T = np.eye(4)
    if o is not None:
        T[:3, :3] = _rpy_matrix([float(v) for v in (o.get("rpy") or "0 0 0").split()])
        T[:3, 3] = [float(v) for v in (o.get("xyz") or "0 0 0").split()]
    return T


def _set_origin(elem, T):
    o = elem.find("origin")
    if o is None:
        o = ET.Element("origin")
        elem.insert(0, o)
    o.set("xyz", "%.12g %.12g %.12g" % tuple(T[:3, 3]))
    o.set("rpy", "%.12g %.12g %.12g" % tuple(_matrix_rpy(T[:3, :3])))


def _inertial(link):
    """(mass, centre of mass in the link frame, inertia tensor about it in the link's axes) or None."""
    inert = link.find("inertial")
    if inert is None:
        return None
    T = _origin(inert)
    i = inert.find("inertia")
    g = {k: float(i.get(k, 0.0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    I = np.array([[g["ixx"], g["ixy"], g["ixz"]], [g["ixy"], g["iyy"], g["iyz"]], [g["ixz"], g["iyz"], g["izz"]]])
    R = T[:3, :3]
    return float(inert.find("mass").get("value")), T[:3, 3], R @ I @ R.T


def _combine(parts):
    """Masses, centres and tensors (one frame) as one body: (mass, centre, tensor about the centre)."""
    m = sum(p[0] for p in parts)
    c = sum(p[0] * p[1] for p in parts) / m
    I = np.zeros((3, 3))
    for mi, ci, Ii in parts:
        r = ci - c
        I += Ii + mi * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
    return m, c, I


def merge_fixed_links(root, keep=()):
    """Merge every link hung on a fixed joint into its parent (not into the root link, whose frame is
    pybullet's base; not the links in `keep`), in place: its mass and inertia join the parent's (the
    parallel axis theorem: the same mass, centre of mass and inertia of the rigid whole), its collision
    and visual shapes move to the parent with their poses unchanged, its child joints hang from the
    parent. Fewer links make pybullet's step cheaper (the contact rows walk every link of the body).
    Returns the merged frames: link name -> (the link that carries it now, its 4x4 pose in that link)."""
    links = {l.get("name"): l for l in root.iter("link")}
    base = _root_link(root).get("name")
    frames = {}
    while True:
        joint = next((j for j in root.iter("joint") if j.get("type") == "fixed"
                      and j.find("parent").get("link") != base and j.find("child").get("link") not in keep), None)
        if joint is None:
            return frames
        parent, child = links[joint.find("parent").get("link")], links[joint.find("child").get("link")]
        T = _origin(joint)                        # the child's frame in the parent's
        parts = [x for x in (_inertial(parent),) if x is not None]
        ci = _inertial(child)
        if ci is not None:
            parts.append((ci[0], T[:3, :3] @ ci[1] + T[:3, 3], T[:3, :3] @ ci[2] @ T[:3, :3].T))
        if parts:
            m, c, I = _combine(parts)
            inert = parent.find("inertial")
            if inert is None:
                inert = ET.SubElement(parent, "inertial")
            for e in list(inert):
                inert.remove(e)
            ET.SubElement(inert, "origin", xyz="%.12g %.12g %.12g" % tuple(c), rpy="0 0 0")
            ET.SubElement(inert, "mass", value="%.12g" % m)
            ET.SubElement(inert, "inertia", ixx="%.12g" % I[0, 0], ixy="%.12g" % I[0, 1], ixz="%.12g" % I[0, 2],
                          iyy="%.12g" % I[1, 1], iyz="%.12g" % I[1, 2], izz="%.12g" % I[2, 2])
        for tag in ("collision", "visual"):
            for e in child.findall(tag):
                _set_origin(e, T @ _origin(e))
                parent.append(e)
        for j in root.iter("joint"):
            if j.find("parent").get("link") == child.get("name"):
                j.find("parent").set("link", parent.get("name"))
                _set_origin(j, T @ _origin(j))
        for name, (carrier, pose) in list(frames.items()):
            if carrier == child.get("name"):
                frames[name] = (parent.get("name"), T @ pose)
        frames[child.get("name")] = (parent.get("name"), T)
        root.remove(joint)
        root.remove(child)
        del links[child.get("name")]

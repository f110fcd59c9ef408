#!/usr/bin/env python3
"""A humanoid nobody has shown us, from one of ours: every link and joint renamed (regex rules, in order),
proportions changed (per link: its geometry, its inertial origin and the origins of the joints out of it
scaled; the first rule that matches a link's original name counts), masses scaled, and optionally a
<gazebo> IMU sensor declared on a link. Session 11's robots A and B (the maker, the demo, the survey and
sim.launch on them: docs/robot_yaml.md, "A URDF the package has not seen"):

  python3 tools/transform_urdf.py urdf/kid_humanoid.urdf A.urdf --name nimbus_kid \
      --rename '^base_link$=trunk_root' --rename '^torso$=chassis' --rename '^imu_link$=mpu6050_board' \
      --rename '^([LR])HipYaw$=\1_leg_j1' ... --scale-link '_upper_leg$=1,1,1.1' --mass 'torso=1.15' ...
  python3 tools/transform_urdf.py urdf/cad_humanoid.urdf B.urdf --name hexa_kid --gazebo-imu torso_imu \
      --rename '^torso_imu$=gyro_link' ... --scale-link '_foot$=0.74,0.74,0.74' --scale-link '.*=0.82,0.82,0.82' \
      --mass '_foot$=0.46' --mass '.*=0.58'
"""
import argparse
import re
import xml.etree.ElementTree as ET
import numpy as np



def fl(s):
    return [float(v) for v in s.split()]


def st(v):
    return " ".join("%.6g" % x for x in v)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("urdf")
    ap.add_argument("out")
    ap.add_argument("--rename", action="append", default=[], help="REGEX=REPL applied to every link and joint name, in order")
    ap.add_argument("--scale-link", action="append", default=[], help="REGEX=sx,sy,sz on the (original) link name: "
                    "its geometry, inertial origin, and the origins of joints whose parent it is")
    ap.add_argument("--mass", action="append", default=[], help="REGEX=factor on the (original) link name")
    ap.add_argument("--name", default="renamed_humanoid")
    ap.add_argument("--gazebo-imu", default="", help="original link name: add a <gazebo><sensor type=imu> on it")
    a = ap.parse_args()
    root = ET.parse(a.urdf).getroot()
    root.set("name", a.name)
    rules = [r.split("=", 1) for r in a.rename]
    def new(n):
        for p, r in rules:
            n = re.sub(p, r, n)
        return n
    def match(rules_, n, default):
        for p, v in rules_:
            if re.search(p, n):
                return v
        return default
    scales = [(p, np.array([float(x) for x in v.split(",")])) for p, v in (r.split("=", 1) for r in a.scale_link)]
    masses = [(p, float(v)) for p, v in (r.split("=", 1) for r in a.mass)]
    for link in root.iter("link"):
        n = link.get("name")
        s = match(scales, n, np.ones(3))
        m = match(masses, n, 1.0)
        for el in link:
            o = el.find("origin")
            if o is not None and o.get("xyz"):
                o.set("xyz", st(np.array(fl(o.get("xyz"))) * s))   # link-frame scale (frames not turned inside a link)
            g = el.find("geometry")
            if g is not None:
                b = g.find("box")
                if b is not None:
                    # the box's own axes may be turned: scale by the link's axes seen through its rpy
                    rpy = fl(el.find("origin").get("rpy", "0 0 0")) if el.find("origin") is not None else [0, 0, 0]
                    R = rot(rpy)
                    sb = np.sqrt((R.T ** 2) @ s ** 2)  # each box axis scaled by the link axes it lies along
                    b.set("size", st(np.array(fl(b.get("size"))) * sb))
            if el.tag == "inertial":
                ms = el.find("mass")
                ms.set("value", "%.6g" % (float(ms.get("value")) * m))
                I = el.find("inertia")
                f = m * float(np.mean(s)) ** 2
                for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"):
                    I.set(k, "%.6g" % (float(I.get(k)) * f))
        link.set("name", new(n))
    for j in root.iter("joint"):
        parent = j.find("parent").get("link")
        s = match(scales, parent, np.ones(3))
        o = j.find("origin")
        if o is not None and o.get("xyz"):
            o.set("xyz", st(np.array(fl(o.get("xyz"))) * s))
        j.find("parent").set("link", new(parent))
        j.find("child").set("link", new(j.find("child").get("link")))
        j.set("name", new(j.get("name")))
    for g in root.iter("gazebo"):
        if g.get("reference"):
            g.set("reference", new(g.get("reference")))
    if a.gazebo_imu:
        g = ET.SubElement(root, "gazebo", reference=new(a.gazebo_imu))
        sn = ET.SubElement(g, "sensor", name="trunk_gyro", type="imu")
        ET.SubElement(sn, "always_on").text = "true"
        ET.SubElement(sn, "update_rate").text = "500"
    ET.ElementTree(root).write(a.out, xml_declaration=True, encoding="unicode")


def rot(rpy):
    r, p, y = rpy
    cx, sx, cy, sy, cz, sz = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


if __name__ == "__main__":
    main()

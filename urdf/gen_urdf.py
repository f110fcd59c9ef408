#!/usr/bin/env python3
"""Generate kid_humanoid.urdf: a kid-size humanoid modelled on Wolfgang-OP (about 0.8 m, 7.5 kg, 20 DoF).

Standard library only. Run `python3 urdf/gen_urdf.py` to rewrite urdf/kid_humanoid.urdf (the committed
output); `--check` exits non-zero when the committed file differs from what this script generates.

Conventions (the IK relies on them): every joint origin is a pure translation (rpy 0); the leg axes are
the same for both legs (yaw z, roll x, pitch y, knee y, ankle pitch y, ankle roll x), so positive hip
pitch swings the leg backward and positive knee bends it. REP 120 frames: base_link (massless root),
l_sole / r_sole on the ground contact plane under each ankle, l_toe / r_toe at the sole's front edge,
four cleats per foot whose collision spheres are the only parts touching flat ground.
"""
import os
import sys

# ---- dimensions (m) ----
HIP_Y = 0.055          # hip yaw axis either side of the centre line
HIP_Z = -0.03          # hip yaw joint below base_link
HIP_ROLL_Z = -0.042    # hip roll below hip yaw
THIGH = 0.169
SHANK = 0.170
ANKLE_TO_SOLE = 0.039
SOLE_LENGTH = 0.18     # foot plate
SOLE_WIDTH = 0.106
CLEAT_X = 0.085        # cleats at (+-CLEAT_X, +-CLEAT_Y) in the sole frame
CLEAT_Y = 0.045
CLEAT_R = 0.005        # cleat collision sphere radius (bottom on the sole plane)
PLATE_BOTTOM = 0.006   # foot plate bottom above the sole plane (only the cleats touch flat ground)
PLATE_THICK = 0.010
FRAME_MASS = 1e-3      # tiny inertial for frame-only links

# ---- servos: (effort N*m, velocity rad/s) ----
MX106 = (8.4, 5.5)
XH540 = (10.6, 4.0)
MX64 = (6.0, 6.6)

MATERIALS = {
    "dark": (0.15, 0.15, 0.18, 1.0),
    "blue": (0.10, 0.25, 0.65, 1.0),
    "grey": (0.60, 0.62, 0.65, 1.0),
    "white": (0.92, 0.92, 0.92, 1.0),
    "black": (0.05, 0.05, 0.05, 1.0),
    "red": (0.85, 0.10, 0.10, 1.0),
    "orange": (0.95, 0.55, 0.10, 1.0),
}


def f(x):
    s = "%.6g" % x
    return "0" if s in ("-0", "0") else s


def vec(v):
    return " ".join(f(x) for x in v)


def box_inertia(m, size):
    x, y, z = size
    return (m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0, m * (x * x + y * y) / 12.0)


def cyl_inertia(m, r, h):  # axis z
    a = m * (3 * r * r + h * h) / 12.0
    return (a, a, m * r * r / 2.0)


def sphere_inertia(m, r):
    a = 0.4 * m * r * r
    return (a, a, a)


def geom_xml(g):
    kind = g[0]
    if kind == "box":
        return '<box size="%s"/>' % vec(g[1])
    if kind == "cylinder":
        return '<cylinder radius="%s" length="%s"/>' % (f(g[1]), f(g[2]))
    if kind == "sphere":
        return '<sphere radius="%s"/>' % f(g[1])
    if kind == "mesh":
        return '<mesh filename="%s"/>' % g[1]
    raise ValueError(kind)


class Urdf:
    def __init__(self, name, description="Kid-size humanoid modelled on Wolfgang-OP", generator="gen_urdf.py"):
        self.name = name
        self.description = description    # the header comment's first words
        self.generator = generator        # the script named in the header
        self.parts = []
        self.mass = 0.0

    def link(self, name, mass=None, com=(0, 0, 0), inertia=None, visuals=(), collisions=()):
        """visuals: [(geom, xyz, material)], collisions: [(geom, xyz)]; mass None = no <inertial>."""
        out = ['  <link name="%s">' % name]
        if mass is not None:
            ixx, iyy, izz = inertia
            assert ixx > 0 and iyy > 0 and izz > 0
            assert ixx + iyy >= izz and ixx + izz >= iyy and iyy + izz >= ixx
            out.append('    <inertial>\n      <origin xyz="%s" rpy="0 0 0"/>\n      <mass value="%s"/>\n'
                       '      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>\n'
                       '    </inertial>' % (vec(com), f(mass), f(ixx), f(iyy), f(izz)))
            self.mass += mass
        for g, xyz, mat in visuals:
            out.append('    <visual>\n      <origin xyz="%s" rpy="0 0 0"/>\n      <geometry>%s</geometry>\n'
                       '      <material name="%s"/>\n    </visual>' % (vec(xyz), geom_xml(g), mat))
        for g, xyz in collisions:
            out.append('    <collision>\n      <origin xyz="%s" rpy="0 0 0"/>\n      <geometry>%s</geometry>\n'
                       '    </collision>' % (vec(xyz), geom_xml(g)))
        out.append('  </link>')
        self.parts.append("\n".join(out))

    def box_link(self, name, mass, size, center, material, collision=True, extra_visuals=()):
        """A link whose mass is a uniform box at `center` (visual and collision the same box)."""
        g = ("box", size)
        self.link(name, mass, center, box_inertia(mass, size),
                  visuals=[(g, center, material)] + list(extra_visuals),
                  collisions=[(g, center)] if collision else [])

    def frame_link(self, name, collisions=(), visuals=()):
        self.link(name, FRAME_MASS, (0, 0, 0), box_inertia(FRAME_MASS, (0.01, 0.01, 0.01)),
                  visuals=visuals, collisions=collisions)

    def joint(self, name, parent, child, xyz, axis=None, limits=None, servo=None):
        if axis is None:
            self.parts.append('  <joint name="%s" type="fixed">\n    <parent link="%s"/>\n'
                              '    <child link="%s"/>\n    <origin xyz="%s" rpy="0 0 0"/>\n  </joint>'
                              % (name, parent, child, vec(xyz)))
            return
        lo, hi = limits
        eff, vel = servo
        self.parts.append(
            '  <joint name="%s" type="revolute">\n    <parent link="%s"/>\n    <child link="%s"/>\n'
            '    <origin xyz="%s" rpy="0 0 0"/>\n    <axis xyz="%s"/>\n'
            '    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>\n'
            '    <dynamics damping="0" friction="0"/>\n  </joint>'
            % (name, parent, child, vec(xyz), vec(axis), f(lo), f(hi), f(eff), f(vel)))

    def xml(self):
        mats = "\n".join('  <material name="%s">\n    <color rgba="%s"/>\n  </material>' % (n, vec(c))
                         for n, c in MATERIALS.items())
        dof = sum('type="revolute"' in part for part in self.parts)
        return ('<?xml version="1.0"?>\n<!-- Generated by urdf/%s; do not edit by hand. -->\n'
                '<!-- %s: %d DoF, summed link mass %.3f kg. -->\n'
                '<robot name="%s">\n%s\n%s\n</robot>\n'
                % (self.generator, self.description, dof, self.mass, self.name, mats, "\n".join(self.parts)))


def build():
    u = Urdf("kid_humanoid")
    # ---- trunk ----
    u.link("base_link")  # massless root (kdl_parser wants it without inertia)
    u.joint("base_link_to_torso", "base_link", "torso", (0, 0, 0))
    torso_size = (0.12, 0.17, 0.21)
    torso_c = (0, 0, 0.08)
    u.link("torso", 2.4, torso_c, box_inertia(2.4, torso_size),
           visuals=[(("box", torso_size), torso_c, "blue"),
                    (("box", (0.06, 0.12, 0.05)), (-0.075, 0, 0.11), "dark"),   # backpack (PC)
                    (("box", (0.09, 0.15, 0.03)), (0, 0, -0.035), "dark")],     # pelvis plate
           collisions=[(("box", torso_size), torso_c)])
    u.joint("imu_joint", "torso", "imu_link", (0, 0, 0.05))
    u.frame_link("imu_link")

    # ---- head ----
    u.joint("HeadPan", "torso", "neck", (0, 0, 0.195), (0, 0, 1), (-1.6, 1.6), MX64)
    u.box_link("neck", 0.12, (0.04, 0.04, 0.04), (0, 0, 0.02), "dark")
    u.joint("HeadTilt", "neck", "head", (0, 0, 0.04), (0, 1, 0), (-1.2, 0.8), MX64)
    head_size = (0.11, 0.12, 0.11)
    u.box_link("head", 0.38, head_size, (0, 0, 0.06), "white",
               extra_visuals=[(("cylinder", 0.02, 0.02), (0.06, 0.0, 0.07), "black")])  # camera
    u.joint("camera_joint", "head", "camera", (0.065, 0, 0.07))
    u.frame_link("camera")

    # ---- arms ----
    for side, sy in (("L", 1), ("R", -1)):
        s = side.lower()
        u.joint(side + "ShoulderPitch", "torso", s + "_shoulder", (0, sy * 0.105, 0.165), (0, 1, 0),
                (-3.14, 3.14), MX64)
        u.box_link(s + "_shoulder", 0.1, (0.04, 0.04, 0.04), (0, sy * 0.02, 0), "dark")
        roll = (-0.3, 1.8) if sy > 0 else (-1.8, 0.3)
        u.joint(side + "ShoulderRoll", s + "_shoulder", s + "_upper_arm", (0, sy * 0.04, 0), (1, 0, 0),
                roll, MX64)
        u.box_link(s + "_upper_arm", 0.2, (0.04, 0.045, 0.13), (0, 0, -0.07), "grey")
        u.joint(side + "Elbow", s + "_upper_arm", s + "_lower_arm", (0, 0, -0.15), (0, 1, 0),
                (-2.5, 0.5), MX64)
        u.box_link(s + "_lower_arm", 0.2, (0.035, 0.04, 0.14), (0, 0, -0.07), "white")

    # ---- legs ----
    for side, sy in (("L", 1), ("R", -1)):
        s = side.lower()
        roll = (-0.5, 0.9) if sy > 0 else (-0.9, 0.5)   # outward (abduction) wider
        u.joint(side + "HipYaw", "base_link", s + "_hip_1", (0, sy * HIP_Y, HIP_Z), (0, 0, 1),
                (-1.0, 1.0), MX106)
        u.box_link(s + "_hip_1", 0.15, (0.05, 0.04, 0.03), (0, 0, -0.02), "dark", collision=False)
        u.joint(side + "HipRoll", s + "_hip_1", s + "_hip_2", (0, 0, HIP_ROLL_Z), (1, 0, 0),
                roll, MX106)
        u.box_link(s + "_hip_2", 0.35, (0.065, 0.05, 0.05), (0, 0, 0), "dark", collision=False)
        u.joint(side + "HipPitch", s + "_hip_2", s + "_upper_leg", (0, 0, 0), (0, 1, 0),
                (-1.8, 1.0), MX106)
        u.box_link(s + "_upper_leg", 0.45, (0.05, 0.06, 0.13), (0, 0, -THIGH / 2), "grey")
        u.joint(side + "Knee", s + "_upper_leg", s + "_lower_leg", (0, 0, -THIGH), (0, 1, 0),
                (0.0, 2.4), XH540)
        u.box_link(s + "_lower_leg", 0.45, (0.05, 0.06, 0.13), (0, 0, -SHANK / 2), "white",
                   extra_visuals=[(("cylinder", 0.025, 0.07), (0, 0, 0), "black")])
        u.joint(side + "AnklePitch", s + "_lower_leg", s + "_ankle", (0, 0, -SHANK), (0, 1, 0),
                (-1.2, 1.0), MX106)
        u.box_link(s + "_ankle", 0.15, (0.05, 0.05, 0.03), (0, 0, 0), "dark", collision=False)
        u.joint(side + "AnkleRoll", s + "_ankle", s + "_foot", (0, 0, 0), (1, 0, 0), (-0.8, 0.8), MX106)
        plate = (SOLE_LENGTH, SOLE_WIDTH, PLATE_THICK)
        plate_c = (0, 0, -ANKLE_TO_SOLE + PLATE_BOTTOM + PLATE_THICK / 2)
        u.link(s + "_foot", 0.25, plate_c, box_inertia(0.25, plate),
               visuals=[(("box", plate), plate_c, "black"),
                        (("box", (0.05, 0.05, 0.02)), (0, 0, plate_c[2] + 0.015), "dark")],
               collisions=[(("box", plate), plate_c)])
        u.joint(s + "_sole_joint", s + "_foot", s + "_sole", (0, 0, -ANKLE_TO_SOLE))
        u.frame_link(s + "_sole")
        u.joint(s + "_toe_joint", s + "_sole", s + "_toe", (SOLE_LENGTH / 2, 0, 0))
        u.frame_link(s + "_toe")
        for tag, cx, cy in (("fl", CLEAT_X, CLEAT_Y), ("fr", CLEAT_X, -CLEAT_Y),
                            ("bl", -CLEAT_X, CLEAT_Y), ("br", -CLEAT_X, -CLEAT_Y)):
            name = "%s_cleat_%s" % (s, tag)
            u.joint(name + "_joint", s + "_sole", name, (cx, cy, 0))
            g = ("sphere", CLEAT_R)
            u.frame_link(name, collisions=[(g, (0, 0, CLEAT_R))], visuals=[(g, (0, 0, CLEAT_R), "red")])
    return u


def write_or_check(name, urdf, argv):
    """A generator's command line: write urdf/NAME (default), `--check` whether it is up to date (exit
    1 if not), or `--stdout`."""
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), name)
    text = urdf.xml()
    if "--check" in argv:
        with open(out) as fh:
            same = fh.read() == text
        print("up to date" if same else "%s differs from the generator's output" % out)
        return 0 if same else 1
    if "--stdout" in argv:
        sys.stdout.write(text)
        return 0
    with open(out, "w") as fh:
        fh.write(text)
    print("wrote %s" % out)
    return 0


def main(argv):
    return write_or_check("kid_humanoid.urdf", build(), argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

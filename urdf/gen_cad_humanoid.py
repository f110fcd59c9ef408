#!/usr/bin/env python3
"""Generate cad_humanoid.urdf: a fourth humanoid written the way a CAD exporter writes one (about 0.95 m,
9.6 kg, 18 DoF), unlike the other three in how its frames are laid out, not only in names and sizes.

Standard library only (it shares the XML helpers of gen_urdf.py). Run `python3 urdf/gen_cad_humanoid.py`
to rewrite urdf/cad_humanoid.urdf (the committed output); `--check` exits non-zero when the committed
file differs from what this script generates. Its YAML comes from `rosrun dynamic_kick make_robot_yaml
urdf/cad_humanoid.urdf > urdf/cad_humanoid.yaml`.

How it differs from kid_humanoid, small_humanoid and teen_humanoid (what the package must not assume):
- rotated frames: every moving link's frame is turned (joint origins with non-zero rpy, most of them
  by quarter turns, the knee and the foot by odd angles), so the joint axes read `0 0 1`, `0 0 -1`,
  `-1 0 0` ... in their own frames while meaning hip yaw, roll, pitch, knee, ankle pitch, roll of the
  unrotated robot; inertias are full tensors in those frames (off-diagonal terms), collision shapes
  carry rpy to stay upright;
- axis signs mixed (left and right legs not alike, nor mirrored like small_humanoid's);
- offsets along x: the hips sit behind the trunk frame, the knee ahead of the hip-ankle line (the
  straight leg at zero is a zigzag), the foot's box ahead of and outward of the ankle, the sole frame
  `left_sole` at the box's centre, not under the ankle (`build(sole_at_ankle=True)`: under the ankle, the
  plate reaching ahead and outward of it);
- names by number as on TALOS/REEM-C: joints `leg_left_1_joint` ... `leg_left_6_joint`, links
  `leg_left_N_link`; an extra fixed link `left_foot` (the foot plate) between the ankle roll link and
  the sole frame; the root `body_link` carries the trunk's mass;
- the IMU frame `torso_imu` is mounted turned (upside down and a quarter turn about the vertical);
- cylinders for the hip and shank collision shapes (a cylinder along x at the hip);
- other proportions: wide hips (0.144 m), long feet (0.215 x 0.125 m), a heavy trunk (3.9 of 9.6 kg);
  other joint limits and servos; the root's inertia has products of inertia (its principal axes turned).
Physically the legs are still hip yaw -> roll -> pitch, knee, ankle pitch -> roll with the three hip
axes meeting in a point and the two ankle axes meeting.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gen_urdf import MATERIALS, box_inertia, cyl_inertia, f, geom_xml, write_or_check  # noqa: E402

# ---- dimensions (m), in the unrotated robot (x forward, y left, z up) ----
HIP_X = -0.012         # the hip axes' point behind the trunk frame
HIP_Y = 0.072          # either side of the centre line
HIP_Z = -0.060         # hip yaw joint below the trunk frame
HIP_ROLL_Z = -0.045    # hip roll and pitch below the hip yaw joint
THIGH = 0.195          # hip pitch to knee, vertically
SHANK = 0.190          # knee to ankle, vertically
KNEE_X = 0.014         # the knee ahead of the hip-ankle line (the leg straight at zero)
ANKLE_TO_SOLE = 0.048
FOOT = (0.215, 0.125, 0.014)   # the foot plate (collision box)
FOOT_X = 0.022         # the plate's centre ahead of the ankle ...
FOOT_Y = 0.012         # ... and outward of it
SHOULDER_Y = 0.135
SHOULDER_Z = 0.230
# ---- servos: (effort N*m, velocity rad/s) ----
HIP = (12.0, 5.0)
KNEE = (16.0, 4.4)
ANKLE = (10.0, 5.2)
SMALL = (6.0, 6.0)     # hip yaw, arms, head

PI2 = math.pi / 2


# ---- 3x3 rotations as nested lists ----
def rx(a):
    c, s = math.cos(a), math.sin(a)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, 0, s], [0, 1, 0], [-s, 0, c]]


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def mul(*ms):
    out = [[1.0 if i == j else 0.0 for j in range(3)] for i in range(3)]
    for m in ms:
        out = [[sum(out[i][k] * m[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return out


def tr(m):
    return [[m[j][i] for j in range(3)] for i in range(3)]


def apply(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def rpy_of(m):
    """URDF rpy (fixed axes x, y, z) of a rotation."""
    pitch = math.asin(max(-1.0, min(1.0, -m[2][0])))
    if abs(m[2][0]) > 1 - 1e-12:      # gimbal lock: yaw 0
        return (math.atan2(-m[1][2], m[1][1]), pitch, 0.0)
    return (math.atan2(m[2][1], m[2][2]), pitch, math.atan2(m[1][0], m[0][0]))


def num(x):
    return f(0.0 if abs(x) < 1e-9 else x)


def vec(v):
    return " ".join(num(x) for x in v)


I3 = mul()


class CadUrdf:
    """A URDF written from the unrotated robot: each link has a frame (its origin and rotation in the
    robot at zero, in the root's frame); joint origins, axes, inertias and shapes are written in those
    frames."""

    def __init__(self, name):
        self.name = name
        self.frames = {}          # link -> (position, rotation) in the root frame at zero
        self.parts = []
        self.mass = 0.0
        self.dof = 0

    def link(self, name, at, rot=I3, mass=None, com=(0, 0, 0), inertia=(0, 0, 0), shapes=(), axes=I3):
        """at, com: in the root frame (com relative to `at`, unrotated); inertia: principal moments along
        `axes` (a rotation in the root frame); shapes: [(geom, centre relative to `at` (unrotated),
        rotation of the shape in the root frame, material, collides)]."""
        self.frames[name] = (list(at), rot)
        inv = tr(rot)
        out = ['  <link name="%s">' % name]
        if mass is not None:
            principal = mul(axes, [[inertia[0], 0, 0], [0, inertia[1], 0], [0, 0, inertia[2]]], tr(axes))
            I = mul(inv, principal, rot)
            out.append('    <inertial>\n      <origin xyz="%s" rpy="0 0 0"/>\n      <mass value="%s"/>\n'
                       '      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>\n'
                       '    </inertial>' % (vec(apply(inv, com)), f(mass), num(I[0][0]), num(I[0][1]),
                                            num(I[0][2]), num(I[1][1]), num(I[1][2]), num(I[2][2])))
            self.mass += mass
        for geom, centre, shape_rot, material, collides in shapes:
            origin = '<origin xyz="%s" rpy="%s"/>' % (vec(apply(inv, centre)), vec(rpy_of(mul(inv, shape_rot))))
            out.append('    <visual>\n      %s\n      <geometry>%s</geometry>\n      <material name="%s"/>\n'
                       '    </visual>' % (origin, geom_xml(geom), material))
            if collides:
                out.append('    <collision>\n      %s\n      <geometry>%s</geometry>\n    </collision>'
                           % (origin, geom_xml(geom)))
        out.append('  </link>')
        self.parts.append("\n".join(out))

    def frame(self, name, at, rot=I3):
        self.link(name, at, rot, 1e-3, (0, 0, 0), box_inertia(1e-3, (0.01, 0.01, 0.01)))

    def joint(self, name, parent, child, axis=None, limits=None, servo=None):
        """axis: in the root frame (the unrotated robot); written in the child's frame."""
        (pp, pr), (cp, cr) = self.frames[parent], self.frames[child]
        xyz = apply(tr(pr), [c - p for c, p in zip(cp, pp)])
        origin = '<origin xyz="%s" rpy="%s"/>' % (vec(xyz), vec(rpy_of(mul(tr(pr), cr))))
        if axis is None:
            self.parts.append('  <joint name="%s" type="fixed">\n    <parent link="%s"/>\n    <child link="%s"/>\n'
                              '    %s\n  </joint>' % (name, parent, child, origin))
            return
        lo, hi = limits
        eff, vel = servo
        self.dof += 1
        self.parts.append(
            '  <joint name="%s" type="revolute">\n    <parent link="%s"/>\n    <child link="%s"/>\n    %s\n'
            '    <axis xyz="%s"/>\n    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>\n'
            '    <dynamics damping="0" friction="0"/>\n  </joint>'
            % (name, parent, child, origin, vec(apply(tr(cr), axis)), f(lo), f(hi), f(eff), f(vel)))

    def xml(self, generator="gen_cad_humanoid.py", description="Kid-size humanoid with CAD-style rotated frames"):
        mats = "\n".join('  <material name="%s">\n    <color rgba="%s"/>\n  </material>' % (n, vec(c))
                         for n, c in MATERIALS.items())
        return ('<?xml version="1.0"?>\n<!-- Generated by urdf/%s; do not edit by hand. -->\n'
                '<!-- %s: %d DoF, summed link mass %.3f kg. -->\n'
                '<robot name="%s">\n%s\n%s\n</robot>\n' % (generator, description, self.dof, self.mass, self.name,
                                                             mats, "\n".join(self.parts)))


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def box(mass, size, centre, material, rot=I3, collides=True):
    """(mass, com, principal inertia, shapes) of a uniform box."""
    return dict(mass=mass, com=centre, inertia=box_inertia(mass, size),
                shapes=[(("box", size), centre, rot, material, collides)])


def build(hip_pitch_first=False, sole_at_ankle=False):
    """hip_pitch_first: the hip's pitch joint before its roll joint (yaw -> pitch -> roll), a variant for the
    tests (the committed URDF has yaw -> roll -> pitch); sole_at_ankle: the sole frames under the ankles
    (REP 120), the plates' centres 22 mm ahead and 12 mm outward of them (the committed URDF has them
    at the plates' centres)."""
    u = CadUrdf("cad_humanoid")
    # ---- trunk: the root carries its mass ----
    trunk = (0.14, 0.22, 0.24)
    trunk_c = (-0.01, 0, 0.11)
    # its principal axes turned (the battery behind, the computer in front): products of inertia
    u.link("body_link", (0, 0, 0), I3, 3.9, trunk_c, box_inertia(3.9, trunk), axes=mul(ry(0.3), rz(0.1)),
           shapes=[(("box", trunk), trunk_c, I3, "white", True),
                   (("box", (0.05, 0.14, 0.10)), (-0.10, 0, 0.14), I3, "dark", False)])   # battery
    # the IMU board mounted upside down and turned a quarter about the vertical
    u.frame("torso_imu", (-0.02, 0, 0.06), mul(rz(-PI2), rx(math.pi)))
    u.joint("torso_imu_joint", "body_link", "torso_imu")

    # ---- head (frames turned as an exporter turns them) ----
    u.link("head_1_link", (0, 0, 0.25), rz(PI2), **box(0.1, (0.04, 0.04, 0.04), (0, 0, 0.02), "dark"))
    u.joint("head_1_joint", "body_link", "head_1_link", (0, 0, 1), (-1.5, 1.5), SMALL)
    u.link("head_2_link", (0, 0, 0.29), rx(-PI2), **box(0.35, (0.12, 0.13, 0.12), (0.0, 0, 0.06), "grey"))
    u.joint("head_2_joint", "head_1_link", "head_2_link", (0, 1, 0), (-1.0, 1.0), SMALL)

    # ---- arms ----
    for side, sy in (("left", 1), ("right", -1)):
        a1, a2, a3 = ("arm_%s_%d_link" % (side, k) for k in (1, 2, 3))
        shoulder = (0, sy * SHOULDER_Y, SHOULDER_Z)
        u.link(a1, shoulder, rx(-sy * PI2), **box(0.1, (0.04, 0.04, 0.04), (0, sy * 0.02, 0), "dark"))
        u.joint("arm_%s_1_joint" % side, "body_link", a1, (0, 1, 0), (-3.1, 3.1), SMALL)
        u.link(a2, add(shoulder, (0, sy * 0.04, 0)), ry(PI2), **box(0.25, (0.045, 0.045, 0.14), (0, 0, -0.07), "grey"))
        u.joint("arm_%s_2_joint" % side, a1, a2, (sy, 0, 0), (-0.2, 1.6), SMALL)
        u.link(a3, add(shoulder, (0, sy * 0.04, -0.15)), I3, **box(0.2, (0.04, 0.04, 0.14), (0, 0, -0.07), "white"))
        u.joint("arm_%s_3_joint" % side, a2, a3, (0, 1, 0), (-2.4, 0.4), SMALL)

    # ---- legs ----
    # the physical convention (the kid humanoid's): yaw about +z, roll +x, pitch +y (positive swings the
    # leg back), knee +y (positive bends it), ankle pitch +y, ankle roll +x; per joint the sign its URDF
    # axis takes (the limits follow it, so a joint's range means the same motion)
    signs = {"left": (1, 1, -1, -1, 1, -1), "right": (-1, 1, 1, -1, -1, 1)}
    for side, sy in (("left", 1), ("right", -1)):
        links = ["leg_%s_%d_link" % (side, k) for k in range(1, 7)]
        yaw_at = (HIP_X, sy * HIP_Y, HIP_Z)
        hip_at = add(yaw_at, (0, 0, HIP_ROLL_Z))
        knee_at = add(hip_at, (KNEE_X, 0, -THIGH))
        ankle_at = add(knee_at, (-KNEE_X, 0, -SHANK))
        # the sole frame under the plate's centre, or (sole_at_ankle, a variant) under the ankle (REP 120)
        sole_at = add(ankle_at, (0.0 if sole_at_ankle else FOOT_X, 0.0 if sole_at_ankle else sy * FOOT_Y,
                                 -ANKLE_TO_SOLE))
        # each link's frame: the local z along the joint's axis, turned about it as an exporter would
        frames = [rz(sy * PI2),                             # hip yaw: z up, x to the side
                  mul(ry(PI2), rz(PI2)),                    # hip roll: z forward
                  rx(PI2),                                  # hip pitch: z to the right
                  mul(rx(PI2), rz(0.35)),                   # knee: z to the right, turned 0.35 rad
                  mul(rz(math.pi), rx(-PI2)),               # ankle pitch: z to the left, x back
                  mul(ry(-PI2), rz(PI2))]                   # ankle roll: z back, x down
        points = [yaw_at, hip_at, hip_at, knee_at, ankle_at, ankle_at]
        axes = [(0, 0, 1), (1, 0, 0), (0, 1, 0), (0, 1, 0), (0, 1, 0), (1, 0, 0)]
        roll = (-0.45, 1.0) if sy > 0 else (-1.0, 0.45)      # outward wider
        yaw = (-0.9, 1.2) if sy > 0 else (-1.2, 0.9)
        ankle_roll = (-0.6, 0.8) if sy > 0 else (-0.8, 0.6)
        limits = [yaw, roll, (-2.0, 0.8), (-0.05, 2.5), (-1.1, 0.9), ankle_roll]
        if hip_pitch_first:
            axes[1], axes[2], limits[1], limits[2] = axes[2], axes[1], limits[2], limits[1]
        servos = [SMALL, HIP, HIP, KNEE, ANKLE, ANKLE]
        bodies = [
            box(0.12, (0.04, 0.04, 0.03), (0, 0, -0.015), "dark", collides=False),
            dict(mass=0.40, com=(0, 0, 0), inertia=(0.4 * 0.03 ** 2 / 2,) + (0.4 * (3 * 0.03 ** 2 + 0.07 ** 2) / 12,) * 2,
                 shapes=[(("cylinder", 0.03, 0.07), (0, 0, 0), ry(PI2), "dark", True)]),     # along x
            box(0.55, (0.06, 0.065, 0.15), (KNEE_X / 2, 0, -THIGH / 2), "grey"),
            dict(mass=0.45, com=(-KNEE_X / 2, 0, -SHANK / 2), inertia=cyl_inertia(0.45, 0.032, 0.14),
                 shapes=[(("cylinder", 0.032, 0.14), (-KNEE_X / 2, 0, -SHANK / 2), I3, "white", True)]),
            box(0.18, (0.05, 0.05, 0.035), (0, 0, 0), "dark", collides=False),
            box(0.06, (0.03, 0.03, 0.03), (0, 0, -0.015), "dark", collides=False),
        ]
        parent = "body_link"
        for k in range(6):
            u.link(links[k], points[k], frames[k], **bodies[k])
            s = signs[side][k]
            lo, hi = limits[k]
            u.joint("leg_%s_%d_joint" % (side, k + 1), parent, links[k], tuple(s * a for a in axes[k]),
                    (lo, hi) if s > 0 else (-hi, -lo), servos[k])
            parent = links[k]
        # the foot plate: an extra fixed link in an odd frame, the sole frame under the plate's centre
        foot = "%s_foot" % side
        plate_c = (FOOT_X, sy * FOOT_Y, -ANKLE_TO_SOLE + FOOT[2] / 2)
        u.link(foot, ankle_at, mul(rz(0.4), ry(-0.25), rx(0.2)), **box(0.32, FOOT, plate_c, "black"))
        u.joint("%s_foot_joint" % side, links[5], foot)
        u.frame("%s_sole" % side, sole_at)
        u.joint("%s_sole_joint" % side, foot, "%s_sole" % side)
    return u


def main(argv):
    return write_or_check("cad_humanoid.urdf", build(), argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

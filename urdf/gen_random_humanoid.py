#!/usr/bin/env python3
"""Generate a random plausible humanoid from a seed: a robot the package has never seen, to find what it
assumes (`python3 urdf/gen_random_humanoid.py --seed N --out DIR` writes DIR/random_N.urdf and, where
the robot has them, its STL meshes in DIR/meshes_N/; `--describe` prints what was drawn).

Standard library only (the XML and frame helpers of gen_cad_humanoid.py). What a seed draws:
- height 0.4-1.3 m; the leg (hip pitch axis to sole) 0.44-0.52 of it, thigh/shank 0.85-1.2, the ankle
  axis 7-14 % of the leg above the sole, the hip roll 0-12 % of the leg below the hip yaw;
- the feet: length 0.18-0.26 of the height, width 0.45-0.62 of the length, 6 mm to a foot width apart
  under the hips (the hips at most 0.45 leg lengths apart: a wider robot's feet narrower), the plate's centre
  -5 ... +15 % of its length ahead of the ankle and 0 ... 15 % of its width outward; the sole frame
  under the ankle (REP 120) or under the plate's centre; the plate one box, heel and toe boxes, a
  box on four cleat spheres, or an STL mesh beside a thin box;
- mass 7.5 kg x (height / 0.8 m)^2.5 x 0.75-1.3, 45-70 % of it above the hips (a heavy head or heavy
  arms now and then), the root with mass or massless (REP 120 base_link);
- servos: torque 0.25-0.7 x m g L for the hip pitch and knee (the rest 0.6-1.0 of that), speed
  0.55-1.35 x sqrt(g / L) rad/s (weak and slow to strong and fast);
- names in one of five conventions (Wolfgang-like, OP3-like, TALOS-like numbers, DARwIn-like,
  long words), axis signs as they come (all positive, mirrored, mixed), link frames unturned or turned
  as a CAD exporter turns them, an IMU frame mounted turned (or none), leg collision shapes as boxes,
  cylinders or STL meshes (absolute or relative file names).
The legs keep a joint order the kinematics supports: hip yaw, roll, pitch (now and then pitch before
roll), knee, ankle pitch, roll.
"""
import argparse
import math
import os
import random
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gen_cad_humanoid import I3, CadUrdf, add, mul, rx, ry, rz  # noqa: E402
from gen_urdf import box_inertia, cyl_inertia  # noqa: E402

GRAVITY = 9.81
PI2 = math.pi / 2
NAMES = {   # convention -> (joint name of (side, index 0..5), link name of (side, index))
    "wolfgang": (lambda s, k: s[0].upper() + ["HipYaw", "HipRoll", "HipPitch", "Knee", "AnklePitch", "AnkleRoll"][k],
                 lambda s, k: "%s_%s" % (s[0], ["hip_1", "hip_2", "upper_leg", "lower_leg", "ankle", "foot"][k])),
    "op3": (lambda s, k: "%s_%s" % (s[0], ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ank_pitch", "ank_roll"][k]),
            lambda s, k: "%s_%s_link" % (s[0], ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ank_pitch", "ank_roll"][k])),
    "talos": (lambda s, k: "leg_%s_%d_joint" % (s, k + 1), lambda s, k: "leg_%s_%d_link" % (s, k + 1)),
    "darwin": (lambda s, k: "j_%s_%s" % (["pelvis", "thigh1", "thigh2", "tibia", "ankle1", "ankle2"][k], s[0]),
               lambda s, k: "MP_%s_%s" % (["PELVIS", "THIGH1", "THIGH2", "TIBIA", "ANKLE1", "ANKLE2"][k], s[0].upper())),
    "words": (lambda s, k: "%s_%s_joint" % (s, ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"][k]),
              lambda s, k: "%s_%s" % (s, ["hip_yaw_link", "hip_roll_link", "thigh", "shin", "ankle_link", "foot"][k])),
}
QUARTER_TURNS = [I3, rz(PI2), rz(-PI2), rx(PI2), rx(-PI2), ry(PI2), ry(-PI2), rz(math.pi), rx(math.pi)]


def write_box_stl(path, size):
    """A binary STL of a box centred on its origin."""
    hx, hy, hz = (s / 2 for s in size)
    v = [(sx * hx, sy * hy, sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    with open(path, "wb") as fh:
        fh.write(b"box".ljust(80, b" ") + struct.pack("<I", len(faces)))
        for a, b, c in faces:
            fh.write(struct.pack("<3f", 0, 0, 0))
            for i in (a, b, c):
                fh.write(struct.pack("<3f", *v[i]))
            fh.write(b"\0\0")


class Draw:
    """Everything one seed draws (the numbers a run's report names)."""

    def __init__(self, seed):
        r = random.Random(seed)
        self.seed = seed
        u = r.uniform
        self.height = u(0.4, 1.3)
        H = self.height
        self.leg = H * u(0.44, 0.52)
        self.ankle = self.leg * u(0.07, 0.14)
        ratio = u(0.85, 1.2)
        self.thigh = (self.leg - self.ankle) * ratio / (1 + ratio)
        self.shank = self.leg - self.ankle - self.thigh
        self.hip_roll_z = self.leg * u(0.0, 0.12)
        self.hip_z = H * u(0.0, 0.06)
        self.foot_length = H * u(0.18, 0.26)
        self.foot_width = self.foot_length * u(0.45, 0.62)
        gap = u(0.006, self.foot_width)          # between the feet under the hips: nearly touching to wide
        scale = min(1.0, 0.45 * self.leg / (self.foot_width + gap))   # hips at most 0.45 leg lengths apart
        self.foot_width *= scale
        self.hip_y = (self.foot_width + max(0.006, gap * scale)) / 2
        self.foot_x = self.foot_length * u(-0.05, 0.15)
        self.foot_y = self.foot_width * u(0.0, 0.15)
        self.sole_at = r.choice(["ankle", "plate"])
        self.foot_kind = r.choice(["box", "heel_toe", "cleats", "mesh"])
        self.mass = 7.5 * (H / 0.8) ** 2.5 * u(0.75, 1.3)
        self.upper_share = u(0.45, 0.7)
        self.heavy = r.choice(["", "", "head", "arms"])
        self.root_mass = r.random() < 0.5
        k, w = u(0.25, 0.7), u(0.55, 1.35) * math.sqrt(GRAVITY / self.leg)
        big = k * self.mass * GRAVITY * self.leg
        self.servo_big = (big, w)
        self.servo_small = (big * u(0.6, 1.0), w * u(0.9, 1.2))
        self.names = r.choice(sorted(NAMES))
        self.signs = r.choice(["plain", "mirrored", "mixed"])
        self.sign_draw = [[r.choice((1, -1)) for _k in range(6)] for _s in range(2)]
        self.turned = r.random() < 0.5
        self.turns = [[r.choice(QUARTER_TURNS) for _k in range(7)] for _s in range(2)]
        self.imu = r.choice(["none", "plain", "turned"])
        self.imu_turn = r.choice(QUARTER_TURNS[1:])
        self.shapes = r.choice(["box", "cylinder", "mesh"])
        self.mesh_paths = r.choice(["absolute", "relative"])
        self.hip_pitch_first = r.random() < 0.15
        self.limits = dict(yaw=u(0.8, 1.2), roll_in=u(0.35, 0.6), roll_out=u(0.7, 1.0), pitch_fwd=u(1.7, 2.2),
                           pitch_back=u(0.6, 1.0), knee=u(2.1, 2.6), ankle_up=u(0.8, 1.1), ankle_down=u(0.9, 1.3),
                           ankle_roll=u(0.55, 0.9))

    def describe(self):
        return ("seed %d: %.2f m, %.1f kg (%.0f %% above the hips%s), leg %.3f m (thigh %.3f, shank %.3f, ankle "
                "%.3f), feet %.3f x %.3f m, hips %.3f m apart, plate %+.3f / %+.3f m off the ankle, sole frame at "
                "the %s, foot %s, servos %.1f N m %.1f rad/s, names %s, signs %s%s, IMU %s, leg shapes %s%s"
                % (self.seed, self.height, self.mass, 100 * self.upper_share,
                   ", heavy " + self.heavy if self.heavy else "", self.leg, self.thigh, self.shank, self.ankle,
                   self.foot_length, self.foot_width, 2 * self.hip_y, self.foot_x, self.foot_y, self.sole_at,
                   self.foot_kind, self.servo_big[0], self.servo_big[1], self.names, self.signs,
                   ", frames turned" if self.turned else "", self.imu, self.shapes,
                   ", hip pitch before roll" if self.hip_pitch_first else ""))


def box(mass, size, centre, material, collides=True):
    return dict(mass=mass, com=centre, inertia=box_inertia(mass, size),
                shapes=[(("box", size), centre, I3, material, collides)])


def build(seed, mesh_dir=None):
    """(CadUrdf, Draw) of the seed's robot; mesh_dir: where its STL files go (None: no files written, the
    names still in the URDF)."""
    d = Draw(seed)
    u = CadUrdf("random_humanoid_%d" % seed)
    mesh_count = [0]

    def mesh(size, centre, material, collides=True):
        """A box-shaped STL collision mesh (and its box as the visual)."""
        mesh_count[0] += 1
        name = "part_%d.stl" % mesh_count[0]
        if mesh_dir is not None:
            os.makedirs(mesh_dir, exist_ok=True)
            write_box_stl(os.path.join(mesh_dir, name), size)
        ref = os.path.join(os.path.abspath(mesh_dir or "."), name) if d.mesh_paths == "absolute" \
            else "meshes_%d/%s" % (seed, name)
        return (("mesh", ref), centre, I3, material, collides)

    H, M = d.height, d.mass
    hip_drop = d.hip_z + d.hip_roll_z
    base_h = d.leg + hip_drop                 # base_link above the soles, legs straight
    upper = M * d.upper_share
    head_m = upper * (0.25 if d.heavy == "head" else 0.08)
    arm_m = upper * (0.15 if d.heavy == "arms" else 0.06)    # each arm
    trunk_m = upper - head_m - 2 * arm_m
    trunk_h = max(0.1, (H - base_h) * 0.72)
    trunk = (0.6 * d.foot_length, max(2 * d.hip_y + 0.04, 0.9 * d.foot_width * 2), trunk_h)
    thick = min(0.3 * d.thigh, 2 * d.hip_y - 0.02, 0.8 * d.foot_width)     # the leg links' thickness
    # the trunk's box ends 2 cm above the thighs' swing (the reach of the thigh box's top corners about the
    # hip pitch axis): a box round the hip axes would stop the thigh (a real pelvis is shaped round them)
    swing = math.hypot(0.15 * d.thigh, thick / 2)
    trunk_c = (0, 0, trunk_h / 2 - hip_drop + swing + 0.02)
    root = {"wolfgang": "base_link", "op3": "body_link", "talos": "base_link", "darwin": "MP_BODY",
            "words": "pelvis"}[d.names]
    if d.root_mass:
        u.link(root, (0, 0, 0), I3, **box(trunk_m, trunk, trunk_c, "white"))
    else:
        u.link(root, (0, 0, 0), I3)
        u.link("torso", (0, 0, 0), I3, **box(trunk_m, trunk, trunk_c, "white"))
        u.joint("torso_joint", root, "torso")
    body = root if d.root_mass else "torso"
    if d.imu != "none":
        u.frame("imu_link", (-0.02, 0, 0.3 * trunk_h), d.imu_turn if d.imu == "turned" else I3)
        u.joint("imu_joint", body, "imu_link")
    top = trunk_c[2] + trunk_h / 2
    hs = (H - base_h - top) * 0.8
    u.link("neck", (0, 0, top), I3, **box(0.1 * head_m, (0.04, 0.04, 0.04), (0, 0, 0.02), "dark"))
    u.joint("head_pan", body, "neck", (0, 0, 1), (-1.5, 1.5), d.servo_small)
    u.link("head", (0, 0, top + 0.04), I3, **box(0.9 * head_m, (hs, hs, hs), (0, 0, hs / 2), "grey"))
    u.joint("head_tilt", "neck", "head", (0, 1, 0), (-1.0, 1.0), d.servo_small)
    arm_len = 0.42 * (H - d.leg)
    for side, sy in (("left", 1), ("right", -1)):
        sh = (0, sy * (trunk[1] / 2 + 0.03), top - 0.03)
        a1, a2 = side + "_upper_arm", side + "_lower_arm"
        u.link(a1, sh, I3, **box(arm_m / 2, (0.04, 0.04, arm_len / 2), (0, 0, -arm_len / 4), "grey"))
        u.joint(side + "_shoulder_pitch", body, a1, (0, 1, 0), (-3.1, 3.1), d.servo_small)
        u.link(a2, add(sh, (0, 0, -arm_len / 2)), I3, **box(arm_m / 2, (0.035, 0.035, arm_len / 2),
                                                            (0, 0, -arm_len / 4), "white"))
        u.joint(side + "_elbow", a1, a2, (0, 1, 0), (-2.4, 0.4), d.servo_small)

    jname, lname = NAMES[d.names]
    leg_m = M * (1 - d.upper_share) / 2
    L = d.limits
    for si, (side, sy) in enumerate((("left", 1), ("right", -1))):
        yaw_at = (0, sy * d.hip_y, -d.hip_z)
        hip_at = add(yaw_at, (0, 0, -d.hip_roll_z))
        knee_at = add(hip_at, (0, 0, -d.thigh))
        ankle_at = add(knee_at, (0, 0, -d.shank))
        plate_c = (d.foot_x, sy * d.foot_y, -d.ankle)   # the plate's bottom centre against the ankle
        sole_at = add(ankle_at, (0, 0, -d.ankle) if d.sole_at == "ankle" else plate_c)
        points = [yaw_at, hip_at, hip_at, knee_at, ankle_at, ankle_at]
        axes = [(0, 0, 1), (1, 0, 0), (0, 1, 0), (0, 1, 0), (0, 1, 0), (1, 0, 0)]
        roll = (-L["roll_in"], L["roll_out"]) if sy > 0 else (-L["roll_out"], L["roll_in"])
        ankle_roll = (-L["ankle_roll"], L["ankle_roll"])
        limits = [(-L["yaw"], L["yaw"]), roll, (-L["pitch_fwd"], L["pitch_back"]), (0.0, L["knee"]),
                  (-L["ankle_down"], L["ankle_up"]), ankle_roll]
        if d.hip_pitch_first:
            axes[1], axes[2], limits[1], limits[2] = axes[2], axes[1], limits[2], limits[1]
        signs = {"plain": [1] * 6, "mirrored": [sy, 1, sy, 1, 1, sy] if sy < 0 else [1] * 6,
                 "mixed": d.sign_draw[si]}[d.signs]
        small, big = d.servo_small, d.servo_big
        servos = [small, small, big, big, small, small]
        order = [0, 2, 1, 3, 4, 5] if d.hip_pitch_first else list(range(6))   # names and servos follow the axes
        if d.hip_pitch_first:
            servos[1], servos[2] = servos[2], servos[1]
        tube = (lambda m, length, c, mat: dict(mass=m, com=c, inertia=cyl_inertia(m, thick / 2, length),
                                               shapes=[(("cylinder", thick / 2, length), c, I3, mat, True)]))

        def segment(m, length, c, mat):
            if d.shapes == "cylinder":
                return tube(m, length, c, mat)
            if d.shapes == "mesh":
                b = box(m, (thick, thick, length), c, mat, collides=False)
                b["shapes"].append(mesh((thick, thick, length), c, mat))
                return b
            return box(m, (thick, thick, length), c, mat)
        bodies = [box(0.05 * leg_m, (0.04, 0.04, 0.03), (0, 0, -0.015), "dark", collides=False),
                  box(0.12 * leg_m, (0.05, 0.05, 0.05), (0, 0, 0), "dark", collides=False),
                  segment(0.3 * leg_m, 0.7 * d.thigh, (0, 0, -d.thigh / 2), "grey"),
                  segment(0.28 * leg_m, 0.7 * d.shank, (0, 0, -d.shank / 2), "white"),
                  box(0.08 * leg_m, (0.04, 0.04, 0.03), (0, 0, 0), "dark", collides=False),
                  box(0.02 * leg_m, (0.03, 0.03, 0.03), (0, 0, -0.01), "dark", collides=False)]
        turns = d.turns[si] if d.turned else [I3] * 7
        parent = body
        links = [lname(side, order[k]) for k in range(6)]
        for k in range(6):
            u.link(links[k], points[k], turns[k], **bodies[k])
            s = signs[k]
            lo, hi = limits[k]
            u.joint(jname(side, order[k]), parent, links[k], tuple(s * a for a in axes[k]),
                    (lo, hi) if s > 0 else (-hi, -lo), servos[k])
            parent = links[k]
        # the foot plate, a fixed link below the ankle roll, and the sole frame
        foot = side + "_foot_plate"
        fl, fw = d.foot_length, d.foot_width
        thick_plate = 0.1 * d.ankle
        fm = 0.15 * leg_m
        c = add(plate_c, (0, 0, thick_plate / 2))
        if d.foot_kind == "box":
            u.link(foot, ankle_at, turns[6], **box(fm, (fl, fw, thick_plate), c, "black"))
        elif d.foot_kind == "heel_toe":
            heel, toe = (0.4 * fl, fw, thick_plate), (0.55 * fl, fw, thick_plate)
            shapes = [(("box", heel), add(c, (-0.3 * fl, 0, 0)), I3, "black", True),
                      (("box", toe), add(c, (0.225 * fl, 0, 0)), I3, "black", True)]
            u.link(foot, ankle_at, turns[6], fm, c, box_inertia(fm, (fl, fw, thick_plate)), shapes=shapes)
        elif d.foot_kind == "cleats":
            r = 0.004 + 0.01 * H / 1.3
            shapes = [(("box", (fl, fw, thick_plate)), add(c, (0, 0, 2 * r)), I3, "black", True)]
            shapes += [(("sphere", r), add(plate_c, (gx * 0.45 * fl, gy * 0.42 * fw, r)), I3, "red", True)
                       for gx in (1, -1) for gy in (1, -1)]
            u.link(foot, ankle_at, turns[6], fm, c, box_inertia(fm, (fl, fw, thick_plate)), shapes=shapes)
        else:   # a mesh plate on a thin box (what an exporter gives a foot with a mesh and a sole pad)
            b = box(fm, (fl, fw, thick_plate / 3), add(plate_c, (0, 0, thick_plate / 6)), "black")
            b["shapes"].append(mesh((fl, fw, 0.6 * thick_plate), add(c, (0, 0, 0.2 * thick_plate)), "black"))
            u.link(foot, ankle_at, turns[6], **b)
        u.joint(side + "_foot_joint", links[5], foot)
        sole = {"wolfgang": "%s_sole", "op3": "%s_sole_link", "talos": "%s_sole_link", "darwin": "%s_sole",
                "words": "%s_foot_sole"}[d.names] % side[0 if d.names in ("wolfgang", "darwin") else slice(None)]
        u.frame(sole, sole_at)
        u.joint(sole + "_joint", foot, sole)
    return u, d


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--out", default=".", help="directory for random_SEED.urdf and its meshes")
    ap.add_argument("--describe", action="store_true", help="print what the seed drew")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    u, d = build(a.seed, os.path.join(a.out, "meshes_%d" % a.seed))
    path = os.path.join(a.out, "random_%d.urdf" % a.seed)
    with open(path, "w") as fh:
        fh.write(u.xml("gen_random_humanoid.py, seed %d" % a.seed, d.describe()))
    print(d.describe() if a.describe else path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

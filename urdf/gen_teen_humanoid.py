#!/usr/bin/env python3
"""Generate teen_humanoid.urdf: a third humanoid, teen-size (1.17 m tall standing, 17.9 kg, 20 DoF),
far from kid_humanoid.urdf in size, mass, servos and names.

Standard library only (it shares the XML writer of gen_urdf.py). Run `python3 urdf/gen_teen_humanoid.py`
to rewrite urdf/teen_humanoid.urdf (the committed output); `--check` exits non-zero when the committed
file differs from what this script generates. Its YAML comes from `rosrun dynamic_kick make_robot_yaml
urdf/teen_humanoid.urdf` plus the few tuned lines listed at the top of urdf/teen_humanoid.yaml.

How it differs from the kid humanoid (what the package must not assume):
- size: legs 0.50 m hip to ankle (the kid's 0.34), long feet 0.27 x 0.14 m (the kid's 0.18 x 0.106),
  hips 0.16 m apart, the head's top 1.17 m above the soles standing; 17.9 kg (the kid's 7.5);
- names: the root link is `pelvis` (it carries mass: the hip servos' housing), the trunk's mass is a link
  `chest` above it (the heaviest link); joints `left_hip_yaw` ... `left_ankle_roll`, links
  `left_thigh`, `left_shin`, `left_foot`, the sole frame `left_sole_plate`, the IMU `chest_imu`;
- the pressure sensors are frames in the foot's four corners (`left_fsr_fl` ...), not collision
  spheres: the foot's collision is one box that touches the ground;
- every leg link has a collision box (the hip yaw and ankle links too), so the legs' self-collision
  check sees all of them;
- slower, stronger servos (H54-like, 44 N m at 3.4 rad/s; the hip pitch and knee two of them in
  parallel, 88 N m at 3.0 rad/s), so the kick's foot speed is bounded by the servos, not the plan;
- joint axes as the kid humanoid's (both legs alike: positive pitch swings the leg backward), with
  the three hip axes meeting in a point and the two ankle axes meeting (closed-form IK seed).
Every link's inertia is the one of a uniform box of its mass and size (gen_urdf.box_inertia), centred
on its centre of mass.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gen_urdf import Urdf, box_inertia, write_or_check  # noqa: E402  (the shared XML writer)

# ---- dimensions (m) ----
HIP_Y = 0.080          # hip yaw axis either side of the centre line
HIP_Z = -0.045         # hip yaw joint below the pelvis frame
HIP_ROLL_Z = -0.060    # hip roll (and pitch) below hip yaw
THIGH = 0.250
SHANK = 0.250
ANKLE_TO_SOLE = 0.065
FOOT_LENGTH = 0.270    # the foot's collision box
FOOT_WIDTH = 0.140
FOOT_THICK = 0.025
FSR_X = 0.115          # pressure sensor frames at (+-FSR_X, +-FSR_Y) on the sole plane
FSR_Y = 0.058
CHEST_Z = 0.06         # chest frame above the pelvis
SHOULDER_Y = 0.17
SHOULDER_Z = 0.26      # above the chest frame
# ---- servos: (effort N*m, velocity rad/s) ----
H54 = (44.0, 3.4)      # H54-like: 44 N m stall, 32 rpm
H54_PAIR = (88.0, 3.0)  # two in parallel (hip pitch, knee): double torque, a little slower under load
H42 = (20.0, 4.4)      # arms and head


def build():
    u = Urdf("teen_humanoid", description="Teen-size humanoid (1.17 m, H54-like servos)",
             generator="gen_teen_humanoid.py")
    # ---- trunk: the pelvis (root, with mass) and the chest above it ----
    pelvis = (0.14, 0.26, 0.08)
    u.link("pelvis", 1.6, (0, 0, -0.01), box_inertia(1.6, pelvis),
           visuals=[(("box", pelvis), (0, 0, -0.01), "dark")], collisions=[(("box", pelvis), (0, 0, -0.01))])
    u.joint("pelvis_to_chest", "pelvis", "chest", (0, 0, CHEST_Z))
    chest = (0.18, 0.30, 0.26)
    chest_c = (-0.01, 0, 0.13)
    u.link("chest", 4.6, chest_c, box_inertia(4.6, chest),
           visuals=[(("box", chest), chest_c, "white"),
                    (("box", (0.07, 0.20, 0.16)), (-0.13, 0, 0.14), "dark")],     # computer and battery
           collisions=[(("box", chest), chest_c)])
    u.joint("chest_imu_joint", "chest", "chest_imu", (0, 0, 0.05))
    u.frame_link("chest_imu")

    # ---- head ----
    u.joint("neck_yaw", "chest", "neck", (0, 0, 0.27), (0, 0, 1), (-2.0, 2.0), H42)
    u.box_link("neck", 0.25, (0.05, 0.05, 0.06), (0, 0, 0.03), "dark")
    u.joint("neck_pitch", "neck", "head", (0, 0, 0.06), (0, 1, 0), (-0.6, 1.2), H42)
    head = (0.14, 0.16, 0.15)
    u.box_link("head", 0.75, head, (0.01, 0, 0.08), "grey",
               extra_visuals=[(("cylinder", 0.025, 0.02), (0.08, 0, 0.09), "black")])   # camera

    # ---- arms ----
    for s, sy in (("left", 1), ("right", -1)):
        u.joint(s + "_shoulder_pitch", "chest", s + "_shoulder", (0, sy * SHOULDER_Y, SHOULDER_Z), (0, 1, 0),
                (-3.14, 3.14), H42)
        u.box_link(s + "_shoulder", 0.25, (0.05, 0.05, 0.05), (0, sy * 0.025, 0), "dark")
        roll = (-0.3, 1.8) if sy > 0 else (-1.8, 0.3)
        u.joint(s + "_shoulder_roll", s + "_shoulder", s + "_upper_arm", (0, sy * 0.05, 0), (1, 0, 0), roll, H42)
        u.box_link(s + "_upper_arm", 0.6, (0.06, 0.06, 0.22), (0, 0, -0.11), "white")
        u.joint(s + "_elbow", s + "_upper_arm", s + "_forearm", (0, 0, -0.22), (0, 1, 0), (-2.5, 0.3), H42)
        u.box_link(s + "_forearm", 0.4, (0.05, 0.05, 0.22), (0, 0, -0.11), "grey")

    # ---- legs (both alike: yaw z, roll x, pitch y, knee y, ankle pitch y, ankle roll x) ----
    for s, sy in (("left", 1), ("right", -1)):
        roll = (-0.5, 0.8) if sy > 0 else (-0.8, 0.5)   # outward (abduction) wider
        u.joint(s + "_hip_yaw", "pelvis", s + "_hip_yaw_link", (0, sy * HIP_Y, HIP_Z), (0, 0, 1), (-0.9, 0.9), H54)
        u.box_link(s + "_hip_yaw_link", 0.25, (0.08, 0.06, 0.03), (0, 0, -0.02), "dark")
        u.joint(s + "_hip_roll", s + "_hip_yaw_link", s + "_hip_roll_link", (0, 0, HIP_ROLL_Z), (1, 0, 0), roll, H54)
        u.box_link(s + "_hip_roll_link", 0.55, (0.10, 0.07, 0.06), (0, 0, 0), "dark")
        u.joint(s + "_hip_pitch", s + "_hip_roll_link", s + "_thigh", (0, 0, 0), (0, 1, 0), (-1.8, 0.9), H54_PAIR)
        u.box_link(s + "_thigh", 1.30, (0.08, 0.09, 0.18), (0, 0, -THIGH / 2), "white")
        u.joint(s + "_knee", s + "_thigh", s + "_shin", (0, 0, -THIGH), (0, 1, 0), (0.0, 2.3), H54_PAIR)
        u.box_link(s + "_shin", 1.05, (0.08, 0.09, 0.18), (0, 0, -SHANK / 2), "grey",
                   extra_visuals=[(("cylinder", 0.035, 0.09), (0, 0, 0), "black")])
        u.joint(s + "_ankle_pitch", s + "_shin", s + "_ankle", (0, 0, -SHANK), (0, 1, 0), (-1.1, 1.0), H54)
        u.box_link(s + "_ankle", 0.30, (0.07, 0.07, 0.04), (0, 0, 0), "dark")
        u.joint(s + "_ankle_roll", s + "_ankle", s + "_foot", (0, 0, 0), (1, 0, 0), (-0.7, 0.7), H54)
        # the foot: one box whose bottom is the sole plane (it touches the ground); sensors are frames
        plate = (FOOT_LENGTH, FOOT_WIDTH, FOOT_THICK)
        plate_c = (0, 0, -ANKLE_TO_SOLE + FOOT_THICK / 2)
        u.link(s + "_foot", 0.65, plate_c, box_inertia(0.65, plate),
               visuals=[(("box", plate), plate_c, "black"),
                        (("box", (0.07, 0.07, 0.03)), (0, 0, plate_c[2] + 0.028), "dark")],
               collisions=[(("box", plate), plate_c)])
        u.joint(s + "_sole_plate_joint", s + "_foot", s + "_sole_plate", (0, 0, -ANKLE_TO_SOLE))
        u.frame_link(s + "_sole_plate")
        for tag, cx, cy in (("fl", FSR_X, FSR_Y), ("fr", FSR_X, -FSR_Y), ("bl", -FSR_X, FSR_Y),
                            ("br", -FSR_X, -FSR_Y)):
            u.joint("%s_fsr_%s_joint" % (s, tag), s + "_sole_plate", "%s_fsr_%s" % (s, tag), (cx, cy, 0))
            u.frame_link("%s_fsr_%s" % (s, tag))
    return u


def main(argv):
    return write_or_check("teen_humanoid.urdf", build(), argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

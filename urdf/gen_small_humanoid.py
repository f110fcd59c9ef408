#!/usr/bin/env python3
"""Generate small_humanoid.urdf: a second humanoid, modelled on ROBOTIS OP3 (about 0.5 m, 3.5 kg, 20 DoF),
different from kid_humanoid.urdf in names, proportions and conventions.

Standard library only (it shares the XML writer of gen_urdf.py). Run `python3 urdf/gen_small_humanoid.py`
to rewrite urdf/small_humanoid.urdf (the committed output); `--check` exits non-zero when the committed
file differs from what this script generates. Its YAML comes from `rosrun dynamic_kick make_robot_yaml
urdf/small_humanoid.urdf > urdf/small_humanoid.yaml`.

How it differs from the kid humanoid (what the package must not assume):
- names: OP3's joints (l_hip_yaw ... l_ank_roll, head_pan, l_sho_pitch, l_el), links named after their
  joint (l_hip_yaw_link ...), the foot is l_ank_roll_link, the sole frame l_foot_contact, no toe frame,
  the IMU frame body_imu;
- base_link carries the trunk's mass (the torso is the root: kdl_parser warns that KDL ignores a root's
  inertia; the IK library adds it back);
- the feet are a plain collision box with no cleat shapes (the pressure sensors are not in the URDF);
- mirrored joint axes as on OP3 (e.g. the left hip pitch turns about -y, the right about +y), so
  joint angles of the two legs have opposite signs for the same motion;
- one servo type everywhere (XM430-W350: 4.1 N m, 4.8 rad/s), slower than the kid's;
- 6-DoF legs whose three hip axes meet in a point and whose two ankle axes meet (closed-form IK).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gen_urdf import Urdf, box_inertia, write_or_check  # noqa: E402  (the shared XML writer)

# ---- dimensions (m) ----
HIP_Y = 0.037          # hip yaw axis either side of the centre line
HIP_Z = -0.030         # hip yaw joint below base_link
HIP_ROLL_Z = -0.028    # hip roll (and pitch) below hip yaw
THIGH = 0.110
SHANK = 0.110
ANKLE_TO_SOLE = 0.0305
FOOT_LENGTH = 0.120    # the foot's collision box
FOOT_WIDTH = 0.066
FOOT_THICK = 0.008
SHOULDER_Y = 0.082
SHOULDER_Z = 0.125
# ---- servos: (effort N*m, velocity rad/s) ----
XM430 = (4.1, 4.8)     # XM430-W350 at 12 V: 4.1 N m stall, 46 rpm


def build():
    u = Urdf("small_humanoid", description="Small humanoid modelled on ROBOTIS OP3",
             generator="gen_small_humanoid.py")
    # ---- trunk: base_link itself carries the torso's mass ----
    torso = (0.10, 0.14, 0.13)
    torso_c = (-0.005, 0, 0.07)
    u.link("base_link", 1.30, torso_c, box_inertia(1.30, torso),
           visuals=[(("box", torso), torso_c, "white"),
                    (("box", (0.04, 0.10, 0.08)), (-0.07, 0, 0.08), "dark")],     # battery pack
           collisions=[(("box", torso), torso_c)])
    u.joint("body_imu_joint", "base_link", "body_imu", (0, 0, 0.05))
    u.frame_link("body_imu")

    # ---- head ----
    u.joint("head_pan", "base_link", "head_pan_link", (0, 0, 0.135), (0, 0, 1), (-2.0, 2.0), XM430)
    u.box_link("head_pan_link", 0.03, (0.03, 0.03, 0.03), (0, 0, 0.015), "dark")
    u.joint("head_tilt", "head_pan_link", "head_tilt_link", (0, 0, 0.03), (0, -1, 0), (-1.0, 1.2), XM430)
    u.box_link("head_tilt_link", 0.30, (0.08, 0.10, 0.08), (0.005, 0, 0.045), "grey",
               extra_visuals=[(("cylinder", 0.015, 0.015), (0.05, 0, 0.05), "black")])   # camera

    # ---- arms ----
    for s, sy in (("l", 1), ("r", -1)):
        u.joint(s + "_sho_pitch", "base_link", s + "_sho_pitch_link", (0, sy * SHOULDER_Y, SHOULDER_Z),
                (0, sy, 0), (-3.14, 3.14), XM430)
        u.box_link(s + "_sho_pitch_link", 0.02, (0.03, 0.03, 0.03), (0, sy * 0.015, 0), "dark")
        u.joint(s + "_sho_roll", s + "_sho_pitch_link", s + "_sho_roll_link", (0, sy * 0.03, 0), (-1, 0, 0),
                (-1.6, 1.6), XM430)
        u.box_link(s + "_sho_roll_link", 0.17, (0.035, 0.035, 0.09), (0, 0, -0.045), "white")
        u.joint(s + "_el", s + "_sho_roll_link", s + "_el_link", (0, 0, -0.09), (0, sy, 0),
                (-2.5, 2.5), XM430)
        u.box_link(s + "_el_link", 0.07, (0.03, 0.03, 0.10), (0, 0, -0.05), "grey")

    # ---- legs (OP3's mirrored axes: sy = +1 left, -1 right) ----
    for s, sy in (("l", 1), ("r", -1)):
        # roll about -x: a positive angle moves the foot to -y (inward on the left, outward on the right)
        roll = (-0.9, 0.5) if sy > 0 else (-0.5, 0.9)
        # pitch about -y on the left, +y on the right: a positive angle swings the left leg forward
        pitch = (-1.0, 1.8) if sy > 0 else (-1.8, 1.0)
        knee = (-2.4, 0.0) if sy > 0 else (0.0, 2.4)
        ankle = (-1.2, 1.0) if sy > 0 else (-1.0, 1.2)
        u.joint(s + "_hip_yaw", "base_link", s + "_hip_yaw_link", (0, sy * HIP_Y, HIP_Z), (0, 0, -1),
                (-1.0, 1.0), XM430)
        u.box_link(s + "_hip_yaw_link", 0.03, (0.03, 0.03, 0.02), (0, 0, -0.01), "dark", collision=False)
        u.joint(s + "_hip_roll", s + "_hip_yaw_link", s + "_hip_roll_link", (0, 0, HIP_ROLL_Z), (-1, 0, 0),
                roll, XM430)
        u.box_link(s + "_hip_roll_link", 0.18, (0.05, 0.045, 0.04), (0, 0, 0), "dark")
        u.joint(s + "_hip_pitch", s + "_hip_roll_link", s + "_hip_pitch_link", (0, 0, 0), (0, -sy, 0),
                pitch, XM430)
        u.box_link(s + "_hip_pitch_link", 0.12, (0.04, 0.045, 0.07), (0, 0, -THIGH / 2), "white")
        u.joint(s + "_knee", s + "_hip_pitch_link", s + "_knee_link", (0, 0, -THIGH), (0, -sy, 0), knee, XM430)
        u.box_link(s + "_knee_link", 0.07, (0.04, 0.045, 0.07), (0, 0, -SHANK / 2), "grey")
        u.joint(s + "_ank_pitch", s + "_knee_link", s + "_ank_pitch_link", (0, 0, -SHANK), (0, sy, 0), ankle,
                XM430)
        u.box_link(s + "_ank_pitch_link", 0.17, (0.045, 0.045, 0.03), (0, 0, 0), "dark")
        u.joint(s + "_ank_roll", s + "_ank_pitch_link", s + "_ank_roll_link", (0, 0, 0), (1, 0, 0), (-0.8, 0.8),
                XM430)
        # the foot: one plain box whose bottom is the sole plane; no cleats, no toe frame
        plate = (FOOT_LENGTH, FOOT_WIDTH, FOOT_THICK)
        plate_c = (0, 0, -ANKLE_TO_SOLE + FOOT_THICK / 2)
        u.link(s + "_ank_roll_link", 0.08, plate_c, box_inertia(0.08, plate),
               visuals=[(("box", plate), plate_c, "black")], collisions=[(("box", plate), plate_c)])
        u.joint(s + "_foot_contact_joint", s + "_ank_roll_link", s + "_foot_contact", (0, 0, -ANKLE_TO_SOLE))
        u.frame_link(s + "_foot_contact")
    return u


def main(argv):
    return write_or_check("small_humanoid.urdf", build(), argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""The robot YAML's text, every value commented with where it came from: the frames, the legs, the sole,
the standing pose and the kick defaults, put together from the URDF's facts, the IK's poses and the
kick defaults table."""
import math
import os
from typing import Dict, List, Optional

from ..robot_config import SIDES
from .facts import RobotFacts, robot_facts
from .kick_defaults import MAX_TRUNK_LEAN, Entry, kick_entries, known_kick_keys
from .ball_speed import DEMO_FRACTION, MIN_BALL_FRACTION, top_ball_speed
from .kick_speed import LOWEST_FRACTION, top_straight_speed
from .stance import (STANDING_CROUCH, KickPoseUnreachable, hip_stance, kick_height, kick_trunk_height,
                     servo_foot_speed, standing_pose, plate_centre, soles_off_the_boxes, standing_stance,
                     standing_trunk_height)
from ..urdf_text import read_urdf
from .standing_torque import standing_verdict
from .urdf_tree import RobotYamlError, UrdfTree
from .values import num as _num, text as _text

REASON_CHARS = 400         # of the planner's reason in a NOTE
DEFAULT_BALL_RADIUS = 0.07  # m: RoboCup KidSize ball (size 1 FIFA ball's radius is about 0.07 m too)


def make_robot_yaml(urdf_xml: str, urdf_name: str = "", base_link: Optional[str] = None,
                    left_sole: Optional[str] = None, right_sole: Optional[str] = None,
                    ball_radius: float = DEFAULT_BALL_RADIUS, max_trunk_lean: float = MAX_TRUNK_LEAN,
                    urdf_path: Optional[str] = None) -> str:
    """The robot YAML's text, every value commented with where it came from (max_trunk_lean: the trunk's
    lean over the support foot, trunk_lean.py; 0 keeps it upright). Where no straight kick plans
    with the stance of the rule (hip distance + half the sole width) and the feet under the hips make a
    narrower one, the YAML has that stance (a NOTE says why): a wide-hipped robot's flying leg, a
    stance out, moves the centre of mass so far that the support leg runs out of hip and ankle roll.
    urdf_path: the URDF's file (its meshes beside it): max_kick_speed is then also checked in the
    simulation, where the ball must leave at the speed asked (ball_speed.py); without it, the planner's."""
    f = robot_facts(urdf_xml, base_link, left_sole, right_sole)
    names = {"left": left_sole, "right": right_sole}
    wide, narrow = standing_stance(f), hip_stance(f)
    try:
        text, kickable = _yaml_at_stance(f, urdf_xml, urdf_name, names, ball_radius, wide, (), max_trunk_lean,
                                          urdf_path)
        why = "no straight kick plans"
    except KickPoseUnreachable as e:   # a wide-hipped robot's flying leg, a stance out, runs out of hip roll
        if narrow > wide - 1e-3:
            raise
        text, kickable, why = None, False, "the flying leg cannot hold its sole level beside the support foot (%s)" % e
    if kickable or narrow > wide - 1e-3:
        return text
    narrowed, narrow_kickable = _yaml_at_stance(f, urdf_xml, urdf_name, names, ball_radius, narrow, [
        "the stance is the hip distance (the feet under the hips): with the rule's %.4f m (hip distance + half "
        "the sole width) %s" % (wide, why)], max_trunk_lean, urdf_path)
    return narrowed if narrow_kickable or text is None else text


def _yaml_at_stance(f: RobotFacts, urdf_xml: str, urdf_name: str, names, ball_radius: float, stance: float,
                    notes: List[str] = (), max_trunk_lean: float = MAX_TRUNK_LEAN,
                    urdf_path: Optional[str] = None):
    """(the YAML's text with this standing stance, whether a straight kick plans with it)."""
    trunk_height = standing_trunk_height(f)
    joints, com, ik_mass = standing_pose(f, urdf_xml, stance, trunk_height)
    error, note = standing_verdict(UrdfTree(urdf_xml), f, joints)
    if error:
        raise RobotYamlError(error)
    notes = list(notes) + ([note] if note else [])
    v_servo, servo_joint, ahead = servo_foot_speed(f, urdf_xml, stance, kick_trunk_height(f),
                                                   kick_height(f, ball_radius))

    def text(top_speed=None, more_notes=()):
        out = (_header(f, urdf_name, ik_mass, list(notes) + list(more_notes)) + _frames(f, UrdfTree(urdf_xml).root)
               + [""] + _legs(f, names) + [""] + _sole(f) + [""]
               + _standing(f, stance, trunk_height, joints, com) + [""]
               + _kick(kick_entries(f, stance, ball_radius, v_servo, servo_joint, ahead, top_speed, max_trunk_lean)))
        return "\n".join(out) + "\n"
    rule = _num(1.25 * v_servo, 2)
    speed, refusal = top_straight_speed(lambda v: text((v, "")), urdf_xml, rule)
    if refusal is not None and speed == rule:   # not even a slow straight kick plans: the robot cannot kick
        return text((rule, "m/s: 1.25 x the servos' foot speed at the kick pose; no straight kick plans at any "
                           "speed with this YAML: see the NOTE"),
                    ["no straight kick in front of a foot plans, not even at %.0f %% of max_kick_speed; "
                     "%s" % (100 * LOWEST_FRACTION, refusal[:REASON_CHARS])]), False
    top, comment, more = rule, None, []
    if refusal is not None:
        top = math.floor(speed * 100) / 100
        comment = ("m/s: the fastest straight kick in front of each foot that plans (1.25 x the servos' foot "
                   "speed at the kick pose, %.2f m/s, does not: see the NOTE)" % rule)
        more.append("max_kick_speed %.2f m/s, not the rule's %.2f, at which a straight kick is refused: %s"
                    % (top, rule, refusal[:REASON_CHARS]))
    if urdf_path is not None:      # the ball's speed in the simulation (ball_speed.py)
        ball_top, why = top_ball_speed(text((top, "")), urdf_path, top)
        if ball_top < top:
            measured = math.floor(ball_top * 100) / 100
            comment = ("m/s: the planner's top %.2f m/s lowered to where kick_demo's four kicks (%.0f %% of it) stay "
                       "up, hit the ball and send it at %.1f of the asked or faster in the simulation, at most to "
                       "half of it (see the NOTE)" % (top, 100 * DEMO_FRACTION, MIN_BALL_FRACTION))
            more.append("max_kick_speed %.2f m/s, not the planner's %.2f: %s" % (measured, top, why))
            top = measured
        elif why:
            more.append(why)
    return text(None if comment is None else (top, comment), more), True


def make_robot_yaml_file(urdf_path: str, **kw) -> str:
    """make_robot_yaml of the URDF file, max_kick_speed checked in the simulation (check_ball_speed=False:
    the planner's alone, as make_robot_yaml of its text)."""
    measured = urdf_path if kw.pop("check_ball_speed", True) else None
    return make_robot_yaml(read_urdf(urdf_path), urdf_name=kw.pop("urdf_name", os.path.basename(urdf_path)),
                           urdf_path=measured, **kw)


def _header(f: RobotFacts, urdf_name: str, ik_mass: float, notes=()) -> List[str]:
    return [
        "# The robot %r of %s: frames, leg joints, sole, standing pose and kick defaults."
        % (f.urdf_name, urdf_name or "its URDF"),
        "# Generated by `rosrun dynamic_kick make_robot_yaml %s`: a starting point to tune from (docs in"
        % (urdf_name or "URDF"),
        "# cfg/DynamicKick.cfg); every value says where it came from.",
        "# Measured: leg length (hip pitch axis to sole, straight) %.4f m, base_link %.4f m above the hip pitch"
        % (f.leg_length, f.hip_drop),
        "# axes, hips %.4f m apart, mass %.3f kg (URDF; the IK library's CoM model: %.3f kg)."
        % (f.hip_distance, f.urdf_mass, ik_mass)] + ["# NOTE: " + note for note in f.notes + list(notes)]


def _frames(f: RobotFacts, urdf_root: str) -> List[str]:
    return [
        "frames:",
        "  base_link: %s%s# %s" % (f.base_link, " " * max(1, 22 - len(f.base_link)),
                                  "the URDF's root" if f.base_link == urdf_root else
                                  "below the URDF's root %s (--base-link, or where the legs branch off)" % urdf_root),
        "  base_footprint: %s%s# published by base_footprint_publisher, not in the URDF" % (
            f.footprint, " " * max(1, 16 - len(f.footprint))),
        "  imu: %s%s# %s" % (f.imu, " " * max(1, 28 - len(f.imu)),
                             f.imu_from),
        "  torso: %s%s# the URDF's heaviest link (%.3f kg): pushes and extra mass in the simulation" % (
            f.torso, " " * max(1, 26 - len(f.torso)), f.torso_mass)]


def _legs(f: RobotFacts, named_soles: Dict[str, Optional[str]]) -> List[str]:
    w = ["# Leg joints from hip to ankle (the chain %s -> sole): hip yaw, hip roll, hip pitch, knee, ankle pitch,"
         % f.base_link,
         "# ankle roll.",
         "legs:"]
    for side in SIDES:
        lg = f.legs[side]
        ft = lg.foot
        w.append("  %s:" % side)
        w.append("    sole: %s  # %s" % (ft.sole, "named on the command line" if named_soles[side]
                                        else "the frame at the bottom of the foot below %s" % ft.ankle_joint))
        if ft.toe:
            w.append("    toe: %s  # the frame at the sole's front edge" % ft.toe)
        w.append("    joints: [%s]  # axes at zero: %s" % (", ".join(lg.joints), " ".join(lg.axes)))
        if ft.sensors:
            w.append("    # pressure sensors, in FootPressure order: front-left, front-right, back-left, back-right")
            w.append("    cleats: [%s]" % ", ".join(ft.sensors))
    return w


def _sole(f: RobotFacts) -> List[str]:
    foot = f.legs["left"].foot
    cx, cy = plate_centre(f)
    return [
        "# The sole: the foot's collision box (%s), its centre in the sole frame, and the four pressure sensors"
        % foot.box_link,
        "# at (+-cleat_x, +-cleat_y) from that centre.",
        "sole:",
        "  length: %s  # the box's x extent" % _text(_num(foot.length)),
        "  width: %s  # the box's y extent" % _text(_num(foot.width)),
        "  height: %s  # the box's top above the sole plane" % _text(_num(foot.height)),
        "  centre_x: %s  # the box's centre ahead of the sole frame ..." % _text(_num(cx)),
        "  centre_y: %s  # ... and outward of it (the left foot's +y, the right's -y)" % _text(_num(cy)),
        "  cleat_x: %s  # %s" % (_text(_num(foot.sensor_x)), foot.sensors_from),
        "  cleat_y: %s" % _text(_num(foot.sensor_y))]


def _standing(f: RobotFacts, stance: float, trunk_height: float, joints: Dict[str, float], com) -> List[str]:
    L, foot, off = f.leg_length, f.legs["left"].foot, soles_off_the_boxes(f)
    w = [
        "# Default standing pose from the IK: soles flat, base_link upright over their midpoint; joints not"
        " listed",
        "# stand at 0. CoM %.4f m ahead of and %.4f m left of the soles' midpoint, %.3f m above them." % tuple(com),
        "standing:",
        "  trunk_height: %s  # hips %.2f x leg length above the soles (%.4f + %.2f x %.4f m)" % (
            _text(_num(trunk_height)), STANDING_CROUCH, f.hip_drop, STANDING_CROUCH, L),
        "  foot_distance: %s  # %s%s" % (_text(_num(stance)), "hip distance %.4f + half the sole width %.4f m" % (
            f.hip_distance, foot.width / 2) if abs(stance - standing_stance(f)) < 1e-9 and stance + off > 1.25 * foot.width
            else "the hip distance %.4f m (the feet under the hips: see the NOTE)" % f.hip_distance
            if abs(stance - hip_stance(f)) < 1e-9 and stance + off > 1.25 * foot.width
            else "1.25 x the sole width (the feet apart)",
            "" if abs(off) < 5e-4 else " between the feet's boxes, %.4f m less between the sole frames" % off),
        "  joints:"]
    for name in f.legs["left"].joints + f.legs["right"].joints:
        if abs(joints[name]) > 5e-5:
            w.append("    %s: %s" % (name, _text(_num(joints[name]))))
    return w


def _kick(entries: List[Entry]) -> List[str]:
    """The kick section: the entries whose key is a kick parameter of the package, each with its comment."""
    w = ["# Kick defaults: every engine and stabilizer parameter (cfg/DynamicKick.cfg documents each one);",
         "# dynamic_reconfigure starts from these.",
         "kick:"]
    known = known_kick_keys()
    for entry in entries:
        if entry.key not in known:
            continue
        line = "  %s: %s" % (entry.key, _text(entry.value))
        w.append(line + ("%s# %s" % (" " * max(2, 30 - len(line)), entry.comment) if entry.comment else ""))
    return w

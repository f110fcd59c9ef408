"""The closed loop's balance watch (capture.py) and the kick it gives up (stop_plan hurry, KickSession)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.capture import BalanceWatch
from dynamic_kick.controller import KickController
from dynamic_kick.engine import KickGoal, KickParams
from dynamic_kick.kick_session import ABORTED, SUCCESS, KickSession
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, GRAVITY, load_robot_yaml
from dynamic_kick.stabilizer import StabilizerParams

ROBOT = load_robot_yaml()
PARAMS = StabilizerParams.from_dict(ROBOT.kick_defaults)
L, W = ROBOT.sole_length, ROBOT.sole_width
Z = ROBOT.trunk_height
DT = 0.002
# in front of the right foot: the left foot supports, the flying foot is on its right (-y)
GOAL = KickGoal(ROBOT.sole_length / 2 + 0.11, -ROBOT.foot_distance / 2, 0.0, 1.0)


def watch_run(coms, tilts=None, rates=None, single=True, flying_y=-ROBOT.foot_distance, **params):
    """The watch's answers over a run of CoMs (x, y, z), sole tilts and torso rates, one per DT."""
    w = BalanceWatch(replace(PARAMS, **params), {side: ROBOT.plate(side) for side in ("left", "right")})
    out = []
    for k, com in enumerate(coms):
        tilt = (0.0, 0.0) if tilts is None else tilts[k]
        rate = (0.0, 0.0) if rates is None else rates[k]
        out.append(w.update(k * DT, single, com, tilt, rate, (0.0, 0.0), flying_y))
    return w, out


def test_a_capture_point_over_the_sole_is_quiet():
    w, out = watch_run([(0.01, -0.02, Z)] * 200)
    assert out == [None] * 200
    assert w.excess < 0 and w.capture == pytest.approx((0.01, -0.02))


def test_past_the_margin_for_capture_time_the_balance_is_lost():
    y = -(W / 2 + PARAMS.capture_margin + 0.005)      # toward the flying foot, past the margin
    w, out = watch_run([(0.0, y, Z)] * 100)
    first = next(k for k, r in enumerate(out) if r)
    # it must stay out capture_time first (a reading's noise is not a fall)
    assert first * DT == pytest.approx(PARAMS.capture_time, abs=DT + 1e-9)
    assert "flying foot's side" in out[first] and "%.0f mm past" % (1000 * (PARAMS.capture_margin + 0.005)) in out[first]
    # the same on the other three sides, each named
    for com, side in (((L / 2 + PARAMS.capture_margin + 0.005, 0.0, Z), "front"),
                      ((-L / 2 - PARAMS.capture_margin - 0.005, 0.0, Z), "back"),
                      ((0.0, -y, Z), "outer side")):
        assert side in watch_run([com] * 100)[1][-1]


def test_a_blip_past_the_margin_shorter_than_capture_time_is_no_fall():
    # the sole's estimated tilt (the IMU's orientation, noisy) puts the CoM out for a few readings
    out_tilt = (math.asin((W / 2 + PARAMS.capture_margin + 0.01) / Z), 0.0)
    n = int(PARAMS.capture_time / DT) - 2
    tilts = ([out_tilt] * n + [(0.0, 0.0)] * 20) * 5
    w, out = watch_run([(0.0, 0.0, Z)] * len(tilts), tilts=tilts)
    assert not any(out) and w.max_excess > PARAMS.capture_margin
    _, out = watch_run([(0.0, 0.0, Z)] * 40, tilts=[out_tilt] * 40)
    assert any(out)


def test_the_velocity_leads_the_com():
    """A CoM still over the sole but moving out fast has its capture point past the edge: the watch
    fires before the CoM is out (the velocity x sqrt(z/g)); the same CoM at rest does not."""
    v = 0.4                                        # m/s toward the flying foot
    ys = [-(W / 2 - 0.03) + -v * DT * k for k in range(25)]
    w, out = watch_run([(0.0, y, Z) for y in ys], capture_filter_hz=200.0)
    assert any(out) and all(y > -W / 2 for y in ys)
    assert w.capture[1] < ys[-1] - 0.8 * v * math.sqrt(Z / GRAVITY)


def test_a_sole_tipping_over_its_edge_moves_the_capture_point():
    """The joint-based CoM sits over the sole, but the sole is tilting (rolling toward the flying foot:
    roll > 0) and rotating fast: the CoM turned by the tilt and its rate put the capture point out."""
    tilt = [(0.02 + 0.6 * DT * k, 0.0) for k in range(60)]
    w, out = watch_run([(0.0, 0.0, Z)] * 60, tilts=tilt, rates=[(0.6, 0.0)] * 60)
    assert any(out) and "flying foot's side" in [r for r in out if r][0]
    _, level = watch_run([(0.0, 0.0, Z)] * 60)
    assert not any(level)


def test_no_watch_in_double_support_or_when_switched_off():
    far = [(0.0, -(W / 2 + 0.1), Z)] * 100
    assert not any(watch_run(far, single=False)[1])
    w, out = watch_run(far, capture_abort=False)
    assert not any(out) and w.excess > 0.09       # measured all the same


# ---------------------------------------------------------------------- the kick given up
class BalancedKinematics:
    """The kid's kinematics, with the CoM over the support sole's centre (the robot stands still: the
    standing pose's joints; a real robot's CoM follows the trunk over the support foot)."""

    def __init__(self, kinematics):
        self._k = kinematics

    def __getattr__(self, name):
        return getattr(self._k, name)

    def com_in_support(self, support, joints, sole=None):
        return np.array([0.0, 0.0, Z])


@pytest.fixture(scope="module")
def kinematics():
    with open(DEFAULT_URDF) as f:
        return BalancedKinematics(Kinematics(ROBOT, f.read()))


def standing_joints():
    joints = {n: 0.0 for leg in ROBOT.legs.values() for n in leg.joints}
    joints.update(ROBOT.standing_joints)
    return joints


def roll_quaternion(angle):
    return (math.sin(angle / 2), 0.0, 0.0, math.cos(angle / 2))


def kick(kinematics, push_rate, **params):
    """A kick whose robot starts to tip toward its flying foot (rolling right at push_rate rad/s) once
    the foot is up; (events, commands, the controller's plan when the kick was given up)."""
    # this robot's joints are its goals at once (no servo lag): the goals lead nothing
    c = KickController(ROBOT, kinematics, replace(KickParams.from_dict(ROBOT.kick_defaults), servo_lag=0.0),
                       stabilizer_params=replace(PARAMS, **params))
    s = KickSession(c)
    joints = standing_joints()
    t, roll, rate = 0.0, 0.0, 0.0
    cmds, events, given_up, notices = [], [], None, []
    while t < 10.0 and not events:
        s.on_joints(list(joints), list(joints.values()), t)
        up = cmds and cmds[-1].flying_foot[2, 3] > 0.002     # the flying (right) foot's cells read nothing
        s.on_pressure([9.0] * 4, [0.0 if up else 9.0] * 4, t)
        s.on_imu(roll_quaternion(roll), (rate, 0.0, 0.0), t)
        if t == 0.0:
            assert s.submit("a", GOAL, 0.0)[0].status == "accepted"
        out = s.step(t)
        events, notices = out.events, notices + out.notices
        cmd = out.command
        if cmd is not None:
            cmds.append(cmd)
            if cmd.flying_foot[2, 3] > 0.6 * c.engine.params.foot_rise and c.balance_lost is None:
                rate = push_rate                     # tipping over while the foot is up
            if cmd.balance_lost:
                given_up = c.plan
                rate = 0.0                           # the foot is coming down: it stops
        roll += rate * DT
        t += DT
    return events, cmds, given_up, notices


def test_a_robot_tipping_toward_its_flying_foot_puts_the_foot_down(kinematics):
    events, cmds, given_up, notices = kick(kinematics, push_rate=1.0)
    assert [(e.status, e.code) for e in events] == [("aborted", ABORTED)]
    reason = events[0].reason
    assert reason.startswith("balance lost in raise_foot") and "flying foot's side" in reason
    assert "foot put down" in reason and "robot stands" in reason
    assert any("flying foot put down at once" in n for n in notices)
    lost = next(k for k, cmd in enumerate(cmds) if cmd.balance_lost)
    # the foot goes straight down from where it was (no detour to the stance), flat, then the trunk back
    assert given_up.hurried and [p[0] for p in given_up.phases] == ["lower_foot", "trunk_back"]
    at = cmds[lost].flying_foot[:3, 3]
    landed = given_up.foot.sample(given_up.end_time)
    assert landed[2] == pytest.approx(0.0, abs=1e-9) and np.allclose(landed[3:5], 0.0)
    assert landed[0] == pytest.approx(at[0], abs=1e-6) and abs(landed[1]) >= abs(at[1]) - 1e-6
    down = given_up.phase_times("lower_foot")
    assert down[1] - down[0] <= 1.875 * max(at[2], 0.0) / ROBOT.kick_defaults["foot_speed"] + 0.1
    heights = [cmd.flying_foot[2, 3] for cmd in cmds[lost:]]
    assert max(heights) <= at[2] + 0.005 and heights[-1] == pytest.approx(0.0, abs=0.002)
    assert cmds[-1].done and not cmds[-1].fell and "kick" not in [cmd.phase for cmd in cmds[lost:]]


def test_an_upright_robot_kicks_on_and_the_switch_turns_the_watch_off(kinematics):
    events, cmds, given_up, _ = kick(kinematics, push_rate=0.0)
    assert [(e.status, e.code) for e in events] == [("succeeded", SUCCESS)] and given_up is None
    assert "kick" in [cmd.phase for cmd in cmds]
    events, cmds, given_up, _ = kick(kinematics, push_rate=1.0, capture_abort=False)
    # nothing gives it up: it kicks on tipping over (and here, the IMU past fall_tilt, falls)
    assert given_up is None and events[0].status == "aborted" and "fell" in events[0].reason



def test_the_edges_are_the_support_plates_not_the_sole_frames():
    """A plate reaching 30 mm ahead of its sole frame (a REP 120 sole under the ankle): a capture point
    20 mm past where a centred plate's toe would be lies 10 mm inside the real one."""
    x = L / 2 + 0.02
    centred, _ = watch_run([(x, 0.0, Z)] * 5)
    plates = {side: replace(ROBOT.plate(side), x=0.03) for side in ("left", "right")}
    w = BalanceWatch(PARAMS, plates)
    w.update(0.0, True, (x, 0.0, Z), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), -ROBOT.foot_distance)
    assert centred.excess == pytest.approx(0.02, abs=1e-6) and w.excess == pytest.approx(-0.01, abs=1e-6)

"""The support foot turning on the ground: the kick's direction held in the world.

In a fast diagonal kick the swing's reaction torque turns the support foot on the ground (a few degrees
on the kid humanoid). The plan lives in the support sole's frame, so a flying foot on its plan there
meets the ball turned by as much, and the ball goes off short of its direction. SupportYaw measures the
support sole's yaw in the world against its yaw when the foot lifted -- the IMU's orientation of the
trunk composed with the support leg's forward kinematics (the sole in base_link from the measured
joints) -- and turns the flying foot's commanded pose back by that turn about the point the sole pivots
on (its centre of pressure), so the foot meets the ball where the plan put it in the world.

- The reference is taken while both feet are down (the sole cannot turn then): a line fitted to the
  measured yaw over that time gives the yaw at the lift and the IMU's yaw drift (an IMU integrates its
  gyro's bias into its yaw), which is taken off the turn from then on.
- The turn is low-passed (support_yaw_filter_hz) and bounded (max_support_yaw): a noisy estimate must
  not shake the leg, a wrong one not throw it.
- It acts while the flying foot is off the ground and before it goes back: full in raise_foot, windup
  and kick, fading out over move_back, none in lower_foot and with both feet down -- the foot lands at
  the plan's stance beside the support foot (the robot as a whole has turned a little), and no step in
  the command where a stopped kick's phases jump (the weight moves at most 1/feedback_ramp per second).

The trunk is left as planned: the balance is about the support sole, which has turned with the trunk.
Plain Python (numpy; no ROS).
"""
import math
from typing import Optional

import numpy as np

from .geometry import quaternion_matrix, wrap_angle
from .stabilizer import LowPass

# phases in which the turn is held (the flying foot is up and has not started back)
HOLD_PHASES = ("raise_foot", "windup", "kick")
FADE_PHASE = "move_back"
MIN_FIT_TIME = 0.2   # s of double support before a drift is fitted (a shorter line's slope is noise)
MAX_DRIFT = 0.05     # rad/s: the largest drift taken off (a MEMS gyro's bias is 0.01-0.05 rad/s); a
                     # faster change with both feet down is the robot moving, not the IMU
MAX_FIT_RESIDUAL = 0.01   # rad: the yaw's scatter about the drift's line (the IMU's noise is less)
RATE_FILTER_HZ = 30.0   # Hz: the yaw rate's low-pass for the lead (an encoder's steps in the leg's rate)


def sole_yaw_in_world(trunk, sole_in_base) -> float:
    """The support sole's yaw (rad) in the world: the trunk's orientation (3x3, base_link in the world)
    composed with the sole in base_link (4x4)."""
    R = trunk @ np.asarray(sole_in_base)[:3, :3]
    return math.atan2(R[1, 0], R[0, 0])


def turned_about(pose: np.ndarray, angle: float, pivot) -> np.ndarray:
    """pose (4x4, support sole frame) turned by angle (rad) about the vertical through pivot (x, y)."""
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    p = np.asarray(pivot, float)
    T[:2, 3] = p - T[:2, :2] @ p
    return T @ pose


class SupportYaw:
    def __init__(self, params, pivot_default=(0.0, 0.0)):
        """params: StabilizerParams (support_yaw, max_support_yaw, support_yaw_filter_hz, feedback_ramp,
        cop_filter_hz); pivot_default: the support plate's centre (x, y) in its sole frame, the pivot
        while no centre of pressure is measured."""
        self.params = params
        self.pivot_default = np.asarray(pivot_default, float)
        self.reset()

    def reset(self):
        self.turn_filter = LowPass(self.params.support_yaw_filter_hz)
        self.rate_filter = LowPass(RATE_FILTER_HZ)
        self._leg_yaw = None
        self.rate = 0.0                   # the sole's yaw rate (filtered), rad/s
        self.cop_filter = LowPass(self.params.cop_filter_hz)
        self._fit = np.zeros(6)           # n, sums of t, yaw, t^2, t*yaw, yaw^2 (t from _t0)
        self.standing_filter = LowPass(self.params.support_yaw_filter_hz)   # the yaw with both feet down
        self._t0 = self._last_yaw = None
        self.reference = None             # (t, yaw at t, drift rad/s) once the foot has lifted
        self.turn = 0.0                   # the sole's measured turn since the lift (filtered), rad
        self.weight = 0.0
        self.correction = 0.0             # the angle the flying foot is turned back by (rad)
        self.last_t = None

    def _double_support(self, t, yaw, dt):
        if self._t0 is None:
            self._t0 = t
        else:   # unwrapped against the last sample (a yaw near +-pi)
            yaw = self._last_yaw + wrap_angle(yaw - self._last_yaw)
        self._last_yaw = yaw
        self.standing_filter.update(yaw, dt)
        u = t - self._t0
        self._fit += (1.0, u, yaw, u * u, u * yaw, yaw * yaw)

    def _lift(self, t):
        """The reference at the lift: the low-passed yaw, and the IMU's drift -- the slope of a line
        fitted to the yaw while both feet stood, where the yaw lies on a line (else the robot moved)."""
        n, st, sy, stt, sty, syy = self._fit / self._fit[0]
        var_t, var_y, cov = stt - st * st, syy - sy * sy, sty - st * sy
        drift = 0.0
        if self._fit[0] > 2 and 2 * st >= MIN_FIT_TIME and var_t > 0:
            slope = cov / var_t
            if max(var_y - slope * cov, 0.0) <= MAX_FIT_RESIDUAL ** 2:
                drift = min(max(slope, -MAX_DRIFT), MAX_DRIFT)
        self.reference = (t, float(self.standing_filter.value), drift)

    def _rate(self, trunk, trunk_rates, sole_in_base, dt):
        """The sole's yaw rate in the world (rad/s): the gyro's (the trunk's rate about the world's
        vertical) plus the support leg's own turn under the trunk (its joints' change)."""
        R = np.asarray(sole_in_base)[:3, :3]
        leg_yaw = math.atan2(R[1, 0], R[0, 0])
        leg_rate = 0.0
        if self._leg_yaw is not None and dt > 0:
            leg_rate = wrap_angle(leg_yaw - self._leg_yaw) / dt
        self._leg_yaw = leg_yaw
        return float((trunk @ np.asarray(trunk_rates, float))[2]) + leg_rate

    def _measure(self, t, dt, yaw, trunk, trunk_rates, sole_in_base):
        """The turn since the lift, complementary: the gyro's rate integrated (fast, little noise) drawn
        to the orientation's turn (no drift) at support_yaw_filter_hz; the orientation's alone,
        low-passed, without rates."""
        t_ref, yaw_ref, drift = self.reference
        measured = wrap_angle(yaw - yaw_ref - drift * (t - t_ref))
        if trunk_rates is None:
            self.turn = float(self.turn_filter.update(measured, dt))
            return
        rate = self._rate(trunk, trunk_rates, sole_in_base, dt) - drift
        self.rate = float(self.rate_filter.update(rate, dt))
        alpha = 1.0 - math.exp(-2 * math.pi * self.params.support_yaw_filter_hz * dt)
        self.turn += rate * dt
        self.turn += alpha * (measured - self.turn)

    def update(self, t: float, phase: str, phase_progress: float, trunk_orientation: Optional[tuple],
               sole_in_base: np.ndarray, cop=None, trunk_rates=None) -> float:
        """One control step: the angle (rad) to turn the flying foot back by (0 while switched off or
        without an IMU). phase_progress: 0..1 through the running phase; trunk_rates: the gyro's
        (base_link's angular velocity in base_link, rad/s), None: without them."""
        p = self.params
        dt = 0.0 if self.last_t is None else max(t - self.last_t, 0.0)
        self.last_t = t
        lifted = phase in HOLD_PHASES or phase in (FADE_PHASE, "lower_foot")
        if trunk_orientation is not None:
            trunk = quaternion_matrix(trunk_orientation)     # once a step: the yaw and the rate use it
            yaw = sole_yaw_in_world(trunk, sole_in_base)
            if not lifted and self.reference is None:
                self._double_support(t, yaw, dt)
            elif lifted and self.reference is None and self._t0 is not None:
                self._lift(t)
            if self.reference is not None:
                self._measure(t, dt, yaw, trunk, trunk_rates, sole_in_base)
        if cop is not None:
            self.cop_filter.update(cop, dt)
        target = 0.0
        if p.support_yaw and self.reference is not None and trunk_orientation is not None:
            if phase in HOLD_PHASES:
                target = 1.0
            elif phase == FADE_PHASE:   # smooth down over the way back
                u = min(max(phase_progress, 0.0), 1.0)
                target = 1.0 - u * u * (3.0 - 2.0 * u)
        step = math.inf if p.feedback_ramp <= 0 else dt / p.feedback_ramp
        self.weight = min(max(target, self.weight - step), self.weight + step)
        bound = p.max_support_yaw
        ahead = self.turn + p.support_yaw_lead * self.rate     # the servos' delay: the turn they will meet
        self.correction = self.weight * min(max(ahead, -bound), bound)
        return self.correction

    @property
    def pivot(self):
        """Where the sole turns: its low-passed centre of pressure, else the plate's centre."""
        return self.pivot_default if self.cop_filter.value is None else self.cop_filter.value

    def held(self, flying: np.ndarray) -> np.ndarray:
        """The flying foot's pose (support sole frame) turned back by the correction of the last update:
        where the plan put it in the world."""
        if self.correction == 0.0:
            return flying
        return turned_about(flying, -self.correction, self.pivot)

"""The closed loop's balance watch: in single support, the capture point leaving the support sole.

The capture point is where the robot would have to step to come to rest (the linear inverted pendulum):
the centre of mass plus its velocity times sqrt(z / g), z the CoM's height above the sole. While it
lies over the support sole the ankle and the trunk's shift can still bring the robot to rest; once it
is well outside, no torque the sole can take at its edge will, and a robot that carries on kicking
falls. The watch says so: the capture point more than `capture_margin` past the sole's edge for
`capture_time`. The controller then gives the kick up and puts the flying foot down at once
(stop_plan.stop_plan(hurry=True)), and the goal ends ABORTED with the reason.

Where the robot is (not where its model thinks it is): the CoM from the measured joint angles in the
support sole's frame, turned by the sole's estimated tilt (the stabilizer's: the IMU's lean less what
the joints explain, from the standing start), so a robot tipping over the sole's edge -- a rigid turn
about it, which the joint angles do not see -- moves its CoM and capture point out. The velocity: the
joint-based CoM's rate plus the sole's tilt rate (the gyro's roll and pitch rates less the rate the
joints turn the trunk over the sole) times the CoM's height, low-passed at `capture_filter_hz` (the
IMU's orientation differentiated would be noise). Plain Python.
"""
import math
from typing import Optional

from .robot_config import GRAVITY

SIDES = ("front", "back", "flying foot's side", "outer side")


class BalanceWatch:
    def __init__(self, params, plates):
        """params: StabilizerParams (capture_abort, capture_margin, capture_time, capture_filter_hz);
        plates: {"left", "right": foot_plate.FootPlate}, each foot's plate in its sole frame (its centre
        need not be the sole frame's origin)."""
        self.params = params
        self.plates = plates
        self.reset()

    def reset(self):
        self.last_t = None
        self.last_com = None
        self.last_model = None
        self.velocity = None          # the CoM's velocity (x, y), low-passed, m/s
        self.capture = None           # the capture point (x, y) in the support sole frame, None: not watched
        self.excess = 0.0             # m the capture point lies past the sole's nearest edge (< 0: inside)
        self.side = ""
        self.out_since = None         # when the capture point went past the margin
        self.max_excess = -math.inf   # the largest excess over the watched steps (for benchmarks)
        self.max_side = ""            # and on which side it was

    def _stop(self):
        self.last_t = self.last_com = self.last_model = self.velocity = self.capture = self.out_since = None
        self.excess, self.side = 0.0, ""

    def update(self, t: float, single_support: bool, com, sole_tilt, rates, model_rpy,
               flying_y: Optional[float]) -> Optional[str]:
        """One control step: com (x, y, z) measured in the support sole frame, sole_tilt (roll, pitch)
        the sole's estimated tilt (rad), rates the torso's (roll, pitch) rates (rad/s), model_rpy the
        trunk's (roll, pitch) over a flat sole from the joints, flying_y the flying foot's y in the
        support sole frame (its side). The reason when the balance is lost, else None."""
        p = self.params
        if not single_support or sole_tilt is None or rates is None or model_rpy is None:
            self._stop()
            return None
        cx0, cy0, cz0 = float(com[0]), float(com[1]), float(com[2])
        roll, pitch = float(sole_tilt[0]), float(sole_tilt[1])
        # the CoM turned by the sole's tilt (the sole's roll, then pitch): where it is over the ground
        # (plain floats: this runs every control step)
        cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
        y, z_r = cy0 * cr - cz0 * sr, cy0 * sr + cz0 * cr
        x, z = cx0 * cp + z_r * sp, -cx0 * sp + z_r * cp
        mr, mp = float(model_rpy[0]), float(model_rpy[1])
        if self.last_t is None:
            self.velocity = (0.0, 0.0)
        else:
            dt = t - self.last_t
            if dt > 0:
                # the joint CoM's rate, and the sole's tilt rate (the torso's less the joints' turn of
                # it) times the CoM's height
                roll_rate = float(rates[0]) - (mr - self.last_model[0]) / dt
                pitch_rate = float(rates[1]) - (mp - self.last_model[1]) / dt
                vx = (cx0 - self.last_com[0]) / dt + z * pitch_rate
                vy = (cy0 - self.last_com[1]) / dt - z * roll_rate
                alpha = 1.0 - math.exp(-2 * math.pi * p.capture_filter_hz * dt)
                ox, oy = self.velocity
                self.velocity = (ox + alpha * (vx - ox), oy + alpha * (vy - oy))
        self.last_t, self.last_com, self.last_model = t, (cx0, cy0), (mr, mp)
        k = math.sqrt(max(z, 1e-3) / GRAVITY)
        cx, cy = x + self.velocity[0] * k, y + self.velocity[1] * k
        self.capture = (cx, cy)
        toward = 1.0 if (flying_y or 0.0) >= 0 else -1.0    # +1: the flying foot on the sole's left
        plate = self.plates["right" if toward > 0 else "left"]   # the support foot's
        hx, hy = plate.half_length, plate.half_width
        px, py = cx - plate.x, cy - plate.y
        past = (px - hx, -px - hx, toward * py - hy, -toward * py - hy)
        i = max(range(4), key=past.__getitem__)
        self.excess, self.side = past[i], SIDES[i]
        if self.excess > self.max_excess:
            self.max_excess, self.max_side = self.excess, self.side
        if not p.capture_abort or self.excess <= p.capture_margin:
            self.out_since = None
            return None
        if self.out_since is None:
            self.out_since = t
        if t - self.out_since + 1e-9 < p.capture_time:
            return None
        return ("the capture point %.0f mm past the support sole's edge on the %s (capture_margin %.0f mm)"
                % (1000 * self.excess, self.side, 1000 * p.capture_margin))

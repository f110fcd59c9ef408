"""After the last phase: the stabilizer keeps balancing until the robot has settled, then hands the
trunk back to the plan's standing pose.

The kick's last phase (trunk_back) ends with the robot on both feet, but a robot that a kick, a late
touchdown or a model error set swinging is not still yet: ending the stabilizer's corrections then
drops it on its swing. So after the plan's end the corrections stay in full until the robot is quiet
-- the torso's roll and pitch rates below `settle_rate` and the centre of pressure of both feet
moving less than `settle_cop` -- for SETTLE_WINDOW, or `settle_max` has passed; then they fade out
over `settle_fade` and the kick is done. Plain Python.
"""
from collections import deque
import math

import numpy as np

SETTLE_WINDOW = 0.3     # s the robot must be quiet for (a kid-size robot sways at about 1 Hz: a swing
                        # passing through upright is not quiet)
FILTER_HZ = 2.0         # rates and CoP are low-passed first (a gyro's or a pressure cell's noise is
                        # not a motion)


class Settle:
    def __init__(self, params, t0: float):
        """params: StabilizerParams (settle_max, settle_rate, settle_cop, settle_fade); t0: the plan's end."""
        self.params = params
        self.t0 = t0
        self.fade_start = None if params.settle_max > 0 else t0
        self.cop = None
        self.rates = None
        self.window = deque()           # (t, filtered rate, filtered CoP) over the last SETTLE_WINDOW
        self.first = None               # the first step with rates
        self.last_t = t0
        self.reason = "settle_max" if params.settle_max <= 0 else None   # why the fade began

    def update(self, t: float, rates, cop) -> float:
        """The stabilizer's weight (1 -> 0) at time t, given the torso's (roll, pitch) rates (rad/s) or
        None and both feet's CoP (x, y, support sole frame) or None."""
        p = self.params
        dt = max(t - self.last_t, 0.0)
        self.last_t = t
        if self.fade_start is None:
            if self._quiet(t, dt, rates, cop):
                self.fade_start, self.reason = t, "quiet"
            elif t - self.t0 >= p.settle_max:
                self.fade_start, self.reason = t, "settle_max"
        if self.fade_start is None:
            return 1.0
        if p.settle_fade <= 0:
            return 0.0
        return max(0.0, 1.0 - (t - self.fade_start) / p.settle_fade)

    def done(self, t: float) -> bool:
        return self.fade_start is not None and t >= self.fade_start + max(self.params.settle_fade, 0.0)

    def _quiet(self, t, dt, rates, cop) -> bool:
        """Quiet for the whole of the last SETTLE_WINDOW: the filtered rates below settle_rate all
        along, the filtered CoP within settle_cop (without pressure, the rates alone: the IMU is the
        sensor every robot has; without rates, never: settle_max ends it)."""
        p = self.params
        alpha = 1.0 - math.exp(-2 * math.pi * FILTER_HZ * dt)
        if rates is None:
            self.window.clear()
            self.first = None
            return False
        rates = np.asarray(rates[:2], float)
        self.rates = rates.copy() if self.rates is None else self.rates + alpha * (rates - self.rates)
        if cop is not None:
            cop = np.asarray(cop, float)
            self.cop = cop.copy() if self.cop is None else self.cop + alpha * (cop - self.cop)
        self.window.append((t, float(np.hypot(*self.rates)), None if cop is None else self.cop.copy()))
        if self.first is None:
            self.first = t
        while self.window and self.window[0][0] < t - SETTLE_WINDOW:
            self.window.popleft()
        if t - self.first < SETTLE_WINDOW:
            return False
        if max(r for _t, r, _c in self.window) >= p.settle_rate:
            return False
        cops = [c for _t, _r, c in self.window if c is not None]
        return not cops or float(np.max(np.ptp(np.array(cops), axis=0))) < p.settle_cop

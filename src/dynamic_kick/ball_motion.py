"""The ball rolling on the field: constant deceleration (rolling resistance on artificial grass, the
simulation's model and B-Human's), along a straight line, until it stops.

    speed(t)  = max(v0 - a t, 0)
    s(t)      = v0 t - a t^2 / 2 until the stop time v0 / a, then v0^2 / (2 a)

Used for where a rolling ball will be when (interception) and for the ball speed that makes a kicked
ball roll a given distance. Plain Python, no ROS."""
import math
from dataclasses import dataclass
from typing import Tuple

import numpy as np

@dataclass(frozen=True)
class BallMotion:
    """A ball at (x, y) at time t0, rolling with velocity (vx, vy), decelerating at `deceleration` m/s^2."""
    x: float
    y: float
    vx: float
    vy: float
    t0: float
    deceleration: float

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)

    @property
    def rolling(self) -> bool:
        return self.speed > 1e-6

    @property
    def heading(self) -> np.ndarray:
        v = self.speed
        return np.array([self.vx / v, self.vy / v]) if v > 1e-6 else np.zeros(2)

    @property
    def stop_time(self) -> float:
        """When the ball stops (absolute time)."""
        if not self.rolling:
            return self.t0
        if self.deceleration <= 0:
            return math.inf
        return self.t0 + self.speed / self.deceleration

    def distance_at(self, t: float) -> float:
        """How far the ball has rolled from t0 to t (0 before t0)."""
        tau = min(max(t - self.t0, 0.0), self.stop_time - self.t0)
        return self.speed * tau - 0.5 * self.deceleration * tau * tau

    def position_at(self, t: float) -> np.ndarray:
        return np.array([self.x, self.y]) + self.distance_at(t) * self.heading

    def velocity_at(self, t: float) -> np.ndarray:
        tau = max(t - self.t0, 0.0)
        return max(self.speed - self.deceleration * tau, 0.0) * self.heading

    def state_at(self, t: float) -> Tuple[np.ndarray, np.ndarray]:
        return self.position_at(t), self.velocity_at(t)

    def path(self, t1: float, steps: int = 30):
        """Points of the predicted path from t0 to t1 (or the stop, whichever comes first)."""
        t_end = min(t1, self.stop_time) if self.rolling else self.t0
        return [self.position_at(t) for t in np.linspace(self.t0, max(t_end, self.t0), steps)]


def rolling_speed(kick_speed: float, roll_gain: float, roll_offset: float) -> float:
    """The speed a kicked ball rolls on at once it stops sliding: it leaves the foot at kick_speed with
    little spin and the ground's friction turns sliding into rolling (a hollow ball keeps 3/5 of a
    spinless ball's speed; the foot's push gives it some spin): roll_gain x kick_speed + roll_offset,
    never more than kick_speed (slow kicks roll on at nearly their speed)."""
    v = max(kick_speed, 0.0)
    return min(v, roll_gain * v + roll_offset)


def rolled_distance(kick_speed: float, deceleration: float, roll_gain: float, roll_offset: float) -> float:
    """How far a ball kicked at kick_speed rolls until it stops."""
    v = rolling_speed(kick_speed, roll_gain, roll_offset)
    return math.inf if deceleration <= 0 else v * v / (2.0 * deceleration)


def speed_for_distance(distance: float, deceleration: float, roll_gain: float, roll_offset: float) -> float:
    """The kick speed (ball speed right after contact) that makes the ball roll `distance` m; the
    inverse of rolled_distance."""
    if distance <= 0:
        return 0.0
    v_roll = math.sqrt(2.0 * deceleration * distance)
    if roll_gain >= 1.0 or v_roll <= roll_offset / (1.0 - roll_gain):
        return v_roll          # the range where the ball rolls on at its kick speed
    return (v_roll - roll_offset) / roll_gain

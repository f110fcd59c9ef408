"""Rolling-ball goals placed relative to the robot's feet (goal_places.py): balls rolling toward the
robot, across in front of it, in diagonally and slowly away from it, at 0.2..1.0 m/s when the goal is
sent, each passing a point in front of the feet. Used by kick_benchmark --rolling and the rostest.

A case is where the ball is and how fast it rolls when the goal is sent (base_footprint), the kick
direction and speed (or distance) asked, and the point it was made to pass. Plain Python."""
import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

from .ball_motion import BallMotion
from .goal_places import GoalPlaces

# the point the ball passes (ahead, aside in goal_places units) ...
THROUGH = ((1.25, 0.0), (1.25, 1.0), (1.25, -1.0))
ARRIVAL = 2.0       # ... this long after the goal is sent (or where it stops, if sooner)


@dataclass(frozen=True)
class RollingCase:
    kind: str                      # "toward", "across", "diagonal", "away"
    start: Tuple[float, float]     # ball at the goal (m, base_footprint)
    velocity: Tuple[float, float]  # its velocity then (m/s)
    kick_yaw: float                # rad
    kick_speed: float              # m/s (0 with kick_distance)
    kick_distance: float = 0.0     # m, or 0
    through: Tuple[float, float] = (0.0, 0.0)   # the point it was made to pass (m)

    @property
    def speed(self):
        return math.hypot(*self.velocity)

    def motion(self, deceleration, t0=0.0) -> BallMotion:
        return BallMotion(self.start[0], self.start[1], self.velocity[0], self.velocity[1], t0, deceleration)

    def as_dict(self):
        return dict(kind=self.kind, start=list(self.start), velocity=list(self.velocity), kick_yaw=self.kick_yaw,
                    kick_speed=self.kick_speed, kick_distance=self.kick_distance, through=list(self.through))


def passing(kind, through, heading_deg, speed, deceleration, kick_deg, kick_speed, kick_distance=0.0,
            arrival=ARRIVAL) -> RollingCase:
    """A ball rolling along heading_deg at `speed` now that passes `through` (m) `arrival` s from now,
    or stops there if it stops sooner."""
    h = (math.cos(math.radians(heading_deg)), math.sin(math.radians(heading_deg)))
    t = min(arrival, speed / deceleration)
    back = speed * t - 0.5 * deceleration * t * t
    start = (through[0] - back * h[0], through[1] - back * h[1])
    return RollingCase(kind, start, (speed * h[0], speed * h[1]), math.radians(kick_deg), kick_speed,
                       kick_distance, tuple(through))


def rolling_cases(places: GoalPlaces, deceleration: float, quick: bool = False,
                  distances: Optional[List[float]] = None) -> List[RollingCase]:
    """The rolling-ball set. Kick directions cycle through 0, +30 and -30 deg; kick speed 2/3 of
    max_kick_speed; with `distances`, every third goal asks for a distance instead (cycling)."""
    speed = places.speed(2.0 / 3.0)
    out = []
    spec = []
    for a, s in THROUGH:
        p = (places.x(a), places.y(s))
        # toward the robot: straight and 20 deg off, from the middle outward
        for v in ((0.3, 0.6, 1.0) if quick else (0.3, 0.6, 0.8, 1.0)):
            for off in ((0,) if quick else (0, 20 if s <= 0 else -20)):
                spec.append(("toward", p, 180 + off, v))
        # across in front of the feet, from either side
        for v in ((0.3, 0.6) if quick else (0.3, 0.6, 0.9)):
            for heading in (90, -90):
                spec.append(("across", p, heading, v))
        # diagonally in from the front
        for v in (() if quick else (0.5, 0.8)):
            for heading in (135, -135):
                spec.append(("diagonal", p, heading, v))
    # slowly away from the toes (it starts just in front of them)
    for s in (1.0, -1.0):
        for v in ((0.2,) if quick else (0.2, 0.3)):
            for off in ((0,) if quick else (0, 20 if s < 0 else -20)):
                spec.append(("away", (places.x(1.05), places.y(s)), off, -v))
    directions = (0.0, 30.0, -30.0)
    for i, (kind, p, heading, v) in enumerate(spec):
        deg = directions[i % 3]
        if kind == "away":
            h = math.radians(heading)
            vel = (-v * math.cos(h), -v * math.sin(h))
            case = RollingCase(kind, p, vel, math.radians(deg), speed, 0.0, p)
        else:
            case = passing(kind, p, heading, v, deceleration, deg, speed)
        if distances and i % 3 == 2:
            d = distances[(i // 3) % len(distances)]
            case = RollingCase(case.kind, case.start, case.velocity, case.kick_yaw, 0.0, d, case.through)
        out.append(case)
    return out

"""Kick goals placed relative to the robot's feet and stance, not in fixed metres, so that the demo, the
benchmark grids and the tests ask every robot for the same kicks in its own proportions.

Units (all from the robot's YAML):
- ahead (x): `reach` = the toe's face ahead of the sole frame (half the sole length, plus the plate's
  centre ahead of the frame, sole.centre_x) + the ball radius: ahead 1.0 is a ball touching the toes of a
  foot standing at x = 0; ahead 1.25 is a quarter of that further out;
- aside (y): `half_stance` = half the standing foot distance (plus the plate's centre outward of the sole
  frame, sole.centre_y): aside +1.0 is straight in front of the left foot's plate, -1.0 of the right's,
  0 between the feet;
- speed: fractions of the robot's `max_kick_speed`.
"""
import math
from dataclasses import dataclass
from typing import Sequence, Tuple

from .kick_params import KickParams
from .robot_config import RobotConfig


@dataclass(frozen=True)
class GoalPlaces:
    reach: float            # m per unit ahead
    half_stance: float      # m per unit aside
    max_kick_speed: float   # m/s per unit of speed

    @classmethod
    def of(cls, robot: RobotConfig, params: KickParams = None) -> "GoalPlaces":
        p = params or KickParams.from_dict(robot.kick_defaults)
        return cls(reach=robot.sole_centre_x + robot.sole_length / 2 + p.ball_radius,
                   half_stance=robot.foot_distance / 2 + robot.sole_centre_y, max_kick_speed=p.max_kick_speed)

    def x(self, ahead: float) -> float:
        return ahead * self.reach

    def y(self, aside: float) -> float:
        return aside * self.half_stance

    def speed(self, fraction: float) -> float:
        return fraction * self.max_kick_speed

    def goal(self, ahead: float, aside: float, direction_deg: float, speed_fraction: float) -> Tuple[float, ...]:
        """(ball x m, ball y m, kick yaw rad, speed m/s): a task's or KickGoal's arguments."""
        return (self.x(ahead), self.y(aside), math.radians(direction_deg), self.speed(speed_fraction))

    def xs(self, aheads: Sequence[float]):
        return [self.x(a) for a in aheads]

    def ys(self, asides: Sequence[float]):
        return [self.y(a) for a in asides]

    def speeds(self, fractions: Sequence[float]):
        return [self.speed(f) for f in fractions]


def ball_place(robot: RobotConfig, x="", y="", ahead: float = 1.25, aside: float = 0.0) -> Tuple[float, float]:
    """(x, y) m of a ball in base_footprint: x and y where given (metres, a number or its text), else
    placed in the robot's units (`ahead`, `aside`) -- the simulation's starting ball (sim_node's ~ball_x,
    ~ball_y, ~ball_ahead, ~ball_aside): 1.25 ahead lies a quarter of a reach clear of the toes on every
    robot, where a fixed 0.2 m would overlap a long foot."""
    places = GoalPlaces.of(robot)
    return (places.x(float(ahead)) if x in ("", None) else float(x),
            places.y(float(aside)) if y in ("", None) else float(y))

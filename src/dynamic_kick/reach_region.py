"""The region of ball places, directions and speeds the reach benchmark plans (and perf_benchmark's
refused goals come from), in the robot's own units (goal_places: ahead x half the sole + the ball
radius, aside x half the stance, speed x max_kick_speed): for the kid humanoid exactly ball x
0.14..0.26 m, |y| <= 0.15 m, directions -90..90 deg, speeds 0.6..1.4 m/s. Plain Python."""
import numpy as np

from .engine import KickGoal

REGION = dict(aheads=np.linspace(0.875, 1.625, 5), asides=np.linspace(-1.875, 1.875, 7),
              directions=list(range(-90, 91, 15)), speeds=[0.4, 2.0 / 3.0, 0.28 / 0.3])
QUICK = dict(aheads=[0.875, 1.25, 1.625], asides=[-1.875, -0.625, 0.625, 1.875],
             directions=list(range(-90, 91, 30)), speeds=[2.0 / 3.0])


def region_goals(region, places):
    """Every goal of the region (a dict as REGION) for a robot's GoalPlaces."""
    return [KickGoal(*places.goal(a, b, d, v))
            for d in region["directions"] for a in region["aheads"] for b in region["asides"]
            for v in region["speeds"]]

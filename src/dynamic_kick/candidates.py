"""Candidate kicks for one goal: which foot, which windup distance (Eq. (2)), which point of the toe or
side meets the ball, and which path the lifted foot takes to the kick-ready point.

Pure geometry and ordering; whether a candidate can be kicked is feasibility.py's question, and the
keyframes of a candidate are keyframes.py's."""
from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from .foot_selection import FRONT_KICK_LIMIT
from .robot_config import other_side

# How the flying foot gets to the kick-ready point, tried in this order (see windup_waypoints)
WINDUP_PATHS = (None, "sideways_first", "forward_first")
MIN_RUN_UP = 0.01   # m of acceleration before the constant-speed stretch through the contact


@dataclass(frozen=True)
class Candidate:
    kicking: str                 # the kicking (flying) foot
    windup: float                # Eq. (2): kick-ready point this far behind the ball, against the kick
    along: float                 # the contact point's offset along the toe (or side) edge
    via: Optional[str] = None    # the windup path (WINDUP_PATHS)

    @property
    def support(self):
        return other_side(self.kicking)


def windup_distances(params, min_run_up=MIN_RUN_UP) -> List[float]:
    """The configured windup distance first, then others from a minimal run-up to 3 times it,
    nearest first: a ball close to the support foot often needs a short windup, a far one a
    long windup (balancing the leg that waits far back, the trunk leans toward the ball)."""
    p = params
    shortest = p.contact_radius + p.contact_margin + min_run_up
    others = np.linspace(shortest, max(3.0 * p.windup_distance, shortest), 9)
    return [p.windup_distance] + sorted((w for w in others if abs(w - p.windup_distance) > 0.005),
                                        key=lambda w: abs(w - p.windup_distance))


def contact_offsets(kick_yaw: float, kicking_foot: str, sole_length: float, sole_width: float):
    """Candidate `along` offsets, best first: the edge's middle, then towards the edge's end that moves
    the foot away from the support foot, then towards the other end (a foot that would reach too far
    out)."""
    if abs(kick_yaw) <= FRONT_KICK_LIMIT:
        away = sole_width / 2.0 * (-1.0 if kicking_foot == "left" else 1.0)
        return [0.0, 0.5 * away, 0.85 * away, -0.5 * away, -0.85 * away]
    e = 0.6 * sole_length / 2.0
    return [0.0, -e, e]


def candidates(goal, kicking, robot, windups) -> List[Candidate]:
    """One foot's candidates in the order they are tried: windup distance, then contact point, then
    path."""
    offsets = contact_offsets(goal.kick_yaw, kicking, robot.sole_length, robot.sole_width)
    return [Candidate(kicking, w, s, via) for w in windups for s in offsets for via in WINDUP_PATHS]


def windup_waypoints(via, here, ready, params):
    """The flying foot's poses on its way from `here` (the pose at the windup's start) to `ready` (the
    kick-ready pose), ready included: straight there, or sideways first (keeping x), or forward/back
    first (keeping y), at the foot's raised height."""
    if via is None:
        return [ready]
    waypoint = ready.copy()
    waypoint[2] = max(params.foot_rise, params.kick_height)
    waypoint[0 if via == "sideways_first" else 1] = here[0 if via == "sideways_first" else 1]
    return [waypoint, ready]

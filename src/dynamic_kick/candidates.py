"""Candidate kicks for one goal: which foot, which windup distance (Eq. (2)), which point of the toe or
side meets the ball, how high the lifted foot rises and which path it takes to the kick-ready point.

Pure geometry and ordering; whether a candidate can be kicked is feasibility.py's question, and the
keyframes of a candidate are keyframes.py's."""
import functools
import math
from dataclasses import dataclass, replace
from typing import List

import numpy as np

from .foot_selection import faces
from .robot_config import other_side

# How the flying foot gets from its raised pose to the kick-ready point (see windup_waypoints):
# straight (descending from its rise to the kick height), sideways first (keeping x: around a ball
# ahead of it), forward or back first (keeping y: over the support foot's toe, behind the ball)
WINDUP_PATHS = ("direct", "sideways_first", "forward_first")
MIN_RUN_UP = 0.01   # m of acceleration before the constant-speed stretch through the contact


@dataclass(frozen=True)
class Candidate:
    kicking: str                 # the kicking (flying) foot
    windup: float                # Eq. (2): kick-ready point this far behind the ball, against the kick
    along: float                 # the contact point's offset along the toe (or side) edge
    via: str = "direct"          # the windup path (WINDUP_PATHS)
    rise: float = 0.05           # sole height of the lifted foot on its way to the kick-ready point
    tilt: float = 0.0            # rad the kicking foot turns about the normal of its contact face
                                 # (roll for the toe, pitch for the side): the face stays upright
    face: str = "front"          # the face that pushes the ball: "front" (the toe) or "side"
    back: str = ""               # the path of move_back (WINDUP_PATHS); "" the windup's backwards
    approach: float = 0.0        # rad the run-up (kick-ready point to the constant-speed stretch) is
                                 # turned from the kick direction: 0 is Eq. (2), else the foot comes in
                                 # on a curve and meets the ball moving along the kick direction
    stretch: float = 0.0         # m the foot runs at constant speed either side of the contact (0:
                                 # contact_margin); its plan and checks take it as their contact_margin
                                 # (stretch_params), so Eq. (2)'s windup and the run-up count from it
    swing: float = 0.0           # rad/s the foot turns about its contact point through the constant-speed
                                 # stretch (contact_swing.py: a kick the servos' speed limits stop)

    @property
    def support(self):
        return other_side(self.kicking)


def stretch_params(params, candidate: Candidate):
    """The kick's parameters with the candidate's constant-speed stretch (search.PASSES: a pass halves
    it where the full stretch's poses fail) as contact_margin: keyframes, checks and plan agree on it."""
    if candidate.stretch <= 0 or abs(candidate.stretch - params.contact_margin) < 1e-12:
        return params
    return replace(params, contact_margin=candidate.stretch)


def shortest_stretch(params, kick_speed, fraction):
    """The constant-speed stretch either side of the contact a kick at kick_speed may shorten to:
    `fraction` of contact_margin, and in time no shorter than the whole stretch lasts at max_kick_speed
    (the servos, lagging on the run-up, catch up to the planned speed on it: in the simulation the kid's
    1.4 m/s kicks on half the stretch met the ball 20-26 % slow, its 0.6 and 1.0 m/s ones within 20 %)."""
    p = params
    timed = p.contact_margin * kick_speed / max(p.max_kick_speed, 1e-6)
    return float(min(p.contact_margin, max(fraction * p.contact_margin, timed)))


def windup_distances(params, min_run_up=MIN_RUN_UP, count=9, longest=3.0) -> List[float]:
    """The configured windup distance first, then others from a minimal run-up to `longest` times it,
    nearest first: a ball close to the support foot often needs a short windup, a far one a long
    windup (balancing the leg that waits far back, the trunk leans toward the ball)."""
    p = params
    shortest = p.contact_radius + p.contact_margin + min_run_up
    others = np.linspace(shortest, max(longest * p.windup_distance, shortest), count)
    return [p.windup_distance] + sorted((float(w) for w in others if abs(w - p.windup_distance) > 0.005),
                                        key=lambda w: abs(w - p.windup_distance))


def contact_offsets(face: str, kicking_foot: str, sole_length: float, sole_width: float, count=5):
    """Candidate `along` offsets, best first: the edge's middle, then towards the edge's end that moves
    the foot away from the support foot, then towards the other end. Up to 0.85 of the half edge
    (front kick: the toe; side kick: the side, the ball's reach kept off the corners)."""
    front = face == "front"
    half = sole_width / 2.0 if front else 0.6 * sole_length / 2.0 / 0.85
    away = (-1.0 if kicking_foot == "left" else 1.0) if front else -1.0
    steps = np.linspace(0.0, 0.85, (count + 1) // 2)[1:]
    out = [0.0]
    for f in steps:
        out.append(f * half * away)
    for f in steps:
        out.append(-f * half * away)
    return [float(x) for x in out]


def rises(params, count=3) -> List[float]:
    """Heights of the lifted foot, lowest first: foot_rise up to max_foot_rise."""
    lo, hi = params.foot_rise, max(params.max_foot_rise, params.foot_rise)
    return [float(x) for x in np.linspace(lo, hi, count)] if hi > lo + 1e-6 else [float(lo)]


def tilts(params, count=3, limit=math.inf) -> List[float]:
    """Tilts of the kicking foot about its contact face's normal, flat first: 0, then +-max_foot_tilt
    or `limit` if less (and steps between when count > 3). A tilted foot lets the leg reach further out
    or back."""
    t = min(abs(params.max_foot_tilt), limit)
    if t < 1e-6 or count < 2:
        return [0.0]
    steps = np.linspace(0.0, t, (count + 1) // 2)[1:]
    return [0.0] + [float(s * sign) for s in steps for sign in (1.0, -1.0)]


def approaches(params, count=3) -> List[float]:
    """Turns of the run-up from the kick direction, straight (Eq. (2)) first: 0, then
    +-max_run_up_turn (and steps between when count > 3). A turned run-up puts the kick-ready point
    off the line through the ball, away from the support leg or nearer the hip, where Eq. (2)'s point
    lies inside the other leg or beyond the leg's reach; the foot still meets the ball along the kick
    direction (the stretch of contact_margin before the contact stays straight). Never past
    wide_run_up.steady_turn (~0.89 rad), beyond which the run-up would be faster than the contact."""
    from .wide_run_up import steady_turn      # here: wide_run_up needs keyframes, which needs this module
    return list(_turns(min(abs(params.max_run_up_turn), steady_turn()), count))


@functools.lru_cache(maxsize=64)
def _turns(t, count):
    """approaches() for the turn's limit t and count (the search asks for them thousands of times a plan)."""
    if t < 1e-6 or count < 2:
        return (0.0,)
    steps = np.linspace(0.0, t, (count + 1) // 2)[1:]
    return (0.0,) + tuple(float(s * sign) for s in steps for sign in (1.0, -1.0))


def kicks(goal, kicking, robot, params, windups, offsets=5, tilt_count=3, approach_count=1) -> List[Candidate]:
    """One foot's kicks (face, windup distance, contact point, tilt, run-up turn; the lowest rise and
    the straight path), in the configured order: the 45 degree rule's face, the configured windup
    first, the edge's middle, flat, straight run-up; then the other face where the foot need not turn
    beyond max_foot_turn."""
    return [c for group in kick_groups(goal, kicking, robot, params, windups, offsets, tilt_count, approach_count)
            for c in group]


def kick_groups(goal, kicking, robot, params, windups, offsets=5, tilt_count=3, approach_count=1):
    """kicks() a run at a time, as a generator: the kicks of one face, run-up turn and windup (every
    contact point and tilt) each, in kicks()'s order (the search's first kick is of the first run, and
    mostly passes: the others need not be made for it)."""
    for face in faces(goal.kick_yaw, params.max_foot_turn):
        along = contact_offsets(face, kicking, robot.sole_length, robot.sole_width, offsets)
        face_tilts = tilts(params, tilt_count, ground_tilt(face, kicking, robot, params))
        for u in approaches(params, approach_count):
            for w in windups:
                yield [Candidate(kicking, w, a, tilt=t, rise=params.foot_rise, face=face, approach=u)
                       for a in along for t in face_tilts]


def ground_tilt(face, kicking, robot, params) -> float:
    """The largest tilt about the face's normal that keeps the plate's lower edge ground_clearance above
    the ground at kick_height (a toe kick tilts about the foot's length, lowering a side by half the
    plate's width; a side kick about its width, lowering the toe or the heel by half its length; a
    plate off its sole frame, foot_plate.py, lowers its far end by that much more)."""
    plate = robot.plate(kicking)
    half = plate.half_width + abs(plate.y) if face == "front" else plate.half_length + abs(plate.x)
    room = (params.kick_height - params.ground_clearance) / max(half, 1e-9)
    return math.asin(min(max(room, 0.0), 1.0))


def paths(kick: Candidate, params, heights=3) -> List[Candidate]:
    """The ways of one kick's foot to its kick-ready point, lowest and straightest first."""
    return [replace(kick, via=via, rise=h) for h in rises(params, heights) for via in WINDUP_PATHS]


# move_back's default path: the windup's backwards (a foot that crossed in front of the support foot
# comes back the way it went)
REVERSE_PATH = {"direct": "direct", "sideways_first": "forward_first", "forward_first": "sideways_first"}


def back_paths(kick: Candidate) -> List[str]:
    """move_back's paths to try, the windup's backwards first."""
    first = kick.back or REVERSE_PATH[kick.via]
    return [first] + [v for v in WINDUP_PATHS if v != first]


def windup_waypoints(via, here, ready, rise):
    """The flying foot's poses on its way from `here` (the pose at the windup's start) to `ready` (the
    kick-ready pose), ready included: straight there, or sideways first (keeping x), or forward/back
    first (keeping y), at the height `rise`."""
    if via == "direct":
        return [ready]
    waypoint = np.array(ready, float)
    waypoint[2] = max(rise, ready[2])
    waypoint[0 if via == "sideways_first" else 1] = here[0 if via == "sideways_first" else 1]
    return [waypoint, ready]

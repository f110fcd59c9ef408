"""The CoM held off the stabilizing point, toward the ball, in single support.

The plan balances the trunk so that the centre of mass lies over the stabilizing point (near the support
sole's middle: the paper's target "near the center of the foot"). For a ball beyond what the flying
leg reaches from there — far ahead, or beside the flying foot kicked inward across the body — the
hips stand too far from it, although the support sole would carry the CoM nearer its edge: moving the
CoM toward the ball moves the trunk, and with it the flying leg's hip, the same way. The search's late
passes (search.LATE_PASSES), tried only when every other pass found no kick, hold the CoM over a point
moved from the stabilizing point toward the ball, a fraction (max_com_shift) of the way to the support
plate's edge: the stabilizer then tracks that CoM as it tracks every planned CoM. The kick's
follow-through carries the CoM further toward the ball (the trunk is held through the kick):
com_verdict keeps it com_margin inside the support foot's cleats, in every pass. Plain Python."""
import numpy as np

from .servo_checks import Verdict


def edge_distance(centre, half, origin, u):
    """How far from `origin` along the unit vector u the rectangle (centre, half extents) ends; 0 when
    origin lies outside it."""
    rel = np.asarray(origin, float) - np.asarray(centre, float)
    if np.any(np.abs(rel) > half + 1e-12):
        return 0.0
    t = np.inf
    for axis in (0, 1):
        if abs(u[axis]) > 1e-12:
            t = min(t, ((half[axis] if u[axis] > 0 else -half[axis]) - rel[axis]) / u[axis])
    return float(t) if np.isfinite(t) else 0.0


def shifted_target(plate, stabilizing, ball, fraction):
    """The CoM's target (x, y, support sole frame): from the stabilizing point toward the ball (its
    centre, same frame), `fraction` of the way to the support plate's edge; the stabilizing point
    itself when fraction <= 0 or the ball is over it."""
    stabilizing = np.asarray(stabilizing, float)
    d = np.asarray(ball, float)[:2] - stabilizing
    n = float(np.linalg.norm(d))
    if fraction <= 0.0 or n < 1e-9:
        return stabilizing
    u = d / n
    half = np.array([plate.half_length, plate.half_width])
    return stabilizing + min(fraction, 1.0) * edge_distance(plate.centre, half, stabilizing, u) * u


def com_verdict(com_model, robot, params, support, trunk, feet):
    """Whether the planned CoM keeps params.com_margin of the cleats' half extents inside the support
    foot's cleats (the rectangle of its pressure cells, where the stabilizer can put the centre of
    pressure) with the trunk at `trunk` (4x4) and the flying foot at each of `feet` ({name: 4x4}, the
    kick's poses: the trunk is held through the kick, so the follow-through carries the CoM toward the
    ball, the further from the cleats' middle the further the late passes hold it). A Verdict
    (servo_checks)."""
    plate = robot.plate(support)
    half = np.array([robot.cleat_x, robot.cleat_y], float)
    allowed = 1.0 - params.com_margin
    worst, where, at = -1.0, "", None
    for name, foot in feet.items():
        com = com_model(support, trunk, foot)
        if com is None:
            continue
        share = float(np.max(np.abs(np.asarray(com[:2], float) - plate.centre) / half))
        if share > worst:
            worst, where, at = share, name, com
    if worst <= allowed:
        return Verdict(True)
    room = float(np.min(half - np.abs(np.asarray(at[:2], float) - plate.centre)))
    return Verdict(False, "the centre of mass would come %.0f%% of the way from the support foot's middle to its "
                   "cleats (%.0f mm inside them) at the kick's %s pose, past the %.0f%% com_margin allows"
                   % (100 * worst, 1000 * room, where.replace("_", " "), 100 * allowed), "balance",
                   badness=worst - allowed)

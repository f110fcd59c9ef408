"""The legs apart on a robot whose servos' zeros are off: a servo's encoder reads its joint's angle plus
an unknown offset (its calibration), so the motor holds the joint that far from the command, and the
legs stand where no planned pose put them. Measured: a randomized simulated robot (joint zeros within
±1.5 deg) kicked a plan whose legs kept 12.2 mm apart; the commanded joints kept 10.5 mm (the
stabilizer), the joints as the motors held them -3.3 mm (their zeros: -13.7 mm, the knee's 1.8 deg
alone -7 mm); the servos' lag changed nothing (tools/leg_gap.py). The legs touched in 155 ticks.

Joint zeros off independently, each uniformly within ±joint_zero_error (the robot YAML), move the
legs' distance by g . e to first order (g: the distance's gradient over the 12 leg joints), whose
standard deviation is joint_zero_error / sqrt(3) x |g|. The search (search.FootSearch.slowed) asks it
of every whole plan that passed everything else: a plan whose legs keep ZERO_ERROR_SIGMAS of those
apart where they come closest (they touch on fewer than 1 in 700 such robots) is kicked; one that
does not is kept, and the search goes on; when the pass (or the shorter stretch's retry) finds no
other, its first kept one (the preferred foot's first) is the kick, before later passes are tried
(feet_search.fallback): the goals planned are the same as without the margin, only their plans may
differ.

Feasibility inherits ZeroErrorCheck; it needs `servos.leg_distances` and `servos.leg_distance` (the IK
library's model)."""
import math

import numpy as np

from .servo_checks import Verdict

ZERO_ERROR_SIGMAS = 3.0


def distance_spread(leg_distances, angles, error):
    """(the legs' distance (M,), its standard deviation (M,)) at M poses (M, 12 leg angles) when every
    joint's zero is off uniformly within ±error, independently: error / sqrt(3) x the distance's
    gradient's length, the gradient by differences of `error` along each joint (the distance's change
    at an error that size, where the closest pair may change). One call of leg_distances for all."""
    angles = np.asarray(angles, float).reshape(-1, 12)
    m = len(angles)
    stepped = np.repeat(angles, 12, axis=0) + error * np.tile(np.eye(12), (m, 1))
    d = np.asarray(leg_distances(np.concatenate([angles, stepped]))[0], float)
    base, moved = d[:m], d[m:].reshape(m, 12)
    grad = (moved - base[:, None]) / error
    return base, error / math.sqrt(3.0) * np.linalg.norm(grad, axis=1)


def closest_poses(distances):
    """The indices of the poses where the legs come closest: each local minimum of the distance along
    the samples (a plateau once), nearest first."""
    d = np.asarray(distances, float)
    if len(d) < 3:
        return list(np.argsort(d))
    left = np.concatenate([[np.inf], d[:-1]])
    right = np.concatenate([d[1:], [np.inf]])
    minima = np.flatnonzero((d <= left) & (d < right))
    return list(minima[np.argsort(d[minima])])


class ZeroErrorCheck:
    """The mixin of feasibility.Feasibility: `self.params` (joint_zero_error, min_leg_distance),
    `self.servos` (leg_distances, joint_names)."""

    def zero_error_verdict(self, samples, angles, rows=None) -> Verdict:
        """The legs apart at ZERO_ERROR_SIGMAS of what the joints' zero errors do to their distance, at
        the poses where they come closest (each local minimum of their distance; the nearest first,
        on while one is nearer than twice the largest margin yet asked). rows: the samples to weigh
        (their indices; default all). Passes with joint_zero_error 0 or without the model."""
        error = float(getattr(self.params, "joint_zero_error", 0.0))
        many = getattr(self.servos, "leg_distances", None)
        if error <= 0.0 or many is None or angles is None or not len(samples):
            return Verdict(True)
        rows = list(range(len(samples))) if rows is None else list(rows)
        if not rows:
            return Verdict(True)
        d = np.asarray(many(np.asarray(angles, float)[rows])[0], float)
        asked = 0.0
        for k in closest_poses(d):
            if asked > 0.0 and d[k] >= 2.0 * asked:
                break
            dist, sd = distance_spread(many, np.asarray(angles, float)[rows[k]][None], error)
            margin = ZERO_ERROR_SIGMAS * float(sd[0])
            asked = max(asked, margin)
            if float(dist[0]) < margin:
                i = rows[k]
                _, left, right = self.servos.leg_distance(np.asarray(angles, float)[i])
                s = samples[i]
                return Verdict(False, "%s and %s would keep only %.3f m apart in phase %s (t=%.2f s), where "
                               "joint zeros %.1f deg off move them %.3f m (%g standard deviations)"
                               % (left, right, float(dist[0]), s.phase, s.t - samples[0].t, math.degrees(error),
                                  margin, ZERO_ERROR_SIGMAS), "collision", i / max(len(samples), 1),
                               phase=s.phase, badness=margin - float(dist[0]))
        return Verdict(True)

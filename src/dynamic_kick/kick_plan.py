"""The data of a kick: the goal, a planned kick (quintic splines of the trunk and the flying foot in the
support sole's frame, its phases and contact), samples of it, and the two ways a goal is refused.

Plain data and sampling, no planning: the engine makes KickPlans, the controller runs them."""
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np

from .geometry import pose_matrices, pose_matrix
from .spline import PoseSpline

PHASES = ("trunk_to_support", "raise_foot", "windup", "kick", "move_back", "lower_foot", "trunk_back")
# Phases in which a new goal can still re-aim the flying foot (it has not touched the ball yet).
REPLANNABLE_PHASES = PHASES[:3]


@dataclass
class KickGoal:
    """A goal in base_footprint: ball centre (x, y), kick direction yaw (rad), ball speed (m/s); a
    rolling ball's velocity (m/s; the ball is at (x, y) at `stamp`, None: when the goal is planned),
    and the distance the kicked ball should roll (m; 0: kick_speed says how hard)."""
    ball_x: float
    ball_y: float
    kick_yaw: float
    kick_speed: float
    ball_vx: float = 0.0
    ball_vy: float = 0.0
    kick_distance: float = 0.0
    stamp: Optional[float] = None


class GoalRejected(Exception):
    """The goal itself is bad (not a number, out of the kickable area, too fast)."""


class GoalUnreachable(Exception):
    """The goal is sane but neither foot can kick it."""


@dataclass
class KickSample:
    t: float
    phase: str
    support: str
    trunk: np.ndarray          # base_link in the support sole frame (4x4)
    flying_foot: np.ndarray    # flying sole in the support sole frame (4x4)
    done: bool


@dataclass
class KickPlan:
    goal: KickGoal
    support: str
    kicking_foot: str
    trunk: PoseSpline
    foot: PoseSpline
    phases: List[Tuple[str, float, float]]
    t_contact: float
    ball: np.ndarray                 # ball centre in the support sole frame (x, y)
    direction: np.ndarray            # unit kick direction in the support sole frame
    kick_ready_point: np.ndarray     # Eq. (2), support sole frame
    foot_velocity: float             # flying foot speed through the contact
    footprint: np.ndarray = field(default=None)   # base_footprint in the support sole frame (4x4)
    # where the plan expects the CoM relative to base_link (x, y), as (t, xy) keyframes: the
    # stabilizer drives the measured CoM to trunk(t) + com_bias_at(t)
    com_bias_frames: List[Tuple[float, np.ndarray]] = field(default_factory=list)
    # a rolling ball's predicted motion (ball_motion.BallMotion, base_footprint), None for a lying one
    ball_motion: Optional[object] = None
    # a safe end in a hurry (the balance lost: stop_plan): the foot meets the ground at its own speed
    hurried: bool = False
    # the search's pass that planned it (search.PASSES, LATE_PASSES: what defines its trunk, the CoM's
    # target, the stretch), so that a new goal is replanned with the same trunk (feet_search.replan_foot);
    # None: not planned by a search (the first pass's trunk)
    search_pass: Optional[dict] = None

    def first_step_delay(self, t) -> float:
        """How much later the plan must start when its first control step comes at t: a plan that
        waits for a rolling ball absorbs the delay in its wait (its contact time stays), others move."""
        start = self.phases[1][1] if self.phases and self.phases[0][0] == "wait" else self.start_time
        return max(0.0, t - start)

    @property
    def start_time(self):
        return self.phases[0][1]

    @property
    def end_time(self):
        return self.phases[-1][2]

    def phase_at(self, t):
        for name, t0, t1 in self.phases:
            if t < t1:
                return name
        return "done"

    def phase_times(self, name):
        """(start, end) of the named phase, or None when the plan has no such phase."""
        for n, t0, t1 in self.phases:
            if n == name:
                return t0, t1
        return None

    def shift(self, dt: float):
        """Move the whole plan dt later (a kick planned from a standing robot starts when the control
        loop first runs it, however long the planning took)."""
        self.trunk.shift(dt)
        self.foot.shift(dt)
        self.phases = [(name, t0 + dt, t1 + dt) for name, t0, t1 in self.phases]
        self.t_contact += dt
        self.com_bias_frames = [(t + dt, xy) for t, xy in self.com_bias_frames]

    def com_bias_at(self, t) -> np.ndarray:
        """Linear between the keyframes, held outside them."""
        frames = self.com_bias_frames
        if not frames:
            return np.zeros(2)
        if t <= frames[0][0]:
            return np.asarray(frames[0][1], float)
        for (t0, a), (t1, b) in zip(frames, frames[1:]):
            if t <= t1:
                u = (t - t0) / (t1 - t0)
                return np.asarray(a, float) + u * (np.asarray(b, float) - np.asarray(a, float))
        return np.asarray(frames[-1][1], float)

    def sample(self, t) -> KickSample:
        return KickSample(t=t, phase=self.phase_at(t), support=self.support,
                          trunk=pose_matrix([s.sample(t) for s in self.trunk.splines]),
                          flying_foot=pose_matrix([s.sample(t) for s in self.foot.splines]),
                          done=t >= self.end_time)

    def samples(self, step=0.02, ts=None):
        """Samples every `step` s from start to end (or at the times ts)."""
        if ts is None:
            ts = np.arange(self.start_time, self.end_time, step).tolist() + [self.end_time]
        ts = np.asarray(ts, float)
        trunks = pose_matrices(self.trunk.sample_array(ts))
        feet = pose_matrices(self.foot.sample_array(ts))
        ends = np.array([t1 for _name, _t0, t1 in self.phases])
        names = [name for name, _t0, _t1 in self.phases] + ["done"]
        phase_index = np.searchsorted(ends, ts, side="right").tolist()
        end, support = self.end_time, self.support
        # Python floats and ints (tolist), not a numpy scalar per sample
        return Samples([KickSample(t, names[i], support, trunk, foot, t >= end)
                        for t, i, trunk, foot in zip(ts.tolist(), phase_index, trunks, feet)], trunks, feet)


class Samples(list):
    """A plan's KickSamples (a list), with their trunks and flying feet as the (N, 4, 4) arrays they
    are views of, so that the checks need not stack them again."""

    def __init__(self, samples, trunks, feet):
        super().__init__(samples)
        self.trunks, self.feet = trunks, feet


def dedupe(frames):
    """Drop keyframes that repeat the previous time (phases of zero length)."""
    out = []
    for f in frames:
        if out and f[0] <= out[-1][0] + 1e-9:
            out[-1] = f if len(f) >= len(out[-1]) else out[-1]
            continue
        out.append(f)
    return out

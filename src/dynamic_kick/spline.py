"""Quintic splines: each segment meets position, velocity and acceleration at both of its keyframes,
so a spline through keyframes is C2 continuous (no jumps in acceleration, which servos cannot follow)."""
import bisect
from dataclasses import dataclass
from typing import List, Optional, Sequence

import numpy as np


@dataclass
class Keyframe:
    t: float
    pos: float
    vel: float = 0.0
    acc: float = 0.0


def quintic_coefficients(p0, v0, a0, p1, v1, a1, T):
    """Coefficients c0..c5 of p(s) = sum c_i s^i on s in [0, T] meeting both boundary triples. The
    boundary values may be arrays (several axes of one segment at once, T a number)."""
    return _quintic(p0, v0, a0, p1, v1, a1, T, T * T, T ** 3, T ** 4, T ** 5)


def _quintic(p0, v0, a0, p1, v1, a1, T, T2, T3, T4, T5):
    """quintic_coefficients with T's powers given (arrays of segments: the powers computed per number,
    as quintic_coefficients does, so that every coefficient is the same to the last bit)."""
    c0, c1, c2 = p0, v0, a0 / 2.0
    dp = p1 - (c0 + c1 * T + c2 * T2)
    dv = v1 - (c1 + 2 * c2 * T)
    da = a1 - 2 * c2
    c3 = (10 * dp - 4 * dv * T + 0.5 * da * T2) / T3
    c4 = (-15 * dp + 7 * dv * T - da * T2) / T4
    c5 = (6 * dp - 3 * dv * T + 0.5 * da * T2) / T5
    return (c0, c1, c2, c3, c4, c5)


class QuinticSpline:
    """One axis through keyframes; holds the first/last keyframe outside their time range."""

    def __init__(self, keyframes: Sequence[Keyframe]):
        if not keyframes:
            raise ValueError("a spline needs at least one keyframe")
        self._keyframes: Optional[List[Keyframe]] = list(keyframes)
        self.times = [k.t for k in self._keyframes]
        if any(b.t <= a.t for a, b in zip(self._keyframes, self._keyframes[1:])):
            raise ValueError("keyframe times must increase: %s" % self.times)
        self.coeffs = [quintic_coefficients(a.pos, a.vel, a.acc, b.pos, b.vel, b.acc, b.t - a.t)
                       for a, b in zip(self._keyframes, self._keyframes[1:])]
        first, last = self._keyframes[0], self._keyframes[-1]
        self._ends = ((first.pos, first.vel, first.acc), (last.pos, last.vel, last.acc))

    @property
    def keyframes(self) -> List[Keyframe]:
        """The keyframes; a restored spline (restored, unpickled) makes them when first asked (sampling
        needs only the times, the coefficients and the ends: the plan is unpickled on the goal's way to
        its first command)."""
        if self._keyframes is None:
            self._keyframes = [Keyframe(*row) for row in self._rows]
        return self._keyframes

    def rows(self) -> list:
        """The keyframes as rows (t, pos, vel, acc); a restored spline's own rows (no Keyframe made)."""
        if self._keyframes is None:
            return self._rows
        return [(k.t, k.pos, k.vel, k.acc) for k in self._keyframes]

    def __getstate__(self):
        # compact for the planner process's pipe: arrays, not one Keyframe object per value
        return {"frames": np.array(self.rows(), float),
                "coeffs": np.array(self.coeffs, float).reshape(-1, 6)}

    def __setstate__(self, state):
        # tolist: Python floats at once (the plan is unpickled on the goal's way to its first command)
        self._restore(state["frames"].tolist(), state["coeffs"].tolist())

    @classmethod
    def restored(cls, frames, coeffs) -> "QuinticSpline":
        """The spline of these keyframe rows (t, pos, vel, acc) and segment coefficients as they were
        computed (lists of Python floats; PoseSpline's pickled form), nothing recomputed."""
        spline = cls.__new__(cls)
        spline._restore(frames, coeffs)
        return spline

    def _restore(self, frames, coeffs):
        self._keyframes, self._rows = None, frames          # rows (t, pos, vel, acc): keyframes when asked
        self.times = [row[0] for row in frames]
        self.coeffs = [tuple(c) for c in coeffs]
        first, last = frames[0], frames[-1]
        self._ends = (tuple(first[1:4]), tuple(last[1:4]))

    def shift(self, dt: float):
        """Move the whole spline dt later in time (the segments' shapes do not change)."""
        self._keyframes = [Keyframe(k.t + dt, k.pos, k.vel, k.acc) for k in self.keyframes]
        self.times = [t + dt for t in self.times]
        self.__dict__.pop("_time_array", None)

    def sample_array(self, ts) -> np.ndarray:
        """Positions at many times at once (numpy; the plan's checks sample whole trajectories)."""
        ts = np.asarray(ts, float)
        (first, _, _), (last, _, _) = self._ends
        if len(self.times) == 1:
            return np.full(ts.shape, first)
        if not hasattr(self, "_time_array"):     # shift() drops the times
            self._coeff_array = np.array(self.coeffs)
            self._time_array = np.array(self.times)
        i = np.clip(np.searchsorted(self._time_array, ts, side="right") - 1, 0, len(self.coeffs) - 1)
        s = ts - self._time_array[i]
        c = self._coeff_array[i]
        out = c[:, 0] + s * (c[:, 1] + s * (c[:, 2] + s * (c[:, 3] + s * (c[:, 4] + s * c[:, 5]))))
        out = np.where(ts <= self.times[0], first, out)
        return np.where(ts >= self.times[-1], last, out)

    def _segment(self, t):
        i = bisect.bisect_right(self.times, t) - 1
        return min(max(i, 0), len(self.coeffs) - 1)

    def sample(self, t: float, derivative: int = 0) -> float:
        times = self.times
        if len(times) == 1 or t <= times[0]:
            return self._ends[0][derivative]
        if t >= times[-1]:
            return self._ends[1][derivative]
        i = self._segment(t)
        s = t - self.times[i]
        c = self.coeffs[i]
        if derivative == 0:
            return c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))))
        if derivative == 1:
            return c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])))
        return 2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]))


class PoseSpline:
    """A pose (x, y, z, roll, pitch, yaw) as six quintic splines on shared keyframe times.

    Keyframes are (t, pose6, vel6, acc6); velocities and accelerations default to zero (the pose is at
    rest there)."""

    AXES = ("x", "y", "z", "roll", "pitch", "yaw")

    def __init__(self, keyframes):
        frames = []
        for k in keyframes:
            t, pos = k[0], np.asarray(k[1], float)
            vel = np.asarray(k[2], float) if len(k) > 2 and k[2] is not None else np.zeros(6)
            acc = np.asarray(k[3], float) if len(k) > 3 and k[3] is not None else np.zeros(6)
            frames.append((t, pos, vel, acc))
        if not frames:
            raise ValueError("a spline needs at least one keyframe")
        times = [f[0] for f in frames]
        if any(b <= a for a, b in zip(times, times[1:])):
            raise ValueError("keyframe times must increase: %s" % times)
        # the six axes' segments at once (numpy), each coefficient as QuinticSpline computes it
        pos, vel, acc = (np.array([f[i] for f in frames]) for i in (1, 2, 3))      # (K, 6) each
        T = [b - a for a, b in zip(times, times[1:])]
        powers = [np.array(v, float)[:, None] for v in (T, [t * t for t in T], [t ** 3 for t in T],
                                                          [t ** 4 for t in T], [t ** 5 for t in T])]
        coeffs = np.stack(_quintic(pos[:-1], vel[:-1], acc[:-1], pos[1:], vel[1:], acc[1:], *powers),
                          axis=2) if T else np.zeros((0, 6, 6))                       # (K-1, 6 axes, 6)
        rows = np.concatenate([np.broadcast_to(np.array(times, float)[:, None, None], (len(times), 6, 1)),
                               pos[:, :, None], vel[:, :, None], acc[:, :, None]], axis=2)   # (K, 6, 4)
        frame_lists, coeff_lists = rows.transpose(1, 0, 2).tolist(), coeffs.transpose(1, 0, 2).tolist()
        self.splines = [QuinticSpline.restored(frame_lists[i], coeff_lists[i]) for i in range(6)]
        if T:        # sample_array's arrays, as it would build them from the splines
            self._arrays = (np.array(times, float), coeffs, pos[0].copy(), pos[-1].copy())
        # __getstate__'s arrays, as it would build them from the splines (until a shift)
        self._packed = (np.ascontiguousarray(rows.transpose(1, 0, 2)), np.ascontiguousarray(coeffs.transpose(1, 0, 2)))
        self.start_time = frames[0][0]
        self.end_time = frames[-1][0]

    def sample(self, t: float, derivative: int = 0) -> np.ndarray:
        return np.array([s.sample(t, derivative) for s in self.splines])

    def __getstate__(self):
        # compact for the planner process's pipe (the plan crosses it on the goal's way to its first
        # command): the six axes' keyframes and coefficients as two arrays, not two per axis; without
        # sample_array's cache (rebuilt when next needed)
        state = {k: v for k, v in self.__dict__.items() if k not in ("_arrays", "splines", "_packed")}
        if "_packed" in self.__dict__:
            state["frames"], state["coeffs"] = self._packed
            return state
        state["frames"] = np.array([s.rows() for s in self.splines], float)
        state["coeffs"] = np.array([s.coeffs for s in self.splines], float).reshape(len(self.splines), -1, 6)
        return state

    def __setstate__(self, state):
        state = dict(state)
        frames, coeffs = state.pop("frames").tolist(), state.pop("coeffs").tolist()
        self.__dict__.update(state)
        self.splines = [QuinticSpline.restored(f, c) for f, c in zip(frames, coeffs)]

    def shift(self, dt: float):
        for s in self.splines:
            s.shift(dt)
        self.start_time += dt
        self.end_time += dt
        self.__dict__.pop("_arrays", None)
        self.__dict__.pop("_packed", None)

    def sample_array(self, ts) -> np.ndarray:
        """(len(ts), 6) poses; the six axes at once (they share their keyframe times)."""
        ts = np.asarray(ts, float)
        first = self.splines[0]
        if len(first.times) == 1:
            return np.stack([s.sample_array(ts) for s in self.splines], axis=1)
        if "_arrays" not in self.__dict__:       # shift() drops them
            self._arrays = (np.array(first.times), np.stack([np.array(s.coeffs) for s in self.splines], axis=1),
                            np.array([s._ends[0][0] for s in self.splines]),
                            np.array([s._ends[1][0] for s in self.splines]))
        times, coeffs, start, end = self._arrays              # coeffs: (segments, 6 axes, 6)
        i = np.clip(np.searchsorted(times, ts, side="right") - 1, 0, len(coeffs) - 1)
        u = (ts - times[i])[:, None]
        c = coeffs[i]
        out = c[..., 0] + u * (c[..., 1] + u * (c[..., 2] + u * (c[..., 3] + u * (c[..., 4] + u * c[..., 5]))))
        out = np.where((ts <= times[0])[:, None], start[None, :], out)
        return np.where((ts >= times[-1])[:, None], end[None, :], out)

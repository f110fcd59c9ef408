"""The kick teams use instead of a dynamic one (the paper's Sect. 2.1): fixed joint keyframes,
interpolated and played back, the same whatever the goal says. The benchmark's baseline.

Keyframes are a YAML file (`scripts/record_animation_kick` records one from a dynamic kick of the
ball straight in front of the right foot, the case such an animation is tuned for). Plain Python.
"""
from dataclasses import dataclass
from typing import Dict, List

import yaml

from .spline import Keyframe, QuinticSpline


@dataclass
class Animation:
    kicking_foot: str
    keyframes: List[tuple]            # (t, {joint: angle}) with t from 0, increasing
    tuned_for: dict = None            # the goal it was recorded for (documentation only)

    @classmethod
    def load(cls, path):
        with open(path) as f:
            d = yaml.safe_load(f)
        frames = [(float(k["t"]), {n: float(a) for n, a in k["joints"].items()}) for k in d["keyframes"]]
        return cls(kicking_foot=d["kicking_foot"], keyframes=frames, tuned_for=d.get("tuned_for"))

    def save(self, path, comment=""):
        d = {"kicking_foot": self.kicking_foot, "tuned_for": self.tuned_for,
             "keyframes": [{"t": round(t, 4), "joints": {n: round(a, 5) for n, a in j.items()}}
                           for t, j in self.keyframes]}
        with open(path, "w") as f:
            f.write("".join("# %s\n" % line for line in comment.splitlines()))
            yaml.safe_dump(d, f, sort_keys=False)

    @property
    def duration(self):
        return self.keyframes[-1][0]

    def splines(self) -> Dict[str, QuinticSpline]:
        """One quintic per joint through the keyframes; the velocity at an inner keyframe is the
        slope between its neighbours (Catmull-Rom), zero at the first and last, so the foot keeps
        moving through the kick's keyframes as it did when recorded."""
        times = [t for t, _ in self.keyframes]
        out = {}
        for name in self.keyframes[0][1]:
            q = [j[name] for _, j in self.keyframes]
            vel = [0.0] + [(q[i + 1] - q[i - 1]) / (times[i + 1] - times[i - 1])
                           for i in range(1, len(q) - 1)] + [0.0]
            out[name] = QuinticSpline([Keyframe(t, a, v) for t, a, v in zip(times, q, vel)])
        return out


class AnimationKick:
    """Plays an Animation in a simulation run (the start/joint_goals protocol of sim_kick.run_kick):
    it accepts every goal and kicks the same way."""

    def __init__(self, animation: Animation):
        self.animation = animation
        self._splines = animation.splines()
        self.t0 = None

    def start(self, goal, sensors):
        self.t0 = sensors.t
        return self.animation.kicking_foot, self.animation.duration

    def joint_goals(self, sensors):
        if self.t0 is None:
            return None
        t = sensors.t - self.t0
        if t > self.animation.duration:
            self.t0 = None
            t = self.animation.duration
        return {name: s.sample(t) for name, s in self._splines.items()}

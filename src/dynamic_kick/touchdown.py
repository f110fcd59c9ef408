"""Touchdown of the flying foot: lower_foot ends when the foot's pressure cells load, not on the clock.

A real robot's joint zeros are off by a degree or two, so the flying foot meets the ground a few
millimetres before or after the plan says. Touching early, the plan would go on pressing the foot
down and lever the robot off its support foot; touching late, the trunk would start back over a
foot still in the air and tip the robot. So, in lower_foot:

- the last `touchdown_depth` above the ground, the foot comes down at no more than `touchdown_speed`
  (the plan's clock runs slower there), so it meets the ground softly wherever it meets it (not a
  hurried plan's: the balance is lost, the foot goes down at once, stop_plan.py);
- the foot loads (its cells carry `touchdown_load` of the robot's weight in two readings in a row)
  within touchdown_depth of the ground, before the phase's end: it stops where it is (its height is held for the rest of the kick) and
  trunk_back starts at once (the plan moves earlier by what is left of lower_foot);
- the phase ends without a load: the plan's clock waits at lower_foot's end while the foot goes on
  down at `touchdown_speed`, at most `touchdown_depth` below the plan, then trunk_back starts on the
  load -- or, with no load by then (a dead sensor, a hole), after touchdown_depth / touchdown_speed
  plus `touchdown_wait`, as planned;
- without fresh pressure (none, or older than the stabilizer's pressure_timeout), or with cells that
  read a load while the foot is still high in the air (they cannot tell the ground), the plan's timing.

Plain Python; the controller calls `update` once per control step, before it samples the plan.
"""
from dataclasses import dataclass
from typing import Optional

TOUCHDOWN_READINGS = 2       # loaded readings in a row that count as a touchdown (one is noise)


@dataclass
class TouchdownState:
    dz: float = 0.0                  # m added to the flying foot's planned height (negative: lower)
    waiting: bool = False            # the plan's clock waits at lower_foot's end (the foot goes on down)
    touched: Optional[str] = None    # how lower_foot ended: "early", "on time", "late", "no load",
                                     # "no pressure", "loaded in the air"


class Touchdown:
    def __init__(self, params, weight: float):
        """params: the engine's KickParams (touchdown_load, _depth, _speed, _wait); weight in N."""
        self.params = params
        self.threshold = params.touchdown_load * weight
        self.reset()

    def reset(self):
        self.state = TouchdownState()
        self.plan = None
        self.loaded_readings = 0
        self.last_stamp = None
        self.extra_time = 0.0        # s the clock has waited at lower_foot's end

    def update(self, plan, t: float, dt: float, load: Optional[float], stamp: Optional[float],
               fresh: bool) -> TouchdownState:
        """One control step at time t (dt since the last): `load` the flying foot's cells' sum (N) or
        None, `stamp` that reading's time, `fresh` whether it is new enough to act on. Moves the plan
        (KickPlan.shift) when lower_foot ends early or waits."""
        if plan is not self.plan:
            # a new plan (a cancel's stop plan): a foot already down stays where it was held
            dz, touched = self.state.dz, self.state.touched
            self.reset()
            self.plan = plan
            if touched is not None:
                self.state.dz, self.state.touched = dz, touched
        s = self.state
        span = plan.phase_times("lower_foot")
        if s.touched is not None or span is None or t < span[0]:
            return s
        t0, t1 = span
        if not fresh or load is None:
            if t >= t1:
                s.touched, s.waiting = "no pressure", False
            return s
        p = self.params
        z = plan.foot.splines[2]
        height = z.sample(t) - z.sample(t1)      # the plan's foot above where it ends
        if self.last_stamp is None and load >= self.threshold and height > p.touchdown_depth:
            # loaded while the foot is still high in the air: the cells do not tell the ground
            s.touched = "loaded in the air"
            return s
        if stamp != self.last_stamp:       # a reading counts once, however many steps it serves
            self.last_stamp = stamp
            near = height <= p.touchdown_depth
            self.loaded_readings = self.loaded_readings + 1 if load >= self.threshold and near else 0
        if self.loaded_readings >= TOUCHDOWN_READINGS:
            if t < t1:
                # down early: the foot stays at this height, trunk_back begins now
                s.dz, s.touched = float(height), "early"
                plan.shift(t - t1)
            else:
                s.touched = "late" if s.waiting else "on time"
            s.waiting = False
            return s
        if t < t1:
            self._approach(plan, t, dt, t1)
            return s
        # the phase is over and the foot carries nothing: it goes on down, the clock waits
        limit = p.touchdown_depth / max(p.touchdown_speed, 1e-6) + p.touchdown_wait
        if self.extra_time + dt > limit:
            s.touched, s.waiting = "no load", False
            return s
        s.waiting = True
        wait = t - t1
        plan.shift(wait)
        self.extra_time += wait
        s.dz = -min(p.touchdown_depth, p.touchdown_speed * self.extra_time)
        return s

    def _approach(self, plan, t, dt, t1):
        """The last touchdown_depth above the ground at no more than touchdown_speed: the plan's clock
        runs slower there (the foot meets the ground softly, wherever it is)."""
        p = self.params
        z = plan.foot.splines[2]
        height = z.sample(t) - z.sample(t1)
        speed = abs(z.sample(t, 1))
        if dt <= 0 or plan.hurried or height > p.touchdown_depth or speed <= p.touchdown_speed:
            return
        plan.shift(dt * (1.0 - p.touchdown_speed / speed))

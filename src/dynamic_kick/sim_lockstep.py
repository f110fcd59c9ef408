"""The simulation's side of the lockstep with the controller (sim_node's state, without ROS or threads):
whether the simulation waits for an answer to the tick it published, and when a scheduled push of the
robot is due. Plain Python; sim_node holds it under its condition variable.

Lockstep: the first answer (a joint_goals message) engages it; engaged, the simulation publishes tick k
and waits until an answer stamped at or after tick k's time has arrived (a stamp of 0 answers the latest
tick; an answer without joint names -- no kick running -- and a refused one count too). A release (the
service sim/release_lockstep, or an answer missing for the timeout: the controller is gone) lets it run
freely until an answer to a later tick arrives; a message already under way at the release does not
engage it again.

Pushes (sim/push): now, or armed to start a delay after the next kick's first control step -- the first
answer with joint names after answers without (the kick node answers without names while no kick runs).
"""
from typing import Optional, Tuple


class Lockstep:
    def __init__(self, enabled: bool):
        self.enabled = enabled
        self.engaged = False
        self.answered_ns = -1       # the newest answer's stamp (ns), good or refused
        self.released_ns = -1       # the tick at which it was last released
        self.idle = True            # the last answer had no joint names (no kick running)
        self.timeouts = 0

    def answer(self, stamp_ns: int, has_names: bool, latest_tick_ns: int) -> bool:
        """An answer arrived (stamp 0: to the latest tick). True when it is a kick's first control step
        (joint names after answers without)."""
        kick_start = has_names and self.idle
        self.idle = not has_names
        if self.enabled and (stamp_ns == 0 or stamp_ns > self.released_ns):
            self.engaged = True
        self.answered_ns = max(self.answered_ns, stamp_ns if stamp_ns > 0 else latest_tick_ns)
        return kick_start

    def waits(self, tick_ns: int) -> bool:
        """Whether the simulation waits before the tick after `tick_ns`: engaged and not yet answered."""
        return self.engaged and self.answered_ns < tick_ns

    def release(self, tick_ns: int) -> bool:
        """Run freely from `tick_ns` on until an answer to a later tick; whether it was engaged."""
        was, self.engaged, self.released_ns = self.engaged, False, tick_ns
        return was

    def time_out(self, tick_ns: int):
        """No answer to `tick_ns` came in time: released, and counted."""
        self.timeouts += 1
        self.release(tick_ns)


Push = Tuple[Tuple[float, float, float], float]     # (force N in the world, duration s)


class PushSchedule:
    def __init__(self):
        self.armed = None           # (force, duration, delay after the next kick's first step)
        self.at = None              # (sim time, force, duration)

    def now(self, force, duration):
        self.at, self.armed = (0.0, tuple(force), duration), None

    def after_kick_start(self, force, duration, delay):
        self.armed, self.at = (tuple(force), duration, delay), None

    def kick_started(self, t: float):
        """The next kick's first control step, stamped `t` (sim time): an armed push counts from it."""
        if self.armed is not None:
            force, duration, delay = self.armed
            self.at, self.armed = (t + delay, force, duration), None

    def due(self, t: float, time_step: float) -> Optional[Push]:
        """The push to start at this tick (sim time `t`), once, or None."""
        if self.at is not None and t >= self.at[0] - time_step / 2:
            (_, force, duration), self.at = self.at, None
            return force, duration
        return None

    def clear(self):
        self.armed = self.at = None

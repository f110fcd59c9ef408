"""Where the milliseconds of a goal go, from the client's send to the first joint goal (or to the
answer of a goal that does not kick). Plain Python, no ROS.

The kick node stamps each stage of a goal's path (`GoalTimeline.mark`) with `time.monotonic()`, which is
CLOCK_MONOTONIC and so comparable between the processes of one machine: the planner process stamps its
own plan's start and end, a client (perf_benchmark) its send and what it receives. The node publishes
a goal's timeline once on `kick/goal_timing` (a diagnostic_msgs/DiagnosticArray with one status: its
values are `key_values`, read back by `stamps_from_key_values`) when its path is over; `breakdown`
turns the stamps of one goal into the stages' durations, each from the stage that caused it (CAUSE), so
stages that run side by side (the answer and the first command) each get their own figure.
"""
import statistics
import time
from typing import Dict, List, Optional, Tuple

# stage -> the stages it may follow from, the first stamped counts (a refused goal is answered from
# its plan, or from its check), in the order of the path. The node's stages:
#   received       actionlib's goal callback (the goal handed to the goal thread)
#   picked         the goal thread took it up
#   checked        the goal's numbers checked, its frame transformed (tf)
#   snapshot       the node's lock taken, the planning's inputs read
#   plan_start     planning began where it runs (the planner process, or the goal thread)
#   plan_end       planning ended there
#   prepared       the plan (or the refusal) back in the goal thread
#   committed      the plan started in the controller (the node's lock taken again)
#   first_command  the kick's first LegPoses published (kicks only)
#   answered       actionlib told: accepted, or the refusal (UNREACHABLE, REJECTED)
#   reported       the log line and the plan's markers done (after the answer: not on the path)
# and a client's: sent, client_poses (the first kick/leg_poses), client_joint_goal (the first
# joint_goals after it), client_active (the status ACTIVE), client_result (a refused goal's result).
CAUSE = {
    "received": ("sent",),
    "picked": ("received",),
    "checked": ("picked",),
    "snapshot": ("checked",),
    "plan_start": ("snapshot",),
    "plan_end": ("plan_start",),
    "prepared": ("plan_end", "snapshot", "checked"),
    "committed": ("prepared",),
    "first_command": ("committed",),
    "answered": ("committed", "prepared", "checked", "picked"),
    "reported": ("answered",),
    "client_poses": ("first_command",),
    "client_joint_goal": ("client_poses",),
    "client_active": ("answered",),
    "client_result": ("answered",),
}
STAGES = list(CAUSE)
# the stages of a goal's whole path in the node's process (the plan itself is plan_start -> plan_end)
PLAN = ("plan_start", "plan_end")


class GoalTimeline:
    """The stamps (time.monotonic) of one goal's stages; the first stamp of a stage counts."""

    def __init__(self, goal_id: str, received: Optional[float] = None):
        self.goal_id = goal_id
        self.stamps: Dict[str, float] = {}
        self.result = ""                 # accepted, rejected, unreachable or canceled
        self.expects_command = False     # a kick from standing was committed: its first command ends the path
        self.closed = False              # the goal thread is done with it
        self.plan_cpu: Optional[float] = None   # s of CPU the plan took where it ran (its wall: plan_start..end)
        self.plan_wait: Optional[float] = None  # s it waited there, runnable, for a core (planner.run_queue_wait)
        self.mark("received", received)

    def mark(self, stage: str, t: Optional[float] = None):
        if stage not in CAUSE:
            raise ValueError("no goal stage %r (one of %s)" % (stage, ", ".join(STAGES)))
        self.stamps.setdefault(stage, time.monotonic() if t is None else t)

    def has(self, stage: str) -> bool:
        return stage in self.stamps

    @property
    def complete(self) -> bool:
        """The goal's path is over: the goal thread is done and a kick's first command is out."""
        return self.closed and (not self.expects_command or "first_command" in self.stamps)

    def ordered(self) -> Tuple[List[str], List[float]]:
        """(stages, stamps) in the order of the path."""
        stages = [s for s in STAGES if s in self.stamps]
        return stages, [self.stamps[s] for s in stages]

    def key_values(self) -> List[Tuple[str, str]]:
        """The diagnostic status's (key, value) strings: the goal, its result, then each stage's stamp
        in the order of the path (microsecond digits: the stamps are seconds of CLOCK_MONOTONIC)."""
        stages, stamps = self.ordered()
        return ([("goal_id", self.goal_id), ("result", self.result)] +
                [(s, "%.6f" % t) for s, t in zip(stages, stamps)] +
                ([("plan_cpu", "%.6f" % self.plan_cpu)] if self.plan_cpu is not None else []) +
                ([("plan_wait", "%.6f" % self.plan_wait)] if self.plan_wait is not None else []))


def stamps_from_key_values(pairs) -> Tuple[str, Dict[str, object]]:
    """(goal id, {stage: stamp, "result": result, "plan_cpu", "plan_wait": s when given}) from a
    timeline's key_values (any (key, value) pairs)."""
    values = dict(pairs)
    goal_id = values.pop("goal_id", "")
    stamps: Dict[str, object] = {k: float(v) for k, v in values.items() if k in CAUSE}
    stamps["result"] = values.get("result", "")
    for key in ("plan_cpu", "plan_wait"):
        if key in values:
            stamps[key] = float(values[key])
    return goal_id, stamps


def cause_of(stage: str, stamps: Dict[str, float]) -> Optional[str]:
    """The stage `stage` follows from in these stamps, or None."""
    return next((c for c in CAUSE[stage] if c in stamps), None)


def breakdown(stamps: Dict[str, float]) -> Dict[str, float]:
    """{stage: ms since the stage it follows from} for the stages whose cause is stamped too."""
    out = {}
    for stage in STAGES:
        cause = cause_of(stage, stamps) if stage in stamps else None
        if cause is not None:
            out[stage] = (stamps[stage] - stamps[cause]) * 1e3
    return out


def path_ms(stamps: Dict[str, float], end: str) -> Optional[float]:
    """ms from the client's send (else the node's receipt) to `end`, or None."""
    start = stamps.get("sent", stamps.get("received"))
    return None if start is None or end not in stamps else (stamps[end] - start) * 1e3


def not_planning_ms(stamps: Dict[str, float], end: str) -> Optional[float]:
    """The part of the path to `end` that is not the plan itself."""
    whole = path_ms(stamps, end)
    if whole is None or not all(s in stamps for s in PLAN):
        return None
    return whole - (stamps["plan_end"] - stamps["plan_start"]) * 1e3


def medians(goals: List[Dict[str, float]]) -> Dict[str, Tuple[float, int]]:
    """{stage: (median ms over the goals that have it, how many)} of the goals' breakdowns."""
    per: Dict[str, List[float]] = {}
    for stamps in goals:
        for stage, ms in breakdown(stamps).items():
            per.setdefault(stage, []).append(ms)
    return {stage: (statistics.median(per[stage]), len(per[stage])) for stage in STAGES if stage in per}


def causes(goals: List[Dict[str, float]]) -> Dict[str, str]:
    """{stage: the stage it followed from in the first of the goals that has it}."""
    out: Dict[str, str] = {}
    for stamps in goals:
        for stage in STAGES:
            if stage in stamps and stage not in out and cause_of(stage, stamps) is not None:
                out[stage] = cause_of(stage, stamps)
    return out


def format_breakdown(goals: List[Dict[str, float]], end: str, label: str = "") -> List[str]:
    """Lines for a report: each stage's median (ms, from the stage it follows from), the whole path to
    `end` and the part of it that is not the plan."""
    lines = []
    cause = causes(goals)
    for stage, (ms, n) in medians(goals).items():
        lines.append("%s%-18s %8.2f ms  (from %s; n=%d)" % (label, stage, ms, cause[stage], n))
    for name, fn in (("whole path to " + end, path_ms), ("of it not the plan", not_planning_ms)):
        values = [v for v in (fn(g, end) for g in goals) if v is not None]
        if values:
            lines.append("%s%-18s %8.2f ms  (median, n=%d)" % (label, name, statistics.median(values), len(values)))
    cpu = [1e3 * g["plan_cpu"] for g in goals if g.get("plan_cpu") is not None]
    if cpu:      # the plan's CPU time where it ran (a loaded machine stretches its wall time, not this)
        lines.append("%s%-18s %8.2f ms  (median, n=%d; plan_end's wall %s)" % (
            label, "the plan's CPU", statistics.median(cpu), len(cpu),
            "%.2f ms" % medians(goals)["plan_end"][0] if "plan_end" in medians(goals) else "not stamped"))
    wait = [1e3 * g["plan_wait"] for g in goals if g.get("plan_wait") is not None]
    if wait:     # runnable but not running: the rest of the plan's wall time
        lines.append("%s%-18s %8.2f ms  (median, n=%d; runnable, not running)" % (
            label, "the plan's wait for a core", statistics.median(wait), len(wait)))
    return lines

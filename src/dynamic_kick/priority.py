"""A process's share of a busy machine's cores while a goal is on its way to its first command. Plain
Python (Linux's niceness and autogroups; elsewhere, or without the privilege, nothing changes).

Measured (planner.run_queue_wait, perf_benchmark's "the plan's wait for a core"): on two cores shared
with other work a plan waited as long for a core as it ran (9-56 ms of waiting in 12-73 ms plans at
load 2.6-3.8). Linux shares the CPU between autogroups (one per session: roslaunch starts every node
in a session of its own) before it looks at a process's niceness, so niceness alone changed nothing
against other sessions' load; a session's own autogroup at the same niceness did (the planner's
wait 15 ms -> 0.03 ms at load 6). Lowering niceness needs CAP_SYS_NICE or an RLIMIT_NICE (limits.conf
`nice`)."""
import os
from contextlib import contextmanager


def raise_priority(pid: int, nice: int):
    """Give process pid `nice` steps of niceness against this process's (negative: a larger share of a
    busy core; its threads made later inherit it), and its autogroup (Linux, when pid leads a session
    of its own: the share its session gets against the others) the same: (what was done, for the log;
    (this process's niceness, pid's) when pid may go between them, else None). Lowering niceness needs
    CAP_SYS_NICE or an RLIMIT_NICE (limits.conf `nice`); without them it stays at this process's."""
    mine = os.getpriority(os.PRIO_PROCESS, 0)
    want = max(-20, min(19, mine + nice))
    if nice == 0 or want == mine:
        return "at the node's niceness %d" % mine, None
    try:
        os.setpriority(os.PRIO_PROCESS, pid, want)
    except OSError as e:
        return "at the node's niceness %d (niceness %d refused: %s; it needs CAP_SYS_NICE or a nice limit)" % (
            mine, want, e.strerror), None
    done = "at niceness %d (the node's %d) while it plans a kick from standing, at the node's while a kick runs" % (
        want, mine)
    if not set_niceness(want, pid):
        done += " (its autogroup's niceness refused)"
    return done, (mine, want)


def set_niceness(level: int, pid: int = 0) -> bool:
    """Process pid (0: this one) and, when it leads a session of its own, its autogroup at niceness
    `level`; False when refused (nothing raised)."""
    try:
        os.setpriority(os.PRIO_PROCESS, pid, level)
        me = pid or os.getpid()
        group = "/proc/%d/autogroup" % me
        if os.getsid(me) == me and os.path.exists(group):
            with open(group, "w") as f:
                f.write("%d" % level)
    except OSError:
        return False
    return True


class GoalPathPriority:
    """This process (its autogroup, when it leads its session; the calling thread always) `nice` steps of
    niceness above its own while a goal goes from its pick-up to its first command (`raised()`, a
    context manager), then back: the kick node's goal path (the hand-offs to the planner process and
    back, the commit, the first control step) gets the cores first, and between goals the node shares
    them as before. Refused once (no privilege): never tried again, `note` says why."""

    def __init__(self, nice: int):
        self.base = os.getpriority(os.PRIO_PROCESS, 0)
        self.level = max(-20, min(19, self.base + nice))
        self.note = "" if self.level < self.base else "off (niceness %d asked)" % nice
        self.enabled = self.level < self.base

    @contextmanager
    def raised(self):
        if not self.enabled:
            yield
            return
        if not set_niceness(self.level):
            self.enabled = False
            self.note = "refused: lowering niceness needs CAP_SYS_NICE or a nice limit"
            set_niceness(self.base)          # whatever part of it was done, undone
            yield
            return
        try:
            yield
        finally:
            set_niceness(self.base)

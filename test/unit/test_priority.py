"""A goal's path at a higher priority (priority.GoalPathPriority, the kick node's ~goal_nice): the thread
that carries the goal runs at the niceness asked while it does and at its own again after, also when
the path raises; refused (no privilege), it says so and leaves the niceness as it was."""
import os
import threading

import pytest

from dynamic_kick import priority
from dynamic_kick.priority import GoalPathPriority


def niceness():
    return os.getpriority(os.PRIO_PROCESS, threading.get_native_id())


def in_thread(fn):
    """fn run in a thread of its own (niceness is per thread on Linux: the test's own stays)."""
    out = {}

    def run():
        try:
            out["value"] = fn()
        except Exception as e:      # handed to the test
            out["error"] = e
    t = threading.Thread(target=run)
    t.start()
    t.join()
    if "error" in out:
        raise out["error"]
    return out["value"]


def privileged():
    def probe():
        try:
            os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), niceness() - 1)
            return True
        except OSError:
            return False
    return in_thread(probe)


def test_the_goal_path_runs_at_the_niceness_asked_and_after_it_at_its_own():
    if not privileged():
        pytest.skip("lowering niceness needs CAP_SYS_NICE or a nice limit here")

    def path():
        p = GoalPathPriority(-5)
        before = niceness()
        with p.raised():
            during = niceness()
        after = niceness()
        with pytest.raises(RuntimeError):
            with p.raised():
                raise RuntimeError("a bug on the way")
        return before, during, after, niceness(), p.enabled
    before, during, after, after_error, enabled = in_thread(path)
    assert during == max(-20, before - 5) and after == before and after_error == before and enabled


def test_refused_it_says_why_and_leaves_the_niceness_as_it_was(monkeypatch):
    monkeypatch.setattr(priority, "set_niceness", lambda level, pid=0: False)

    def path():
        p = GoalPathPriority(-5)
        before = niceness()
        with p.raised():
            during = niceness()
        with p.raised():
            pass
        return before, during, p
    before, during, p = in_thread(path)
    assert during == before and not p.enabled and "CAP_SYS_NICE" in p.note


def test_no_raise_asked_changes_nothing():
    def path():
        p = GoalPathPriority(0)
        before = niceness()
        with p.raised():
            return before, niceness(), p
    before, during, p = in_thread(path)
    assert during == before and not p.enabled and p.note

"""sim_node's lockstep and push schedule (dynamic_kick.sim_lockstep): the simulation waits for the
controller's answer to each tick once engaged, never re-engages on a message from before a release, and
a push armed for the next kick starts its delay after that kick's first control step."""
from dynamic_kick.sim_lockstep import Lockstep, PushSchedule

MS = 1000000      # ns


def test_runs_freely_until_the_first_answer_then_waits_for_each_tick():
    lock = Lockstep(enabled=True)
    assert not lock.waits(2 * MS)                 # nothing answered yet: not engaged
    lock.answer(2 * MS, has_names=False, latest_tick_ns=2 * MS)
    assert lock.engaged and not lock.waits(2 * MS)
    assert lock.waits(4 * MS)                     # tick 4 ms published, not answered
    lock.answer(4 * MS, has_names=False, latest_tick_ns=4 * MS)
    assert not lock.waits(4 * MS)


def test_a_zero_stamp_answers_the_latest_tick():
    lock = Lockstep(enabled=True)
    lock.answer(0, has_names=True, latest_tick_ns=6 * MS)
    assert not lock.waits(6 * MS) and lock.waits(8 * MS)


def test_disabled_never_waits():
    lock = Lockstep(enabled=False)
    lock.answer(2 * MS, has_names=True, latest_tick_ns=2 * MS)
    assert not lock.engaged and not lock.waits(4 * MS)


def test_a_message_under_way_at_the_release_does_not_engage_again():
    lock = Lockstep(enabled=True)
    lock.answer(2 * MS, has_names=True, latest_tick_ns=2 * MS)
    assert lock.release(10 * MS) is True
    assert lock.release(10 * MS) is False           # released already
    lock.answer(8 * MS, has_names=True, latest_tick_ns=10 * MS)    # sent before the release
    assert not lock.engaged
    lock.answer(12 * MS, has_names=True, latest_tick_ns=12 * MS)   # an answer to a later tick
    assert lock.engaged and lock.waits(14 * MS)


def test_a_missing_answer_times_out_and_is_counted():
    lock = Lockstep(enabled=True)
    lock.answer(2 * MS, has_names=True, latest_tick_ns=2 * MS)
    assert lock.waits(4 * MS)
    lock.time_out(4 * MS)
    assert lock.timeouts == 1 and not lock.engaged and not lock.waits(6 * MS)
    lock.answer(4 * MS, has_names=True, latest_tick_ns=6 * MS)     # late answer to the timed-out tick
    assert not lock.engaged


def test_a_kick_starts_at_the_first_answer_with_joint_names():
    lock = Lockstep(enabled=True)
    assert lock.answer(2 * MS, has_names=False, latest_tick_ns=2 * MS) is False
    assert lock.answer(4 * MS, has_names=True, latest_tick_ns=4 * MS) is True
    assert lock.answer(6 * MS, has_names=True, latest_tick_ns=6 * MS) is False   # the kick goes on
    lock.answer(8 * MS, has_names=False, latest_tick_ns=8 * MS)
    assert lock.answer(10 * MS, has_names=True, latest_tick_ns=10 * MS) is True  # the next kick


def test_an_armed_push_counts_from_the_kick_start_and_fires_once():
    pushes, dt = PushSchedule(), 0.002
    pushes.after_kick_start((0.0, 5.0, 0.0), 0.1, delay=0.5)
    assert pushes.due(10.0, dt) is None             # armed, no kick yet
    pushes.kick_started(1.0)
    assert pushes.due(1.496, dt) is None
    assert pushes.due(1.5, dt) == ((0.0, 5.0, 0.0), 0.1)
    assert pushes.due(1.502, dt) is None            # once
    pushes.kick_started(2.0)                        # nothing armed any more
    assert pushes.due(3.0, dt) is None


def test_a_push_now_fires_at_the_next_tick_and_a_reset_clears_pushes():
    pushes, dt = PushSchedule(), 0.002
    pushes.now((1.0, 0.0, 0.0), 0.2)
    assert pushes.due(0.002, dt) == ((1.0, 0.0, 0.0), 0.2)
    pushes.after_kick_start((1.0, 0.0, 0.0), 0.2, delay=0.0)
    pushes.clear()
    pushes.kick_started(1.0)
    assert pushes.due(1.0, dt) is None

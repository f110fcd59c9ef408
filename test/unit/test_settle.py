"""After the last phase the stabilizer balances on until the robot is quiet (settle.py)."""
import math

import numpy as np
import pytest

from dynamic_kick.settle import SETTLE_WINDOW, Settle
from dynamic_kick.stabilizer import StabilizerParams

P = StabilizerParams()
DT = 0.002


def run(rates_of, cop_of, params=P, until=5.0):
    """(times, fades, done time) from the plan's end at t = 0."""
    s = Settle(params, 0.0)
    ts, fades, t = [], [], 0.0
    while t < until:
        fades.append(s.update(t, rates_of(t), cop_of(t)))
        ts.append(t)
        if s.done(t):
            return np.array(ts), np.array(fades), t
        t += DT
    return np.array(ts), np.array(fades), None


def test_a_quiet_robot_is_handed_back_soon_and_smoothly():
    ts, fades, done = run(lambda t: (0.01, -0.01), lambda t: (0.0, 0.05))
    assert done is not None and done <= SETTLE_WINDOW + P.settle_fade + 0.05
    assert fades[-1] == 0.0 and fades[0] == 1.0
    assert np.max(np.abs(np.diff(fades))) <= DT / P.settle_fade + 1e-9     # no step


def test_a_swinging_robot_is_balanced_until_settle_max():
    ts, fades, done = run(lambda t: (0.5 * math.cos(6 * t), 0.0), lambda t: (0.0, 0.05))
    assert np.all(fades[ts < P.settle_max - DT] == 1.0)
    assert done == pytest.approx(P.settle_max + P.settle_fade, abs=2 * DT)


def test_a_centre_of_pressure_on_the_move_is_not_quiet():
    ts, fades, done = run(lambda t: (0.0, 0.0), lambda t: (0.03 * math.sin(3 * math.pi * t), 0.05))
    assert np.all(fades[ts < P.settle_max - DT] == 1.0)


def test_it_settles_once_the_swing_dies_down():
    # a swing decaying with 0.15 s: quiet after roughly half a second, well before settle_max
    ts, fades, done = run(lambda t: (0.8 * math.exp(-t / 0.15), 0.0),
                          lambda t: (0.02 * math.exp(-t / 0.15), 0.05))
    start = ts[np.argmax(fades < 1.0)]
    assert 0.3 < start < P.settle_max - 0.1


def test_without_pressure_the_rates_alone_decide():
    _ts, _fades, done = run(lambda t: (0.0, 0.0), lambda t: None)
    assert done is not None and done < SETTLE_WINDOW + P.settle_fade + 0.05
    _ts, _fades, done = run(lambda t: None, lambda t: None)     # nothing to tell: settle_max
    assert done == pytest.approx(P.settle_max + P.settle_fade, abs=2 * DT)


def test_settle_max_zero_hands_back_at_once():
    from dataclasses import replace
    _ts, fades, done = run(lambda t: (1.0, 1.0), lambda t: None, params=replace(P, settle_max=0.0))
    assert done == pytest.approx(P.settle_fade, abs=2 * DT)

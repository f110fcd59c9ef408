"""Stabilizer, PID and LowPass on synthetic signals.

Frames and signs (stabilizer.py): everything in the support sole frame, x forward, y left, z up;
trunk pitch > 0 is leaning forward, roll > 0 is leaning right. A CoP ahead of the CoM target moves the
trunk back, a CoP to the right moves it left; a forward lean moves it back, a lean to the right left.
"""
import math

import numpy as np
import pytest

from dynamic_kick.stabilizer import (LowPass, PID, Stabilizer, StabilizerInput,
                                     StabilizerParams)

DT = 0.002                          # 500 Hz control loop
PLANNED_XY = np.array([0.012, -0.008])


def planned_trunk(x=PLANNED_XY[0], y=PLANNED_XY[1], z=0.38, roll=0.0, pitch=0.0):
    T = np.eye(4)
    T[:3, :3] = rot_y(pitch) @ rot_x(roll)
    T[:3, 3] = (x, y, z)
    return T


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def roll_pitch_yaw(R):
    """ZYX Euler angles of a rotation matrix, computed here independently of stabilizer.py."""
    return (math.atan2(R[2, 1], R[2, 2]), -math.asin(R[2, 0]), math.atan2(R[1, 0], R[0, 0]))


def make(mode="closed_loop", **kw):
    return Stabilizer(StabilizerParams(stabilizer=mode, **kw))


def measure(t, com_xy=PLANNED_XY, cop=None, cop_age=0.0, single_support=True, rpy=None,
            rates=None, cop_stamp="auto", model_rpy=None):
    if cop_stamp == "auto":
        cop_stamp = None if cop is None else t - cop_age
    return StabilizerInput(
        t=t, com=np.array([com_xy[0], com_xy[1], 0.30]), single_support=single_support,
        cop=None if cop is None else np.asarray(cop, float), cop_stamp=cop_stamp,
        trunk_rpy=None if rpy is None else np.array([rpy[0], rpy[1], rpy[2] if len(rpy) > 2 else 0.0]),
        trunk_rates=None if rates is None else np.asarray(rates, float),
        trunk_model_rpy=None if model_rpy is None else np.asarray(model_rpy, float))


def run(stab, duration, t0=0.0, trunk=None, fade=1.0, **signals):
    """Steps the stabilizer at DT; each signal is a value or a function of t. Returns (times, outputs)."""
    trunk = planned_trunk() if trunk is None else trunk
    n = int(round(duration / DT))
    times, outs = [], []
    for k in range(n):
        t = t0 + k * DT
        kw = {name: (v(t) if callable(v) else v) for name, v in signals.items()}
        outs.append(stab.update(trunk, measure(t, **kw), fade=fade))
        times.append(t)
    return np.array(times), outs


def xy_offsets(outs, trunk=None):
    trunk = planned_trunk() if trunk is None else trunk
    return np.array([o[:2, 3] - trunk[:2, 3] for o in outs])


# ============================================================================ PID

def test_pid_zero_error_gives_zero_output():
    pid = PID(kp=2.0, ki=5.0, kd=0.3, limit=1.0)
    for _ in range(500):
        assert pid.update(0.37, 0.37, DT) == 0.0
    assert pid.integral == 0.0


def test_pid_setpoint_step_gives_no_derivative_kick():
    dt = 0.01
    pid = PID(kp=1.0, ki=0.0, kd=0.5, limit=100.0)
    for _ in range(10):
        assert pid.update(0.0, 0.0, dt) == 0.0
    # setpoint jumps by 0.2: only the proportional part reacts (a derivative on the error would add
    # kd * 0.2 / dt = 10)
    assert pid.update(0.2, 0.0, dt) == pytest.approx(0.2, abs=1e-12)
    assert pid.update(0.2, 0.0, dt) == pytest.approx(0.2, abs=1e-12)


def test_pid_measurement_step_gives_derivative_kick():
    dt = 0.01
    pid = PID(kp=1.0, ki=0.0, kd=0.5, limit=100.0)
    for _ in range(10):
        pid.update(0.0, 0.0, dt)
    # measurement jumps up by 0.2: error -0.2, derivative of the measurement +20/s
    out = pid.update(0.0, 0.2, dt)
    assert out == pytest.approx(-0.2 - 0.5 * 0.2 / dt, rel=1e-9)
    # the kick lasts one sample: the measurement then holds still
    assert pid.update(0.0, 0.2, dt) == pytest.approx(-0.2, abs=1e-12)


def test_pid_derivative_needs_a_previous_sample():
    # the first sample (after a reset) has no derivative, whatever the measurement
    pid = PID(kp=0.0, ki=0.0, kd=1.0, limit=100.0)
    assert pid.update(0.0, 5.0, 0.01) == 0.0
    pid.update(0.0, 6.0, 0.01)
    pid.reset()
    assert pid.update(0.0, -3.0, 0.01) == 0.0


def test_pid_integral_integrates_error_over_time():
    pid = PID(kp=0.0, ki=2.0, kd=0.0, limit=100.0)
    for _ in range(100):            # 1 s of error 0.1
        out = pid.update(0.1, 0.0, 0.01)
    assert out == pytest.approx(2.0 * 0.1 * 1.0, rel=1e-9)
    # the same 1 s at a different, irregular rate gives the same integral
    pid2 = PID(kp=0.0, ki=2.0, kd=0.0, limit=100.0)
    rng = np.random.default_rng(3)
    dts = rng.uniform(0.001, 0.02, 200)
    dts *= 1.0 / dts.sum()
    for dt in dts:
        out2 = pid2.update(0.1, 0.0, dt)
    assert out2 == pytest.approx(out, rel=1e-9)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_pid_output_clamped_to_limit(sign):
    pid = PID(kp=3.0, ki=10.0, kd=0.2, limit=0.03)
    outs = [pid.update(sign * 1.0, 0.0, DT) for _ in range(1000)]
    assert max(abs(o) for o in outs) <= 0.03
    assert outs[0] == pytest.approx(sign * 0.03)
    assert outs[-1] == pytest.approx(sign * 0.03)
    # a derivative kick is clamped too
    assert abs(pid.update(0.0, -sign * 50.0, DT)) <= 0.03


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_pid_anti_windup_leaves_saturation_promptly(sign):
    """After a long saturation the output leaves the limit as soon as the error changes sign.

    Without anti-windup, 20 s of error 0.5 would store 10 in the integral (ki * 10 = 10 against a
    limit of 1) and the output would stay saturated for ~20 s after the error turned."""
    dt, limit = 0.01, 1.0
    pid = PID(kp=0.1, ki=1.0, kd=0.0, limit=limit)
    for _ in range(2000):                                # 20 s saturated by the integral
        out = pid.update(sign * 0.5, 0.0, dt)
    # at the limit (conditional integration stops one integration step, ki * e * dt, short of it)
    assert limit - 0.5 * dt - 1e-9 <= sign * out <= limit
    assert abs(pid.ki * pid.integral) <= limit + 1e-9    # the integral stopped growing at the limit
    # the error changes sign
    first = pid.update(-sign * 0.5, 0.0, dt)
    assert sign * first < limit - 0.04                   # off the limit on the very first sample
    outs = [first] + [pid.update(-sign * 0.5, 0.0, dt) for _ in range(300)]
    crossing = next(i for i, o in enumerate(outs) if sign * o < 0) * dt
    assert crossing < 2.5                                # ~1.8 s with anti-windup, ~20 s without
    assert all(abs(o) <= limit for o in outs)


def test_pid_saturated_integral_still_unwinds():
    # saturated by a large stored integral while the error already pulls the other way: the
    # integral keeps integrating (unwinding), the output stays clamped meanwhile
    pid = PID(kp=0.1, ki=1.0, kd=0.0, limit=0.5)
    pid.integral = 2.0
    out = pid.update(0.0, 0.2, 0.01)        # error -0.2, unclamped 1.978
    assert out == pytest.approx(0.5)
    assert pid.integral == pytest.approx(2.0 - 0.2 * 0.01)
    # saturated and the error pushes further into the limit: the integral holds
    pid.integral = 2.0
    assert pid.update(0.2, 0.0, 0.01) == pytest.approx(0.5)
    assert pid.integral == pytest.approx(2.0)


# ============================================================================ LowPass

@pytest.mark.parametrize("cutoff_hz", [0.5, 2.0, 10.0])
def test_lowpass_step_reaches_63_percent_after_one_time_constant(cutoff_hz):
    tau = 1.0 / (2 * math.pi * cutoff_hz)
    f = LowPass(cutoff_hz)
    assert f.update(0.0, 0.0) == 0.0           # first sample initialises the filter
    n = 200
    dt = tau / n
    values = [float(f.update(1.0, dt)) for _ in range(n)]
    assert values[-1] == pytest.approx(1.0 - math.exp(-1.0), abs=1e-6)   # 63.2 %
    assert np.all(np.diff(values) > 0) and values[0] < 0.01               # smooth rise, no jump
    for _ in range(2 * n):
        v = float(f.update(1.0, dt))
    assert v == pytest.approx(1.0 - math.exp(-3.0), abs=1e-6)            # 95 % after 3 tau


def test_lowpass_irregular_sampling_same_time_response():
    cutoff = 2.0
    tau = 1.0 / (2 * math.pi * cutoff)
    rng = np.random.default_rng(11)
    dts = rng.uniform(0.2, 1.8, 150)
    dts *= tau / dts.sum()
    f = LowPass(cutoff)
    f.update(0.0, 0.0)
    for dt in dts:
        v = f.update(1.0, dt)
    assert float(v) == pytest.approx(1.0 - math.exp(-1.0), abs=1e-6)


def test_lowpass_first_sample_initialises_and_reset_forgets():
    f = LowPass(2.0)
    assert np.allclose(f.update([0.3, -0.1], 0.002), [0.3, -0.1])   # no ramp from zero
    f.update([1.0, 1.0], 0.002)
    f.reset()
    assert np.allclose(f.update([-0.2, 0.4], 0.002), [-0.2, 0.4])


def test_lowpass_attenuates_noise_keeps_mean():
    rng = np.random.default_rng(42)
    n, dt, cutoff = 5000, DT, 2.0
    x = 0.03 + rng.normal(0.0, 0.01, size=(n, 2))
    f = LowPass(cutoff)
    y = np.array([f.update(xi, dt) for xi in x])
    settled = y[500:]
    ratio = settled.std(axis=0) / x.std(axis=0)
    # first order at 2 Hz sampled at 500 Hz: sqrt(alpha / (2 - alpha)) = 0.11
    assert np.all(ratio < 0.2)
    assert np.all(ratio > 0.05)          # a filter, not a hold
    assert np.allclose(settled.mean(axis=0), 0.03, atol=0.002)   # unit DC gain


def test_lowpass_higher_cutoff_passes_more_noise():
    rng = np.random.default_rng(7)
    x = rng.normal(0.0, 1.0, 4000)
    stds = []
    for cutoff in (1.0, 5.0, 50.0):
        f = LowPass(cutoff)
        stds.append(np.std([float(f.update(xi, DT)) for xi in x][400:]))
    assert stds[0] < stds[1] < stds[2]


# ============================================================================ closed loop: CoP

def cop_step(delta, t_step=0.2, base=PLANNED_XY):
    delta = np.asarray(delta, float)
    return lambda t: base + (delta if t >= t_step else 0.0)


def test_cop_ahead_moves_trunk_back():
    s = make("closed_loop")
    times, outs = run(s, 1.2, cop=cop_step([0.02, 0.0]))
    off = xy_offsets(outs)
    before, after = off[times < 0.2], off[times >= 0.2]
    assert np.allclose(before, 0.0, atol=1e-15)          # CoP on target: trunk as planned
    assert s.mode_in_use == "closed_loop"
    assert after[-1, 0] < -2e-4                          # moved back
    assert np.all(np.diff(after[:, 0]) <= 1e-15)         # and keeps going back (integral)
    assert np.allclose(after[:, 1], 0.0, atol=1e-15)     # y untouched
    assert s.correction[0] == pytest.approx(after[-1, 0])


def test_cop_behind_moves_trunk_forward():
    s = make("closed_loop")
    _, outs = run(s, 1.2, cop=cop_step([-0.02, 0.0]))
    assert xy_offsets(outs)[-1, 0] > 2e-4


def test_cop_right_moves_trunk_left():
    s = make("closed_loop")
    times, outs = run(s, 1.2, cop=cop_step([0.0, -0.02]))     # right = -y
    off = xy_offsets(outs)
    after = off[times >= 0.2]
    assert after[-1, 1] > 2e-4                                # left = +y
    assert np.all(np.diff(after[:, 1]) >= -1e-15)
    assert np.allclose(off[:, 0], 0.0, atol=1e-15)


def test_cop_left_moves_trunk_right():
    s = make("closed_loop")
    _, outs = run(s, 1.2, cop=cop_step([0.0, 0.02]))
    assert xy_offsets(outs)[-1, 1] < -2e-4


def test_cop_target_follows_com_bias():
    # the CoP target is the planned CoM (trunk point + com_bias), not the trunk point
    bias = np.array([0.01, -0.005])
    s = make("closed_loop", com_rate=0.0)
    trunk = planned_trunk()
    for k in range(500):
        t = k * DT
        out = s.update(trunk, measure(t, com_xy=PLANNED_XY + bias, cop=PLANNED_XY + bias),
                       com_bias=bias)
    assert np.allclose(out[:2, 3], trunk[:2, 3], atol=1e-15)
    assert np.allclose(s.target, PLANNED_XY + bias)


def test_cop_axes_use_their_own_gains():
    # P only, different gains per axis: each axis' settled correction is its own kp times its error
    s = make("closed_loop", cop_x_p=0.5, cop_x_i=0.0, cop_x_d=0.0,
             cop_y_p=0.1, cop_y_i=0.0, cop_y_d=0.0, pid_limit=1.0)
    _, outs = run(s, 2.0, cop=cop_step([0.02, -0.03]))
    off = xy_offsets(outs)[-1]
    assert off[0] == pytest.approx(-0.5 * 0.02, rel=1e-4)
    assert off[1] == pytest.approx(+0.1 * 0.03, rel=1e-4)


def test_zero_x_gains_freeze_x_only():
    s = make("closed_loop", cop_x_p=0.0, cop_x_i=0.0, cop_x_d=0.0)
    _, outs = run(s, 1.5, cop=cop_step([0.02, -0.02]))
    off = xy_offsets(outs)
    assert np.allclose(off[:, 0], 0.0, atol=1e-15)
    assert off[-1, 1] > 2e-4


def test_zero_y_gains_freeze_y_only():
    s = make("closed_loop", cop_y_p=0.0, cop_y_i=0.0, cop_y_d=0.0)
    _, outs = run(s, 1.5, cop=cop_step([0.02, -0.02]))
    off = xy_offsets(outs)
    assert np.allclose(off[:, 1], 0.0, atol=1e-15)
    assert off[-1, 0] < -2e-4


def test_set_params_changes_gains_live():
    s = make("closed_loop", cop_x_p=0.5, cop_x_i=0.0, cop_y_p=0.5, cop_y_i=0.0, pid_limit=1.0)
    _, outs = run(s, 1.0, cop=PLANNED_XY + [0.02, 0.02])
    assert xy_offsets(outs)[-1, 0] == pytest.approx(-0.01, rel=1e-4)
    s.set_params(StabilizerParams(stabilizer="closed_loop", cop_x_p=0.0, cop_x_i=0.0,
                                  cop_y_p=0.5, cop_y_i=0.0, pid_limit=1.0))
    _, outs = run(s, 0.1, t0=1.0, cop=PLANNED_XY + [0.02, 0.02])
    off = xy_offsets(outs)[-1]
    assert off[0] == pytest.approx(0.0, abs=1e-15)
    assert off[1] == pytest.approx(-0.01, rel=1e-4)


@pytest.mark.parametrize("axis,sign", [(0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)])
def test_cop_ramp_correction_grows_and_stays_within_pid_limit(axis, sign):
    limit = 0.01
    s = make("closed_loop", pid_limit=limit)
    rate = np.zeros(2)
    rate[axis] = sign * 0.02                   # the CoP drifts away at 2 cm/s
    times, outs = run(s, 7.0, cop=lambda t: PLANNED_XY + rate * t)
    corr = xy_offsets(outs)[:, axis]
    other = xy_offsets(outs)[:, 1 - axis]
    assert np.allclose(other, 0.0, atol=1e-15)
    assert np.all(np.abs(corr) <= limit + 1e-12)
    # against the drift: a CoP drifting forward / left moves the trunk back / right
    mag = -sign * corr
    assert np.all(np.diff(mag) >= -1e-15)      # grows monotonically
    at = lambda tt: mag[np.searchsorted(times, tt)]
    assert 0 < at(1.0) < at(2.0) < at(3.0)
    assert mag[-1] == pytest.approx(limit)     # and ends held at the limit


def test_noisy_cop_is_filtered_before_the_pid():
    """With a purely proportional unit gain the correction is the CoP error itself, so only the
    2 Hz filter can make the correction quieter than the CoP."""
    rng = np.random.default_rng(1234)
    noise = rng.normal(0.0, 0.005, size=(3000, 2))
    gains = dict(cop_x_p=1.0, cop_x_i=0.0, cop_x_d=0.0, cop_y_p=1.0, cop_y_i=0.0, cop_y_d=0.0,
                 pid_limit=1.0)

    def corr_std(cutoff):
        s = make("closed_loop", cop_filter_hz=cutoff, **gains)
        _, outs = run(s, 3000 * DT, cop=lambda t: PLANNED_XY + noise[int(round(t / DT))])
        return xy_offsets(outs)[300:].std(axis=0)

    std_in = noise.std(axis=0)
    filtered = corr_std(2.0)
    assert np.all(filtered < 0.2 * std_in)          # ~0.11 for 2 Hz at 500 Hz
    unfiltered = corr_std(1000.0)                  # filter practically off: noise goes through
    assert np.all(unfiltered > 0.8 * std_in)


def test_noisy_cop_with_default_gains_gives_small_correction():
    rng = np.random.default_rng(99)
    noise = rng.normal(0.0, 0.005, size=(2500, 2))
    s = make("closed_loop")
    _, outs = run(s, 2500 * DT, cop=lambda t: PLANNED_XY + noise[int(round(t / DT))])
    corr = xy_offsets(outs)
    assert np.all(corr.std(axis=0) < 0.05 * noise.std(axis=0))
    assert np.all(np.abs(corr) <= StabilizerParams().pid_limit)
    # and no drift: zero-mean noise stays centred
    assert np.all(np.abs(corr[-1]) < 2e-4)


# ============================================================================ pressure staleness

def reference_open_loop(duration, **signals):
    return run(make("open_loop"), duration, **signals)[1]


def test_stale_pressure_falls_back_to_open_loop():
    com = PLANNED_XY + [0.01, -0.01]              # a CoM error so the open loop does something
    cop = PLANNED_XY + [0.03, 0.03]               # a CoP that would make the closed loop react
    s = make("closed_loop")
    _, outs = run(s, 0.5, com_xy=com, cop=cop, cop_age=0.1)    # 0.1 s > pressure_timeout 0.05
    assert s.pressure_stale is True
    assert s.mode_in_use.startswith("open_loop") and "stale" in s.mode_in_use
    ref = reference_open_loop(0.5, com_xy=com)
    for o, r in zip(outs, ref):
        assert np.allclose(o, r, atol=1e-15)
    assert np.allclose(s.correction, 0.0)


@pytest.mark.parametrize("what", ["cop_none", "stamp_none"])
def test_missing_pressure_is_stale(what):
    s = make("closed_loop")
    if what == "cop_none":
        _, outs = run(s, 0.3, cop=None)
    else:
        _, outs = run(s, 0.3, cop=PLANNED_XY + [0.03, 0.0], cop_stamp=None)
    assert s.pressure_stale is True
    assert s.mode_in_use.startswith("open_loop") and "stale" in s.mode_in_use
    assert np.allclose(xy_offsets(outs), 0.0, atol=1e-15)


def test_pressure_within_timeout_is_fresh():
    s = make("closed_loop")
    _, outs = run(s, 0.5, cop=PLANNED_XY + [0.03, 0.0], cop_age=0.04)   # < 0.05
    assert s.pressure_stale is False
    assert s.mode_in_use == "closed_loop"
    assert xy_offsets(outs)[-1, 0] < 0


def max_step(outs):
    """The largest change of the commanded trunk position between two control steps (m)."""
    xy = np.array([o[:2, 3] for o in outs])
    return float(np.max(np.linalg.norm(np.diff(xy, axis=0), axis=1))) if len(xy) > 1 else 0.0


def test_fresh_pressure_returns_to_closed_loop_without_a_bump():
    com = PLANNED_XY + [0.01, 0.0]
    cop = PLANNED_XY + [0.03, 0.0]
    s = make("closed_loop")
    ref = make("open_loop")
    p = StabilizerParams()
    # fresh, then stale, then fresh again
    _, o1 = run(s, 0.3, com_xy=com, cop=cop)
    run(ref, 0.3, com_xy=com)
    assert s.mode_in_use == "closed_loop" and s.pressure_stale is False
    held = s.correction.copy()
    assert held[0] < -2e-4                               # the CoP ahead moved the trunk back
    _, o2 = run(s, 0.3, t0=0.3, com_xy=com, cop=cop, cop_age=0.2)
    _, r2 = run(ref, 0.3, t0=0.3, com_xy=com)
    assert "stale" in s.mode_in_use and s.pressure_stale is True
    # the held correction fades out over feedback_ramp, then the command is the open loop's
    assert np.allclose(o2[-1], r2[-1], atol=1e-15)
    # no step at the switch: the trunk moves at most the fade's share of the held correction per step
    # (plus the open loop's own integration of the 1 cm CoM error)
    fade_step = np.linalg.norm(held) * DT / p.feedback_ramp
    open_loop_step = (1 - math.exp(-p.com_rate * DT)) * 0.01
    assert max_step([o1[-1]] + list(o2)) <= fade_step + open_loop_step + 1e-7
    _, o3 = run(s, 0.5, t0=0.6, com_xy=com, cop=cop)
    _, r3 = run(ref, 0.5, t0=0.6, com_xy=com)
    assert s.mode_in_use == "closed_loop" and s.pressure_stale is False
    assert o3[-1][0, 3] < r3[-1][0, 3] - 1e-4           # the CoP ahead moves the trunk back again
    assert max_step([o2[-1]] + list(o3)) < 2e-4          # and it comes back without a bump


def test_a_short_outage_holds_the_cop_correction():
    """Pressure stale for less than feedback_ramp: the PID's output is held, and the loop resumes from
    it (bumpless transfer), not from zero."""
    cop = PLANNED_XY + [0.03, 0.0]
    s = make("closed_loop")
    _, o1 = run(s, 0.3, cop=cop)
    held = s.correction.copy()
    _, o2 = run(s, 0.02, t0=0.3, cop=cop, cop_age=0.2)     # 20 ms outage (< 50 ms ramp)
    _, o3 = run(s, 0.02, t0=0.32, cop=cop)
    assert np.linalg.norm(s.correction) > 0.5 * np.linalg.norm(held)
    assert max_step([o1[-1]] + list(o2) + list(o3)) < 2e-4


def test_double_support_is_open_loop_not_stale():
    s = make("closed_loop")
    _, outs = run(s, 0.3, cop=PLANNED_XY + [0.03, 0.0], single_support=False)
    assert s.mode_in_use == "open_loop"
    assert s.pressure_stale is False
    assert np.allclose(xy_offsets(outs), 0.0, atol=1e-15)


# ============================================================================ IMU

def imu_run(mode="closed_loop", duration=0.1, trunk=None, fade=1.0, **kw):
    params = {k: kw.pop(k) for k in list(kw) if k in StabilizerParams.__dataclass_fields__}
    s = make(mode, **params)
    kw.setdefault("cop", PLANNED_XY)        # fresh CoP on target: the CoP PID gives nothing
    _, outs = run(s, duration, trunk=trunk, fade=fade, **kw)
    return s, outs[-1]


def test_imu_forward_pitch_moves_trunk_back():
    s, out = imu_run(rpy=(0.0, 0.1))
    off = out[:2, 3] - PLANNED_XY
    assert s.mode_in_use == "closed_loop"
    assert off[0] == pytest.approx(-StabilizerParams().imu_angle_gain * 0.1, rel=1e-9)
    assert off[1] == pytest.approx(0.0, abs=1e-15)


def test_imu_backward_pitch_moves_trunk_forward():
    _, out = imu_run(rpy=(0.0, -0.1))
    assert out[0, 3] - PLANNED_XY[0] > 1e-3


def test_imu_roll_right_moves_trunk_left():
    _, out = imu_run(rpy=(0.1, 0.0))         # roll > 0: leaning right
    off = out[:2, 3] - PLANNED_XY
    assert off[1] == pytest.approx(+StabilizerParams().imu_angle_gain * 0.1, rel=1e-9)
    assert off[0] == pytest.approx(0.0, abs=1e-15)


def test_imu_rates_push_against_the_motion():
    _, out = imu_run(rpy=(0.0, 0.0), rates=(0.0, 0.5))       # pitching forward
    assert out[0, 3] - PLANNED_XY[0] == pytest.approx(-0.005 * 0.5, rel=1e-9)
    _, out = imu_run(rpy=(0.0, 0.0), rates=(0.5, 0.0))       # rolling right
    assert out[1, 3] - PLANNED_XY[1] == pytest.approx(+0.005 * 0.5, rel=1e-9)


def test_imu_lean_is_relative_to_the_planned_trunk():
    trunk = planned_trunk(roll=0.04, pitch=0.05)
    _, out = imu_run(trunk=trunk, rpy=(0.04, 0.05))          # leaning exactly as planned
    assert np.allclose(out, trunk, atol=1e-12)


@pytest.mark.parametrize("gain", [0.6, 0.3, 1.0])
def test_imu_ankle_gain_turns_trunk_with_the_lean(gain):
    lean = (0.1, -0.05)
    _, out = imu_run(rpy=(lean[0], lean[1], 0.2), imu_ankle_gain=gain)   # yaw is ignored
    R = out[:3, :3]
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
    roll, pitch, yaw = roll_pitch_yaw(R)
    assert roll == pytest.approx(gain * lean[0], abs=1e-9)
    assert pitch == pytest.approx(gain * lean[1], abs=1e-9)
    assert yaw == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("damping", [0.0, 0.05, 0.1])
def test_imu_ankle_holds_back_while_the_tilt_grows_fast(damping):
    """The ankle turns back imu_ankle_gain of (the tilt less imu_ankle_damping times its rate): a tilt
    growing fast is turned back less (servo delay and gear play would put the full turn late and rock
    the robot harder); one that shrinks, more; at rest the plain turn."""
    lean, rates = (0.1, -0.05), (0.4, 0.2)
    p = StabilizerParams(imu_ankle_damping=damping)
    _, growing = imu_run(rpy=lean, rates=rates, imu_ankle_damping=damping)
    _, resting = imu_run(rpy=lean, imu_ankle_damping=damping)
    roll, pitch, _ = roll_pitch_yaw(growing[:3, :3])
    assert roll == pytest.approx(p.imu_ankle_gain * (lean[0] - damping * rates[0]), abs=1e-9)
    assert pitch == pytest.approx(p.imu_ankle_gain * (lean[1] - damping * rates[1]), abs=1e-9)
    roll, pitch, _ = roll_pitch_yaw(resting[:3, :3])
    assert (roll, pitch) == (pytest.approx(p.imu_ankle_gain * lean[0], abs=1e-9),
                             pytest.approx(p.imu_ankle_gain * lean[1], abs=1e-9))


def test_imu_ankle_gain_zero_keeps_planned_orientation():
    _, out = imu_run(rpy=(0.1, 0.1), imu_ankle_gain=0.0)
    assert np.allclose(out[:3, :3], np.eye(3))
    assert out[0, 3] < PLANNED_XY[0] and out[1, 3] > PLANNED_XY[1]   # the shift still acts


def test_use_imu_false_ignores_the_imu():
    _, with_imu = imu_run(use_imu=False, rpy=(0.1, 0.15), rates=(0.4, 0.4))
    _, without = imu_run(use_imu=False)
    assert np.allclose(with_imu, without, atol=1e-15)
    assert np.allclose(with_imu[:3, :3], np.eye(3))
    assert np.allclose(with_imu[:2, 3], PLANNED_XY, atol=1e-15)


def test_open_loop_ignores_the_imu():
    com = PLANNED_XY + [0.01, 0.0]
    s1, with_imu = imu_run(mode="open_loop", com_xy=com, rpy=(0.1, 0.15), rates=(0.4, 0.4))
    _, without = imu_run(mode="open_loop", com_xy=com)
    assert s1.mode_in_use == "open_loop"
    assert np.allclose(with_imu, without, atol=1e-15)
    assert np.allclose(with_imu[:3, :3], np.eye(3))


def test_stale_pressure_keeps_the_imu():
    # stale pressure drops the CoP loop only: the IMU still balances the robot
    s, out = imu_run(rpy=(0.0, 0.1), cop_age=0.2)
    assert s.pressure_stale is True and s.mode_in_use == "closed_loop (pressure stale: IMU only)"
    off = out[:2, 3] - PLANNED_XY
    assert off[0] == pytest.approx(-StabilizerParams().imu_angle_gain * 0.1, rel=1e-9)
    assert not np.allclose(out[:3, :3], np.eye(3))        # the ankle strategy too


def test_single_support_fades_the_cop_loop_in():
    """The CoP loop starts when the flying foot lifts: over feedback_ramp, not in one step."""
    p = StabilizerParams(com_rate=0.0)
    s = Stabilizer(p)
    cop = PLANNED_XY + [0.03, 0.0]
    _, before = run(s, 0.1, cop=cop, single_support=False)
    assert np.allclose(xy_offsets(before), 0.0)              # both feet down: no CoP loop
    _, outs = run(s, 0.3, t0=0.1, cop=cop)
    assert xy_offsets(outs)[-1, 0] < -1e-4                    # then it acts
    step_of_p_term = p.cop_x_p * 0.03 * DT / p.feedback_ramp
    assert max_step([before[-1]] + list(outs)) <= step_of_p_term + 1e-5


def test_the_imu_balances_with_both_feet_down():
    """The trunk's shift over the support foot tips a robot whose soles are not flat: the IMU acts
    before the foot lifts too (on a lean that comes after the standing start's reference)."""
    window = StabilizerParams().imu_reference_time
    s, out = imu_run(rpy=lambda t: (0.0, 0.0 if t < window + 0.01 else 0.1), single_support=False,
                     duration=window + 0.2)
    assert s.mode_in_use == "closed_loop (both feet down: IMU only)"
    assert out[0, 3] - PLANNED_XY[0] == pytest.approx(-StabilizerParams().imu_angle_gain * 0.1, rel=1e-6)


def lean_run(lean_at_start, lean_later, **params):
    """Both feet down for 0.2 s with the trunk at lean_at_start (roll, pitch) while the plan has it
    upright, then single support at lean_later: (stabilizer, last output)."""
    s = make(**params)
    stand_rpy = (lean_at_start[0], lean_at_start[1], 0.0)
    _, before = run(s, 0.2, cop=PLANNED_XY, single_support=False, rpy=stand_rpy)
    _, outs = run(s, 0.2, t0=0.2, cop=PLANNED_XY, rpy=(lean_later[0], lean_later[1], 0.0))
    return s, before[-1], outs[-1]


def test_a_lean_the_robot_stands_with_is_not_corrected():
    """A robot whose joint zeros are off stands flat-footed at a lean its model does not know: the
    standing start's lean is the reference, the ankle strategy does not tilt the flat sole and the
    trunk does not shift for it."""
    lean = (0.03, -0.025)
    s, standing, single = lean_run(lean, lean)
    assert np.allclose(s.lean_reference, lean, atol=1e-12)
    for out in (standing, single):
        assert np.allclose(out[:3, :3], np.eye(3), atol=1e-9)
        assert np.allclose(out[:2, 3], PLANNED_XY, atol=1e-9)


def test_a_lean_beyond_the_standing_one_is_corrected_by_its_change():
    """A lean that grows after the start (the robot tips over its sole's edge) is corrected by how much
    it grew, with the same gains as from upright."""
    p = StabilizerParams()
    start, later = (0.03, -0.025), (0.03 + 0.05, -0.025 - 0.04)
    _s, _standing, out = lean_run(start, later)
    roll, pitch, _yaw = roll_pitch_yaw(out[:3, :3])
    assert roll == pytest.approx(p.imu_ankle_gain * 0.05, abs=1e-9)
    assert pitch == pytest.approx(p.imu_ankle_gain * -0.04, abs=1e-9)
    off = out[:2, 3] - PLANNED_XY
    assert off[0] == pytest.approx(-p.imu_angle_gain * -0.04, rel=1e-6)
    assert off[1] == pytest.approx(p.imu_angle_gain * 0.05, rel=1e-6)


def test_imu_reference_time_zero_measures_the_lean_from_upright():
    p = StabilizerParams()
    lean = (0.03, -0.025)
    s, _standing, out = lean_run(lean, lean, imu_reference_time=0.0)
    assert np.allclose(s.lean_reference, 0.0)
    roll, pitch, _yaw = roll_pitch_yaw(out[:3, :3])
    assert roll == pytest.approx(p.imu_ankle_gain * lean[0], abs=1e-9)
    assert pitch == pytest.approx(p.imu_ankle_gain * lean[1], abs=1e-9)


def test_the_lean_reference_is_the_mean_over_its_window_and_then_fixed():
    """Noise in the standing lean averages out over imu_reference_time; the reference does not follow
    the lean afterwards (nor in a second double support) and a new kick (reset) takes a new one."""
    p = StabilizerParams()
    rng = np.random.default_rng(3)
    noise = {}

    def rpy(t):
        key = round(t / DT)
        if key not in noise:
            noise[key] = rng.normal(0.0, 0.005, 2)
        return (0.02 + noise[key][0], 0.01 + noise[key][1], 0.0)
    s = make()
    run(s, 0.3, cop=PLANNED_XY, single_support=False, rpy=rpy)
    n = int(round(p.imu_reference_time / DT)) + 1
    window = np.array([noise[k] for k in sorted(noise)[:n]])
    assert np.allclose(s.lean_reference, np.array([0.02, 0.01]) + window.mean(axis=0), atol=1e-12)
    assert np.allclose(s.lean_reference, (0.02, 0.01), atol=0.0025)    # 0.005 / sqrt(50) x 3.5
    ref = s.lean_reference.copy()
    run(s, 0.2, t0=0.3, cop=PLANNED_XY, rpy=(0.2, 0.2, 0.0))
    run(s, 0.2, t0=0.5, cop=PLANNED_XY, single_support=False, rpy=(0.2, 0.2, 0.0))
    assert np.array_equal(s.lean_reference, ref)
    s.reset()
    run(s, 0.2, t0=1.0, cop=PLANNED_XY, single_support=False, rpy=(-0.01, 0.0, 0.0))
    assert np.allclose(s.lean_reference, (-0.01, 0.0), atol=1e-12)


# ============================================================================ open loop

def simulate_plant(s, bias, steps, trunk=None):
    """Measured CoM = commanded trunk point + a constant offset the model does not know."""
    trunk = planned_trunk() if trunk is None else trunk
    cmd_xy = trunk[:2, 3].copy()
    errors, cmds = [], []
    for k in range(steps):
        com = cmd_xy + bias
        errors.append(np.linalg.norm(com - trunk[:2, 3]))
        out = s.update(trunk, measure(k * DT, com_xy=com))
        cmd_xy = out[:2, 3].copy()
        cmds.append(cmd_xy - trunk[:2, 3])
    return np.array(errors), np.array(cmds)


def test_open_loop_drives_com_onto_the_target():
    bias = np.array([0.015, -0.01])               # CoM ahead and to the right of the plan
    s = make("open_loop")
    errors, cmds = simulate_plant(s, bias, 3000)
    assert s.mode_in_use == "open_loop"
    assert cmds[0][0] == 0 and cmds[0][1] == 0      # no time has passed at the first step
    assert cmds[1][0] < 0 and cmds[1][1] > 0       # first move: back and left
    assert np.all(np.diff(errors) <= 1e-15)        # the error only shrinks
    assert errors[-1] < 0.01 * errors[0]           # and is gone
    assert np.allclose(cmds[-1], -bias, atol=2e-4)


def test_open_loop_integrates_slowly_not_at_once():
    s = make("open_loop")
    errors, _ = simulate_plant(s, np.array([0.02, 0.0]), 50)
    assert errors[-1] > 0.5 * errors[0]            # 0.1 s in: still mostly uncorrected


def test_open_loop_higher_com_rate_converges_faster():
    bias = np.array([0.0, 0.02])
    slow, _ = simulate_plant(make("open_loop", com_rate=1.5), bias, 300)
    fast, _ = simulate_plant(make("open_loop", com_rate=15.0), bias, 300)
    assert fast[-1] < slow[-1]


@pytest.mark.parametrize("max_off", [0.06, 0.02])
@pytest.mark.parametrize("axis,sign", [(0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)])
def test_open_loop_offset_clamped_by_max_com_offset(max_off, axis, sign):
    com = PLANNED_XY.copy()
    com[axis] += sign * 0.5                        # far off and never corrected (fixed)
    s = make("open_loop", com_rate=5.0, max_com_offset=max_off)
    _, outs = run(s, 2.0, com_xy=com)
    off = xy_offsets(outs)
    assert np.all(np.abs(off) <= max_off + 1e-12)
    assert off[-1, axis] == pytest.approx(-sign * max_off)
    assert np.allclose(off[:, 1 - axis], 0.0, atol=1e-15)


def test_open_loop_ignores_pressure():
    com = PLANNED_XY + [0.01, 0.0]
    a = run(make("open_loop"), 0.5, com_xy=com, cop=PLANNED_XY + [0.03, 0.03])[1]
    b = run(make("open_loop"), 0.5, com_xy=com)[1]
    assert np.allclose(a[-1], b[-1], atol=1e-15)


def test_mode_none_returns_planned_trunk_unchanged():
    trunk = planned_trunk(roll=0.02, pitch=-0.03)
    s = make("none")
    _, outs = run(s, 0.5, trunk=trunk, com_xy=PLANNED_XY + [0.05, 0.05],
                  cop=PLANNED_XY + [0.03, -0.03], rpy=(0.2, 0.2), rates=(1.0, 1.0))
    assert s.mode_in_use == "none"
    for o in outs:
        assert np.array_equal(o, trunk)


@pytest.mark.parametrize("mode", ["open_loop", "closed_loop"])
def test_fade_zero_returns_planned_position(mode):
    trunk = planned_trunk()
    signals = dict(com_xy=PLANNED_XY + [0.02, -0.02], cop=PLANNED_XY + [0.02, 0.02],
                   rpy=(0.1, 0.1))
    s = make(mode)
    _, outs = run(s, 1.0, trunk=trunk, **signals)
    assert not np.allclose(outs[-1][:2, 3], trunk[:2, 3])      # the stabilizer was acting
    out = s.update(trunk, measure(1.0, **signals), fade=0.0)
    assert np.allclose(out[:3, 3], trunk[:3, 3], atol=1e-15)
    assert np.allclose(out[:3, :3], trunk[:3, :3], atol=1e-15)  # and the ankle turn is gone too


def test_fade_scales_the_stabilizer_offset():
    signals = dict(com_xy=PLANNED_XY + [0.02, -0.02])
    a, b = make("open_loop"), make("open_loop")
    run(a, 0.5, **signals)
    run(b, 0.5, **signals)
    full = a.update(planned_trunk(), measure(0.5, **signals), fade=1.0)
    half = b.update(planned_trunk(), measure(0.5, **signals), fade=0.5)
    assert np.allclose(half[:2, 3] - PLANNED_XY, 0.5 * (full[:2, 3] - PLANNED_XY), atol=1e-15)


def test_planned_trunk_is_not_modified():
    trunk = planned_trunk()
    keep = trunk.copy()
    run(make("closed_loop"), 0.3, trunk=trunk, com_xy=PLANNED_XY + [0.02, 0.0],
        cop=PLANNED_XY + [0.02, 0.0], rpy=(0.1, 0.1))
    assert np.array_equal(trunk, keep)


def test_reset_forgets_the_integrators():
    s = make("closed_loop")
    run(s, 1.0, com_xy=PLANNED_XY + [0.02, 0.0], cop=PLANNED_XY + [0.02, 0.0])
    s.reset()
    _, outs = run(s, 0.01, cop=PLANNED_XY)
    assert np.allclose(xy_offsets(outs), 0.0, atol=1e-15)


# ============================================================================ parameters

@pytest.mark.parametrize("bad", ["closed", "Closed_Loop", "open-loop", ""])
def test_set_params_rejects_unknown_mode(bad):
    s = make("closed_loop", cop_x_p=0.7)
    with pytest.raises(ValueError):
        s.set_params(StabilizerParams(stabilizer=bad))
    assert s.params.stabilizer == "closed_loop" and s.params.cop_x_p == 0.7   # kept
    assert s.pid_x.kp == 0.7


def test_constructor_rejects_unknown_mode():
    with pytest.raises(ValueError):
        Stabilizer(StabilizerParams(stabilizer="closedloop"))


def test_params_from_dict_ignores_unknown_keys():
    p = StabilizerParams.from_dict({"stabilizer": "closed_loop", "cop_y_i": 0.3, "kick_height": 1})
    assert p.stabilizer == "closed_loop" and p.cop_y_i == 0.3 and p.cop_x_i == 0.05


@pytest.mark.parametrize("rate_hz", [100, 500, 1000])
def test_gains_are_per_second_not_per_step(rate_hz):
    """The same robot error gives the same correction after the same time at any control rate."""
    def after(dt, seconds=0.5):
        s = make("closed_loop")
        trunk = planned_trunk()
        out = None
        for k in range(int(round(seconds / dt)) + 1):
            out = s.update(trunk, measure(k * dt, com_xy=PLANNED_XY + [0.01, -0.005],
                                          cop=PLANNED_XY + [0.02, 0.01], rpy=(0.02, 0.03)))
        return out[:2, 3]
    reference = after(0.002)
    assert np.allclose(after(1.0 / rate_hz), reference, atol=2e-4)


# ============================================================================ the sole's tilt

def test_a_lean_the_joints_explain_is_not_a_tilted_sole():
    """The support leg's servos sag under the robot's weight: the trunk leans and the joints' readings
    say so (the model's trunk leans as much). The sole is flat: the ankle strategy leaves it, the
    trunk still shifts against the lean."""
    p = StabilizerParams()
    s = make()
    run(s, 0.2, cop=PLANNED_XY, single_support=False, rpy=(0.0, 0.0, 0.0), model_rpy=(0.0, 0.0))
    _, outs = run(s, 0.2, t0=0.2, cop=PLANNED_XY, rpy=(0.05, 0.03, 0.0), model_rpy=(0.05, 0.03))
    out = outs[-1]
    assert np.allclose(s.sole_tilt, 0.0, atol=1e-12)
    assert np.allclose(out[:3, :3], np.eye(3), atol=1e-9)
    off = out[:2, 3] - PLANNED_XY
    assert off[0] == pytest.approx(-p.imu_angle_gain * 0.03, rel=1e-6)
    assert off[1] == pytest.approx(p.imu_angle_gain * 0.05, rel=1e-6)


def test_a_lean_the_joints_do_not_explain_tilts_the_sole_back():
    """The robot rolls over its sole's edge: the IMU leans, the joints (and so the model) do not move;
    the ankle turns the trunk by the tilt, times imu_ankle_gain."""
    p = StabilizerParams()
    s = make()
    run(s, 0.2, cop=PLANNED_XY, single_support=False, rpy=(0.0, 0.0, 0.0), model_rpy=(0.0, 0.0))
    _, outs = run(s, 0.2, t0=0.2, cop=PLANNED_XY, rpy=(0.06, -0.04, 0.0), model_rpy=(0.0, 0.0))
    roll, pitch, _yaw = roll_pitch_yaw(outs[-1][:3, :3])
    assert np.allclose(s.sole_tilt, (0.06, -0.04), atol=1e-12)
    assert roll == pytest.approx(p.imu_ankle_gain * 0.06, abs=1e-9)
    assert pitch == pytest.approx(p.imu_ankle_gain * -0.04, abs=1e-9)


def test_the_sole_tilt_is_measured_from_the_standing_start():
    """Joint zeros off: the model's trunk and the IMU's disagree by a constant while the robot stands
    flat-footed. That difference is the reference; a tilt on top of it is corrected by itself."""
    p = StabilizerParams()
    s = make()
    offset = np.array([0.02, -0.03])
    run(s, 0.2, cop=PLANNED_XY, single_support=False, rpy=(offset[0], offset[1], 0.0), model_rpy=(0.0, 0.0))
    assert np.allclose(s.sole_reference, offset, atol=1e-12)
    _, outs = run(s, 0.2, t0=0.2, cop=PLANNED_XY, rpy=(offset[0] + 0.05, offset[1], 0.0), model_rpy=(0.0, 0.0))
    roll, pitch, _yaw = roll_pitch_yaw(outs[-1][:3, :3])
    assert roll == pytest.approx(p.imu_ankle_gain * 0.05, abs=1e-9)
    assert pitch == pytest.approx(0.0, abs=1e-9)


def test_trunk_in_sole_roll_pitch_of_the_standing_robot_and_a_rolled_ankle():
    """The model's trunk over the support sole from the leg's forward kinematics: upright in the
    standing pose (flat soles, upright trunk), and leaning by the ankle roll when only the ankle roll
    turns (the sole stays, the leg above it turns)."""
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml
    from dynamic_kick.stabilizer import trunk_in_sole_roll_pitch
    robot = load_robot_yaml()
    kin = Kinematics(robot, open(DEFAULT_URDF).read())
    joints = dict(robot.standing_joints)
    for side in ("left", "right"):      # (the YAML's standing angles are rounded to 1e-4 rad)
        assert np.allclose(trunk_in_sole_roll_pitch(kin.sole_in_base(side, joints)), 0.0, atol=5e-4)
    ankle_roll = robot.legs["left"].joints[-1]
    joints[ankle_roll] += 0.05
    rp = trunk_in_sole_roll_pitch(kin.sole_in_base("left", joints))
    assert abs(rp[0]) == pytest.approx(0.05, abs=5e-4)
    assert rp[1] == pytest.approx(0.0, abs=5e-4)

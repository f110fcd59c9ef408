"""The stabilizer: moves the trunk so the robot stays balanced on its support foot (Sect. 3.5).

- open loop: the centre of mass (from the URDF's masses and the measured joint angles) is driven over
  the engine's planned trunk point — the engine plans *where the CoM should be*;
- closed loop: plus a PID per axis (x and y separately) on the support foot's centre of pressure from
  its four strain gauges, low-pass filtered, derivative on the measurement, anti-windup, limited output;
- IMU (beyond the paper): trunk pitch and roll error and their rates push the trunk against the lean,
  and the ankle strategy turns the support foot flat again (held back while the tilt grows fast:
  imu_ankle_damping); in every phase, both feet down too. Both measure from the standing start
  (imu_reference_time): a robot whose joint zeros are off stands flat-footed at a lean its model does
  not know. The ankle acts on the sole's estimated tilt: the IMU's
  lean less the lean the measured joint angles give the trunk over a flat sole (trunk_model_rpy).

Every feedback source fades in and out over `feedback_ramp` seconds (bumpless switching): a change of
mode -- single support beginning or ending, the pressure going stale or fresh again -- never makes a
step in the command. Stale pressure drops only the CoP loop (its last output is held while it fades
out, and it resumes from that output); the IMU keeps balancing the robot. Plain Python.
"""
import math
from dataclasses import dataclass, fields

import numpy as np

from .capture import BalanceWatch

MODES = ("none", "open_loop", "closed_loop")


@dataclass
class StabilizerParams:
    stabilizer: str = "closed_loop"
    com_rate: float = 1.5            # 1/s: open loop, the CoM error decays at this rate (any engine_rate)
    cop_x_p: float = 0.02
    cop_x_i: float = 0.05
    cop_x_d: float = 0.0
    cop_y_p: float = 0.02
    cop_y_i: float = 0.05
    cop_y_d: float = 0.0
    pid_limit: float = 0.03
    cop_filter_hz: float = 2.0
    pressure_timeout: float = 0.05
    use_imu: bool = True
    imu_angle_gain: float = 0.05
    imu_rate_gain: float = 0.005
    imu_ankle_gain: float = 0.6      # fraction of the measured lean turned back by the support ankle
    # s: the ankle turns back imu_ankle_gain x (tilt - this x the tilt's rate, the torso's roll and
    # pitch rates): it holds back while the tilt grows fast, so a robot rocking on its support foot
    # is not rocked harder (servo delay and gear play put the plain turn late)
    imu_ankle_damping: float = 0.05
    # s: the lean (IMU against the plan) while both feet stand at the kick's start is the robot's own
    # (joint zeros, the IMU's mounting): its mean over this long is the reference the IMU feedback
    # measures the lean from; 0: from upright (the IMU's lean as it is)
    imu_reference_time: float = 0.1
    max_com_offset: float = 0.06     # largest open-loop trunk shift relative to the plan (m)
    feedback_ramp: float = 0.05      # s: a feedback source fades in or out over this long (bumpless)
    # after the last phase the stabilizer balances on until the robot is quiet (settle.py)
    settle_max: float = 1.0          # s at most
    settle_rate: float = 0.15        # rad/s: torso roll and pitch rates below this are quiet
    settle_cop: float = 0.015        # m: both feet's CoP (low-passed) moving less than this in 0.3 s is
                                     # quiet (a standing simulated robot's: 6-10 mm)
    settle_fade: float = 0.2         # s: then the corrections fade out over this long
    # closed loop, single support: the capture point (CoM + its velocity x sqrt(z/g), the sole's tilt
    # counted) more than capture_margin past the support sole's edge for capture_time: the balance is
    # lost, the kick is given up and the flying foot put down at once (capture.py)
    capture_abort: bool = True
    capture_margin: float = 0.02     # m past the sole's edge
    capture_time: float = 0.02       # s it must stay out (a reading's noise is not a fall)
    capture_filter_hz: float = 10.0  # Hz: the CoM velocity's low-pass
    # the support foot turning on the ground (support_yaw.py): the flying foot's commanded pose is
    # turned back by the support sole's measured yaw since the lift (IMU and the support leg's joints),
    # low-passed and bounded, so the kick keeps its direction in the world
    support_yaw: bool = True
    max_support_yaw: float = 0.15       # rad: the largest turn corrected
    support_yaw_filter_hz: float = 5.0  # Hz: the IMU's orientation below this, its gyro above
    support_yaw_lead: float = 0.03      # s: the turn is taken back this far ahead (its rate x this)
    # closed loop, both feet down: the support foot turns against the rest of the robot until its CoP
    # lies where the CoM is (sole_flattening.py): rad/s per m of CoP error, at most flatten_limit rad
    flatten_rate: float = 2.33
    flatten_limit: float = 0.105

    @classmethod
    def from_dict(cls, values):
        names = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in values.items() if k in names})


class LowPass:
    """First-order low-pass, cut-off in Hz, for a signal sampled at irregular dt."""

    def __init__(self, cutoff_hz):
        self.cutoff_hz = cutoff_hz
        self.value = None

    def update(self, x, dt):
        if self.value is None:
            self.value = np.array(x, float)
        elif dt > 0:   # a repeated (or earlier) stamp brings no new information
            alpha = 1.0 - math.exp(-2 * math.pi * self.cutoff_hz * dt)
            self.value = self.value + alpha * (np.asarray(x, float) - self.value)
        return self.value

    def reset(self):
        self.value = None


class PID:
    """PID with derivative on the measurement (no kick on setpoint steps), clamped output and
    conditional integration (the integral stops growing while the output saturates)."""

    def __init__(self, kp=0.0, ki=0.0, kd=0.0, limit=float("inf")):
        self.kp, self.ki, self.kd, self.limit = kp, ki, kd, limit
        self.reset()

    def reset(self):
        self.integral = 0.0
        self.last_measurement = None

    def resume(self, setpoint, measurement, output):
        """Continue from `output` (the value held while the loop was out): the integral is set so that
        the next update at this measurement gives it again, without a bump (bumpless transfer)."""
        self.last_measurement = measurement
        if self.ki > 0:
            self.integral = (output - self.kp * (setpoint - measurement)) / self.ki

    def update(self, setpoint, measurement, dt):
        error = setpoint - measurement
        dt = max(dt, 0.0)   # time never runs backwards for the integral (a reset clock)
        derivative = 0.0
        if self.last_measurement is not None and dt > 0:
            derivative = -(measurement - self.last_measurement) / dt
        self.last_measurement = measurement
        unclamped = self.kp * error + self.ki * (self.integral + error * dt) + self.kd * derivative
        out = max(-self.limit, min(self.limit, unclamped))
        if out == unclamped or (unclamped > self.limit) != (error > 0):
            self.integral += error * dt
        return max(-self.limit, min(self.limit, self.kp * error + self.ki * self.integral
                                    + self.kd * derivative))


@dataclass
class StabilizerInput:
    t: float
    com: np.ndarray                 # measured CoM in the support sole frame (x, y, z)
    single_support: bool            # only the support foot on the ground
    cop: np.ndarray = None          # support foot's centre of pressure (x, y), None when unloaded
    cop_stamp: float = None         # time of that pressure reading
    trunk_rpy: np.ndarray = None    # measured trunk roll, pitch (yaw ignored) relative to the support sole
    trunk_rates: np.ndarray = None  # measured trunk roll and pitch rates (rad/s)
    # the trunk's roll and pitch relative to the support sole as the measured joint angles put it
    # (forward kinematics: trunk_in_sole_roll_pitch); None: the ankle strategy takes the lean against
    # the plan for the sole's tilt
    trunk_model_rpy: np.ndarray = None
    flying_y: float = None          # the flying foot's y in the support sole frame (which side it is on)


class Stabilizer:
    def __init__(self, params: StabilizerParams = None, plates=None):
        """plates: {"left", "right": foot_plate.FootPlate}, the feet's plates in their sole frames: the
        closed loop watches the capture point against the support foot's (capture.py); None: no balance
        watch."""
        self.params = params or StabilizerParams()
        self.pid_x = PID()
        self.pid_y = PID()
        self.cop_filter = LowPass(self.params.cop_filter_hz)
        self.watch = None if plates is None else BalanceWatch(self.params, plates)
        self.set_params(self.params)
        self.reset()

    def set_params(self, params: StabilizerParams):
        if params.stabilizer not in MODES:
            raise ValueError("stabilizer mode %r is not one of %s" % (params.stabilizer, ", ".join(MODES)))
        self.params = params
        self.pid_x.kp, self.pid_x.ki, self.pid_x.kd = params.cop_x_p, params.cop_x_i, params.cop_x_d
        self.pid_y.kp, self.pid_y.ki, self.pid_y.kd = params.cop_y_p, params.cop_y_i, params.cop_y_d
        self.pid_x.limit = self.pid_y.limit = params.pid_limit
        self.cop_filter.cutoff_hz = params.cop_filter_hz
        if self.watch is not None:
            self.watch.params = params

    def reset(self):
        self.com_offset = np.zeros(2)
        self.pid_x.reset()
        self.pid_y.reset()
        self.cop_filter.reset()
        self.last_t = None
        self.mode_in_use = self.params.stabilizer
        self.pressure_stale = False
        self.target = np.zeros(2)
        self.correction = np.zeros(2)
        # bumpless switching: each feedback source's weight (0..1) and the CoP loop's held output
        self.cop_weight = 0.0
        self.imu_weight = 0.0
        self.cop_output = np.zeros(2)
        self.cop_running = False     # the CoP PID ran at the last step (else its output is held)
        # what the robot stands with at the kick's start (imu_reference_time): its lean against the plan
        # (roll, pitch) and its sole's tilt against the model (roll, pitch)
        self.lean_reference = np.zeros(2)
        self.sole_reference = np.zeros(2)
        self.sole_tilt = np.zeros(2)      # the support sole's estimated tilt (roll, pitch), rad
        self._reference_sum, self._reference_n = np.zeros(4), 0
        self._reference_until = None
        self.balance_lost = None          # why the balance is lost (the watch's reason), or None
        if self.watch is not None:
            self.watch.reset()

    def _update_reference(self, raw, m: StabilizerInput):
        """The lean the robot stands with: the mean of the IMU's lean against the plan over the kick's
        first imu_reference_time seconds while both feet are down (a robot whose joint zeros are off
        stands flat-footed at a lean the model does not know: the ankle strategy would take it for a
        tilted sole and tip the robot over the sole's edge); fixed from the first single support on."""
        window = self.params.imu_reference_time
        if window <= 0:
            return
        if self._reference_until is None:
            self._reference_until = m.t + window
        if m.single_support:
            self._reference_until = -math.inf       # the foot is up: the reference stays as it is
        if m.t <= self._reference_until:
            self._reference_sum = self._reference_sum + raw
            self._reference_n += 1
            mean = self._reference_sum / self._reference_n
            self.lean_reference, self.sole_reference = mean[:2], mean[2:]

    def _ramp(self, weight, active, dt):
        """The weight moved toward 1 (source active) or 0 at 1/feedback_ramp per second."""
        ramp = self.params.feedback_ramp
        if ramp <= 0:
            return 1.0 if active else 0.0
        step = dt / ramp
        return min(1.0, weight + step) if active else max(0.0, weight - step)

    def update(self, planned_trunk: np.ndarray, m: StabilizerInput, fade: float = 1.0,
               com_bias=(0.0, 0.0)) -> np.ndarray:
        """The trunk pose (4x4, support sole frame) to command instead of the planned one. `fade`
        (1 -> 0) hands the trunk back to the plan as the kick ends, so the robot ends in its default
        pose."""
        p = self.params
        dt = 0.0 if self.last_t is None else max(m.t - self.last_t, 0.0)
        self.last_t = m.t
        planned_xy = planned_trunk[:2, 3]
        planned_com = planned_xy + np.asarray(com_bias, float)   # where the plan expects the CoM
        self.target = planned_com.copy()
        if p.stabilizer == "none":
            self.mode_in_use = "none"
            return planned_trunk

        closed_mode = p.stabilizer == "closed_loop"
        # stale pressure is told in every phase (the node logs it once); the loop closes in single support
        self.pressure_stale = closed_mode and (
            m.cop is None or m.cop_stamp is None or m.t - m.cop_stamp > p.pressure_timeout)
        cop_active = closed_mode and m.single_support and not self.pressure_stale
        # the IMU balances in every phase: the trunk's shift over the support foot, with both feet
        # down, tips a robot whose sole is not flat (joint zeros off) as surely as single support does
        imu_active = closed_mode and p.use_imu and m.trunk_rpy is not None

        # the CoP PID: runs while its pressure is fresh; while it is out its last output is held (and
        # faded out), and it resumes from that output
        if cop_active:
            cop = np.asarray(m.cop, float)
            if not self.cop_running:
                self.cop_filter.value = cop.copy()
                self.pid_x.resume(planned_com[0], cop[0], self.cop_output[0])
                self.pid_y.resume(planned_com[1], cop[1], self.cop_output[1])
            cop = self.cop_filter.update(cop, dt)
            # CoP ahead of the CoM target -> move the CoM back (static: CoP = CoM projection)
            self.cop_output = np.array([self.pid_x.update(planned_com[0], cop[0], dt),
                                        self.pid_y.update(planned_com[1], cop[1], dt)])
        self.cop_running = cop_active
        self.cop_weight = self._ramp(self.cop_weight, cop_active, dt)
        if self.cop_weight == 0.0 and not cop_active:
            self.cop_output = np.zeros(2)       # faded out completely: the next kick starts afresh
            self.pid_x.reset()
            self.pid_y.reset()
        correction = self.cop_weight * self.cop_output
        imu_correction = np.zeros(2)

        # the IMU: trunk shift against the lean and its rate, and the ankle strategy; it needs no
        # pressure, so a dead or stale foot sensor does not switch it off
        self.imu_weight = self._ramp(self.imu_weight, imu_active, dt)
        lean = np.zeros(2)
        if m.trunk_rpy is not None:
            planned_roll, planned_pitch = _roll_pitch(planned_trunk)
            raw = np.array([m.trunk_rpy[0] - planned_roll, m.trunk_rpy[1] - planned_pitch])
            # the sole's tilt: the IMU's lean less the lean the measured joints give the trunk over a
            # flat sole (servo sag, lag and gear play are in the joints' readings, not in the sole)
            model = m.trunk_model_rpy
            raw_sole = raw if model is None else np.array([m.trunk_rpy[0] - model[0], m.trunk_rpy[1] - model[1]])
            if imu_active:
                self._update_reference(np.concatenate([raw, raw_sole]), m)
        if self.imu_weight > 0.0 and m.trunk_rpy is not None:
            roll_err, pitch_err = (raw - self.lean_reference).tolist()
            self.sole_tilt = raw_sole - self.sole_reference
            rates = m.trunk_rates if m.trunk_rates is not None else np.zeros(2)
            lean = self.imu_weight * (self.sole_tilt - p.imu_ankle_damping * np.asarray(rates, float))
            # leaning forward (pitch > 0) moves the trunk back; leaning right (roll > 0) moves it left
            imu_correction = self.imu_weight * np.array([-(p.imu_angle_gain * pitch_err + p.imu_rate_gain * rates[1]),
                                                         p.imu_angle_gain * roll_err + p.imu_rate_gain * rates[0]])
        if self.watch is not None and closed_mode and self.balance_lost is None:
            watched = imu_active and self.imu_weight > 0.0 and m.trunk_model_rpy is not None
            self.balance_lost = self.watch.update(
                m.t, m.single_support, m.com, self.sole_tilt if watched else None, m.trunk_rates,
                m.trunk_model_rpy, m.flying_y)
        if not closed_mode:
            self.mode_in_use = p.stabilizer
        elif not m.single_support:   # both feet down: the CoP loop waits for single support
            self.mode_in_use = "closed_loop (both feet down: IMU only)" if imu_active else "open_loop"
        elif cop_active:
            self.mode_in_use = "closed_loop"
        elif imu_active:
            self.mode_in_use = "closed_loop (pressure stale: IMU only)"
        else:
            self.mode_in_use = "open_loop (pressure stale)"

        # open loop: integrate the CoM error slowly so the CoM (not base_link) reaches the plan's
        # point; the feedback terms move the trunk at once, on top (the CoP and the lean react to
        # what the model cannot see: pushes, mass it does not know, the ground)
        # per second, not per step: the same correction at any control rate
        self.com_offset += (1.0 - math.exp(-p.com_rate * dt)) * (planned_com - m.com[:2])
        limit = p.max_com_offset
        self.com_offset = np.array([min(max(float(v), -limit), limit) for v in self.com_offset])
        self.correction = correction + imu_correction
        self.target = planned_com + self.correction
        out = planned_trunk.copy()
        out[:2, 3] = planned_xy + fade * (self.com_offset + correction + imu_correction)
        if p.imu_ankle_gain and (lean[0] or lean[1]):
            # ankle strategy: a robot tipping over an edge of its support foot has that foot tilted;
            # turning the trunk (in the foot's frame) by the tilt flattens the foot again, and the
            # sole's lifted edge pushes the robot back. The tilt is the IMU's lean less what the
            # measured joints explain, from the standing start's: a lean of the body on a flat foot
            # (a sagging servo) turned into the ankle would tilt the flat foot and lean the robot more
            k = fade * p.imu_ankle_gain
            roll, pitch = (k * min(max(float(a), -0.3), 0.3) for a in lean)
            out[:3, :3] = _rotation(roll, pitch) @ planned_trunk[:3, :3]
        return out


def trunk_in_sole_roll_pitch(sole_in_base):
    """(roll, pitch) of the trunk relative to the support sole as the measured joint angles put it (the
    support sole in base_link from the leg's forward kinematics): StabilizerInput.trunk_model_rpy."""
    R = np.eye(4)
    R[:3, :3] = np.asarray(sole_in_base)[:3, :3].T        # the trunk in the sole frame
    return np.array(_roll_pitch(R))


def _rotation(roll, pitch):
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return np.array([[cp, sp * sr, sp * cr], [0.0, cr, -sr], [-sp, cp * sr, cp * cr]])


def _roll_pitch(T):
    R = T[:3, :3]
    return math.atan2(R[2, 1], R[2, 2]), math.asin(max(-1.0, min(1.0, -R[2, 0])))

"""KidSim's servos: the joint goals as the simulation takes them (checked against the URDF's limits)
and as the motors get them, with the realism model's servo faults (dynamic_kick.realism): the command
delay, the encoders' zero offsets, gear play, softer position gains and torque falling with speed.

Servo model (pybullet's velocity-level position motor): v_des = kp * (q_goal - q) / dt + kd * (0 - v),
clamped to the servo's velocity limit (the URDF's), with at most the servo's effort limit (the URDF's).

A mixin of sim.KidSim: it uses the sim's pybullet client `_p`, `body`, `faults`, the joint tables
(`joint_names`, `_joint_idx`, `limits`, `effort`, `velocity_limit`) and keeps `_goals` (what was asked),
`_applied` (what each motor aims at), `_targets` (the motors' side of the gear play) and
`_command_line` (the delay line), all reset by KidSim.reset."""
import math

import pybullet

from dynamic_kick.realism import backlash_target


POSITION_GAIN = 0.1       # -> first-order lag of dt / kp = 20 ms at 500 Hz
VELOCITY_GAIN = 1.0


class ServoMixin:
    def validate_joint_goals(self, names, positions):
        """An error string when the goals are unusable (unknown joint, NaN/inf, outside the URDF limits,
        mismatched lengths), else None."""
        if len(names) != len(positions):
            return "joint_goals has %d names but %d positions" % (len(names), len(positions))
        for n, v in zip(names, positions):
            if n not in self.limits:
                return "unknown joint %r" % (n,)
            try:
                v = float(v)
            except (TypeError, ValueError):
                return "joint %s: position %r is not a number" % (n, v)
            if not math.isfinite(v):
                return "joint %s: position %r is not finite" % (n, v)
            lo, hi = self.limits[n]
            if v < lo - 1e-6 or v > hi + 1e-6:
                return "joint %s: position %.4f outside its limits [%.4f, %.4f]" % (n, v, lo, hi)
        return None

    def set_joint_goals(self, goals):
        """goals: dict joint name -> position (rad), any subset. Raises ValueError (and changes nothing)
        when validate_joint_goals refuses them."""
        names = list(goals.keys())
        err = self.validate_joint_goals(names, [goals[n] for n in names])
        if err:
            raise ValueError(err)
        for n in names:
            self._goals[n] = float(goals[n])
        if not self.faults.command_delay:
            self._apply_goals(self._goals)

    def joint_goals(self):
        return dict(self._goals)

    def _servos_before_step(self):
        """The servo faults' share of a tick, before the physics step: the goals of command_delay ago
        reach the motors; the motors' torque follows their speed."""
        if self.faults.command_delay:   # the goals reach the servos command_delay late
            self._command_line.push(dict(self._goals))
            self._apply_goals(self._command_line.pop())
        if self.faults.torque_speed:
            self._servo_torque_at_speed()

    def _servo_tables(self):
        """Per reset: the faults' per-joint numbers in the joints' order, for the tick's loops."""
        f, names = self.faults, self.joint_names
        self._offsets = [f.joint_offset.get(n, 0.0) for n in names]
        self._efforts = [self.effort[n] for n in names]
        self._speed_limits = [max(self.velocity_limit[n], 1e-6) for n in names]
        k = len(names)
        gain = self.position_gain / f.compliance
        self._motor_gains = dict(targetVelocities=[0.0] * k, positionGains=[gain] * k,
                                 velocityGains=[self.velocity_gain] * k)

    def _apply_goals(self, goals):
        """Drive the servos to the goals (the robot's encoders read a joint's angle plus its zero
        offset, so the motor aims at goal - offset; gear play stops it short: see
        realism.backlash_target). The first time after a reset every servo gets its velocity limit
        (pybullet keeps it); later only the changed targets go to pybullet, in one call."""
        p, f = self._p, self.faults
        gain = self.position_gain / f.compliance
        first = not self._applied
        applied, targets = self._applied, self._targets
        changed = []
        for n, i, off in zip(self.joint_names, self._joint_idx, self._offsets):
            g = goals[n] - off
            if f.backlash:
                g = backlash_target(g, targets.get(n, g), f.backlash)
                targets[n] = g
            if applied.get(n) == g:
                continue
            applied[n] = g
            changed.append((i, g, self.effort[n]))
            if first:
                p.setJointMotorControl2(self.body, i, pybullet.POSITION_CONTROL, targetPosition=g,
                                        targetVelocity=0.0, force=self.effort[n],
                                        maxVelocity=self.velocity_limit[n],
                                        positionGain=gain, velocityGain=self.velocity_gain)
        if changed and not first and not f.torque_speed:   # torque_speed sends every servo each tick
            idx, targets, forces = zip(*changed)
            k = len(idx)
            p.setJointMotorControlArray(self.body, idx, pybullet.POSITION_CONTROL, targetPositions=targets,
                                        targetVelocities=[0.0] * k, forces=forces,
                                        positionGains=[gain] * k, velocityGains=[self.velocity_gain] * k)

    def _servo_torque_at_speed(self):
        """The servo's torque bound at its speed, that of a DC motor driven toward its aim (from the
        stall torque, the URDF's effort, and the no-load speed, its velocity limit) with its current
        limited to the stall current:
        - pushing along the motion toward the aim: stall * (1 - |v| / no-load speed), none at the
          no-load speed;
        - pushing toward the aim while the joint runs away from it (it overshot, or a load pushes it
          off): the back-EMF adds to the supply, the current limit bounds it: the stall torque;
        - pushing against the motion while the joint runs toward its aim faster than the servo's target
          speed: at least the motor's own back-EMF drag with the drive off, stall * |v| / no-load speed
          (and, as before, at low speed what the motor's driving bound would be).
        The motor pushes toward its target speed (pybullet's motor: v_des = kp * (aim - q) / dt within
        the velocity limit). A real servo brakes at least this hard (its current limit at or above the
        stall current, a derivative term reversing the drive), so the simulation is not kinder; a bound
        blind to the direction, as before, let a fast swing run 19 deg past its aim at 5 % of the
        effort (the flying hip roll of a fast crossing kick, into the support leg). Every servo in one
        call."""
        pos, vel = self._joint_state_now()[:2]
        rate = self._motor_gains["positionGains"][0] / self.time_step
        applied = [self._applied[n] for n in self.joint_names]
        forces = []
        for e, q, v, vmax, aim in zip(self._efforts, pos, vel, self._speed_limits, applied):
            error = aim - q
            push = max(-vmax, min(vmax, rate * error)) - v
            driving = 1.0 - abs(v) / vmax
            if push * error > 0.0:      # toward the aim: along the motion, or braking one that overshot
                bound = driving if v * error > 0.0 else 1.0
            else:                       # against the motion, the aim still ahead: the back-EMF's drag
                bound = max(driving, abs(v) / vmax)
            forces.append(e * max(0.05, min(1.0, bound)))
        self._p.setJointMotorControlArray(self.body, self._joint_idx, pybullet.POSITION_CONTROL,
                                          targetPositions=applied, forces=forces, **self._motor_gains)

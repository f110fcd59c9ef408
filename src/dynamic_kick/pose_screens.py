"""The search's screens through the robot model for one planning call (kick_order.py's probes and contact
gate, kick_families.py's shared poses), with what they already found: the passes and their shorter-stretch
retries check many of the same poses with the same trunk (a family's contact pose held with the trunk at
the contact, a contact pose of the gate), each check from a reset warm start, so a check whose first
poses are those of one that failed on them fails the same way (the same pose, the same reason) and
costs a look-up. Keyed exactly (the matrices' bytes, the support foot, the legs' distance); the IK's
failure on the first pose does not depend on the distance (the IK comes before the legs' collision).

validate_poses: Kinematics.validate_poses; first_passing: the same flying sole poses held with each of
several trunks in turn until one passes, the robot model's checks in one call (Kinematics.check_groups)."""
import numpy as np


class PoseScreens:
    def __init__(self, model):
        self.model = model
        # the binding's answers of failed checks: (support, distance, trunks and feet up to the failing pose)
        # -> the answer; (support, first trunk, first foot) -> the IK's failure there (at any distance)
        self._failed, self._unreached = {}, {}

    def validate_poses(self, support, trunks, feet, phase, min_leg_distance):
        """Kinematics.validate_poses(support, trunks, feet, phase, min_leg_distance) (the same answer)."""
        trunks, feet = np.ascontiguousarray(trunks, float), np.ascontiguousarray(feet, float)
        known = self._known(support, min_leg_distance, [trunks[:i + 1].tobytes() for i in range(len(trunks))],
                            [feet[:i + 1].tobytes() for i in range(len(feet))], phase)
        if known is not None:
            return known
        result = self.model.check_poses(support, trunks, feet, min_leg_distance)
        self._keep(support, min_leg_distance, trunks, feet, result)
        return self.model.pose_verdict(result, phase)

    def first_passing(self, support, trunks, feet, phase, min_leg_distance):
        """(k, failures): the first of the trunks (K, 4, 4), in order, with which every one of the flying
        sole poses (M, 4, 4) passes (validate_poses of the trunk repeated, the poses), or None; failures:
        the TrajectoryChecks of those before it (of all when none passes), in order."""
        trunks, feet = np.ascontiguousarray(trunks, float), np.ascontiguousarray(feet, float)
        prefixes = [feet[:i + 1].tobytes() for i in range(len(feet))]
        checks = [self._known(support, min_leg_distance, [t.tobytes() * (i + 1) for i in range(len(feet))],
                              prefixes, phase) for t in trunks]
        todo = [k for k, c in enumerate(checks) if c is None]
        if todo:
            for k, result in zip(todo, self.model.check_groups(support, trunks[todo], feet, min_leg_distance)):
                checks[k] = self.model.pose_verdict(result, phase)
                self._keep(support, min_leg_distance, np.repeat(trunks[k][None], len(feet), 0), feet, result)
        failures = []
        for k, check in enumerate(checks):
            if check is None:       # after the one that passed: not checked
                break
            if check.ok:
                return k, failures
            failures.append(check)
        return None, failures

    def _known(self, support, distance, trunk_prefixes, foot_prefixes, phase):
        """The check of poses whose first ones failed before (a TrajectoryCheck in this phase), or None."""
        result = self._unreached.get((support, trunk_prefixes[0], foot_prefixes[0]))
        for key in zip(trunk_prefixes, foot_prefixes) if result is None else ():
            result = self._failed.get((support, distance) + key)
            if result is not None:
                break
        return None if result is None else self.model.pose_verdict(result, phase)

    def _keep(self, support, distance, trunks, feet, result):
        """Keep a failed check's answer (the binding's: ok, index, reason, angles, kind, collision) under the
        poses up to the failing one."""
        ok, i, _reason, _angles, kind, _collision = result
        if ok:
            return
        self._failed[(support, distance, trunks[:i + 1].tobytes(), feet[:i + 1].tobytes())] = result
        if i == 0 and kind == "ik":
            self._unreached[(support, trunks[:1].tobytes(), feet[:1].tobytes())] = result

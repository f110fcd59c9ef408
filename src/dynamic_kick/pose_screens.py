"""The search's screens through the robot model for one planning call (kick_order.py's probes and contact
gate, kick_families.py's shared poses), with what they already found: the passes and their shorter-stretch
retries check some of the same poses with the same trunk (a family's contact pose held with the trunk at
the contact, a contact pose of the gate), each check from a reset warm start, so a check whose first pose
is one that failed before with the same trunk fails the same way (the same reason) and costs a look-up.
Keyed exactly (the matrices' bytes, the support foot; the legs' distance for a collision: the IK's failure
does not depend on it, the IK coming before the legs' collision). Also what the passes share of a family
(kept: its poses from the constant-speed stretch on, the same at every trunk).

validate_poses: Kinematics.validate_poses; first_passing: the same flying sole poses held with each of
several trunks in turn until one passes, the robot model's checks in one call (Kinematics.check_groups)."""
import numpy as np


class PoseScreens:
    def __init__(self, model):
        self.model = model
        # (support, trunk, first flying pose) -> (the binding's answer of a check failing there, the legs'
        # distance it was asked for: an IK failure's answer holds at any)
        self._failed = {}
        self._kept = {}

    def validate_poses(self, support, trunks, feet, phase, min_leg_distance):
        """Kinematics.validate_poses(support, trunks, feet, phase, min_leg_distance) (the same answer)."""
        trunks, feet = np.ascontiguousarray(trunks, float), np.ascontiguousarray(feet, float)
        key = (support, trunks[0].tobytes(), feet[0].tobytes())
        result = self._known(key, min_leg_distance)
        if result is None:
            result = self.model.check_poses(support, trunks, feet, min_leg_distance)
            self._keep(key, min_leg_distance, result)
        return self.model.pose_verdict(result, phase)

    def first_passing(self, support, trunks, feet, phase, min_leg_distance):
        """(k, failures): the first of the trunks (K, 4, 4), in order, with which every one of the flying
        sole poses (M, 4, 4) passes (validate_poses of the trunk repeated, the poses), or None; failures:
        the TrajectoryChecks of those before it (of all when none passes), in order."""
        trunks, feet = np.ascontiguousarray(trunks, float), np.ascontiguousarray(feet, float)
        first = feet[0].tobytes()
        keys = [(support, t.tobytes(), first) for t in trunks]
        results = [self._known(key, min_leg_distance) for key in keys]
        todo = [k for k, r in enumerate(results) if r is None]
        if todo:
            for k, result in zip(todo, self.model.check_groups(support, trunks[todo], feet, min_leg_distance)):
                results[k] = result
                self._keep(keys[k], min_leg_distance, result)
        failures = []
        for k, result in enumerate(results):
            if result is None:       # after the one that passed: not checked
                break
            if result[0]:
                return k, failures
            failures.append(self.model.pose_verdict(result, phase))
        return None, failures

    def kept(self, key, make):
        """make() the first time for key (what every pass computes alike), then the same object."""
        if key not in self._kept:
            self._kept[key] = make()
        return self._kept[key]

    def _known(self, key, distance):
        """The binding's answer of a check failing at its first pose, as it would be again, or None."""
        known = self._failed.get(key)
        if known is None or (known[0][4] != "ik" and known[1] != distance):
            return None
        return known[0]

    def _keep(self, key, distance, result):
        """Keep the binding's answer (ok, index, reason, angles, kind, collision) of a check failing at
        its first pose."""
        ok, index = result[0], result[1]
        if not ok and index == 0:
            self._failed[key] = (result, distance)

"""The trunk's lean over the support foot in single support.

The kick keeps the trunk upright by default, so the support leg's hip roll and ankle roll carry the whole
shift of the trunk over the support foot: the leg slants from its hip, out beside the trunk, in to the
sole under the centre of mass. A robot with wide hips and a small inward hip roll range cannot stand on
one foot that way. Rolling the trunk toward the support foot takes part of that slant off the hip roll
(the pelvis turns with the leg) and moves the upper body's mass over the support foot, so the trunk
shifts less.

TrunkLean finds the smallest such roll, up to max_trunk_lean, that makes the support leg's joints
feasible (the IK within the joint limits, joint_limit_margin inside them); zero where the upright trunk
works, and zero where no lean up to the bound helps (the plan's checks then name what stops it). The
trunk is balanced anew at each lean tried (keyframes.balanced_trunk: the CoM over the support foot with
the lean's mass shift counted). Plain Python."""
import numpy as np

from .geometry import pose_matrix

BISECTIONS = 4       # the lean to max_trunk_lean / 2^4 (0.0125 rad at 0.2): the smallest feasible end kept


class TrunkLean:
    def __init__(self, servos):
        """servos: the robot model (kinematics.Kinematics)."""
        self.servos = servos

    def toward_support(self, support):
        """The roll's sign that leans the trunk's top toward the support foot: about base_link's x, a
        positive roll lowers its right side."""
        return 1.0 if support == "right" else -1.0

    def support_feasible(self, support, trunk, margin):
        """Whether the support leg reaches its sole from the trunk pose (6-vector, support sole frame)
        within its joint limits, `margin` inside them (Kinematics.support_leg_angles)."""
        q = self.servos.support_leg_angles(support, pose_matrix(trunk))
        if q is None:
            return False
        k = slice(0, 6) if support == "left" else slice(6, 12)
        lower, upper = self.servos.lower_limits[k] + margin, self.servos.upper_limits[k] - margin
        return bool((q >= lower).all() and (q <= upper).all())

    def smallest(self, support, balanced, max_lean, margin):
        """(trunk, bias, lean): balanced(roll) -> (trunk pose, CoM bias) with the trunk rolled by `roll`;
        the upright trunk where the support leg is feasible with it (or no lean up to max_lean makes it
        so), else the smallest lean toward the support foot, to max_lean / 2^BISECTIONS, that does."""
        upright = balanced(0.0)
        if max_lean <= 0.0 or self.support_feasible(support, upright[0], margin):
            return upright[0], upright[1], 0.0
        sign = self.toward_support(support)
        hi = balanced(sign * max_lean)
        if not self.support_feasible(support, hi[0], margin):
            return upright[0], upright[1], 0.0
        lo_lean, hi_lean = 0.0, max_lean
        for _ in range(BISECTIONS):
            mid = 0.5 * (lo_lean + hi_lean)
            at = balanced(sign * mid)
            if self.support_feasible(support, at[0], margin):
                hi, hi_lean = at, mid
            else:
                lo_lean = mid
        return hi[0], hi[1], sign * hi_lean

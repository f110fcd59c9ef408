"""The support sole flat on the ground before it carries the robot alone (the closed loop, both feet down).

A robot whose joint zeros are off stands with its soles not both flat: the commanded relative pose of
the feet is not the real one, and the ground holds one sole on an edge or a corner (its pressure on
one side: the centre of pressure at the cleats' line). When the other foot then unloads -- the trunk
shifting over the support foot, the flying foot lifting -- that sole drops flat, rolling the whole
robot by its tilt, and the roll carries on over the sole's other edge (the robot's CoM high above a
short lever). While both feet are down the support foot is turned relative to the rest of the robot
by its ankle's two joints alone (Kinematics.ankle_turn: the trunk and the flying foot turned the other
way, so every link above the support ankle keeps its place against the trunk and the flying leg, and
the turn brings no leg nearer the other) until its centre of pressure lies where the CoM is (within the cleats' inner half): the
loaded edge rises, the sole goes flat and carries its share of the load over its whole width. The turn
acts only while the other foot carries a share of the weight (it holds the rest of the robot against
the turn), is held while the foot is up and fades out with the kick's corrections. A cell that reads the very
same value STUCK_READINGS times in a row while its foot is loaded is dead (a live strain gauge reads
noise): its foot's CoP says nothing of the sole, so the turn stays as it is for the rest of the kick.
Plain Python.
"""
import math

import numpy as np

from .pressure import centre_of_pressure

STUCK_READINGS = 25      # a cell's reading unchanged this many times in a row, its foot loaded: dead
# a foot carrying this share of the weight is loaded: for the dead-cell check, and the other foot for
# the turn to act (it holds the rest of the robot while the support foot turns against it; with the
# other foot unloaded the ankle's turn tilts the whole robot towards the support sole's loaded edge,
# and a CoP at that edge because the robot already rolls over it is not a tilted sole)
HOLDING_SHARE = 0.1


class SoleFlattening:
    def __init__(self, params, robot, weight):
        """params: StabilizerParams (flatten_rate, flatten_limit, cop_filter_hz); robot: RobotConfig
        (plates, cleats); weight: the robot's weight (N)."""
        self.params, self.robot, self.weight = params, robot, weight
        # the feet's plates and cleats, once (the control loop reads them every step)
        self.plates = {side: robot.plate(side) for side in ("left", "right")}
        self.cleats = {side: robot.cleat_positions(side) for side in ("left", "right")}
        self.reset()

    def reset(self):
        self.turn = np.zeros(2)      # the support foot's (roll, pitch) against the rest of the robot, rad
        self.cop = None              # the support foot's CoP, low-passed (x, y) in its sole frame
        self.last_t = None
        self.last_cells = None       # the support foot's last readings and how often each repeated
        self.repeats = np.zeros(4, int)
        self.dead_cell = False
        self.last_stamp = None

    def update(self, t, support, double_support, pressure, com, stamp=None, other_pressure=None):
        """One control step; pressure: the support foot's 4 cell loads (or None) of time stamp,
        other_pressure the other foot's (None: not read, taken as holding), com (x, y, ...) the CoM in
        the support sole frame. The turn (roll, pitch) to apply (rest_of_robot)."""
        p = self.params
        dt = 0.0 if self.last_t is None else max(t - self.last_t, 0.0)
        self.last_t = t
        if pressure is None or p.flatten_rate <= 0.0 or self._dead(pressure, stamp):
            return self.turn
        if not double_support:
            return self.turn
        if other_pressure is not None and sum(max(float(v), 0.0) for v in other_pressure) < HOLDING_SHARE * self.weight:
            return self.turn
        load = sum(max(float(v), 0.0) for v in pressure)
        cop = centre_of_pressure(pressure, self.cleats[support]) if load > 0.25 * self.weight else None
        if cop is None:
            self.cop = None
            return self.turn
        cop = np.asarray(cop, float)
        if self.cop is None or dt <= 0.0:
            self.cop = cop
        else:
            alpha = 1.0 - math.exp(-2 * math.pi * 4.0 * p.cop_filter_hz * dt)
            self.cop = self.cop + alpha * (cop - self.cop)
        plate = self.plates[support]
        hx, hy = 0.5 * self.robot.cleat_x, 0.5 * self.robot.cleat_y
        target = plate.centre + np.clip(np.asarray(com[:2], float) - plate.centre, (-hx, -hy), (hx, hy))
        err = self.cop - target
        # the loaded side rises: CoP to the sole's +y -> roll +, to its back -> pitch +
        self.turn = np.clip(self.turn + p.flatten_rate * dt * np.array([err[1], -err[0]]),
                            -p.flatten_limit, p.flatten_limit)
        return self.turn

    def _dead(self, pressure, stamp):
        """True once a cell has read the same value STUCK_READINGS times in a row with its foot loaded
        (HOLDING_SHARE of the weight; fresh readings only): a dead cell, the CoP not to be trusted (for the
        rest of the kick)."""
        if stamp is not None and stamp == self.last_stamp:
            return self.dead_cell
        self.last_stamp = stamp
        cells = np.asarray(pressure, float)
        if self.last_cells is not None and float(np.sum(np.maximum(cells, 0.0))) > HOLDING_SHARE * self.weight:
            self.repeats = np.where(cells == self.last_cells, self.repeats + 1, 0)
            self.dead_cell = self.dead_cell or bool(np.any(self.repeats >= STUCK_READINGS))
        self.last_cells = cells
        return self.dead_cell

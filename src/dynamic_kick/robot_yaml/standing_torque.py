"""Can the robot stand? The torque gravity puts on each leg joint in the standing pose against the URDF's
`<limit effort>`: on both feet (each leg's pitch joints holding half of what lies above them) and on one foot (the
support leg holding all of it, the centre of mass moved sideways over the support sole, as the kick's
trunk shift puts it). A robot whose servos cannot hold its standing pose cannot kick at all; one that
cannot hold it on one foot cannot lift a foot. The maker refuses the first with an error naming the joint
and puts a NOTE in the YAML for the second.

A static bound from the URDF's masses (plain numpy): the torques of the legs' own links below a joint are
left out (they hang from the joint toward the ground, which carries them), the trunk is upright, the
ground's reaction is shared equally on two feet.
"""
from typing import Dict, List, Tuple

import numpy as np

from ..robot_config import GRAVITY
from .facts import RobotFacts
from .urdf_tree import UrdfTree


def _below(tree: UrdfTree, link: str) -> List[str]:
    out, todo = [], [link]
    while todo:
        name = todo.pop()
        out.append(name)
        todo += [j.child for j in tree.child_joints.get(name, [])]
    return out


def standing_torques(tree: UrdfTree, facts: RobotFacts, joints: Dict[str, float]) -> List[Tuple[str, float, float, float]]:
    """[(joint, N m on both feet, N m on one foot, effort N m)] for every leg joint, the legs at `joints`
    (the standing pose), in base_link's frame (upright: gravity along -z)."""
    base = facts.base_link
    links = [n for n in _below(tree, base) if tree.links[n].mass > 0.0]
    mass = {n: tree.links[n].mass for n in links}
    com = {n: (tree.pose(n, joints, base) @ np.array([*tree.links[n].com, 1.0]))[:3] for n in links}
    total = sum(mass.values())
    robot_com = sum(mass[n] * com[n] for n in links) / max(total, 1e-9)
    out = []
    for side, leg in facts.legs.items():
        sole_y = tree.pose(tree.joints[leg.joints[-1]].child, joints, base)[1, 3]
        dy = np.array([0.0, sole_y - robot_com[1], 0.0])      # on one foot: the CoM over the support sole
        for name in leg.joints:
            j = tree.joints[name]
            frame = tree.pose(j.child, joints, base)
            axis, point = frame[:3, :3] @ (j.axis / np.linalg.norm(j.axis)), frame[:3, 3]
            hanging = set(_below(tree, j.child))                # toward the foot: the ground carries it
            above = [n for n in links if n not in hanging]
            m = sum(mass[n] for n in above)
            if m <= 0.0:
                continue
            c = sum(mass[n] * com[n] for n in above) / m
            force = np.array([0.0, 0.0, -m * GRAVITY])

            def torque(at):
                return abs(float(np.dot(np.cross(at - point, force), axis)))
            # on both feet the legs and the ground close a loop across: the roll joints' share is the feet's
            # sideways push, so only the joints turning the leg forward (pitch) carry half the weight's torque
            pitch = abs(axis[1]) > 0.7
            out.append((name, 0.5 * torque(c) if pitch else 0.0, torque(c + dy), j.effort))
    return out


def standing_verdict(tree: UrdfTree, facts: RobotFacts, joints: Dict[str, float]):
    """(error or None, note or None): the joint whose servo cannot hold the robot standing on both feet
    (an error: the robot is not plausible), or on one foot (a note: it cannot kick)."""
    rows = standing_torques(tree, facts, joints)
    worst_two = max(rows, key=lambda r: r[1] / r[3])
    worst_one = max(rows, key=lambda r: r[2] / r[3])
    error = note = None
    if worst_two[1] > worst_two[3]:
        error = ("the robot cannot stand: gravity puts %.1f N m on %s in the standing pose on both feet, its "
                 "<limit effort> is %.1f N m (check the URDF's masses and efforts)" % (worst_two[1], worst_two[0],
                                                                                      worst_two[3]))
    elif worst_one[2] > worst_one[3]:
        note = ("the robot cannot stand on one foot: gravity would put %.1f N m on %s with the weight over the "
                "support sole, its <limit effort> is %.1f N m: no kick can lift a foot" % (
                    worst_one[2], worst_one[0], worst_one[3]))
    return error, note

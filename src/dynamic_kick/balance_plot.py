"""A picture of one kick's balance: the centre of mass (projected on the ground), the support foot's
centre of pressure and the stabilizer's target over time, and their paths over the support foot --
beside the same kick on another robot (a `randomized` one). Plain matplotlib (Agg), no ROS.

The samples are the controller's commands (controller.Command: t, phase, com, cop, stabilizer_target),
all in the support sole's frame."""
from typing import List, Sequence, Tuple

import numpy as np


def samples(commands) -> dict:
    """Arrays of a kick's commands: t (from its start), com, cop (NaN where the foot was unloaded),
    target, and the phases as (name, start, end)."""
    cmds = [c for c in commands if c is not None]
    t0 = cmds[0].t
    t = np.array([c.t - t0 for c in cmds])
    com = np.array([c.com[:2] for c in cmds])
    cop = np.array([c.cop if c.cop is not None else (np.nan, np.nan) for c in cmds], float)
    target = np.array([c.stabilizer_target for c in cmds])
    phases: List[Tuple[str, float, float]] = []
    for c, tc in zip(cmds, t):
        if phases and phases[-1][0] == c.phase:
            phases[-1] = (c.phase, phases[-1][1], tc)
        else:
            phases.append((c.phase, tc, tc))
    return dict(t=t, com=com, cop=cop, target=target, phases=phases, support=cmds[0].support)


def top_view_rectangle(plate):
    """(corner, width, height) in mm of a foot_plate.FootPlate in the top view (x forward up, y to the
    left drawn to the left): the corner is the plate's back right one."""
    return ((-1000 * (plate.y + plate.half_width), 1000 * (plate.x - plate.half_length)),
            2000 * plate.half_width, 2000 * plate.half_length)


def plot(kicks: Sequence[Tuple[str, dict]], robot, path: str):
    """One column per kick (title, samples): x and y over time, then the paths over the support foot's
    plate (robot: a RobotConfig; the plate may lie off the sole frame, sole.centre_x/y)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, len(kicks), figsize=(5.5 * len(kicks), 11), squeeze=False)
    for col, (title, s) in enumerate(kicks):
        for row, (axis, name) in enumerate(((0, "x (forward)"), (1, "y (left)"))):
            ax = axes[row][col]
            for k, (phase, a, b) in enumerate(s["phases"]):
                if k % 2:
                    ax.axvspan(a, b, color="0.92", lw=0)
                ax.text((a + b) / 2, 1.0, phase.replace("_", "\n"), transform=ax.get_xaxis_transform(),
                        ha="center", va="bottom", fontsize=6)
            ax.plot(s["t"], 1000 * s["com"][:, axis], label="CoM", color="tab:cyan")
            ax.plot(s["t"], 1000 * s["cop"][:, axis], label="CoP (support foot)", color="tab:pink", lw=0.7)
            ax.plot(s["t"], 1000 * s["target"][:, axis], label="stabilizer target", color="k", lw=0.9, ls="--")
            ax.set_ylabel("%s, mm in the %s sole's frame" % (name, s["support"]))
            ax.set_xlabel("s from the kick's start")
            if row == 0:
                ax.set_title(title, pad=24)
                ax.legend(fontsize=7, loc="lower left")
        ax = axes[2][col]
        corner, width, height = top_view_rectangle(robot.plate(s["support"]))
        ax.add_patch(matplotlib.patches.Rectangle(corner, width, height, color="gold", alpha=0.35,
                                                  label="support sole"))
        # top view, forward up: x up, y to the left
        ax.plot(-1000 * s["com"][:, 1], 1000 * s["com"][:, 0], color="tab:cyan", label="CoM")
        ax.plot(-1000 * s["cop"][:, 1], 1000 * s["cop"][:, 0], color="tab:pink", lw=0.6, label="CoP")
        ax.plot(-1000 * s["target"][:, 1], 1000 * s["target"][:, 0], color="k", lw=0.9, ls="--", label="target")
        ax.set_aspect("equal")
        ax.set_xlabel("mm to the right")
        ax.set_ylabel("mm forward")
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title("paths over the support foot", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path

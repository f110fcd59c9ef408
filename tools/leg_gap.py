#!/usr/bin/env python3
"""Where the legs come together in one simulated kick: at every tick the distance between the legs
(the URDF's collision geometry, the IK library's model) in four joint sets, so a contact can be laid
to its cause:
  plan      the plan's poses at the tick's time (what the planner checked, min_leg_distance apart);
  ahead     the plan's poses `lead` (servo_lag) ahead, as the controller commands them, unstabilized;
  command   the joint goals sent (the stabilizer's trunk, the sole flattening, the support yaw, the lead);
  aimed     the goals as the motors aim at them (less the encoders' zero offsets, through the gear play);
  lagged    the aimed goals through a first-order lag of servo_lag (the planner's model of the servos);
  actual    the simulated joints' true angles (the lagging servos).
Printed: the closest tick of each, the ticks the legs touched in the simulation (sim.leg_contacts) with
the distances there, and the joint furthest from its aim there (aimed - actual) with its torque.

  python3 tools/leg_gap.py X Y DEG SPEED [--seed S] [--realism L] [--stabilizer MODE]
      [--faults-off K,..] [--faults-only K,..] [--urdf U --robot-yaml Y] [--every N]
(the workspace sourced; --every N: every N-th tick of the kick's single support too)
"""
import math
import os
import sys

import numpy as np

from dynamic_kick.controller import SINGLE_SUPPORT_PHASES
from dynamic_kick.kinematics import IKError, Kinematics
from dynamic_kick.realism import backlash_target
from dynamic_kick.sim_kick import sensors_of
from dynamic_kick.urdf_text import read_urdf

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from trace_kick import arguments, started  # noqa: E402  (the same arguments and start as a traced kick)

SETS = ("plan", "ahead", "command", "aimed", "lagged", "actual")


def main():
    ap = arguments(__doc__.splitlines()[0], realism="randomized")
    ap.add_argument("--every", type=int, default=0)
    a = ap.parse_args()
    run = started(a)
    if run is None:
        return 0
    w, sim, controller, kick, _foot, duration = run
    model = Kinematics(w.robot, read_urdf(a.urdf))     # its own solvers: the kick's warm starts untouched
    f = sim.faults
    print("faults: command delay %.1f ms, state delay %.1f ms, compliance %.2f (lag %.0f ms), backlash %.2f deg; "
          "lead %.0f ms" % (1000 * f.command_delay, 1000 * f.state_delay, f.compliance,
                            1000 * sim.time_step * f.compliance / sim.position_gain, math.degrees(f.backlash),
                            1000 * controller.lead))
    names = model.joint_names
    offsets = np.array([f.joint_offset.get(n, 0.0) for n in names])
    sim.step()
    t0 = sim.time
    rows = []      # (t, phase, touching, {set: 12 angles})
    played = {}
    lagged, tau = None, max(controller.engine.params.servo_lag, 1e-3)
    while sim.time < t0 + duration + 0.5:
        s = sensors_of(sim)
        goals = kick.joint_goals(s)
        if goals is not None:
            sim.set_joint_goals(goals)
        plan, cmd = controller.plan, controller.last_command
        sim.step()
        if plan is None or cmd is None or goals is None:
            continue
        q = {"command": np.array([goals[n] for n in names])}
        for label, when in (("plan", s.t), ("ahead", s.t + controller.lead)):
            p = plan.sample(when)
            try:
                sol = model.solve(plan.support, p.trunk, p.flying_foot)
                q[label] = np.array([sol[n] for n in names])
            except IKError:
                q[label] = np.full(12, np.nan)
        aim = q["command"] - offsets
        if f.backlash:      # the motors' side of the gear play, as sim_servos drives it (no command delay)
            aim = np.array([backlash_target(g, played.get(n, g), f.backlash) for n, g in zip(names, aim)])
            played.update(zip(names, aim))
        q["aimed"] = aim
        lagged = aim if lagged is None else lagged + (1.0 - math.exp(-sim.time_step / tau)) * (aim - lagged)
        q["lagged"] = lagged
        pos = sim._joint_state_now()[0]
        q["actual"] = np.array([pos[sim.joint_names.index(n)] for n in names])
        _, _, _, applied = sim.joint_states()
        load = {n: abs(float(e)) / max(sim.effort[n], 1e-9) for n, e in zip(sim.joint_names, applied)}
        rows.append((sim.time - t0, cmd.phase, bool(sim.leg_contacts()), q, load))
    dist = {k: model.leg_distances(np.array([r[3][k] for r in rows]))[0] for k in SETS}
    links = model.leg_distances(np.array([r[3]["actual"] for r in rows]))[1:]
    single = np.array([r[1] in SINGLE_SUPPORT_PHASES for r in rows])
    print("closest in single support (mm):  " + "  ".join(
        "%s %.1f at %.3f s" % (k, 1000 * np.nanmin(np.where(single, dist[k], np.inf)),
                               rows[int(np.nanargmin(np.where(single, dist[k], np.inf)))][0]) for k in SETS))
    touching = [i for i, r in enumerate(rows) if r[2]]
    print("ticks with the legs touching in the simulation: %d" % len(touching))
    shown = set(touching[:3] + touching[-2:])
    if touching:
        worst = min(touching, key=lambda i: dist["actual"][i])
        shown.add(worst)
    if a.every:
        shown |= {i for i in range(0, len(rows), a.every) if single[i]}
    for i in sorted(shown):
        r = rows[i]
        lag = r[3]["aimed"] - r[3]["actual"]
        j = int(np.argmax(np.abs(lag)))
        print("%.3f %-10s %s  " % (r[0], r[1], "TOUCH" if r[2] else "     ")
              + "  ".join("%s %+5.1f" % (k, 1000 * dist[k][i]) for k in SETS)
              + "  mm; %s-%s; largest lag %s %+.1f deg (torque %.0f%% of its effort)"
              % (links[0][i], links[1][i], names[j], math.degrees(lag[j]), 100 * r[4][names[j]]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The planner process's wall time, CPU time and wait for a core (planner.run_queue_wait) per plan, at
three priorities side by side: the node's niceness (--planner-nice 0's), niceness -N in the node's own
session (so sharing its Linux autogroup) and -N in a session of its own (PlannerProcess's default). The
same goals as tools/plan_cpu.py (perf_benchmark's four kicks from the simulation's stance), each
planner process in turn, alternating the order each round, asleep --pause s before each plan as a
planner waits between goals. On a machine busy with other sessions' work the first two wait about as
long as they run; the third does not.

  python3 tools/planner_wait.py [--rounds 6] [--nice -10] [--pause 0.3]
  (the workspace sourced; lowering niceness needs CAP_SYS_NICE or a nice limit)
"""
import argparse
import math
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.realpath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--nice", type=int, default=-10)
    ap.add_argument("--pause", type=float, default=0.3)
    a = ap.parse_args()
    sys.path.insert(0, HERE)
    import plan_cpu
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.planner import PlannerProcess, Snapshot
    from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml
    kicks, _bench = plan_cpu.goals()
    goals = [KickGoal(bx, by, math.radians(deg), v) for bx, by, deg, v in kicks]
    sensors = plan_cpu.stance()
    robot = load_robot_yaml()
    with open(DEFAULT_URDF) as f:
        urdf = f.read()
    mine = os.getpriority(os.PRIO_PROCESS, 0)
    procs = {"the node's niceness": PlannerProcess(robot, urdf, nice=0),
             "%d, the node's session" % a.nice: PlannerProcess(robot, urdf, nice=0),
             "%d, its own session" % a.nice: PlannerProcess(robot, urdf, nice=a.nice)}
    same_session = list(procs.values())[1]
    os.setpriority(os.PRIO_PROCESS, same_session.proc.pid, max(-20, mine + a.nice))
    print("load %.2f %.2f %.2f; %s" % (os.getloadavg() + (list(procs.values())[2].priority,)))
    snap = Snapshot(t=sensors.t, sensors=sensors, running=None)
    for p in procs.values():
        p.prepare("warm-up", goals[0], snap)
    got = {name: [] for name in procs}
    names = list(procs)
    for i in range(a.rounds):
        for g in goals:
            for name in names if i % 2 == 0 else names[::-1]:
                time.sleep(a.pause)
                start = time.perf_counter()
                planning = procs[name].prepare("g", g, snap).planning
                got[name].append(planning + (time.perf_counter() - start,))
    for name, rows in got.items():
        med = [1e3 * statistics.median(r[k] for r in rows if r[k] is not None) if any(r[k] is not None for r in rows)
               else float("nan") for k in range(4)]
        print("%-26s wall %6.2f  CPU %6.2f  wait for a core %6.2f  round trip %6.2f ms (medians, n=%d)"
              % ((name,) + tuple(med) + (len(rows),)))
    print("load %.2f %.2f %.2f" % os.getloadavg())
    for p in procs.values():
        p.close()


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The CPU time of planning perf_benchmark's four kicks (and its UNREACHABLE goal) in-process, from the
simulation's stance (KidSim stood 0.3 s, as perf_benchmark's choose_kicks), as the planner process
plans them: KickController.plan_kick, thread CPU time, medians over the rounds.

  python3 tools/plan_cpu.py [--rounds 20] [--pause S] [--profile OUT.prof] [--src-a DIR --src-b DIR]
                            [--json OUT] [--no-unreachable] [--goals REACH.json]

With --src-a / --src-b (two trees' src/ folders, each with its built _leg_ik next to the package, e.g.
TREE/build/ws/devel/lib/python3/dist-packages/dynamic_kick; each child runs its own tree's C++ library, its devel/lib put
first on LD_LIBRARY_PATH), the same goals are planned by two child
processes, one per tree, alternating which goes first each round (so the machine's load falls on both
alike), and each plan's outcome is compared goal by goal (planned or not, its phases and contact, its
samples); --goals: every goal of a reach_benchmark --json file instead, from the YAML's standing pose
as reach_benchmark plans them (with --src-a/--src-b: the same plans and refusals goal by goal). --profile: cProfile of the rounds in this process, to OUT.prof (and the top of it printed).
The workspace sourced.
"""
import argparse
import json
import math
import os
import pickle
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.realpath(__file__))


def goals():
    """perf_benchmark's four kicks at the speed its choose_kicks gives them, and its UNREACHABLE goal."""
    sys.path.insert(0, os.path.join(os.path.dirname(HERE), "scripts"))
    import importlib.machinery
    import importlib.util
    loader = importlib.machinery.SourceFileLoader("perf_benchmark", os.path.join(os.path.dirname(HERE), "scripts",
                                                                                 "perf_benchmark"))
    spec = importlib.util.spec_from_loader("perf_benchmark", loader)
    bench = importlib.util.module_from_spec(spec)
    loader.exec_module(bench)
    kicks = bench.choose_kicks()
    return kicks, bench


def stance():
    """The Sensors of the simulated robot stood 0.3 s (the stance sim.launch plans the kicks from)."""
    from dynamic_kick.robot_args import load_robot
    from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML
    from dynamic_kick.sim import KidSim
    from dynamic_kick.sim_kick import sensors_of, stand
    r = load_robot(DEFAULT_URDF, DEFAULT_YAML)
    sim = KidSim(r.urdf, robot=r.config)
    sim.reset()
    stand(sim, 0.3)
    s = sensors_of(sim)
    sim.close()
    return s


def plan_all(controller, goal_list, sensors, pause=0.0):
    """[(cpu ms, outcome)] for each goal: the outcome is a digest of the plan (or the refusal); pause: s
    asleep before each plan."""
    import numpy as np
    from dynamic_kick.engine import GoalRejected, GoalUnreachable
    out = []
    for g in goal_list:
        if pause > 0:
            time.sleep(pause)
        t = time.thread_time()
        try:
            plan = controller.plan_kick(g, sensors)
            cpu = 1000.0 * (time.thread_time() - t)
            ts = np.arange(plan.start_time, plan.end_time, 0.01)
            digest = ("planned", plan.kicking_foot, [(n, round(a, 6), round(b, 6)) for n, a, b in plan.phases],
                      round(plan.t_contact, 6), float(np.round(plan.foot.sample_array(ts), 6).sum()),
                      float(np.round(plan.trunk.sample_array(ts), 6).sum()))
        except (GoalRejected, GoalUnreachable) as e:
            cpu = 1000.0 * (time.thread_time() - t)
            digest = (type(e).__name__, str(e))
        out.append((cpu, digest))
    return out


def child():
    """A child of --src-a/--src-b: reads (goals, sensors) then 'go' lines, answers each with plan_all."""
    from dynamic_kick.controller import KickController
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.robot_args import load_robot
    from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML
    r = load_robot(DEFAULT_URDF, DEFAULT_YAML)
    controller = KickController(r.config, Kinematics(r.config, r.urdf_xml))
    inp, out = sys.stdin.buffer, os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    goal_list, sensors = pickle.load(inp)
    while True:
        try:
            pickle.load(inp)
        except EOFError:
            return
        pickle.dump(plan_all(controller, goal_list, sensors), out)
        out.flush()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--profile")
    ap.add_argument("--src-a")
    ap.add_argument("--src-b")
    ap.add_argument("--json")
    ap.add_argument("--no-unreachable", action="store_true")
    ap.add_argument("--pause", type=float, default=0.0,
                    help="s asleep before each plan, as the planner process waits between goals (its caches go cold); "
                         "not with --src-a/--src-b")
    ap.add_argument("--goals", help="a reach_benchmark --json file: its goals, from the standing pose")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        return child()
    from dynamic_kick.engine import KickGoal
    kicks, bench = goals()
    goal_list = [KickGoal(bx, by, math.radians(deg), v) for bx, by, deg, v in kicks]
    names = ["kick %.2f %+.2f %+.0fdeg %.2f m/s" % k for k in kicks]
    if not a.no_unreachable:
        bx, by, deg, v = bench.UNREACHABLE_PLACE if hasattr(bench, "UNREACHABLE_PLACE") else (None,) * 4
        if bx is not None:
            from dynamic_kick.goal_places import GoalPlaces
            places = GoalPlaces.of(bench.robot().config)
            g = KickGoal(places.x(bx), places.y(by), math.radians(deg), places.speed(v))
            goal_list.append(g)
            names.append("UNREACHABLE %.2f %+.2f" % (g.ball_x, g.ball_y))
    sensors = stance()
    if a.goals:
        from dynamic_kick.controller import Sensors
        rows = json.load(open(a.goals))
        goal_list = [KickGoal(**{k: v for k, v in r["goal"].items() if k in KickGoal.__dataclass_fields__})
                     for r in rows]
        names = ["goal %.3f %+.3f %+.0fdeg %.2f m/s" % (g.ball_x, g.ball_y, math.degrees(g.kick_yaw), g.kick_speed)
                 for g in goal_list]
        sensors = Sensors(t=0.0, joints=dict(bench.robot().config.standing_joints))
    print("load %.2f %.2f %.2f" % os.getloadavg())
    if a.src_a and a.src_b:
        return ab(a, goal_list, names, sensors)
    from dynamic_kick.controller import KickController
    from dynamic_kick.kinematics import Kinematics
    r = bench.robot()
    controller = KickController(r.config, Kinematics(r.config, r.urdf_xml))
    plan_all(controller, goal_list, sensors)        # warm up
    prof = None
    if a.profile:
        import cProfile
        prof = cProfile.Profile()
        prof.enable()
    rounds = [plan_all(controller, goal_list, sensors, a.pause) for _ in range(a.rounds)]
    if prof is not None:
        prof.disable()
        prof.dump_stats(a.profile)
        import pstats
        pstats.Stats(a.profile).sort_stats("tottime").print_stats(30)
    for i, n in enumerate(names):
        print("%-40s CPU ms median %.2f  (%s)" % (n, statistics.median(r[i][0] for r in rounds), rounds[0][i][1][0]))
    kick_cpu = [statistics.median(r[i][0] for i in range(len(kicks))) for r in rounds]
    print("the four kicks: median of each round's median %.2f ms CPU" % statistics.median(kick_cpu))
    return 0


def tree_lib(src):
    """The devel space's lib folder (with libdynamic_kick_ik.so) of a --src-a/--src-b folder, or None."""
    here = os.path.realpath(src)
    for _ in range(4):
        if os.path.exists(os.path.join(here, "libdynamic_kick_ik.so")):
            return here
        here = os.path.dirname(here)
    return None


def ab(a, goal_list, names, sensors):
    procs = {}
    for name, src in (("A", a.src_a), ("B", a.src_b)):
        env = dict(os.environ, PYTHONPATH=src + os.pathsep + os.environ.get("PYTHONPATH", ""))
        # the tree's own C++ library too: the binding finds libdynamic_kick_ik.so through LD_LIBRARY_PATH
        # before its RUNPATH, so without this both children would run the sourced tree's IK
        lib = tree_lib(src)
        if lib is not None:
            env["LD_LIBRARY_PATH"] = lib + os.pathsep + os.environ.get("LD_LIBRARY_PATH", "")
        p = subprocess.Popen([sys.executable, os.path.realpath(__file__), "--child"], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, env=env)
        pickle.dump((goal_list, sensors), p.stdin)
        p.stdin.flush()
        procs[name] = p

    def run(name):
        p = procs[name]
        pickle.dump("go", p.stdin)
        p.stdin.flush()
        return pickle.load(p.stdout)
    run("A"), run("B")          # warm up
    results = {"A": [], "B": []}
    for i in range(a.rounds):
        for name in ("A", "B") if i % 2 == 0 else ("B", "A"):
            results[name].append(run(name))
    for p in procs.values():
        p.stdin.close()
        p.wait()
    same = all(ra[i][1] == rb[i][1] for ra, rb in zip(results["A"], results["B"]) for i in range(len(names)))
    report = {}
    for i, n in enumerate(names):
        ma = statistics.median(r[i][0] for r in results["A"])
        mb = statistics.median(r[i][0] for r in results["B"])
        report[n] = (ma, mb)
        print("%-40s CPU ms median A %.2f  B %.2f  (%s)" % (n, ma, mb, results["A"][0][i][1][0]))
    k = len([n for n in names if n.startswith("kick")]) or len(names)
    for name in ("A", "B"):
        print("%s: the %s, median over rounds of the rounds' medians %.2f ms CPU" % (
            name, "four kicks" if k < len(names) or not a.goals else "goals", statistics.median(statistics.median(r[i][0] for i in range(k)) for r in results[name])))
    print("the same outcome goal by goal, every round: %s" % same)
    if not same:
        for i, n in enumerate(names):
            if results["A"][0][i][1] != results["B"][0][i][1]:
                print("  differs:", n, results["A"][0][i][1], results["B"][0][i][1])
    print("load %.2f %.2f %.2f" % os.getloadavg())
    if a.json:
        with open(a.json, "w") as f:
            json.dump(report, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())

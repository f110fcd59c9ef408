"""Kick evaluation in simulation: run many kicks in-process (in parallel worker processes, each with
its own pybullet world), summarize them. Used by scripts/kick_benchmark (the grid, dynamic kick against
the animation baseline) and scripts/stabilizer_benchmark (stabilizer modes under disturbances).

A task is a plain dict, so it crosses process boundaries and lands in the JSON as it is:
  kick: "dynamic" or "animation"; goal: (ball x, ball y, kick yaw rad, speed m/s);
  stabilizer: mode or None (the YAML's); friction; torso_offset: (kg, (x, y, z)) or None;
  push: (s after start, (fx, fy, fz) N, duration s) or None; ball_offset: (dx, dy) m;
  verify_rejection: for a goal the dynamic kick rejects as unreachable, search exhaustively (every
  candidate of a denser set, both feet: KickEngine(search="exhaustive")) and kick any plan found, to
  tell a right rejection from a miss;
  params: engine and stabilizer parameters that differ from the robot YAML's (tuning);
  seed: the sensor noise's seed for this kick (None: the worker's stream goes on), so a rerun (in-process
  or over ROS) is the same run; realism: "ideal", "robot" or "randomized" (dynamic_kick.realism: a
  randomized robot's faults are drawn from the seed);
  ball_velocity: (vx, vy) m/s in base_footprint, a rolling ball (set rolling from the goal's place when
  the robot has stood); kick_distance: m the ball should roll (0: the goal's speed); the run then
  watches the ball until it stops (ball_distance: how far it rolled from the contact), as it does with
  roll_to_stop.
"""
import math
import multiprocessing
import os
import statistics
import sys
import time
from dataclasses import replace

import numpy as np

from .animation import Animation, AnimationKick
from .controller import KickController
from .engine import KickGoal, KickParams
from .kinematics import Kinematics
from .robot_config import DEFAULT_ANIMATION, DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
from .sim import KidSim
from .sim_kick import run_kick
from .stabilizer import StabilizerParams
from .urdf_text import read_urdf


def task(kick, goal, **kw):
    t = dict(kick=kick, goal=tuple(goal), stabilizer=None, friction=1.0, torso_offset=None, push=None,
             ball_offset=(0.0, 0.0), verify_rejection=False, params={}, seed=None, realism="ideal")
    t.update(kw)
    return t


class Worker:
    """One process's robot, kinematics and simulation worlds (one per ground friction and torso mass)."""

    def __init__(self, robot_yaml=DEFAULT_YAML, urdf=DEFAULT_URDF, animation=DEFAULT_ANIMATION):
        self.robot = load_robot_yaml(robot_yaml)
        self.urdf = urdf
        self.kinematics = Kinematics(self.robot, read_urdf(urdf))
        self.animation = Animation.load(animation) if os.path.exists(animation) else None
        self.sims = {}

    def sim(self, friction, torso_offset, realism="ideal"):
        key = (friction, None if torso_offset is None else (torso_offset[0], tuple(torso_offset[1])), realism)
        if key not in self.sims:
            self.sims[key] = KidSim(self.urdf, robot=self.robot, ground_friction=friction,
                                    torso_mass_offset=torso_offset, realism=realism)
        return self.sims[key]

    def controller(self, t, search="default"):
        """The kick's controller for a task; search "exhaustive": every candidate of a denser set
        (KickEngine's measuring search), to tell a right rejection from a miss."""
        defaults = dict(self.robot.kick_defaults)
        defaults.update(t.get("params") or {})
        stab = StabilizerParams.from_dict(defaults)
        if t["stabilizer"]:
            stab = replace(stab, stabilizer=t["stabilizer"])
        c = KickController(self.robot, self.kinematics, KickParams.from_dict(defaults), stab)
        c.engine.search = search
        return c

    def run(self, t):
        started = time.perf_counter()
        sim = self.sim(t["friction"], t["torso_offset"], t.get("realism", "ideal"))
        goal = KickGoal(*t["goal"])
        if t.get("kick_distance"):
            goal = replace(goal, kick_distance=float(t["kick_distance"]))
        rolling = dict(ball_velocity=tuple(t["ball_velocity"])) if t.get("ball_velocity") else {}
        if t.get("kick_distance") or t.get("roll_to_stop"):
            rolling["roll_until"] = 100.0      # until it stops
        if t["kick"] == "animation":
            if self.animation is None:
                raise RuntimeError("no animation baseline: run scripts/record_animation_kick")
            kick = AnimationKick(self.animation)
        else:
            kick = self.controller(t)
        push = t["push"]
        sim_start = sim.time       # the simulation's clock runs on across resets
        o = run_kick(sim, kick, goal, ball_offset=t["ball_offset"], push=push, seed=t.get("seed"), **rolling)
        d = o.as_dict()
        d["task"] = t
        d["wrongly_rejected"] = None
        if o.status == "unreachable" and t["verify_rejection"]:
            second = run_kick(sim, self.controller(t, search="exhaustive"), goal,
                              ball_offset=t["ball_offset"], push=push, seed=t.get("seed"), **rolling)
            d["wrongly_rejected"] = bool(second.success)
        d["wall_time"] = time.perf_counter() - started
        d["sim_time"] = sim.time - sim_start
        return d


_worker = None


def _init_worker(args):
    global _worker
    _worker = Worker(*args)


def _run(t):
    return _worker.run(t)


def run_tasks(tasks, workers=None, progress=True, worker_args=()):
    """Run the tasks (in order of the results) in `workers` processes, with a progress bar on stderr."""
    workers = workers or os.cpu_count() or 1
    results = []
    started = time.time()
    if workers == 1:
        _init_worker(worker_args)
        iterator = map(_run, tasks)
        pool = None
    else:
        pool = multiprocessing.get_context("fork").Pool(workers, _init_worker, (worker_args,))
        iterator = pool.imap(_run, tasks, chunksize=1)
    try:
        for r in iterator:
            results.append(r)
            if progress:
                _progress(len(results), len(tasks), started)
    finally:
        if pool is not None:
            pool.close()
            pool.join()
    if progress:
        sys.stderr.write("\n")
    return results


def _progress(done, total, started, width=40):
    elapsed = time.time() - started
    eta = elapsed / done * (total - done)
    filled = int(width * done / total)
    sys.stderr.write("\r[%s%s] %d/%d  %.0f s, %.0f s left " % ("#" * filled, "." * (width - filled),
                                                               done, total, elapsed, eta))
    sys.stderr.flush()


# ---------------------------------------------------------------------------- summaries
def summarize(results):
    """Figures of one set of kicks (one kick type, one condition)."""
    n = len(results)
    kicked = [r for r in results if r["status"] == "kicked"]
    unreachable = [r for r in results if r["status"] == "unreachable"]
    rejected = [r for r in results if r["status"] == "rejected"]
    success = [r for r in kicked if r["success"]]
    errors = [r["direction_error"] for r in kicked if r["ball_hit"]]
    ratios = [r["ball_speed"] / r["goal"]["kick_speed"] for r in kicked if r["ball_hit"] and r["goal"]["kick_speed"] > 0]
    verified = [r for r in unreachable if r["wrongly_rejected"] is not None]
    return {
        "goals": n,
        "kicked": len(kicked),
        "unreachable": len(unreachable),
        "rejected": len(rejected),
        "success": len(success),
        "success_of_all": _ratio(len(success), n),
        "success_of_kicked": _ratio(len(success), len(kicked)),
        "fell": sum(r["fell"] for r in kicked),
        "ball_hit": sum(r["ball_hit"] for r in kicked),
        "median_direction_error": statistics.median(errors) if errors else float("nan"),
        "speed_ratio_median": statistics.median(ratios) if ratios else float("nan"),
        "speed_within_20pct": _ratio(sum(0.8 <= q <= 1.2 for q in ratios), len(ratios)),
        "wrong_rejections": sum(bool(r["wrongly_rejected"]) for r in verified),
        "rejections_verified": len(verified),
        "ik_failures": sum(r["ik_failures"] for r in kicked),
        "leg_contacts": sum(r.get("leg_contacts", 0) for r in kicked),
        "kicks_with_leg_contact": sum(bool(r.get("leg_contacts", 0)) for r in kicked),
    }


def _ratio(a, b):
    return a / b if b else float("nan")


def real_time_factor(results):
    sim = sum(r["sim_time"] for r in results if r["status"] == "kicked")
    wall = sum(r["wall_time"] for r in results if r["status"] == "kicked")
    return sim / wall if wall else float("nan")


def goal_grid(xs, ys, directions_deg, speeds):
    return [(x, y, math.radians(d), v) for v in speeds for d in directions_deg for x in xs for y in ys]


def random_goals(n, seed, x_range, y_range, speed_range, yaw_range=(-90.0, 90.0)):
    """n goals drawn uniformly in the ranges (metres and m/s of the robot: dynamic_kick.goal_places)."""
    rng = np.random.default_rng(seed)
    return [(float(rng.uniform(*x_range)), float(rng.uniform(*y_range)),
             math.radians(float(rng.uniform(*yaw_range))), float(rng.uniform(*speed_range)))
            for _ in range(n)]

"""Kicks of a benchmark's task list through the whole ROS graph (sim.launch: simulation, IK node, kick
node, an actionlib client), measured as the in-process runs measure them, and compared with them.

`kick_over_ros(tasks, logdir)` starts a graph of its own, runs `python3 -m dynamic_kick.ros.kick_set`
as the client inside it, and returns one result dict per task (the fields of sim_kick.KickOutcome
that can be observed from outside: status, foot, ball hit, direction, speed, tilt, fell, leg contacts).
`compare(tasks, in_process, ros)` prints the table and returns the agreement figures.
"""
import json
import math
import os
import sys
import time

UPRIGHT_LIMIT_DEG = 20.0   # the in-process runs' limit (sim_kick.UPRIGHT_LIMIT)
DIRECTION_TOLERANCE = 2.0  # deg: two runs of one goal agree when their ball directions are this close
SPEED_TOLERANCE = 0.05     # and their ball speeds within this fraction


def _client(tasks, out):
    """(In its own process, in the graph's environment.) Kick each task's goal through actionlib."""
    import actionlib
    import rospy
    from geometry_msgs.msg import Point, Pose2D, Vector3
    from nav_msgs.msg import Odometry
    from std_msgs.msg import UInt32

    from dynamic_kick.geometry import tilt_of_quaternion
    from dynamic_kick.msg import KickAction, KickGoal as KickGoalMsg, KickResult
    from dynamic_kick.srv import PushRobot, ResetSim
    from dynamic_reconfigure.client import Client as ReconfigureClient
    rospy.init_node("kick_set_client")
    client = actionlib.SimpleActionClient("dynamic_kick", KickAction)
    client.wait_for_server(rospy.Duration(120))
    rospy.wait_for_service("sim/reset", 60)
    reset = rospy.ServiceProxy("sim/reset", ResetSim)
    push = rospy.ServiceProxy("sim/push", PushRobot)
    reconfigure = ReconfigureClient("dynamic_kick", timeout=60)
    default_mode = rospy.get_param("/robot_config/kick/stabilizer", "closed_loop")
    applied = {}
    state = {"ball": None, "tilt": 0.0, "speed": 0.0, "legs": 0, "watch": False}

    def on_ball(m):
        state["ball"] = m
        if state["watch"]:
            v = m.twist.twist.linear
            state["speed"] = max(state["speed"], math.hypot(v.x, v.y))

    def on_robot(m):
        if state["watch"]:
            q = m.pose.pose.orientation
            state["tilt"] = max(state["tilt"], math.degrees(tilt_of_quaternion(q.x, q.y, q.z, q.w)))

    # every tick's message (a dropped one could be the ball's fastest or the robot's most tilted)
    rospy.Subscriber("sim/ball", Odometry, on_ball, queue_size=100000)
    rospy.Subscriber("sim/robot", Odometry, on_robot, queue_size=100000)
    rospy.Subscriber("sim/leg_contacts", UInt32, lambda m: state.update(legs=m.data), queue_size=10)
    status_of = {KickResult.SUCCESS: "kicked", KickResult.UNREACHABLE: "unreachable",
                 KickResult.REJECTED: "rejected", KickResult.ABORTED: "aborted"}
    results = []
    for t in tasks:
        bx, by, yaw, speed = t["goal"]
        # the task's stabilizer mode and parameters, set as a user would (dynamic_reconfigure)
        wanted = dict(t.get("params") or {}, stabilizer=t.get("stabilizer") or default_mode)
        if any(applied.get(k) != v for k, v in wanted.items()):
            reconfigure.update_configuration(wanted)
            applied.update(wanted)
        state["watch"] = False
        dx, dy = t.get("ball_offset") or (0.0, 0.0)      # the goal is wrong by this much
        reset(robot=Pose2D(0, 0, 0), ball_position=Point(bx + dx, by + dy, 0), ball_velocity=Vector3(),
              seed=int(t.get("seed") or 0))
        rospy.sleep(0.5)                       # sim time: the robot stands, as in-process
        if t.get("push"):
            after, force, duration = t["push"]
            answer = push(force=Vector3(*force), duration=duration, after_kick_start=after)
            assert answer.success, answer.message
        p0 = state["ball"].pose.pose.position
        state.update(tilt=0.0, speed=0.0, watch=True)
        g = KickGoalMsg()
        g.header.frame_id = rospy.get_param("/robot_config/frames/base_footprint", "base_footprint")
        g.ball_position = Point(bx, by, 0.0)
        g.kick_direction.z, g.kick_direction.w = math.sin(yaw / 2), math.cos(yaw / 2)
        g.kick_speed = speed
        feet = []
        client.send_goal(g, feedback_cb=lambda f: feet.append(f.kicking_foot))
        deadline = time.monotonic() + 120
        while not client.wait_for_result(rospy.Duration(0.05)) and time.monotonic() < deadline:
            pass
        res = client.get_result()
        code = res.code if res is not None else -1
        if code in (KickResult.SUCCESS, KickResult.ABORTED):
            rospy.sleep(2.0)                   # sim time: the ball rolls on, the robot must stay up
        p1 = state["ball"].pose.pose.position
        dx, dy = p1.x - p0.x, p1.y - p0.y
        hit = math.hypot(dx, dy) > 0.05
        status = status_of.get(code, "no result")
        fell = status == "aborted" and "fell" in res.reason or state["tilt"] > UPRIGHT_LIMIT_DEG
        kicked = status in ("kicked", "aborted") and bool(feet)
        # the robot stood at the world's origin facing x: world directions are base_footprint's
        error = abs(math.degrees(math.atan2(math.sin(math.atan2(dy, dx) - yaw),
                                            math.cos(math.atan2(dy, dx) - yaw)))) if hit else float("nan")
        results.append({"status": "kicked" if kicked else status, "direction_error": error,
                        "success": bool(kicked and hit and not fell and error <= 15.0),
                        "result": status, "reason": res.reason if res is not None else "no result",
                        "kicking_foot": feet[-1] if feet else "", "ball_hit": hit,
                        "ball_direction": math.atan2(dy, dx) if hit else None,
                        "ball_speed": state["speed"], "max_tilt": state["tilt"], "fell": bool(fell),
                        "leg_contacts": state["legs"]})
    with open(out, "w") as f:
        json.dump(results, f)


def kick_over_ros(tasks, logdir, urdf=None, robot_yaml=None):
    """Kick the tasks through ROS graphs of their own (one per ground friction, torso mass and realism,
    which are the simulation's launch arguments), on the robot of urdf and robot_yaml (default: the
    package's); one result dict per task, or None (with the graph's log tail printed) when a graph did
    not run."""
    robot_args = ["urdf:=%s" % os.path.abspath(urdf)] if urdf else []
    robot_args += ["robot_yaml:=%s" % os.path.abspath(robot_yaml)] if robot_yaml else []
    groups = {}
    for i, t in enumerate(tasks):
        offset = t.get("torso_offset")
        key = (float(t.get("friction", 1.0)), None if not offset else (offset[0], tuple(offset[1])),
               t.get("realism", "ideal"))
        groups.setdefault(key, []).append(i)
    results = [None] * len(tasks)
    for n, ((friction, offset, realism), indices) in enumerate(sorted(groups.items(), key=str)):
        args = ["ground_friction:=%g" % friction, "realism:=%s" % realism] + robot_args
        if offset is not None:
            args.append("torso_mass_offset:=[%g, %g, %g, %g]" % ((offset[0],) + tuple(offset[1])))
        got = _kick_in_one_graph([tasks[i] for i in indices], os.path.join(logdir, "graph%d" % n), args)
        if got is None:
            return None
        for i, r in zip(indices, got):
            results[i] = r
    return results


def _kick_in_one_graph(tasks, logdir, launch_args=()):
    from dynamic_kick.ros.graph import Graph
    os.makedirs(logdir, exist_ok=True)
    g = Graph("kick_set", logdir)
    out = os.path.join(logdir, "kick_set.json")
    tasks_path = os.path.join(logdir, "tasks.json")
    with open(tasks_path, "w") as f:
        json.dump(tasks, f)
    if os.path.exists(out):
        os.unlink(out)
    try:
        g.spawn("roslaunch", ["roslaunch", "-p", str(g.port), "dynamic_kick", "sim.launch",
                              "real_time_factor:=0"] + list(launch_args))
        if not g.wait_master():
            print("the ROS master did not come up:\n" + g.tail())
            return None
        c = g.spawn("client", [sys.executable, "-m", "dynamic_kick.ros.kick_set", tasks_path, out])
        try:
            c.wait(timeout=180 + 60 * len(tasks))
        except Exception:
            print("the ROS client timed out:\n" + g.tail())
            return None
        if c.returncode != 0 or not os.path.exists(out):
            print("the ROS client failed:\n" + g.tail())
            return None
        with open(out) as f:
            return json.load(f)
    finally:
        g.stop()


def _outcome(r):
    """What must be the same over ROS and in-process: kicked / unreachable / rejected, the foot, up or
    fell."""
    if r["status"] != "kicked":
        return r["status"]
    return "kicked %s%s" % (r["kicking_foot"], ", fell" if r["fell"] else "")


def compare(tasks, in_process, ros, out=print):
    """Print the goals side by side; return {"goals", "same_outcome", "agree", "max_ddir",
    "max_dspeed_rel", "ros_falls", "ros_falls_not_in_process", "ros_leg_contacts"}."""
    out("%-30s %-22s %-22s %7s %8s  %s" % ("goal (x, y, deg, m/s)", "in-process", "ROS", "d dir",
                                           "d speed", "agree"))
    figures = dict(goals=len(tasks), same_outcome=0, agree=0, max_ddir=0.0, max_dspeed_rel=0.0,
                   ros_falls=0, ros_falls_not_in_process=0, ros_leg_contacts=0)
    for t, a, b in zip(tasks, in_process, ros):
        oa, ob = _outcome(a), _outcome(b)
        same = oa == ob
        ok = same
        d1 = d2 = ""
        if same and a["status"] == "kicked" and a["ball_hit"] and b["ball_hit"]:
            dd = abs(math.degrees(math.atan2(math.sin(a["ball_direction"] - b["ball_direction"]),
                                             math.cos(a["ball_direction"] - b["ball_direction"]))))
            ds = abs(a["ball_speed"] - b["ball_speed"]) / max(a["ball_speed"], 1e-6)
            figures["max_ddir"] = max(figures["max_ddir"], dd)
            figures["max_dspeed_rel"] = max(figures["max_dspeed_rel"], ds)
            ok = dd <= DIRECTION_TOLERANCE and ds <= SPEED_TOLERANCE
            d1, d2 = "%.1f°" % dd, "%.1f%%" % (100 * ds)
        elif same and a["status"] == "kicked" and a["ball_hit"] != b["ball_hit"]:
            ok = False
        figures["same_outcome"] += same
        figures["agree"] += ok
        figures["ros_falls"] += bool(b["fell"])
        figures["ros_falls_not_in_process"] += bool(b["fell"] and not a["fell"])
        figures["ros_leg_contacts"] += int(b.get("leg_contacts", 0))
        x, y, yaw, v = t["goal"]
        out("%-30s %-22s %-22s %7s %8s  %s" % ("(%.2f, %+.2f, %+4.0f, %.1f)" % (x, y, math.degrees(yaw), v),
                                               oa, ob, d1, d2, "yes" if ok else "NO"))
    out("agreement: %(agree)d of %(goals)d goals (same outcome %(same_outcome)d; direction within 2 deg and "
        "speed within 5%% where both kicked: largest differences %(max_ddir).1f deg, "
        "%(max_dspeed_rel_pct).1f%%); falls over ROS %(ros_falls)d (%(ros_falls_not_in_process)d not in-process); "
        "ticks with leg contact over ROS %(ros_leg_contacts)d"
        % dict(figures, max_dspeed_rel_pct=100 * figures["max_dspeed_rel"]))
    return figures


if __name__ == "__main__":
    with open(sys.argv[1]) as f:
        _client(json.load(f), sys.argv[2])

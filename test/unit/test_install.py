"""The package as it is deployed: `catkin_make install` (under the build lock, as `make build`), then,
from the install space alone (its setup.bash in a clean environment: no devel space, no source
checkout on any path), every script and launch file is there, the nodes of dynamic_kick.launch come
up, and sim.launch kicks a ball. (The install space's local_setup.bash: its setup.bash also sources the
workspaces CMake was configured with, the devel space among them.)"""
import json
import os
import signal
import subprocess
import tempfile
import time

import pytest

from dynamic_kick.ros.graph import free_port

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
BUILD = os.path.join(ROOT, "build")
WS = os.path.join(BUILD, "ws")
INSTALL = os.path.join(WS, "install")
VENV_BIN = os.path.join(BUILD, "venv", "bin")

# runs with the install space's python3: a kick through actionlib, the ball watched on sim/ball
CLIENT = r"""
import json, math, sys, time
import actionlib, rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point, Pose2D, Vector3
from nav_msgs.msg import Odometry
import dynamic_kick
from dynamic_kick.msg import KickAction, KickGoal
from dynamic_kick.srv import ResetSim
rospy.init_node("install_client")
client = actionlib.SimpleActionClient("dynamic_kick", KickAction)
out = {"module": dynamic_kick.__file__, "server": client.wait_for_server(rospy.Duration(90))}
if out["server"] and sys.argv[1] == "kick":
    rospy.wait_for_service("sim/reset", 30)
    rospy.ServiceProxy("sim/reset", ResetSim)(robot=Pose2D(0, 0, 0), ball_position=Point(0.2, -0.09, 0),
                                              ball_velocity=Vector3())
    rospy.sleep(0.5)
    start = rospy.wait_for_message("sim/ball", Odometry, 10).pose.pose.position
    goal = KickGoal()
    goal.header.frame_id = "base_footprint"
    goal.ball_position = Point(0.2, -0.09, 0.0)
    goal.kick_direction.w = 1.0
    goal.kick_speed = 1.2
    client.send_goal(goal)
    deadline = time.monotonic() + 90
    while not client.wait_for_result(rospy.Duration(0.1)) and time.monotonic() < deadline:
        pass
    rospy.sleep(1.5)
    end = rospy.wait_for_message("sim/ball", Odometry, 10).pose.pose.position
    res = client.get_result()
    out.update(state=client.get_state(), reason=res.reason if res else "", dx=end.x - start.x, dy=end.y - start.y,
               succeeded=client.get_state() == GoalStatus.SUCCEEDED)
print("RESULT " + json.dumps(out))
"""


# runs with the install space's python3: every node of the graph and its process's command line
NODES = r"""
import json, xmlrpc.client
import rosgraph
master = rosgraph.Master("/test_install")
out = {}
for name in sorted({n for group in master.getSystemState() for _t, nodes in group for n in nodes}):
    try:
        pid = xmlrpc.client.ServerProxy(master.lookupNode(name)).getPid("/test_install")[2]
        with open("/proc/%d/cmdline" % pid) as f:
            out[name] = f.read().split("\0")
    except Exception:
        pass
print("NODES " + json.dumps(out))
"""


@pytest.fixture(scope="module")
def install_env():
    log = os.path.join(BUILD, "install.log")
    with open(log, "w") as f:
        r = subprocess.run(["flock", os.path.join(BUILD, ".build.lock"), "catkin_make", "-C", WS, "install",
                            "-DPYTHON_EXECUTABLE=%s" % os.path.join(VENV_BIN, "python3"),
                            "-DCMAKE_BUILD_TYPE=Release"], cwd=WS, stdout=f, stderr=subprocess.STDOUT,
                           timeout=900)
    assert r.returncode == 0, "catkin_make install failed; see %s" % log
    clean = {"HOME": os.environ.get("HOME", "/root"), "LANG": "C.UTF-8",
             "PATH": "%s:/usr/bin:/bin" % VENV_BIN}
    # local_setup.bash: this install space alone (setup.bash chains to the workspaces CMake saw when it
    # configured, the devel space among them)
    dump = subprocess.run(["bash", "-c", "source %s/local_setup.bash && env -0" % INSTALL], env=clean,
                          capture_output=True, check=True).stdout.decode()
    env = dict(kv.split("=", 1) for kv in dump.split("\0") if "=" in kv)
    env["PATH"] = "%s:%s" % (VENV_BIN, env["PATH"])   # the venv's python3 (pybullet), as the README says
    for var in ("ROS_PACKAGE_PATH", "PYTHONPATH", "CMAKE_PREFIX_PATH", "LD_LIBRARY_PATH"):
        for path in env.get(var, "").split(":"):
            assert not path.startswith(os.path.join(WS, "devel")) and not path.startswith(os.path.join(WS, "src")), \
                "%s reaches outside the install space: %s" % (var, path)
    return env


def test_every_script_launch_file_and_the_binding_are_installed(install_env):
    scripts = sorted(f for f in os.listdir(os.path.join(ROOT, "scripts"))
                     if os.path.isfile(os.path.join(ROOT, "scripts", f)))
    bin_dir = os.path.join(INSTALL, "lib", "dynamic_kick")
    missing = [f for f in scripts if not os.access(os.path.join(bin_dir, f), os.X_OK)]
    assert not missing, "not installed (add them to catkin_install_python in CMakeLists.txt): %s" % missing
    for f in ("ik_node", "ik_benchmark"):
        assert os.access(os.path.join(bin_dir, f), os.X_OK)
    share = os.path.join(INSTALL, "share", "dynamic_kick")
    for d in ("launch", "urdf", "cfg"):
        assert sorted(os.listdir(os.path.join(share, d))) == sorted(
            f for f in os.listdir(os.path.join(ROOT, d)) if not f.startswith("__"))
    # a self-contained tree: no link back into the checkout
    for base, dirs, files in os.walk(INSTALL):
        for name in dirs + files:
            p = os.path.join(base, name)
            assert not os.path.islink(p) or os.path.realpath(p).startswith(INSTALL), "%s links to %s" % (
                p, os.path.realpath(p))
    found = subprocess.run(["rospack", "find", "dynamic_kick"], env=install_env, capture_output=True, text=True)
    assert found.stdout.strip() == share
    mod = subprocess.run(["python3", "-c", "import dynamic_kick._leg_ik as m, dynamic_kick.cfg.DynamicKickConfig as c; "
                          "print(m.__file__); print(c.__file__)"], env=install_env, capture_output=True, text=True,
                         cwd=tempfile.gettempdir())
    assert mod.returncode == 0, mod.stderr
    assert all(line.startswith(INSTALL) for line in mod.stdout.split()), mod.stdout


def test_make_robot_yaml_from_the_install_space(install_env):
    """The maker's subpackage (dynamic_kick.robot_yaml, setup.py's packages) is installed: the installed
    script gives the installed small humanoid's YAML back."""
    share = os.path.join(INSTALL, "share", "dynamic_kick")
    urdf = os.path.join(share, "urdf", "small_humanoid.urdf")
    r = subprocess.run(["rosrun", "dynamic_kick", "make_robot_yaml", urdf],
                       env=install_env, capture_output=True, text=True, timeout=120, cwd=tempfile.gettempdir())
    assert r.returncode == 0, r.stderr
    with open(os.path.join(share, "urdf", "small_humanoid.yaml")) as f:
        assert r.stdout == f.read()


class Graph:
    """roslaunch from the install space on a free port, stopped by its own process group."""

    def __init__(self, env, args):
        self.logdir = tempfile.mkdtemp(prefix="test_install_")
        self.env = dict(env, ROS_MASTER_URI="http://localhost:%d" % free_port(), ROS_HOSTNAME="localhost",
                        ROS_LOG_DIR=self.logdir, PYTHONUNBUFFERED="1")
        self.env.pop("ROS_IP", None)
        port = self.env["ROS_MASTER_URI"].rsplit(":", 1)[1]
        self.log = open(os.path.join(self.logdir, "roslaunch.log"), "w")
        self.proc = subprocess.Popen(["roslaunch", "-p", port, "dynamic_kick"] + args, env=self.env, stdout=self.log,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True)

    def run(self, cmd, timeout):
        return subprocess.run(cmd, env=self.env, capture_output=True, text=True, timeout=timeout,
                              cwd=tempfile.gettempdir())

    def client(self, what):
        r = self.run(["python3", "-c", CLIENT, what], timeout=240)
        line = [l for l in r.stdout.splitlines() if l.startswith("RESULT ")]
        assert line, "the client failed:\n%s\n%s\n%s" % (r.stdout[-2000:], r.stderr[-3000:], self.tail())
        return json.loads(line[-1][len("RESULT "):])

    def node_executables(self):
        """{node: the command line its process runs}."""
        r = self.run(["python3", "-c", NODES], timeout=60)
        line = [l for l in r.stdout.splitlines() if l.startswith("NODES ")]
        assert line, r.stderr[-2000:]
        return json.loads(line[-1][len("NODES "):])

    def tail(self):
        self.log.flush()
        with open(self.log.name) as f:
            return f.read()[-3000:]

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(timeout=10)
        self.log.close()


def test_sim_launch_from_the_install_space_kicks(install_env):
    g = Graph(install_env, ["sim.launch", "real_time_factor:=0"])
    try:
        out = g.client("kick")
        assert out["server"], g.tail()
        assert out["module"].startswith(INSTALL), out["module"]
        assert out["succeeded"], "%s\n%s" % (out["reason"], g.tail())
        dist = (out["dx"] ** 2 + out["dy"] ** 2) ** 0.5
        assert dist > 0.3, "the ball rolled only %.2f m" % dist
        assert abs(out["dy"]) < 0.27 * out["dx"], "the ball went off to the side"   # within 15 deg
        exes = g.node_executables()
        for node in ("/sim_node", "/dynamic_kick", "/ik_node", "/base_footprint_publisher"):
            assert node in exes, "%s not running: %s" % (node, sorted(exes))
            assert any(a.startswith(os.path.join(INSTALL, "lib", "dynamic_kick")) for a in exes[node]), exes[node]
    finally:
        g.stop()


def test_the_robots_launch_file_from_the_install_space_starts(install_env):
    """dynamic_kick.launch (what runs on a robot, the timer drive): its nodes come up from the install
    space and the action server answers (no robot: the kick node waits for sensors)."""
    g = Graph(install_env, ["dynamic_kick.launch"])
    try:
        out = g.client("server")
        assert out["server"], g.tail()
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            exes = g.node_executables()
            if {"/dynamic_kick", "/ik_node", "/base_footprint_publisher"} <= set(exes):
                break
            time.sleep(1.0)
        assert {"/dynamic_kick", "/ik_node", "/base_footprint_publisher"} <= set(exes), sorted(exes)
        assert g.run(["rosparam", "get", "/dynamic_kick/drive"], timeout=30).stdout.strip() == "timer"
    finally:
        g.stop()

"""A ROS graph of its own (roscore on a free port, launch files, nodes) for benchmarks that run the
kick through ROS beside in-process runs."""
import os
import signal
import socket
import subprocess
import time


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


class Graph:
    """Processes of one ROS graph with its own master (roslaunch -p PORT), stopped by their ids."""

    def __init__(self, name, logdir):
        self.name, self.logdir = name, logdir
        self.port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % self.port, ROS_HOSTNAME="localhost",
                        ROS_LOG_DIR=os.path.join(logdir, "ros"), PYTHONUNBUFFERED="1")
        self.env.pop("ROS_IP", None)
        self.procs = []

    def spawn(self, label, cmd):
        path = os.path.join(self.logdir, "%s_%s.log" % (self.name, label))
        fh = open(path, "w")
        p = subprocess.Popen(cmd, env=self.env, stdout=fh, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                             start_new_session=True)
        self.procs.append((label, p, fh, path))
        return p

    def wait_master(self, timeout=60.0):
        import rosgraph
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                rosgraph.Master("/perf_benchmark", master_uri=self.env["ROS_MASTER_URI"]).getPid()
                return True
            except Exception:
                time.sleep(0.2)
        return False

    def stop(self):
        for _label, p, fh, _path in reversed(self.procs):
            if p.poll() is None:
                try:
                    p.send_signal(signal.SIGINT)
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    for sig, wait in ((signal.SIGTERM, 5), (signal.SIGKILL, 5)):
                        try:
                            os.killpg(p.pid, sig)   # its own session: the process we started, and its children
                            p.wait(timeout=wait)
                            break
                        except (subprocess.TimeoutExpired, ProcessLookupError):
                            pass
            fh.close()
        self.procs = []

    def tail(self, lines=25):
        out = []
        for label, _p, _fh, path in self.procs:
            try:
                with open(path) as f:
                    text = f.read().splitlines()[-lines:]
            except OSError:
                continue
            out.append("---- %s (%s)\n%s" % (label, path, "\n".join(text)))
        return "\n".join(out)

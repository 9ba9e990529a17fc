"""A private ROS 1 master for a test: roscore on 127.0.0.1 on a free port with
its own ROS_HOME, processes started and stopped by their own ids, every wait
bounded. Runs under /usr/bin/python3 (Debian's rospy and rosbag live there)."""

import os
import signal
import socket
import subprocess
import tempfile
import time
import xmlrpc.client


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class RosMaster:
    def __init__(self, log):
        self.home = tempfile.mkdtemp(prefix="twintag-ros-")
        self.port = free_port()
        self.uri = "http://127.0.0.1:%d" % self.port
        self.env = dict(os.environ)
        self.env.update({"ROS_MASTER_URI": self.uri, "ROS_HOME": self.home, "ROS_IP": "127.0.0.1",
                         "ROS_HOSTNAME": "127.0.0.1", "ROS_LOG_DIR": os.path.join(self.home, "log")})
        self.env.pop("ROS_NAMESPACE", None)
        # The harness's own rospy talks to this master too.
        os.environ.update({k: self.env[k] for k in ("ROS_MASTER_URI", "ROS_HOME", "ROS_IP", "ROS_HOSTNAME",
                                                    "ROS_LOG_DIR")})
        self.log = log
        self.processes = []
        self.core = self.start(["/usr/bin/python3", "/usr/bin/roscore", "-p", str(self.port)], "roscore")
        self.wait_for_master(30.0)

    def start(self, argv, name):
        out = open(os.path.join(self.home, name + ".log"), "w")
        p = subprocess.Popen(argv, env=self.env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        self.processes.append((p, name, out))
        self.log("started %s (pid %d): %s" % (name, p.pid, " ".join(argv)))
        return p

    def output(self, name):
        with open(os.path.join(self.home, name + ".log")) as f:
            return f.read()

    def wait_for_master(self, timeout_s):
        master = xmlrpc.client.ServerProxy(self.uri)
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            try:
                code, _, _ = master.getSystemState("/harness")
                if code == 1:
                    return
            except OSError:
                pass
            if self.core.poll() is not None:
                raise RuntimeError("roscore exited: " + self.output("roscore"))
            time.sleep(0.1)
        raise RuntimeError("no ROS master on %s after %.0f s" % (self.uri, timeout_s))

    def set_param(self, name, value):
        xmlrpc.client.ServerProxy(self.uri).setParam("/harness", name, value)

    def delete_params(self, namespace):
        """`_name:=value` arguments stay on the parameter server after their
        node exits: a node started next must not inherit them."""
        master = xmlrpc.client.ServerProxy(self.uri)
        code, _, exists = master.hasParam("/harness", namespace)
        if code == 1 and exists:
            master.deleteParam("/harness", namespace)

    def stop(self, p, timeout_s=10.0):
        """Stops one process (and its children) by its own id."""
        if p.poll() is None:
            try:
                os.killpg(p.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
            try:
                p.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout=timeout_s)

    def shutdown(self):
        for p, _, out in reversed(self.processes):
            self.stop(p)
            out.close()

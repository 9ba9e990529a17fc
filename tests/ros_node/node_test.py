#!/usr/bin/python3
"""twintag_localizer against a real ROS master: a bag made by `twintag export
rosbag` from a small simulated world (tests/ros_node/node_world.yaml: a tag
pair in view at the start, a kidnap, a second pair) played with
`rosbag play --clock`, checked by a rospy client. No initialpose is sent.

Environment: TWINTAG_BINARY, TWINTAG_NODE_BINARY, TWINTAG_SOURCE_DIR."""

import bisect
import csv
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import warnings

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ros_harness import RosMaster  # noqa: E402

SKIP = 77  # ctest's SKIP_RETURN_CODE.
try:
    import rospy  # noqa: E402
    from geometry_msgs.msg import PoseWithCovarianceStamped  # noqa: E402
    from sensor_msgs.msg import Image, LaserScan  # noqa: E402
    from std_msgs.msg import String  # noqa: E402
    from std_srvs.srv import Empty  # noqa: E402
    from tf2_msgs.msg import TFMessage  # noqa: E402
    from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
except ImportError as e:
    sys.stderr.write("node test skipped: %s (scripts/install-deps.sh installs Debian's rospy and messages)\n" % e)
    sys.exit(SKIP)
if not os.path.exists("/usr/bin/roscore"):
    sys.stderr.write("node test skipped: no /usr/bin/roscore (python3-roslaunch)\n")
    sys.exit(SKIP)

TWINTAG = os.environ.get("TWINTAG_BINARY", "twintag")
NODE = os.environ.get("TWINTAG_NODE_BINARY", "twintag_localizer")
SOURCE = os.environ.get("TWINTAG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

# Bounds near what this test measures (printed); the targets are
# 3 cm / 0.5 deg, 1 s, 2 cm ATE and 5 mm node vs offline.
FIRST_POSE_M = 0.0035       # Measured 2.3 mm.
FIRST_POSE_DEG = 0.1        # Measured 0.014 deg.
FIRST_POSE_JPEG_M = 0.01    # From JPEG images (export --compressed-images).
MAX_CLIENT_MISSED = 2       # Messages the rospy client may miss under load (see the check).
POSE_FILE_M = 0.02          # The saved pose, refined on the first scans after the restart.
ATE_M = 0.003               # Outside the kidnap; measured 1.9 mm.
NODE_VS_OFFLINE_M = 0.001   # Measured 0.01 mm: the same Localizer on the same stream.
# Wall-clock bound (a scan period plus a detection; slower under sanitizers):
# measured 0.11 s and 0.42 s.
FIRST_POSE_AFTER_PAIR_S = 1.0
RECOVERY_AFTER_PAIR_S = 1.0
BAG_TIMEOUT_S = 120.0
# rosbag play waits this long after advertising: the node's and the client's
# subscriptions must connect first, or the bag's first scans are lost (seen
# with 1 s on a loaded CI machine).
PLAY_DELAY_S = 3
NODE_START_TIMEOUT_S = 30.0


def log(text):
    sys.stderr.write("[node_test] %s\n" % text)
    sys.stderr.flush()


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def read_tum(path):
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            t, x, y, _z, qx, qy, qz, qw = map(float, line.split()[:8])
            out.append((t, x, y, math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))))
    return out


def interpolate(track, t):
    times = [p[0] for p in track]
    if not times or t < times[0] or t > times[-1]:
        return None
    i = max(1, bisect.bisect_left(times, t))
    (t0, x0, y0, a0), (t1, x1, y1, a1) = track[i - 1], track[i]
    f = (t - t0) / (t1 - t0) if t1 > t0 else 0.0
    return (x0 + f * (x1 - x0), y0 + f * (y1 - y0), a0 + f * wrap(a1 - a0))


def pair_sightings(dataset):
    """Image stamps whose truth shows two or more tags."""
    per_image = {}
    with open(os.path.join(dataset, "truth", "tag_corners.csv")) as f:
        for row in csv.DictReader(f):
            per_image.setdefault(float(row["t"]), set()).add(int(row["id"]))
    return sorted(t for t, ids in per_image.items() if len(ids) >= 2)


_MASTER = []


def shared_master():
    """One master and one rospy client for the module (rospy cannot switch masters)."""
    if not _MASTER:
        master = RosMaster(log)
        master.set_param("/use_sim_time", True)
        rospy.init_node("node_test", anonymous=True, disable_signals=True)
        _MASTER.append(master)
    return _MASTER[0]


def tearDownModule():  # noqa: N802 (unittest's name)
    if _MASTER:
        rospy.signal_shutdown("done")
        _MASTER[0].shutdown()
        shutil.rmtree(_MASTER[0].home, ignore_errors=True)


class Recorder:
    """Everything the node publishes, with header stamps."""

    def __init__(self):
        self.lock = threading.Lock()
        self.poses, self.states, self.map_to_odom, self.scans, self.tag_fixes = [], [], [], [], []
        self.subscribers = [
            rospy.Subscriber("/amcl_pose", PoseWithCovarianceStamped, self.on_pose, queue_size=1000),
            rospy.Subscriber("/localization_state", String, self.on_state, queue_size=100),
            rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=5000),
            rospy.Subscriber("/scan", LaserScan, self.on_scan, queue_size=1000),
            rospy.Subscriber("/tag_pose", PoseWithCovarianceStamped, self.on_tag, queue_size=100),
            rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=10),
        ]
        self.diagnostics = {}

    def on_diagnostics(self, m):
        with self.lock:
            for s in m.status:
                if "localization" in s.name:
                    self.diagnostics = {kv.key: kv.value for kv in s.values}

    def on_pose(self, m):
        with self.lock:
            p = m.pose.pose
            self.poses.append((m.header.stamp.to_sec(), p.position.x, p.position.y, yaw_of(p.orientation)))

    def on_state(self, m):
        with self.lock:
            self.states.append((rospy.get_time(), m.data))

    def on_tf(self, m):
        with self.lock:
            for t in m.transforms:
                if t.header.frame_id.lstrip("/") == "map" and t.child_frame_id.lstrip("/") == "odom":
                    self.map_to_odom.append(t.header.stamp.to_sec())

    def on_scan(self, m):
        with self.lock:
            self.scans.append(m.header.stamp.to_sec())

    def on_tag(self, m):
        with self.lock:
            self.tag_fixes.append(m.header.stamp.to_sec())

    def close(self):
        for s in self.subscribers:
            s.unregister()


class NodeOnASimulatedBag(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix="twintag-node-test-")
        cls.dataset = os.path.join(cls.work, "sim")
        cls.bag = os.path.join(cls.work, "sim.bag")
        cls.jpeg_bag = os.path.join(cls.work, "sim-jpeg.bag")
        world = os.path.join(SOURCE, "tests", "ros_node", "node_world.yaml")
        for argv in ([TWINTAG, "simulate", world, "--out", cls.dataset, "--quiet"],
                     [TWINTAG, "export", "rosbag", cls.dataset, "--out", cls.bag],
                     [TWINTAG, "export", "rosbag", cls.dataset, "--out", cls.jpeg_bag, "--compressed-images"],
                     [TWINTAG, "localize", cls.dataset, "--map", cls.truth("map.yaml"), "--tagdb",
                      cls.truth("tags.yaml"), "--out", os.path.join(cls.work, "offline"), "--quiet"]):
            subprocess.run(argv, check=True, timeout=300, stdout=subprocess.DEVNULL)
        cls.groundtruth = read_tum(os.path.join(cls.dataset, "groundtruth.tum"))
        cls.offline = read_tum(os.path.join(cls.work, "offline", "poses.tum"))
        cls.pairs = pair_sightings(cls.dataset)
        with open(cls.truth("kidnaps.csv")) as f:
            cls.kidnaps = [(float(r["t_start"]), float(r["t_end"])) for r in csv.DictReader(f)]
        cls.master = shared_master()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    @classmethod
    def truth(cls, name):
        return os.path.join(cls.dataset, "truth", name)

    def start_node(self, *extra):
        # The world's robot is omni-directional; amcl's default model is diff.
        argv = [NODE, "image:=/camera/image_raw", "_map_yaml:=" + self.truth("map.yaml"),
                "_odom_model_type:=omni"] + list(extra)
        self.master.delete_params("/amcl")
        node = self.master.start(argv, "node")
        try:
            rospy.wait_for_service("/global_localization", timeout=NODE_START_TIMEOUT_S)
        except rospy.ROSException:
            self.master.stop(node)
            self.fail("the node did not come up: " + self.master.output("node"))
        return node

    def play(self, during=None, bag=None, window=()):
        """Plays the bag in real time; `during()` is polled while it plays;
        window: rosbag play's (-s START, -u DURATION)."""
        span = ["-s", str(window[0]), "-u", str(window[1])] if window else []
        player = self.master.start(["/usr/bin/python3", "/usr/bin/rosbag", "play", "--clock", "-q", "-d", str(PLAY_DELAY_S)] + span +
                                   [bag or self.bag], "play")
        deadline = time.time() + BAG_TIMEOUT_S
        while player.poll() is None and time.time() < deadline:
            if during is not None:
                during()
            time.sleep(0.05)
        finished = player.poll() == 0
        self.master.stop(player)
        self.assertTrue(finished, "rosbag play did not finish in %.0f s" % BAG_TIMEOUT_S)
        time.sleep(1.0)  # The last messages in flight.

    def error_at(self, pose):
        gt = interpolate(self.groundtruth, pose[0])
        if gt is None:
            return None
        return math.hypot(pose[1] - gt[0], pose[2] - gt[1]), abs(wrap(pose[3] - gt[2]))

    def test_starts_itself_tracks_and_recovers_from_a_kidnap(self):
        node = self.start_node("_tag_db:=" + self.truth("tags.yaml"))
        recorder = Recorder()
        try:
            self.play()
            time.sleep(1.5)  # A diagnostics period after the bag.
        finally:
            recorder.close()
            self.master.stop(node)
        self.assertEqual(node.returncode in (0, -2, 130), True, self.master.output("node"))
        poses, states = recorder.poses, [s for _, s in recorder.states]
        log("%d scans, %d poses, %d map->odom, %d tag fixes; states %s" %
            (len(recorder.scans), len(poses), len(recorder.map_to_odom), len(recorder.tag_fixes), states))
        self.assertGreater(len(poses), 0, self.master.output("node"))
        # The first pose, from the first tag pair, without an initialpose.
        first = poses[0]
        err_m, err_rad = self.error_at(first)
        after_pair = first[0] - self.pairs[0]
        log("first pose %.4f s after the first pair sighting, %.1f mm / %.3f deg off" %
            (after_pair, 1000 * err_m, math.degrees(err_rad)))
        self.assertLess(err_m, FIRST_POSE_M)
        self.assertLess(math.degrees(err_rad), FIRST_POSE_DEG)
        self.assertLess(after_pair, FIRST_POSE_AFTER_PAIR_S)

        # The same Localizer as the offline replay: the same first fix.
        offline = interpolate(self.offline, first[0])
        self.assertIsNotNone(offline)
        node_vs_offline = math.hypot(first[1] - offline[0], first[2] - offline[1])
        log("node vs offline localize at the first pose: %.2f mm" % (1000 * node_vs_offline))
        self.assertLess(node_vs_offline, NODE_VS_OFFLINE_M)

        # map -> odom on every scan from the first pose on.
        # The bag's last scan may wait in the tf filter for odometry that never
        # comes (the bag ends at its stamp); every other scan must have one.
        scans_after = [t for t in recorder.scans if first[0] <= t < max(recorder.scans)]
        published = set(round(t - 0.1, 3) for t in recorder.map_to_odom)  # transform_tolerance ahead.
        missing = [t for t in scans_after if round(t, 3) not in published]
        log("map->odom for %d scans since the first pose; missing for %s" % (len(scans_after), missing))
        # The node's own account: it dropped no scan and processed all but at
        # most the last; after the first pose each one sends map -> odom. The
        # client's count is a cross-check: rospy under a loaded CI machine has
        # lost one message now and then (1 of 309 in 1 of 5 runs).
        d = recorder.diagnostics
        self.assertEqual((d.get("scans dropped by tf filter"), d.get("scans unusable")), ("0", "0"), d)
        self.assertGreaterEqual(int(d["scans"]), len(recorder.scans) - 1, d)
        self.assertLessEqual(len(missing), MAX_CLIENT_MISSED, d)

        # ATE outside the kidnap (until the recovery).
        kidnap_start, kidnap_end = self.kidnaps[0]
        next_pair = min(t for t in self.pairs if t >= kidnap_end)
        recovered = [p for p in poses if p[0] >= next_pair and self.error_at(p) and self.error_at(p)[0] < 0.05]
        self.assertTrue(recovered, "never recovered after the kidnap")
        log("recovered %.3f s after the next pair sighting" % (recovered[0][0] - next_pair))
        self.assertLess(recovered[0][0] - next_pair, RECOVERY_AFTER_PAIR_S)
        outside = [self.error_at(p)[0] for p in poses
                   if (p[0] < kidnap_start or p[0] >= recovered[0][0]) and self.error_at(p)]
        ate = math.sqrt(sum(e * e for e in outside) / len(outside))
        log("ATE %.2f mm over %d poses outside the kidnap" % (1000 * ate, len(outside)))
        self.assertLess(ate, ATE_M)

        # What the state topic said: tracking, doubtful at the kidnap's first scan,
        # lost when it lasted, tracking again.
        self.assertEqual(states[0], "uninitialized waiting_for_scan")
        self.assertIn("tracking from_tags", states)
        lost = [i for i, s in enumerate(states) if s.startswith("lost")]
        self.assertTrue(lost, "the state never said lost: %s" % states)
        self.assertEqual(states[lost[0] - 1], "doubtful doubtful_scan_fit", states)
        self.assertTrue(any(s.startswith("tracking") for s in states[lost[0]:]), states)

    def test_compressed_images_start_it_too(self):
        node = self.start_node("_tag_db:=" + self.truth("tags.yaml"), "_image_transport:=compressed")
        recorder = Recorder()
        try:
            self.play(bag=self.jpeg_bag)
        finally:
            recorder.close()
            self.master.stop(node)
        self.assertTrue(recorder.poses, self.master.output("node"))
        err_m, err_rad = self.error_at(recorder.poses[0])
        log("compressed: first pose %.3f s after the first pair, %.1f mm / %.3f deg off; %d tag fixes" %
            (recorder.poses[0][0] - self.pairs[0], 1000 * err_m, math.degrees(err_rad), len(recorder.tag_fixes)))
        self.assertLess(err_m, FIRST_POSE_JPEG_M)
        self.assertLess(recorder.poses[0][0] - self.pairs[0], FIRST_POSE_AFTER_PAIR_S)
        self.assertGreater(len(recorder.tag_fixes), 10)

    def test_a_restart_resumes_from_the_pose_file_and_serves_the_map(self):
        pose_file = os.path.join(self.work, "pose.yaml")
        # Started by the second pair while the robot stands at it (12.8-20.7 s);
        # stopped there: the pose is saved at shutdown.
        node = self.start_node("_tag_db:=" + self.truth("tags.yaml"), "_pose_file:=" + pose_file)
        try:
            self.play(window=(13.0, 5.5))
        finally:
            self.master.stop(node)
        self.assertTrue(os.path.exists(pose_file), self.master.output("node"))
        # Switched on again where it stopped, without tags: the first scan agrees.
        node = self.start_node("_pose_file:=" + pose_file)
        recorder = Recorder()
        try:
            from nav_msgs.srv import GetMap
            grid = rospy.ServiceProxy("/static_map", GetMap)().map
            self.play(window=(19.0, 1.0))
        finally:
            recorder.close()
            self.master.stop(node)
        states = [s for _, s in recorder.states]
        log("after the restart: %s; static_map %d x %d" % (states, grid.info.width, grid.info.height))
        self.assertIn("tracking from_pose_file", states, self.master.output("node"))
        self.assertTrue(recorder.poses)
        self.assertLess(self.error_at(recorder.poses[0])[0], POSE_FILE_M)
        with open(self.truth("map.pgm"), "rb") as f:  # P5, comments, then "W H".
            lines = [line for line in f.read(512).split(b"\n") if not line.startswith(b"#")]
        width, height = map(int, lines[1].split()[:2])
        self.assertEqual((grid.info.width, grid.info.height), (width, height))
        self.assertAlmostEqual(grid.info.resolution, 0.05, places=6)

    def test_unusable_messages_are_counted_and_the_node_keeps_publishing(self):
        from diagnostic_msgs.msg import DiagnosticArray
        node = self.start_node("_initial_pose_x:=%f" % self.groundtruth[0][1],
                               "_initial_pose_y:=%f" % self.groundtruth[0][2],
                               "_initial_pose_a:=%f" % self.groundtruth[0][3], "image:=/bad/image_raw",
                               "_tag_db:=" + self.truth("tags.yaml"))
        recorder = Recorder()
        diagnostics = {}
        diag_sub = rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: diagnostics.update(
            {kv.key: kv.value for s in m.status if "localization" in s.name for kv in s.values}))
        scans = rospy.Publisher("/scan", LaserScan, queue_size=10)
        images = rospy.Publisher("/bad/image_raw", Image, queue_size=10)
        sent = {"n": 0}

        def during():
            with recorder.lock:
                n = len(recorder.scans)
            if n < 20 or sent["n"] >= 5 or rospy.get_time() <= 0:
                return
            stamp = rospy.Time.now() - rospy.Duration(0.05)
            short = LaserScan()  # Another beam grid than the first scan's.
            short.header.stamp, short.header.frame_id = stamp, "laser"
            short.angle_min, short.angle_increment, short.range_min, short.range_max = -1.0, 0.2, 0.05, 30.0
            short.ranges = [2.0] * 10
            scans.publish(short)
            image = Image()  # No camera_info on /bad/camera_info.
            image.header.stamp, image.header.frame_id = stamp, "camera"
            image.height, image.width, image.encoding, image.step = 4, 4, "mono8", 4
            image.data = bytes(16)
            images.publish(image)
            sent["n"] += 1
            time.sleep(0.2)

        try:
            self.play(during, window=(0.0, 8.0))
            time.sleep(1.5)  # A diagnostics period after the last message.
            alive = node.poll() is None
        finally:
            recorder.close()
            diag_sub.unregister()
            self.master.stop(node)
        log("sent %d bad scans and images; refused %s, unusable %s, images without camera_info %s" %
            (sent["n"], diagnostics.get("scans refused (beam grid)"), diagnostics.get("scans unusable"),
             diagnostics.get("images without camera_info")))
        self.assertTrue(alive, self.master.output("node"))
        self.assertEqual(sent["n"], 5)
        # Refused for their beam grid, or (stamped before the bag's scan that
        # overtook them) as out of order: counted either way.
        self.assertEqual(int(diagnostics["scans refused (beam grid)"]) + int(diagnostics["scans unusable"]), 5)
        self.assertEqual(int(diagnostics["images without camera_info"]), 5)
        late = [p for p in recorder.poses if p[0] > 6.0]
        self.assertTrue(late, "no pose after the bad messages")
        self.assertLess(self.error_at(late[-1])[0], 0.01)

    def test_initialpose_and_global_localization_without_tags(self):
        node = self.start_node()
        recorder = Recorder()
        initial = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=1, latch=True)
        global_localization = rospy.ServiceProxy("/global_localization", Empty)
        sent = {"pose": False, "global": False}
        start = self.groundtruth[0]

        def during():
            with recorder.lock:
                n = len(recorder.scans)
            if n >= 3 and not sent["pose"]:
                m = PoseWithCovarianceStamped()
                m.header.frame_id = "map"
                m.pose.pose.position.x = start[1] + 0.1
                m.pose.pose.position.y = start[2] - 0.1
                m.pose.pose.orientation.z = math.sin(0.5 * (start[3] + 0.05))
                m.pose.pose.orientation.w = math.cos(0.5 * (start[3] + 0.05))
                m.pose.covariance[0] = m.pose.covariance[7] = 0.05
                m.pose.covariance[35] = 0.02
                initial.publish(m)
                sent["pose"] = True
            if n >= 60 and not sent["global"]:
                global_localization()
                sent["global"] = True

        try:
            self.play(during)
        finally:
            recorder.close()
            initial.unregister()  # A latched initialpose must not reach the next test's node.
            self.master.stop(node)
        states = [s for _, s in recorder.states]
        log("states %s" % states)
        self.assertIn("tracking from_pose", states, self.master.output("node"))
        before_global = [p for p in recorder.poses if p[0] < self.kidnaps[0][0]]
        self.assertTrue(before_global)
        err = self.error_at(before_global[-1])
        log("from initialpose: %.1f mm off before the global localization" % (1000 * err[0]))
        self.assertLess(err[0], 0.05)
        self.assertIn("uninitialized global_converging", states)


SHARED = os.environ.get("TWINTAG_SHARED_DATA", os.path.join(SOURCE, "..", "shared", "data"))
ACES_BAG = os.path.join(SHARED, "freiburg", "bags", "aces.orig.bag")
ACES_RELATIONS = os.path.join(SHARED, "freiburg", "aces.relations")
ACES_RATE = 20           # rosbag play -r: the 1366 s log in about 70 s.
ACES_VS_OFFLINE = 1.10   # The bound: within 10% of the offline relations error.


def relations_error(poses_tum, out_json):
    subprocess.run([TWINTAG, "eval", "relations", "--poses", poses_tum, "--relations", ACES_RELATIONS,
                    "--skip-missing", "--json", out_json], check=True, timeout=120, stdout=subprocess.DEVNULL)
    import json
    with open(out_json) as f:
        return json.load(f)


@unittest.skipUnless(os.path.exists(ACES_BAG), "../shared/data is absent: the real ACES bag test is skipped")
@unittest.skipIf(os.environ.get("TWINTAG_SKIP_SLOW_TESTS"), "TWINTAG_SKIP_SLOW_TESTS: the ACES bag is skipped")
class NodeOnTheRealAcesBag(unittest.TestCase):
    """LiDAR only, started with an initial pose, on the map `twintag map` built
    from the same bag; against the offline `twintag localize` on that map."""

    def test_tracks_the_aces_bag_like_the_offline_replay(self):
        work = tempfile.mkdtemp(prefix="twintag-aces-node-")
        try:
            dataset, map_dir = os.path.join(work, "aces"), os.path.join(work, "map")
            # Everything from the bag: its import, the map of it (one piece: the 3 s gap in its scans at
            # t = 610 s is one the odometry crossed, not a break), and the map folder's odometry.yaml.
            for argv in ([TWINTAG, "import", "rosbag", ACES_BAG, "--out", dataset, "--quiet"],
                         [TWINTAG, "map", dataset, "--out", map_dir, "--quiet"],
                         [TWINTAG, "localize", dataset, "--map", os.path.join(map_dir, "map.yaml"), "--init",
                          "pose:0,0,0", "--out", os.path.join(work, "offline"), "--quiet"]):
                subprocess.run(argv, check=True, timeout=900, stdout=subprocess.DEVNULL)
            offline = relations_error(os.path.join(work, "offline", "poses.tum"), os.path.join(work, "off.json"))
            master = shared_master()
            master.delete_params("/amcl")
            node = master.start([NODE, "_map_yaml:=" + os.path.join(map_dir, "map.yaml"), "_initial_pose_x:=0.0",
                                 "_initial_pose_y:=0.0", "_initial_pose_a:=0.0"], "node")
            try:
                rospy.wait_for_service("/global_localization", timeout=NODE_START_TIMEOUT_S)
            except rospy.ROSException:
                master.stop(node)
                self.fail("the node did not come up: " + master.output("node"))
            recorder = Recorder()
            player = master.start(["/usr/bin/python3", "/usr/bin/rosbag", "play", "--clock", "-q", "-d", str(PLAY_DELAY_S),
                                   "-r", str(ACES_RATE), ACES_BAG], "play")
            player.wait(timeout=BAG_TIMEOUT_S + 1366.0 / ACES_RATE)
            time.sleep(1.0)
            recorder.close()
            master.stop(node)
            node_tum = os.path.join(work, "node.tum")
            with open(node_tum, "w") as f:
                f.write("# t x y z qx qy qz qw\n")
                for t, x, y, a in recorder.poses:
                    f.write("%.6f %.6f %.6f 0 0 0 %.9f %.9f\n" % (t, x, y, math.sin(0.5 * a), math.cos(0.5 * a)))
            live = relations_error(node_tum, os.path.join(work, "node.json"))
            log("ACES relations: node %.4f m over %d relations (%d scans, %d poses), offline %.4f m over %d" %
                (live["translation_m"]["mean"], live["relations"], len(recorder.scans), len(recorder.poses),
                 offline["translation_m"]["mean"], offline["relations"]))
            self.assertGreater(live["relations"], 0.95 * offline["relations"])
            self.assertLess(live["translation_m"]["mean"], ACES_VS_OFFLINE * offline["translation_m"]["mean"])
            # The node started from the odometry scale the map folder holds, as the offline replay did.
            with open(os.path.join(map_dir, "odometry.yaml")) as f:
                scale = re.search(r"^distance_scale:\s*([0-9.]+)", f.read(), re.M)
            self.assertIsNotNone(scale, "odometry.yaml without a scale")
            used = "odometry distance scale %.4f from %s" % (float(scale.group(1)), os.path.join(map_dir, "odometry.yaml"))
            self.assertIn(used, master.output("node"))
        finally:
            shutil.rmtree(work, ignore_errors=True)


class NodeBadInput(unittest.TestCase):
    def run_node(self, *args):
        master = RosMaster(log)
        try:
            node = master.start([NODE] + list(args), "node")
            try:
                node.wait(timeout=NODE_START_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                master.stop(node)
                self.fail("the node kept running on bad input: " + master.output("node"))
            return node.returncode, master.output("node")
        finally:
            master.shutdown()
            shutil.rmtree(master.home, ignore_errors=True)

    def test_a_missing_map_names_the_file(self):
        code, out = self.run_node("_map_yaml:=/nonexistent/map.yaml")
        self.assertNotEqual(code, 0)
        self.assertIn("/nonexistent/map.yaml", out)

    def test_an_unknown_parameter_is_named(self):
        code, out = self.run_node("_map_yaml:=/nonexistent/map.yaml", "_max_particels:=10")
        self.assertNotEqual(code, 0)
        self.assertIn("max_particels", out)


if __name__ == "__main__":
    # rospy 1.15 under Python 3.11: unclosed xmlrpc sockets, notifyAll().
    warnings.filterwarnings("ignore", category=ResourceWarning)
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    unittest.main(verbosity=2)

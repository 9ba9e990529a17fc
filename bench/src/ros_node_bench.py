#!/usr/bin/python3
"""The live node's speed against a real ROS master (bench/ros_node): scan
arrival (the node's scan callback, after the tf filter) to map -> odom sent,
at 1000 particles and 60 beams, without images and while 1280 x 720 images
arrive at 15 Hz; start-up on the Willow Garage map (load + likelihood field);
beside the offline replay's update time on the same recording. Figures come
from the node's own /diagnostics."""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import warnings

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "ros_node"))
from ros_harness import RosMaster  # noqa: E402

import json  # noqa: E402
import rosbag  # noqa: E402
import rospy  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from sensor_msgs.msg import CameraInfo, Image  # noqa: E402

PARTICLES = 1000
IMAGE_RATE_HZ = 15.0


def quiet(_):
    pass


class Diagnostics:
    def __init__(self):
        self.values = {}
        self.sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self.on, queue_size=10)

    def on(self, m):
        for s in m.status:
            if "localization" in s.name:
                self.values = {kv.key: kv.value for kv in s.values}

    def wait_for(self, key, timeout_s=10.0):
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            if key in self.values:
                return self.values
            time.sleep(0.1)
        raise RuntimeError("no '%s' in the node's diagnostics" % key)


def image_publisher(bag_path, stop):
    """Republishes the bag's first 1280 x 720 image (tags in view) at 15 Hz."""
    image = info = None
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages(topics=["/camera/image_raw", "/camera/camera_info"]):
            if topic == "/camera/image_raw" and image is None:
                image = msg
            if topic == "/camera/camera_info" and info is None:
                info = msg
            if image is not None and info is not None:
                break
    image_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=2)
    info_pub = rospy.Publisher("/camera/camera_info", CameraInfo, queue_size=2)
    period = 1.0 / IMAGE_RATE_HZ
    sent = 0
    while not stop.is_set():
        stamp = rospy.Time.now()
        image.header.stamp = info.header.stamp = stamp
        info_pub.publish(info)
        image_pub.publish(image)
        sent += 1
        time.sleep(period)
    return image.width, image.height, sent


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--twintag", required=True)
    parser.add_argument("--node", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--shared", required=True)
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    work = tempfile.mkdtemp(prefix="twintag-node-bench-")
    dataset, bag = os.path.join(work, "sim"), os.path.join(work, "sim.bag")
    world = os.path.join(args.source, "tests", "ros_node", "node_world.yaml")
    run = lambda argv: subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, timeout=600)  # noqa: E731
    run([args.twintag, "simulate", world, "--out", dataset, "--quiet"])
    run([args.twintag, "export", "rosbag", dataset, "--out", bag])
    with open(os.path.join(work, "amcl.yaml"), "w") as f:
        f.write("min_particles: %d\nmax_particles: %d\nrobot_model_type: omnidirectional\n"
                "twintag: {tag_init_particles: %d}\n"
                % (PARTICLES, PARTICLES, PARTICLES))
    with open(os.path.join(dataset, "groundtruth.tum")) as f:
        first = [line for line in f if not line.startswith("#")][0].split()
    import math
    x, y = float(first[1]), float(first[2])
    qz, qw = float(first[6]), float(first[7])
    yaw = 2.0 * math.atan2(qz, qw)
    truth = os.path.join(dataset, "truth")
    run([args.twintag, "localize", dataset, "--map", os.path.join(truth, "map.yaml"), "--params",
         os.path.join(work, "amcl.yaml"), "--init", "pose:%.6f,%.6f,%.6f" % (x, y, yaw), "--out",
         os.path.join(work, "offline"), "--quiet"])
    with open(os.path.join(work, "offline", "summary.json")) as f:
        offline = json.load(f)

    master = RosMaster(quiet)
    try:
        rows = measure(args, master, work, bag, truth, x, y, yaw, offline)
    finally:  # Every process this bench started, also when a phase fails.
        master.shutdown()
        shutil.rmtree(master.home, ignore_errors=True)
        shutil.rmtree(work, ignore_errors=True)
    print("%-48s %10s  %-92s %s" % ("benchmark", "median", "extra", "target"))
    for r in rows:
        print("%-48s %10s  %-92s %s" % r)


def measure(args, master, work, bag, truth, x, y, yaw, offline):
    master.set_param("/use_sim_time", True)
    rospy.init_node("node_bench", anonymous=True, disable_signals=True)
    diagnostics = Diagnostics()
    node_args = ["image:=/camera/image_raw", "_map_yaml:=" + os.path.join(truth, "map.yaml"),
                 "_params_file:=" + os.path.join(work, "amcl.yaml"), "_initial_pose_x:=%f" % x,
                 "_initial_pose_y:=%f" % y, "_initial_pose_a:=%f" % yaw]
    rows = []

    def phase(name, with_images):
        extra = ["_tag_db:=" + os.path.join(truth, "tags.yaml")] if with_images else []
        master.delete_params("/amcl")
        node = master.start([args.node] + node_args + extra, "node")
        rospy.wait_for_service("/global_localization", timeout=30)
        diagnostics.values = {}
        stop = threading.Event()
        result = {}
        publisher = None
        if with_images:
            publisher = threading.Thread(target=lambda: result.update(images=image_publisher(bag, stop)))
            publisher.start()
        player = master.start(["/usr/bin/python3", "/usr/bin/rosbag", "play", "--clock", "-q", "-d", "3", bag,
                               "--topics", "/scan", "/tf", "/tf_static", "/odom"], "play")
        player.wait(timeout=180)
        time.sleep(1.5)  # One more diagnostics period.
        stop.set()
        if publisher:
            publisher.join(timeout=10)
        values = diagnostics.wait_for("scan to map->odom median ms")
        master.stop(node)
        extra_text = ""
        if with_images:
            w, h, sent = result["images"]
            extra_text = "; %d x %d images at %.0f Hz: %s detected, %s dropped" % (
                w, h, IMAGE_RATE_HZ, values.get("images detected"), values.get("images dropped (detector busy)"))
        rows.append((name + ", all scans", values["scan to map->odom median ms"] + " ms",
                     "max %s ms over %s scans%s" % (values["scan to map->odom max ms"],
                                                   values["scan latency samples"], extra_text), "<= 2 ms"))
        key = "scan to map->odom median ms (filter updates)"
        if key in values:
            rows.append((name + ", filter updates", values[key] + " ms",
                         "max %s ms over %s updates" % (values["scan to map->odom max ms (filter updates)"],
                                                        values["scan latency samples (filter updates)"]),
                         "<= 2 ms"))

    phase("scan -> map->odom, no images", False)
    phase("scan -> map->odom, 720p at 15 Hz", True)

    willow = os.path.join(args.shared, "maps", "willow-garage", "willow-full-0.05.yaml")
    if os.path.exists(willow):
        master.set_param("/use_sim_time", False)
        master.delete_params("/amcl")
        node = master.start([args.node, "_map_yaml:=" + willow], "node")
        rospy.wait_for_service("/global_localization", timeout=30)
        values = Diagnostics().wait_for("start-up s", timeout_s=15)
        master.stop(node)
        rows.append(("start-up, Willow Garage map", values["start-up s"] + " s",
                     "map load %s s, likelihood field %s s" % (values["map load s"], values["likelihood field s"]),
                     "< 0.5 s"))
    rows.append(("offline localize, same recording", "%.3f ms" % offline["update_ms"]["median"]
                 if "update_ms" in offline else "?", "filter update median (twintag localize)", "-"))

    rospy.signal_shutdown("done")
    return rows


if __name__ == "__main__":
    main()

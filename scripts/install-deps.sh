#!/usr/bin/env bash
# Installs every Debian 12 package twintag needs to build and test. Idempotent:
# only packages that are missing are installed. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache git
  libeigen3-dev libceres-dev libpcl-dev liboctomap-dev libapriltag-dev
  libopencv-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev zlib1g-dev
  libzstd-dev liblz4-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox chromium python3
)
# ROS 1 (Debian's ros_comm 1.15) for `import rosbag` / `export rosbag`, and
# Debian's rosbag tool for the tests. TWINTAG_NO_ROS=1 builds without them.
if [ "${TWINTAG_NO_ROS:-0}" != 1 ]; then
  packages+=(librosbag-dev libtf2-dev libtf2-msgs-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
             python3-rosbag)
  # The live node (twintag_localizer) and its tests against a real master.
  packages+=(libroscpp-dev libtf2-ros-dev libmessage-filters-dev libimage-transport-dev libcv-bridge-dev
             libdiagnostic-updater-dev libstd-srvs-dev python3-roslaunch python3-rospy python3-rostopic
             python3-geometry-msgs python3-sensor-msgs python3-tf2-msgs python3-std-srvs python3-nav-msgs
             python3-diagnostic-msgs)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

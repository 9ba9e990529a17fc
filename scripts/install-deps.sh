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
  gnuplot-nox chromium python3 universal-ctags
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

# Node.js for the ROS 2 bag cross-check against Foxglove's libraries
# (tools/ros2-interop); a node already on PATH (any >= 18) is used as is.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The interop tool's packages, from its lock file (skipped when they are in
# place for this lock file; the tests that need them skip without them).
interop="$(dirname "$0")/../tools/ros2-interop"
lock_sum="$(sha256sum "$interop/package-lock.json" | cut -d' ' -f1)"
if [ "$(cat "$interop/node_modules/.twintag-lock-sha256" 2>/dev/null)" != "$lock_sum" ]; then
  if (cd "$interop" && npm ci --no-audit --no-fund --loglevel=error); then
    echo "$lock_sum" > "$interop/node_modules/.twintag-lock-sha256"
    echo "install-deps: tools/ros2-interop packages installed (npm ci)"
  else
    echo "install-deps: warning: npm ci failed in tools/ros2-interop; the ROS 2 interop tests will skip" >&2
  fi
fi

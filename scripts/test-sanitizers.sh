#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (any
# report fails the run). Assumes the dependencies are installed (test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build-sanitize}"
jobs="$(nproc 2>/dev/null || echo 2)"
# Line tables only (-g1): enough for the reports' file:line, a quarter less
# compile time than full debug info.
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DTWINTAG_BUILD_TESTS=ON -DTWINTAG_SANITIZE=ON
cmake --build "$build_dir" -j "$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The fast variants only: real-log mapping runs in the Release suite.
export TWINTAG_SKIP_SLOW_TESTS=1
cd "$build_dir"
# ros_node_test plays bags in real time with leak checks off (ROS 1's own
# allocations at exit); live_test covers the node's logic under the
# sanitizers, so the node test runs in the Release suite only.
ctest --output-on-failure --no-tests=error -j "$jobs" --timeout 1800 -E '^ros_node_test$'

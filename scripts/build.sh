#!/usr/bin/env bash
# Configures and builds twintag (Release, tests on) into BUILD_DIR (default: build).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build}"
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DTWINTAG_BUILD_TESTS=ON
cmake --build "$build_dir" -j "$jobs"

#!/usr/bin/env bash
# README command 2: install what is missing, build, run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
jobs="$(nproc 2>/dev/null || echo 2)"
cd build
ctest --output-on-failure --no-tests=error -j "$jobs" --timeout 900

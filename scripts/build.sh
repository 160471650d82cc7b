#!/usr/bin/env bash
# Configures and builds eva (Release) in ./build. Used by test.sh and demo.sh.
#   scripts/build.sh [CMAKE_OPTION...]   configure with the options, build everything
# EVA_BUILD_DIR names another build folder; EVA_BUILD_TARGETS builds only
# those targets (demo.sh: the eva executable and the Python module, not the
# tests it never runs).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${EVA_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
for t in ${EVA_BUILD_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$BUILD_DIR" -j "$(nproc)" "${targets[@]}"

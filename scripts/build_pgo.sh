#!/usr/bin/env bash
# Builds eva's command-line tool with GCC's profile-guided optimization, for
# long sweeps, in ./build-pgo (EVA_BUILD_DIR):
#   1. an instrumented build of the CLI;
#   2. a training run: the paper benchmark with 2 seeds of each scenario and
#      variant, and the ESDF of a shipped point cloud;
#   3. the build that uses the profile.
# The profile changes how the code is laid out, inlined and unrolled, never
# its arithmetic (GCC reorders no floating-point operation without
# -ffast-math): the flights are the same, bit for bit, as build.sh's
# (README, "Performance"). It takes about twice as long to build, and
# builds the CLI alone; tests, benchmarks and the Python module stay with
# build.sh's build. Like build.sh, it expects the packages of setup.sh.
# Extra arguments go to CMake.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${EVA_BUILD_DIR:-build-pgo}
configure() {
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DEVA_BUILD_TESTS=OFF \
    -DEVA_BUILD_BENCHMARKS=OFF -DEVA_BUILD_PYTHON=OFF "-DCMAKE_CXX_FLAGS=$1" "${@:2}" >/dev/null
  cmake --build "$BUILD_DIR" -j "$(nproc)" --target eva_cli
}

echo "build_pgo.sh: 1/3 the instrumented build in $BUILD_DIR" >&2
if [ -d "$BUILD_DIR" ]; then find "$BUILD_DIR" -name '*.gcda' -delete; fi
# Atomic counters: the training flies on several threads.
configure "-fprofile-generate -fprofile-update=prefer-atomic" "$@"

echo "build_pgo.sh: 2/3 the training run" >&2
training="$BUILD_DIR/training"
train() {  # A command of the training run, its messages in a log.
  local log=$1
  shift
  if ! "$@" >/dev/null 2>"$log"; then
    cat "$log" >&2
    echo "build_pgo.sh: the training run failed (above; $log)" >&2
    exit 1
  fi
}
train "$training.ablate.log" "$BUILD_DIR/cli/eva" ablate datasets/paper/benchmark.yaml \
  --seeds 2 --jobs "$(nproc)" --out "$training" --force
train "$training.map_info.log" "$BUILD_DIR/cli/eva" map info maps/kr_forest_70.pcd

echo "build_pgo.sh: 3/3 the build with the profile" >&2
# Code the training never ran is optimized as usual, not for size; a source
# edited since the training warns about its stale profile instead of
# failing. (-Wrestrict: a false positive of GCC 12 in CLI11's header, with
# the profile's inlining.)
configure "-fprofile-use -fprofile-partial-training -Wno-missing-profile \
-Wno-error=coverage-mismatch -Wno-restrict" "$@"
echo "build_pgo.sh: $BUILD_DIR/cli/eva" >&2

#!/usr/bin/env bash
# The whole test suite from scratch: install packages, build, run ctest.
#   scripts/test.sh              the Release build in ./build
#   scripts/test.sh --sanitize   the same suite built with AddressSanitizer and
#                                UndefinedBehaviorSanitizer in ./build-sanitize
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ "${1:-}" = "--sanitize" ]; then
  export EVA_BUILD_DIR=${EVA_BUILD_DIR:-build-sanitize}
  # Leak checking is off: Debian's third-party libraries (OpenMPI under PCL,
  # yaml-cpp) keep allocations for the process lifetime.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEVA_SANITIZE=address,undefined \
    -DEVA_BUILD_BENCHMARKS=OFF
else
  bash scripts/build.sh
fi
BUILD_DIR=${EVA_BUILD_DIR:-build}
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)"

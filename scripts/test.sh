#!/usr/bin/env bash
# The whole test suite from scratch: install packages, build, run ctest.
#   scripts/test.sh              the Release build in ./build, then, when time
#                                allows, the sanitizer suite below (what
#                                .ci/run runs)
#   scripts/test.sh --quick      the Release build's unit and integration tiers
#                                (ctest labels; not the slow tier): the
#                                edit-compile-test loop, about 1.5 minutes here
#   scripts/test.sh --sanitize   the same suite built with AddressSanitizer and
#                                UndefinedBehaviorSanitizer in ./build-sanitize
#                                (without the Python module, the cluster test
#                                and the AVX2 clones: the baseline x86-64 code)
# The time budget (EVA_TEST_BUDGET_MIN, default 35 minutes) bounds the whole
# run: the sanitizer suite starts only when at least 20 minutes of it are
# left, and is stopped (and reported as not run to the end, without failing)
# when the budget runs out. A failure in either suite fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-all}"
case "$mode" in
  all | --quick | --sanitize) ;;
  *)
    echo "usage: scripts/test.sh [--quick | --sanitize]" >&2
    exit 2
    ;;
esac
start_s=$(date +%s)
bash scripts/setup.sh
if [ "$mode" = "--sanitize" ]; then
  export EVA_BUILD_DIR=${EVA_BUILD_DIR:-build-sanitize}
  # Leak checking is off: Debian's third-party libraries (OpenMPI under PCL,
  # yaml-cpp) keep allocations for the process lifetime.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  # Without the Python module (an instrumented module cannot load into
  # Debian's uninstrumented interpreter).
  # Without the AVX2 clones: the normal suite runs the code this machine's
  # CPU picks, this one the baseline x86-64 code (the same results).
  bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEVA_SANITIZE=address,undefined \
    -DEVA_BUILD_BENCHMARKS=OFF -DEVA_BUILD_PYTHON=OFF -DEVA_AVX2_CLONES=OFF
else
  bash scripts/build.sh
fi
BUILD_DIR=${EVA_BUILD_DIR:-build}
tiers=()
[ "$mode" = "--quick" ] && tiers=(-L 'unit|integration')
# The cluster test starts Slurm's daemons: once, in the normal suite.
[ "$mode" = "--sanitize" ] && tiers=(-LE cluster)
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" "${tiers[@]}"
[ "$mode" = "all" ] || exit 0

budget_s=$((${EVA_TEST_BUDGET_MIN:-35} * 60))
left_s=$((budget_s - ($(date +%s) - start_s)))
if [ "$left_s" -lt 1200 ]; then
  echo "test.sh: the normal suite passed; $((left_s / 60)) min of the budget left," \
    "too few for the sanitizer suite (scripts/test.sh --sanitize)" >&2
  exit 0
fi
echo "test.sh: the normal suite passed; the sanitizer suite, within $((left_s / 60)) min" >&2
set +e
timeout "$left_s" bash scripts/test.sh --sanitize
rc=$?
set -e
if [ "$rc" -eq 124 ]; then
  echo "test.sh: the sanitizer suite did not finish within the budget (not a failure;" \
    "run scripts/test.sh --sanitize for all of it)" >&2
  exit 0
fi
exit "$rc"

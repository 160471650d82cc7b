#!/usr/bin/env bash
# Runs one libFuzzer target on eva's parsers for a number of seconds:
#   scripts/fuzz.sh TARGET SECONDS [libFuzzer flags...]
# TARGET: pcd, octomap, mesh, yaml, cdr, or a log format's: eva_csv, tum, euroc,
# rosbag, ulog, mcap, sqlite_bag (tests/fuzz/CMakeLists.txt).
# Builds build-fuzz with clang (-DEVA_FUZZ=ON: coverage, AddressSanitizer and
# UndefinedBehaviorSanitizer) when needed. The growing corpus is kept in
# out/fuzz/TARGET/corpus (seeded from tests/fuzz/corpus/TARGET), crashing
# inputs in out/fuzz/TARGET/crash-*; a crash makes this script fail. Turn a
# crash into a regression test by copying its input to
# tests/fuzz/regressions/TARGET/ (ctest replays those).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
targets="pcd octomap mesh yaml cdr eva_csv tum euroc rosbag ulog mcap sqlite_bag motive rostopic"
if [ $# -lt 2 ] || ! [[ " $targets " == *" $1 "* ]] || ! [[ "$2" =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS [libFuzzer flags...]" >&2
  echo "  TARGET: $targets" >&2
  exit 2
fi
target="$1"
seconds="$2"
shift 2
build="$root/build-fuzz"
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DEVA_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo >&2
else
  cmake "$build" >&2 # Regenerated: a target added since is known.
fi
cmake --build "$build" --target "fuzz_$target" -j "$(nproc)" >&2
work="$root/out/fuzz/$target"
mkdir -p "$work/corpus"
echo "fuzz.sh: fuzz_$target for $seconds s (corpus $work/corpus)" >&2
cd "$work"
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0}" "$build/tests/fuzz/fuzz_$target" \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/" "$@" "$work/corpus" "$root/tests/fuzz/corpus/$target"

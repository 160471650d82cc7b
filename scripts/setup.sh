#!/usr/bin/env bash
# Installs every Debian package eva needs to build, test and run.
# Idempotent: when everything is present it only checks and exits (about a second).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libceres-dev libeigen3-dev
  libpcl-dev liboctomap-dev libdynamicedt3d-dev libassimp-dev
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev
  libpng-dev zlib1g-dev libsqlite3-dev sqlite3
  # MCAP chunks (ROS 2 bags); the tests' independent MCAP decoder
  liblz4-dev libzstd-dev python3-lz4 python3-zstandard
  libgtest-dev libgmock-dev libbenchmark-dev libnlopt-cxx-dev
  # ROS1 bags (C++ rosbag_storage and the headers its own headers include;
  # python3-rosbag writes the bags the tests read, rostopic their CSV exports)
  librosbag-storage-dev libroscpp-core-dev libconsole-bridge-dev
  pluginlib-dev libclass-loader-dev librcpputils-dev librcutils-dev libament-index-cpp-dev
  libnav-msgs-dev libgeometry-msgs-dev libstd-msgs-dev libtf2-msgs-dev
  python3-rosbag python3-nav-msgs python3-geometry-msgs python3-std-msgs python3-tf2-msgs
  python3-rostopic
  # plots; pandas writes the CSV dialects the tests read (as users export logs)
  python3-matplotlib python3-numpy python3-yaml python3-pandas
  # libFuzzer and the sanitizers' runtime (scripts/fuzz.sh)
  clang libclang-rt-14-dev
  # a one-node Slurm cluster for sweeps and the cluster test (scripts/slurm/local_cluster.sh)
  slurm-wlm munge
  # the Python module (python/)
  pybind11-dev python3-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present" >&2
  exit 0
fi

echo "setup: installing ${#missing[@]} package(s): ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

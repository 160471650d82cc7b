// Helpers shared by the tests: paths to shipped data and scratch folders,
// and brute-force references.
#pragma once

#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "eva/log/trajectory.h"
#include "eva/map/occupancy_grid.h"

namespace eva::test {

inline std::string SourcePath(const std::string& relative) {
  return std::string(EVA_SOURCE_DIR) + "/" + relative;
}

// A fresh, empty folder for one test. Named after the process too: ctest
// runs each test of a file as its own process, in parallel, and two tests
// of one file that ask for the same name must not empty each other's.
inline std::string ScratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("eva_test_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// A helix of n samples from t = 1.5 s at 100 Hz, with velocity,
// acceleration and yaw along it.
inline Trajectory Helix(int n) {
  Trajectory t;
  t.has_velocity = t.has_acceleration = t.has_orientation = true;
  for (int i = 0; i < n; ++i) {
    TrajectorySample s;
    s.t_s = 1.5 + 0.01 * i;
    const double w = 1.3;
    s.position_m = {std::cos(w * s.t_s), std::sin(w * s.t_s), 0.2 * s.t_s};
    s.velocity_mps = {-w * std::sin(w * s.t_s), w * std::cos(w * s.t_s), 0.2};
    s.acceleration_mps2 = {-w * w * std::cos(w * s.t_s), -w * w * std::sin(w * s.t_s), 0.0};
    s.orientation = OrientationFromYaw(w * s.t_s + M_PI / 2);
    t.samples.push_back(s);
  }
  return t;
}

// A grid with each voxel occupied with probability `fill`.
inline OccupancyGrid RandomGrid(const Eigen::Vector3i& dims, double resolution, double fill,
                                uint32_t seed) {
  GridSpec spec;
  spec.origin_m = Eigen::Vector3d(-1.0, 2.0, 0.5);
  spec.resolution_m = resolution;
  spec.dims = dims;
  OccupancyGrid grid(spec);
  std::mt19937 rng(seed);
  std::bernoulli_distribution occupied(fill);
  for (int64_t i = 0; i < spec.NumVoxels(); ++i) grid.SetOccupied(i, occupied(rng));
  return grid;
}

}  // namespace eva::test

#include "eva/map/occupancy_grid.h"

#include <algorithm>
#include <cmath>

#include "map/distance_transform.h"

namespace eva {

OccupancyGrid::OccupancyGrid(const GridSpec& spec) : spec_(spec), cells_(spec.NumVoxels(), 0) {}

int64_t OccupancyGrid::CountOccupied() const {
  return static_cast<int64_t>(
      std::count_if(cells_.begin(), cells_.end(), [](uint8_t c) { return c != 0; }));
}

int64_t OccupancyGrid::Inflate(double radius_m) {
  const double r_voxels = radius_m / spec_.resolution_m;
  if (!(r_voxels >= 1.0) || cells_.empty()) return 0;
  // On free voxels: the squared distance to the nearest occupied one.
  std::vector<float> squared;
  internal::SquaredDistanceToOtherKind(spec_, cells_.data(), Eigen::Vector3i::Zero(), spec_.dims,
                                       &squared);
  // Squared distances are integers; the small tolerance keeps r = 0.1 m at
  // 0.1 m resolution from losing the six face neighbours to rounding.
  const float limit = static_cast<float>(std::floor(r_voxels * r_voxels * (1.0 + 1e-9) + 1e-6));
  int64_t added = 0;
  for (size_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i] == 0 && squared[i] <= limit) {
      cells_[i] = 1;
      ++added;
    }
  }
  return added;
}

int64_t OccupancyGrid::FillEnclosedSpace() {
  const Eigen::Vector3i& d = spec_.dims;
  std::vector<uint8_t> outside(cells_.size(), 0);
  std::vector<int64_t> stack;
  auto push = [&](int i, int j, int k) {
    const int64_t idx = spec_.Index(i, j, k);
    if (cells_[idx] == 0 && outside[idx] == 0) {
      outside[idx] = 1;
      stack.push_back(idx);
    }
  };
  for (int k = 0; k < d.z(); ++k) {
    for (int j = 0; j < d.y(); ++j) {
      for (int i = 0; i < d.x(); ++i) {
        if (i == 0 || j == 0 || k == 0 || i == d.x() - 1 || j == d.y() - 1 || k == d.z() - 1) {
          push(i, j, k);
        }
      }
    }
  }
  while (!stack.empty()) {
    const Eigen::Vector3i v = spec_.VoxelOfIndex(stack.back());
    stack.pop_back();
    if (v.x() > 0) push(v.x() - 1, v.y(), v.z());
    if (v.x() < d.x() - 1) push(v.x() + 1, v.y(), v.z());
    if (v.y() > 0) push(v.x(), v.y() - 1, v.z());
    if (v.y() < d.y() - 1) push(v.x(), v.y() + 1, v.z());
    if (v.z() > 0) push(v.x(), v.y(), v.z() - 1);
    if (v.z() < d.z() - 1) push(v.x(), v.y(), v.z() + 1);
  }
  int64_t filled = 0;
  for (size_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i] == 0 && outside[i] == 0) {
      cells_[i] = 1;
      ++filled;
    }
  }
  return filled;
}

}  // namespace eva

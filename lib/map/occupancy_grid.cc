#include "eva/map/occupancy_grid.h"

#include <algorithm>
#include <cmath>

#include "distance_transform.h"
#include "eva/map/grid_shift.h"

namespace eva {
namespace {

// The largest squared distance (voxels^2) within r_voxels of a voxel centre.
int64_t InflationLimit(double r_voxels) {
  return static_cast<int64_t>(std::floor(r_voxels * r_voxels * (1.0 + 1e-9) + 1e-6));
}

}  // namespace

OccupancyGrid::OccupancyGrid(const GridSpec& spec) : spec_(spec), cells_(spec.NumVoxels(), 0) {}

int64_t OccupancyGrid::CountOccupied() const {
  return static_cast<int64_t>(
      std::count_if(cells_.begin(), cells_.end(), [](uint8_t c) { return c != 0; }));
}

void OccupancyGrid::Fill(bool occupied) {
  std::fill(cells_.begin(), cells_.end(), occupied ? 1 : 0);
}

void OccupancyGrid::Shift(const Eigen::Vector3i& offset, bool entering) {
  const GridSpec old = spec_;
  spec_ = spec_.Shifted(offset);
  ShiftValues(old.dims, offset, static_cast<uint8_t>(entering ? 1 : 0), &cells_);
}

std::vector<Eigen::Vector3i> InflationBall(double radius_m, double resolution_m) {
  const double r_voxels = radius_m / resolution_m;
  std::vector<Eigen::Vector3i> ball;
  if (!(r_voxels >= 1.0)) return ball;
  // Squared distances between voxel centres are integers (in voxels^2); the
  // small tolerance keeps r = 0.1 m at 0.1 m resolution from losing the six
  // face neighbours to rounding.
  const int64_t limit = InflationLimit(r_voxels);
  const int reach = static_cast<int>(std::floor(std::sqrt(static_cast<double>(limit))));
  for (int dz = -reach; dz <= reach; ++dz)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const int64_t d2 = int64_t{dx} * dx + int64_t{dy} * dy + int64_t{dz} * dz;
        if (d2 > 0 && d2 <= limit) ball.emplace_back(dx, dy, dz);
      }
  return ball;
}

int64_t OccupancyGrid::Inflate(double radius_m) {
  const std::vector<Eigen::Vector3i> ball = InflationBall(radius_m, spec_.resolution_m);
  if (ball.empty() || cells_.empty()) return 0;
  const int64_t limit = InflationLimit(radius_m / spec_.resolution_m);
  int reach = 0;
  for (const Eigen::Vector3i& o : ball) reach = std::max(reach, o.maxCoeff());
  const int64_t occupied = CountOccupied();
  int64_t added = 0;
  if (occupied * static_cast<int64_t>(ball.size()) > 4 * static_cast<int64_t>(cells_.size())) {
    // Dense for its radius: the distance transform, whose cost is the grid's.
    std::vector<float> squared;  // On free voxels: to the nearest occupied one.
    internal::SquaredDistanceToOtherKind(spec_, cells_.data(), Eigen::Vector3i::Zero(), spec_.dims,
                                         &squared);
    for (size_t i = 0; i < cells_.size(); ++i) {
      if (cells_[i] == 0 && squared[i] <= static_cast<float>(limit)) {
        cells_[i] = 1;
        ++added;
      }
    }
    return added;
  }
  // Sparse: the ball stamped around each occupied voxel (the same voxels: a
  // free voxel within the radius of an occupied one).
  const std::vector<uint8_t> source = cells_;
  const Eigen::Vector3i& d = spec_.dims;
  std::vector<int64_t> linear;
  for (const Eigen::Vector3i& o : ball) {
    linear.push_back(o.x() + int64_t{d.x()} * (o.y() + int64_t{d.y()} * o.z()));
  }
  const auto mark = [&](int64_t index) {
    if (cells_[index] == 0) {
      cells_[index] = 1;
      ++added;
    }
  };
  for (int k = 0; k < d.z(); ++k) {
    for (int j = 0; j < d.y(); ++j) {
      const int64_t row = spec_.Index(0, j, k);
      const bool inner_row = j >= reach && j < d.y() - reach && k >= reach && k < d.z() - reach;
      for (int i = 0; i < d.x(); ++i) {
        if (source[row + i] == 0) continue;
        if (inner_row && i >= reach && i < d.x() - reach) {
          for (int64_t offset : linear) mark(row + i + offset);
          continue;
        }
        for (const Eigen::Vector3i& o : ball) {
          const Eigen::Vector3i v(i + o.x(), j + o.y(), k + o.z());
          if ((v.array() >= 0).all() && (v.array() < d.array()).all()) mark(spec_.Index(v));
        }
      }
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

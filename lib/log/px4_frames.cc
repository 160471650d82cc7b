#include "px4_frames.h"

namespace eva::internal {

namespace {

// The axis swap: (east, north, up) = (y, x, -z) of (north, east, down).
Eigen::Matrix3d NedToEnu() { return (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished(); }

}  // namespace

Eigen::Vector3d Px4NedVectorToEnu(const Eigen::Vector3d& ned) { return NedToEnu() * ned; }

void Px4NedToEnu(Eigen::Vector3d* position_m, Eigen::Vector3d* velocity_mps,
                 Eigen::Quaterniond* attitude) {
  const Eigen::Matrix3d P = NedToEnu();
  const Eigen::Matrix3d B = Eigen::Vector3d(1, -1, -1).asDiagonal();
  *position_m = P * *position_m;
  *velocity_mps = P * *velocity_mps;
  *attitude = Eigen::Quaterniond(P * attitude->toRotationMatrix() * B).normalized();
}

}  // namespace eva::internal

// Aligning an estimated trajectory to a reference before measuring its error.
//
//   none    the estimate as it is;
//   origin  the rigid transform that puts EST's first pose on REF's first
//           pose (with orientations when both have them, else the
//           translation of the first positions);
//   se3     rotation and translation minimizing the squared position error
//           over the pairs (Umeyama 1991, without scale);
//   posyaw  translation and a rotation about z only (4 DoF), the usual
//           choice for visual-inertial estimates whose gravity direction is
//           known; closed form.
// Degenerate pairs give an eva::Error with a sentence, not a crash: SE(3)
// needs positions that span a plane (not a hover, not a straight line);
// position+yaw needs horizontal motion.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace eva {

enum class AlignmentMode { kNone, kOrigin, kSe3, kPosYaw };
AlignmentMode ParseAlignmentMode(const std::string& name);  // none|origin|se3|posyaw
std::string AlignmentModeName(AlignmentMode mode);

struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};

// ref[i] and est[i] are paired; at least one pair (three for se3). For
// kOrigin, `ref_first` and `est_first` are the orientations of the first
// poses when both trajectories have them.
RigidTransform ComputeAlignment(const std::vector<Eigen::Vector3d>& ref,
                                const std::vector<Eigen::Vector3d>& est, AlignmentMode mode,
                                const Eigen::Quaterniond* ref_first = nullptr,
                                const Eigen::Quaterniond* est_first = nullptr);

}  // namespace eva

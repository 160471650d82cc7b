#include "eva/eval/trajectory_alignment.h"

#include <Eigen/SVD>
#include <cmath>

#include "eva/common/error.h"

namespace eva {

AlignmentMode ParseAlignmentMode(const std::string& name) {
  if (name == "none") return AlignmentMode::kNone;
  if (name == "origin") return AlignmentMode::kOrigin;
  if (name == "se3") return AlignmentMode::kSe3;
  if (name == "posyaw") return AlignmentMode::kPosYaw;
  throw Error("unknown alignment '" + name + "' (none, origin, se3, posyaw)");
}

std::string AlignmentModeName(AlignmentMode mode) {
  switch (mode) {
    case AlignmentMode::kNone:
      return "none";
    case AlignmentMode::kOrigin:
      return "origin";
    case AlignmentMode::kSe3:
      return "se3";
    case AlignmentMode::kPosYaw:
      return "posyaw";
  }
  return "none";
}

RigidTransform ComputeAlignment(const std::vector<Eigen::Vector3d>& ref,
                                const std::vector<Eigen::Vector3d>& est, AlignmentMode mode,
                                const Eigen::Quaterniond* ref_first,
                                const Eigen::Quaterniond* est_first) {
  if (ref.size() != est.size() || ref.empty()) {
    throw Error("alignment: no matched pairs to align");
  }
  RigidTransform t;
  if (mode == AlignmentMode::kNone) return t;
  if (mode == AlignmentMode::kOrigin) {
    if (ref_first != nullptr && est_first != nullptr) {
      t.rotation = (*ref_first * est_first->conjugate()).normalized().toRotationMatrix();
    }
    t.translation = ref[0] - t.rotation * est[0];
    return t;
  }
  const double n = static_cast<double>(ref.size());
  Eigen::Vector3d mean_ref = Eigen::Vector3d::Zero(), mean_est = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < ref.size(); ++i) {
    mean_ref += ref[i] / n;
    mean_est += est[i] / n;
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  // sum (ref - mean)(est - mean)^T / n
  double spread = 0.0;
  for (size_t i = 0; i < ref.size(); ++i) {
    cov += (ref[i] - mean_ref) * (est[i] - mean_est).transpose() / n;
    spread += (est[i] - mean_est).squaredNorm() / n;
  }
  if (mode == AlignmentMode::kSe3) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d s = svd.singularValues();
    // The rotation is determined when the positions span at least a plane:
    // the second singular value must not vanish next to the first.
    if (!(s[0] > 1e-12) || s[1] < 1e-6 * s[0] || spread < 1e-12) {
      throw Error(
          "alignment: se3 is not determined by these positions (a hover or a straight "
          "line: they do not span a plane); use --align origin or posyaw");
    }
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
    t.rotation = svd.matrixU() * d * svd.matrixV().transpose();
  } else {  // kPosYaw: the yaw maximizing sum (R e_i) . r_i over centred pairs.
    const double a = cov(0, 0) + cov(1, 1);  // sum x_r x_e + y_r y_e
    const double b = cov(1, 0) - cov(0, 1);  // sum y_r x_e - x_r y_e
    if (std::hypot(a, b) < 1e-12) {
      throw Error(
          "alignment: posyaw is not determined by these positions (no horizontal motion); "
          "use --align origin");
    }
    t.rotation = Eigen::AngleAxisd(std::atan2(b, a), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  t.translation = mean_ref - t.rotation * mean_est;
  return t;
}

}  // namespace eva

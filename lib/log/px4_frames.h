// PX4's frames and eva's, internal to the log layer: PX4 logs its local frame
// as NED (x north, y east, z down) and its body frame as FRD, in ULog files
// and in the px4_msgs topics its ROS 2 bridge publishes; eva's world is ENU
// and its body frame FLU (REP 103).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace eva::internal {

// A vector of PX4's local frame (NED) in eva's (ENU): P ned.
Eigen::Vector3d Px4NedVectorToEnu(const Eigen::Vector3d& ned);

// In place, from PX4's frames to eva's: p_enu = P p_ned, the velocity alike
// (both in the local frame), and the attitude (body to local) R_enu_flu = P
// R_ned_frd B, with P the NED-to-ENU axis swap and B = diag(1, -1, -1)
// (FLU to FRD); the attitude is normalized.
void Px4NedToEnu(Eigen::Vector3d* position_m, Eigen::Vector3d* velocity_mps,
                 Eigen::Quaterniond* attitude);

}  // namespace eva::internal

// ROS 2 messages in CDR (the XCDR1 "plain CDR" every ROS 2 middleware writes:
// a 4-byte encapsulation header, then the fields in order, each aligned to
// its own size from the byte after the header), internal to the log layer.
// Decodes the trajectory types of pose_messages.h and tf2_msgs/msg/TFMessage;
// encodes nav_msgs/msg/Odometry and nav_msgs/msg/Path (eva's MCAP writer).
// A message shorter than its type, a string or sequence longer than the
// message, or big-endian data is an eva::Error naming `where`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "log/pose_messages.h"

namespace eva::internal {

// `type`: one of pose_messages.h's trajectory types, in ROS1 spelling.
PoseMessage DecodeCdrPose(std::string_view data, const std::string& type, const std::string& where);
std::vector<FrameTransform> DecodeCdrTfMessage(std::string_view data, const std::string& where);

struct StampedPose {
  double stamp_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};
// nav_msgs/msg/Odometry with the twist's linear part in the child frame.
std::string EncodeCdrOdometry(const StampedPose& pose, const Eigen::Vector3d& body_velocity_mps,
                              const std::string& frame_id, const std::string& child_frame_id);
std::string EncodeCdrPath(double stamp_s, const std::vector<StampedPose>& poses,
                          const std::string& frame_id);

}  // namespace eva::internal

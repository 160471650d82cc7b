// ROS 2 messages in CDR (the XCDR1 "plain CDR" every ROS 2 middleware writes:
// a 4-byte encapsulation header, then the fields in order, each aligned to
// its own size from the byte after the header), and the same types in ROS1's
// serialization, internal to the log layer.
// Decodes the trajectory types of pose_messages.h and tf2_msgs/msg/TFMessage;
// encodes nav_msgs/msg/Odometry and nav_msgs/msg/Path (eva's MCAP writer).
// A message shorter than its type, a string or sequence longer than the
// message, or big-endian data is an eva::Error naming `where`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "pose_messages.h"

namespace eva::internal {

// How a message's bytes are laid out: CDR (ROS 2), or ROS1's serialization
// (MCAP files converted from ROS1 bags: message encoding "ros1"): no
// header, fields packed without alignment, std_msgs/Header with its seq,
// strings without a NUL. The fields are the same, in the same order.
enum class MessageEncoding { kCdr, kRos1 };

// `type`: one of pose_messages.h's trajectory types, in ROS1 spelling
// (px4_msgs in CDR only).
PoseMessage DecodeCdrPose(std::string_view data, const std::string& type, const std::string& where,
                          MessageEncoding encoding = MessageEncoding::kCdr);
// geometry_msgs/TwistStamped: its header's stamp (0: none) and linear part.
StampedVelocity DecodeCdrTwist(std::string_view data, const std::string& where,
                               MessageEncoding encoding = MessageEncoding::kCdr);
// tf2_msgs/TFMessage (ROS1's tf/tfMessage is the same).
std::vector<FrameTransform> DecodeCdrTfMessage(std::string_view data, const std::string& where,
                                               MessageEncoding encoding = MessageEncoding::kCdr);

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

// What the bag readers (ROS1 bags, ROS 2 bags in sqlite3 or MCAP) share,
// internal to the log layer: the message types a trajectory comes from, the
// rules that choose the topic, the poses decoded from the messages, the
// trajectory they make, and TF chains.
//
// Types (ROS 2 names without "/msg/", as ROS1 spells them):
//   nav_msgs/Odometry                        pose, and the twist in the child
//                                            frame (rotated into the world)
//   geometry_msgs/PoseStamped                pose (a TwistStamped topic in the
//                                            same namespace gives the velocity)
//   geometry_msgs/PoseWithCovarianceStamped  pose
//   geometry_msgs/TransformStamped           translation and rotation
//   px4_msgs/VehicleOdometry                 PX4's odometry over its ROS 2
//                                            bridge (PX4 v1.14 on): position,
//                                            attitude and velocity in PX4's
//                                            frames (px4_frames.h), stamped
//                                            with its timestamp (us, PX4's
//                                            clock, as in its ULog files)
//   geometry_msgs/PointStamped               position alone, no attitude (a
//                                            laser tracker's: EuRoC's
//                                            /leica/position)
//   tf2_msgs/TFMessage                       through "/tf:PARENT.CHILD"
// Topic rules: the topic asked for, with or without its leading slash (ROS
// resolves both to the same global name); else the only Odometry topic, else
// the only PoseStamped, else the only PoseWithCovarianceStamped, else the
// only px4_msgs VehicleOdometry, else the only PointStamped; several, or
// none, is an error listing what the bag has.
//
// TF (evo's syntax "/tf:PARENT.CHILD"): the transforms of /tf and /tf_static
// form a tree; the chain from PARENT to CHILD goes up from each to their
// common ancestor. It is evaluated at every stamp of the chain's last dynamic
// transform (the one nearest CHILD), the other dynamic ones interpolated
// there (linear, slerp; clamped to their first and last stamps), the static
// ones as they are. A chain that does not connect is an error listing the
// frames the bag has.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "eva/log/log_info.h"
#include "eva/log/trajectory_io.h"
#include "row_validator.h"

namespace eva::internal {

// "pkg/msg/Type" -> "pkg/Type".
std::string Ros1TypeName(const std::string& type);

inline constexpr char kPx4Odometry[] = "px4_msgs/VehicleOdometry";
inline constexpr char kPointStamped[] = "geometry_msgs/PointStamped";

// A type a trajectory can be read from (not TFMessage).
bool IsPoseType(const std::string& type);

// A requested topic of the form "/tf:PARENT.CHILD" (or "tf:..."): the two
// frames (TfFrameId's). False for other topics.
bool ParseTfTopic(const std::string& topic, std::string* parent, std::string* child);

// A TF frame id as tf2 takes it: without leading slashes ("/base_link" is
// "base_link"; tf1's bags, the TUM RGB-D dataset's among them, write them).
std::string TfFrameId(const std::string& frame_id);

// The topic to read from `topics` (name -> type, ROS1 names) as the rules
// above choose it; the name as the bag spells it. Throws eva::Error naming
// `path`.
std::string ChooseTrajectoryTopic(const std::string& path,
                                  const std::map<std::string, std::string>& topics,
                                  const std::string& requested);

// "name (type), ..." for messages.
std::string TopicList(const std::map<std::string, std::string>& topics);

// One decoded message of a trajectory topic.
struct PoseMessage {
  double stamp_s = 0.0;  // The header's stamp; 0: none (the log time is used).
  std::string frame_id, child_frame_id;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  bool has_velocity = false;       // Odometry: twist.linear in the child frame.
  bool velocity_in_world = false;  // The velocity in the pose's frame instead.
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  // px4_msgs VehicleOdometry: its reset_counter (uint8, a reset of the
  // estimate in any dimension since boot); -1 for the other types.
  int reset_counter = -1;
};

// A decoded message of a trajectory topic, with the log time it was
// received at and its number in the topic (from 1, for messages).
struct LoggedPose {
  PoseMessage pose;
  double log_time_s = 0.0;
  int64_t index = 0;
};

// The trajectory of a topic's messages of `type`, ordered by their stamps
// (the header's, else the log time; stable), under the bad-row policy:
// non-finite values and zero quaternions are rejected, repeated stamps
// dropped. Odometry's twist is rotated into the world. The trajectory has
// velocities for Odometry, and for VehicleOdometry when every message has.
// Where `resets` is not null it receives the changes of VehicleOdometry's
// reset_counter between consecutive kept samples (axes "any", delta NaN:
// the message does not carry the jump), as the ULog reader reports them.
Trajectory PoseTrajectory(std::vector<LoggedPose> poses, const std::string& type,
                          RowValidator* validator, std::vector<EstimatorReset>* resets = nullptr);

inline constexpr char kPoseStamped[] = "geometry_msgs/PoseStamped";
inline constexpr char kTwistStamped[] = "geometry_msgs/TwistStamped";

// The TwistStamped topic of `topics` (name -> type) in the namespace of
// `pose_topic` ("/mavros/local_position/velocity_local" for
// "/mavros/local_position/pose"), when there is exactly one; else "".
std::string TwistTopicFor(const std::map<std::string, std::string>& topics,
                          const std::string& pose_topic);

// A TwistStamped's stamp (the header's, else the log time) and linear part.
struct StampedVelocity {
  double stamp_s = 0.0;
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
};

// PoseStamped's velocity: sets every sample's from the twist within 1 ms of
// its stamp (non-finite twists ignored), when each has one; returns whether
// it did (else the trajectory is left as it is).
bool AddTwistVelocities(std::vector<StampedVelocity> twists, Trajectory* trajectory);

// A stamped transform between two frames (TransformStamped).
struct FrameTransform {
  double stamp_s = 0.0;
  std::string parent, child;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

// The TF transforms of a bag: dynamic (/tf) and static (/tf_static).
struct TfRecording {
  std::vector<FrameTransform> dynamic, fixed;
};

// The names `topics` (name -> type) spells /tf and /tf_static with (with or
// without their slash). None: empty, or with `required` an eva::Error naming
// `path`.
std::vector<std::string> TfTopics(const std::string& path,
                                  const std::map<std::string, std::string>& topics, bool required);

// One edge per (parent, child) pair of `tf`, sorted, with its count.
std::vector<LogTfEdge> TfEdges(const TfRecording& tf);

// The trajectory of `child` in `parent` (see above). Throws eva::Error
// naming `path`.
Trajectory ComposeTfChain(const std::string& path, const TfRecording& tf, const std::string& parent,
                          const std::string& child);

// What every bag reader does with the topic asked for: "/tf:PARENT.CHILD"
// composes the chain in the recording `read_tf()` returns; any other topic is
// chosen by the rules above among `topics` (name -> type) and read by
// `read_topic(name, type)`. Fills the summary's topic and message type.
Trajectory ReadBagTrajectory(
    const std::string& path, const std::map<std::string, std::string>& topics,
    const std::string& requested, TrajectoryReadSummary* summary,
    const std::function<TfRecording()>& read_tf,
    const std::function<Trajectory(const std::string&, const std::string&)>& read_topic);

}  // namespace eva::internal

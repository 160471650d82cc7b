// ROS1 bags through Debian's rosbag_storage (no ROS master, no roscpp).
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "eva/common/error.h"
#include "log_formats.h"
#include "pose_messages.h"
#include "rosbag_file.h"
#include "temporary_file.h"
#include "topic_name.h"

namespace eva::internal {
namespace {

constexpr char kOdometry[] = "nav_msgs/Odometry";
constexpr char kPoseWithCovariance[] = "geometry_msgs/PoseWithCovarianceStamped";

// The stamp of a message: its header's, or the bag's receive time when the
// header has none.
double StampOf(const ros::Time& header, const ros::Time& received) {
  return header.isZero() ? received.toSec() : header.toSec();
}

// A bag open for reading, after CheckBag: the file itself or, for a bag
// without a usable index opened with `recover`, a copy with its index
// rebuilt (ReindexBag) in a temporary file (as large as the bag, in TMPDIR),
// removed with this. Throws eva::Error naming the bag.
class OpenBag {
 public:
  OpenBag(const std::string& path, bool recover) {
    std::string read_from = path;
    if (!CheckBag(path)) {
      if (!recover) {
        throw Error(path +
                    ": a ROS1 bag without a usable index (a recording that was not closed, or a "
                    "file cut short); --skip-bad-rows reads its whole chunks, as `rosbag "
                    "reindex` would");
      }
      copy_ = std::make_unique<TemporaryFile>("eva-reindexed", path, "its reindexed copy");
      try {
        recovery_ = ReindexBag(path, copy_->path()).Describe();
      } catch (const Error& e) {
        throw Error(std::string(e.what()) + " (the copy is as large as " + path +
                    "; TMPDIR sets where it is written)");
      }
      read_from = copy_->path();
    }
    try {
      bag_.open(read_from, rosbag::bagmode::Read);
    } catch (const std::exception& e) {
      throw Error(path + ": not a readable ROS1 bag (" + std::string(e.what()) + ")");
    }
  }
  ~OpenBag() { bag_.close(); }
  OpenBag(const OpenBag&) = delete;
  OpenBag& operator=(const OpenBag&) = delete;

  rosbag::Bag& bag() { return bag_; }
  // "" when the bag was read as it is, else what ReindexBag kept.
  const std::string& recovery() const { return recovery_; }

 private:
  // Removed when the bag is closed, or when the constructor throws.
  std::unique_ptr<TemporaryFile> copy_;  // Before bag_, which is closed first.
  std::string recovery_;
  rosbag::Bag bag_;
};

// Runs `read` on an open bag, turning rosbag's exceptions into eva::Error.
template <typename Read>
auto Guard(const std::string& path, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const rosbag::BagException& e) {
    throw Error(path + ": corrupt or truncated ROS1 bag (" + std::string(e.what()) + ")");
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    // A message that does not deserialize (ros::serialization's stream
    // overrun, found by fuzz_rosbag).
    throw Error(path + ": corrupt ROS1 bag message (" + std::string(e.what()) + ")");
  }
}

template <typename Pose>
void SetPose(const Pose& pose, PoseMessage* m) {
  m->position_m = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  m->orientation = Eigen::Quaterniond(pose.orientation.w, pose.orientation.x, pose.orientation.y,
                                      pose.orientation.z);
}

// The message as a pose, or false when it does not decode as `type`.
bool Decode(const rosbag::MessageInstance& instance, const std::string& type, PoseMessage* m) {
  if (type == kOdometry) {
    const auto msg = instance.instantiate<nav_msgs::Odometry>();
    if (!msg) return false;
    m->stamp_s = msg->header.stamp.toSec();
    SetPose(msg->pose.pose, m);
    const auto& l = msg->twist.twist.linear;
    m->velocity_mps = Eigen::Vector3d(l.x, l.y, l.z);  // The child (body) frame.
    m->has_velocity = true;
  } else if (type == kPoseStamped) {
    const auto msg = instance.instantiate<geometry_msgs::PoseStamped>();
    if (!msg) return false;
    m->stamp_s = msg->header.stamp.toSec();
    SetPose(msg->pose, m);
  } else if (type == kPointStamped) {
    const auto msg = instance.instantiate<geometry_msgs::PointStamped>();
    if (!msg) return false;
    m->stamp_s = msg->header.stamp.toSec();
    m->position_m = Eigen::Vector3d(msg->point.x, msg->point.y, msg->point.z);
  } else if (type == kPoseWithCovariance) {
    const auto msg = instance.instantiate<geometry_msgs::PoseWithCovarianceStamped>();
    if (!msg) return false;
    m->stamp_s = msg->header.stamp.toSec();
    SetPose(msg->pose.pose, m);
  } else {
    const auto msg = instance.instantiate<geometry_msgs::TransformStamped>();
    if (!msg) return false;
    m->stamp_s = msg->header.stamp.toSec();
    const auto& t = msg->transform;
    m->position_m = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
    m->orientation = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
  }
  return true;
}

std::map<std::string, std::string> Topics(rosbag::Bag& bag) {
  std::map<std::string, std::string> types;  // Topic -> message type.
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
  return types;
}

// The transforms of /tf and /tf_static (either name with or without its
// slash); none: an empty recording, or with `required` an error.
// *messages (when not null): the TF messages read.
TfRecording ReadTfRecording(const std::string& path, rosbag::Bag& bag,
                            const std::map<std::string, std::string>& types, bool required,
                            int64_t* messages = nullptr) {
  TfRecording tf;
  const std::vector<std::string> topics = TfTopics(path, types, required);
  if (topics.empty()) return tf;
  rosbag::View view(bag, rosbag::TopicQuery(topics));
  if (messages != nullptr) *messages = static_cast<int64_t>(view.size());
  for (const rosbag::MessageInstance& m : view) {
    const auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    const bool fixed = GlobalTopicName(m.getTopic()) == "/tf_static";
    for (const geometry_msgs::TransformStamped& t : msg->transforms) {
      FrameTransform f;
      f.stamp_s = t.header.stamp.toSec();
      f.parent = TfFrameId(t.header.frame_id);
      f.child = TfFrameId(t.child_frame_id);
      const auto& x = t.transform;
      f.translation = Eigen::Vector3d(x.translation.x, x.translation.y, x.translation.z);
      f.rotation = Eigen::Quaterniond(x.rotation.w, x.rotation.x, x.rotation.y, x.rotation.z);
      (fixed ? tf.fixed : tf.dynamic).push_back(f);
    }
  }
  return tf;
}

// PoseStamped: the velocity of a TwistStamped topic in the same namespace
// (AddTwistVelocities).
void AddTwistTopic(rosbag::Bag& bag, const std::map<std::string, std::string>& types,
                   const std::string& chosen, Trajectory* trajectory,
                   TrajectoryReadSummary* summary) {
  const std::string twist = TwistTopicFor(types, chosen);
  if (twist.empty()) return;
  std::vector<StampedVelocity> v;
  rosbag::View twist_view(bag, rosbag::TopicQuery(twist));
  for (const rosbag::MessageInstance& m : twist_view) {
    const auto msg = m.instantiate<geometry_msgs::TwistStamped>();
    if (!msg) continue;
    const auto& l = msg->twist.linear;
    v.push_back({StampOf(msg->header.stamp, m.getTime()), Eigen::Vector3d(l.x, l.y, l.z)});
  }
  if (AddTwistVelocities(std::move(v), trajectory)) summary->velocity_topic = twist;
}

}  // namespace

Trajectory ReadBag(const std::string& path, const TrajectoryReadOptions& options,
                   RowValidator* validator, TrajectoryReadSummary* summary) {
  // A bag without a usable index is an error, or with skip_bad_rows a bad
  // row after the messages of its whole chunks.
  OpenBag open(path, options.skip_bad_rows);
  rosbag::Bag& bag = open.bag();
  const auto reject_recovery = [&](int64_t read) {
    if (!open.recovery().empty()) validator->Reject(read + 1, open.recovery());
  };
  return Guard(path, [&] {
    const std::map<std::string, std::string> types = Topics(bag);
    return ReadBagTrajectory(
        path, types, options.topic, summary,
        [&] {
          int64_t messages = 0;
          TfRecording tf = ReadTfRecording(path, bag, types, true, &messages);
          reject_recovery(messages);
          return tf;
        },
        [&](const std::string& topic, const std::string& type) {
          std::vector<LoggedPose> poses;
          rosbag::View view(bag, rosbag::TopicQuery(topic));
          int64_t index = 0;
          for (const rosbag::MessageInstance& m : view) {
            ++index;
            PoseMessage pose;
            if (Decode(m, type, &pose)) {
              poses.push_back({pose, m.getTime().toSec(), index});
            } else {
              validator->Reject(index, "cannot decode the message");
            }
          }
          reject_recovery(index);
          Trajectory t = PoseTrajectory(std::move(poses), type, validator);
          if (type == kPoseStamped) AddTwistTopic(bag, types, topic, &t, summary);
          return t;
        });
  });
}

LogInfo BagInfo(const std::string& path) {
  OpenBag open(path, /*recover=*/true);
  rosbag::Bag& bag = open.bag();
  return Guard(path, [&] {
    LogInfo info;
    if (!open.recovery().empty()) info.info.emplace_back("truncated", open.recovery());
    bool first = true;
    for (const auto& [name, type] : Topics(bag)) {
      rosbag::View view(bag, rosbag::TopicQuery(name));
      LogTopicInfo t;
      t.name = name;
      t.type = type;
      t.count = static_cast<int64_t>(view.size());
      if (t.count > 0) {
        t.first_s = view.getBeginTime().toSec();
        t.last_s = view.getEndTime().toSec();
        info.start_s = first ? t.first_s : std::min(info.start_s, t.first_s);
        info.end_s = first ? t.last_s : std::max(info.end_s, t.last_s);
        first = false;
      }
      info.topics.push_back(t);
    }
    info.tf_edges = TfEdges(ReadTfRecording(path, bag, Topics(bag), false));
    return info;
  });
}

void WriteBag(const std::string& path, const Trajectory& trajectory, const std::string& topic) {
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    uint32_t seq = 0;
    for (const TrajectorySample& s : trajectory.samples) {
      nav_msgs::Odometry msg;
      msg.header.seq = seq++;
      // ros::Time cannot hold negative times; eva's flights start at 0.
      msg.header.stamp = ros::Time(std::max(s.t_s, 0.0));
      msg.header.frame_id = "world";
      msg.child_frame_id = "base_link";
      msg.pose.pose.position.x = s.position_m.x();
      msg.pose.pose.position.y = s.position_m.y();
      msg.pose.pose.position.z = s.position_m.z();
      msg.pose.pose.orientation.w = s.orientation.w();
      msg.pose.pose.orientation.x = s.orientation.x();
      msg.pose.pose.orientation.y = s.orientation.y();
      msg.pose.pose.orientation.z = s.orientation.z();
      const Eigen::Vector3d body_velocity = s.orientation.conjugate() * s.velocity_mps;
      msg.twist.twist.linear.x = body_velocity.x();
      msg.twist.twist.linear.y = body_velocity.y();
      msg.twist.twist.linear.z = body_velocity.z();
      // A bag's receive times must be positive.
      bag.write(topic, ros::Time(std::max(s.t_s, 0.0) + 1e-9 * seq), msg);
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw Error(path + ": cannot write the bag (" + e.what() + ")");
  }
}

}  // namespace eva::internal

// ROS1 bags through Debian's rosbag_storage (no ROS master, no roscpp).
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "eva/common/error.h"
#include "log/log_formats.h"

namespace eva::internal {
namespace {

constexpr char kOdometry[] = "nav_msgs/Odometry";
constexpr char kPose[] = "geometry_msgs/PoseStamped";
constexpr char kTwist[] = "geometry_msgs/TwistStamped";

std::string Namespace(const std::string& topic) {
  const auto slash = topic.rfind('/');
  return slash == std::string::npos ? "" : topic.substr(0, slash);
}

// The stamp of a message: its header's, or the bag's receive time when the
// header has none.
double StampOf(const ros::Time& header, const ros::Time& received) {
  return header.isZero() ? received.toSec() : header.toSec();
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

Trajectory ReadBag(const std::string& path, const std::string& topic, RowValidator* validator,
                   TrajectoryReadSummary* summary) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw Error(path + ": not a readable ROS1 bag (" + e.what() + ")");
  }
  try {
    std::map<std::string, std::string> types;  // Topic -> message type.
    {
      rosbag::View all(bag);
      for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
    }
    const auto list = [&]() {
      std::string s;
      for (const auto& [name, type] : types)
        s += (s.empty() ? "" : ", ") + name + " (" + type + ")";
      return s.empty() ? std::string("no topics") : s;
    };
    std::string chosen = topic;
    if (chosen.empty()) {
      for (const char* wanted : {kOdometry, kPose}) {
        std::vector<std::string> found;
        for (const auto& [name, type] : types) {
          if (type == wanted) found.push_back(name);
        }
        if (found.size() > 1) {
          std::string names;
          for (const auto& n : found) names += (names.empty() ? "" : ", ") + n;
          throw Error(path + ": several " + wanted + " topics (" + names +
                      "); choose one with --topic");
        }
        if (found.size() == 1) {
          chosen = found[0];
          break;
        }
      }
      if (chosen.empty()) {
        throw Error(path + ": no nav_msgs/Odometry or geometry_msgs/PoseStamped topic; it has " +
                    list());
      }
    }
    const auto it = types.find(chosen);
    if (it == types.end()) throw Error(path + ": no topic '" + chosen + "'; it has " + list());
    if (it->second != kOdometry && it->second != kPose) {
      throw Error(path + ": topic '" + chosen + "' holds " + it->second +
                  ", not nav_msgs/Odometry or geometry_msgs/PoseStamped");
    }
    summary->topic = chosen;
    summary->message_type = it->second;

    Trajectory trajectory;
    trajectory.has_orientation = true;
    const bool odometry = it->second == kOdometry;
    if (odometry) {
      trajectory.has_velocity = true;
      trajectory.velocity_source = "logged";
    }
    rosbag::View view(bag, rosbag::TopicQuery(chosen));
    int64_t index = 0;
    for (const rosbag::MessageInstance& m : view) {
      ++index;
      TrajectorySample s;
      geometry_msgs::Pose pose;
      double t = 0.0;
      if (odometry) {
        const auto msg = m.instantiate<nav_msgs::Odometry>();
        if (!msg) {
          validator->Reject(index, "cannot decode the message");
          continue;
        }
        pose = msg->pose.pose;
        t = StampOf(msg->header.stamp, m.getTime());
        const auto& l = msg->twist.twist.linear;
        s.velocity_mps = Eigen::Vector3d(l.x, l.y, l.z);  // Child (body) frame for now.
      } else {
        const auto msg = m.instantiate<geometry_msgs::PoseStamped>();
        if (!msg) {
          validator->Reject(index, "cannot decode the message");
          continue;
        }
        pose = msg->pose;
        t = StampOf(msg->header.stamp, m.getTime());
      }
      s.t_s = t;
      s.position_m = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
      const Eigen::Quaterniond q(pose.orientation.w, pose.orientation.x, pose.orientation.y,
                                 pose.orientation.z);
      if (!Finite(s.position_m) || !std::isfinite(q.norm()) || !Finite(s.velocity_mps)) {
        validator->Reject(index, "NaN or infinite value");
        continue;
      }
      if (q.norm() < 1e-6) {
        validator->Reject(index, "the orientation quaternion is zero");
        continue;
      }
      s.orientation = q.normalized();
      if (odometry) s.velocity_mps = s.orientation * s.velocity_mps;
      if (!validator->AcceptStamp(index, t, t)) continue;
      trajectory.samples.push_back(s);
    }
    // PoseStamped: a TwistStamped topic in the same namespace gives the velocity.
    if (!odometry) {
      std::vector<std::string> twists;
      for (const auto& [name, type] : types) {
        if (type == kTwist && Namespace(name) == Namespace(chosen)) twists.push_back(name);
      }
      if (twists.size() == 1 && !trajectory.samples.empty()) {
        std::vector<std::pair<double, Eigen::Vector3d>> v;
        rosbag::View twist_view(bag, rosbag::TopicQuery(twists[0]));
        for (const rosbag::MessageInstance& m : twist_view) {
          const auto msg = m.instantiate<geometry_msgs::TwistStamped>();
          if (!msg) continue;
          const auto& l = msg->twist.linear;
          const Eigen::Vector3d vel(l.x, l.y, l.z);
          if (Finite(vel)) v.emplace_back(StampOf(msg->header.stamp, m.getTime()), vel);
        }
        std::sort(v.begin(), v.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        // Each pose takes the twist of the same stamp (within 1 ms); all must match.
        bool all = !v.empty();
        std::vector<Eigen::Vector3d> matched;
        for (const TrajectorySample& s : trajectory.samples) {
          const auto lo = std::lower_bound(v.begin(), v.end(), s.t_s - 1e-3,
                                           [](const auto& a, double t) { return a.first < t; });
          if (lo == v.end() || lo->first > s.t_s + 1e-3) {
            all = false;
            break;
          }
          matched.push_back(lo->second);
        }
        if (all) {
          for (size_t k = 0; k < matched.size(); ++k) {
            trajectory.samples[k].velocity_mps = matched[k];
          }
          trajectory.has_velocity = true;
          trajectory.velocity_source = "logged";
          summary->velocity_topic = twists[0];
        }
      }
    }
    bag.close();
    return trajectory;
  } catch (const rosbag::BagException& e) {
    throw Error(path + ": corrupt or truncated ROS1 bag (" + e.what() + ")");
  }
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

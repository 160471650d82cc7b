#include "pose_messages.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "eva/common/error.h"
#include "topic_name.h"

namespace eva::internal {
namespace {

constexpr const char* kPoseTypes[] = {"nav_msgs/Odometry",
                                      "geometry_msgs/PoseStamped",
                                      "geometry_msgs/PoseWithCovarianceStamped",
                                      "geometry_msgs/TransformStamped",
                                      kPx4Odometry,
                                      kPointStamped};

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// The transform of one edge at time t: interpolated between its stamps.
FrameTransform At(const std::vector<const FrameTransform*>& samples, double t) {
  const auto hi =
      std::lower_bound(samples.begin(), samples.end(), t,
                       [](const FrameTransform* a, double x) { return a->stamp_s < x; });
  if (hi == samples.begin()) return **hi;
  if (hi == samples.end()) return *samples.back();
  const FrameTransform& a = **(hi - 1);
  const FrameTransform& b = **hi;
  const double span = b.stamp_s - a.stamp_s;
  const double f = span > 0.0 ? (t - a.stamp_s) / span : 0.0;
  FrameTransform x = a;
  x.stamp_s = t;
  x.translation = (1.0 - f) * a.translation + f * b.translation;
  x.rotation = a.rotation.slerp(f, b.rotation);
  return x;
}

}  // namespace

std::string Ros1TypeName(const std::string& type) {
  const size_t at = type.find("/msg/");
  return at == std::string::npos ? type : type.substr(0, at) + "/" + type.substr(at + 5);
}

std::string TwistTopicFor(const std::map<std::string, std::string>& topics,
                          const std::string& pose_topic) {
  const auto namespace_of = [](const std::string& topic) {
    const size_t slash = topic.rfind('/');
    return slash == std::string::npos ? std::string() : topic.substr(0, slash);
  };
  std::string found;
  for (const auto& [name, type] : topics) {
    if (type != kTwistStamped || namespace_of(name) != namespace_of(pose_topic)) continue;
    if (!found.empty()) return "";  // Several: none is the pose's.
    found = name;
  }
  return found;
}

bool AddTwistVelocities(std::vector<StampedVelocity> twists, Trajectory* trajectory) {
  twists.erase(std::remove_if(twists.begin(), twists.end(),
                              [](const StampedVelocity& v) { return !v.velocity_mps.allFinite(); }),
               twists.end());
  std::sort(twists.begin(), twists.end(), [](const StampedVelocity& a, const StampedVelocity& b) {
    return a.stamp_s < b.stamp_s;
  });
  if (trajectory->samples.empty()) return false;
  std::vector<Eigen::Vector3d> matched;
  for (const TrajectorySample& s : trajectory->samples) {
    const auto lo =
        std::lower_bound(twists.begin(), twists.end(), s.t_s - 1e-3,
                         [](const StampedVelocity& v, double t) { return v.stamp_s < t; });
    if (lo == twists.end() || lo->stamp_s > s.t_s + 1e-3) return false;
    matched.push_back(lo->velocity_mps);
  }
  for (size_t k = 0; k < matched.size(); ++k) trajectory->samples[k].velocity_mps = matched[k];
  trajectory->has_velocity = true;
  trajectory->velocity_source = "logged";
  return true;
}

bool IsPoseType(const std::string& type) {
  return std::find(std::begin(kPoseTypes), std::end(kPoseTypes), type) != std::end(kPoseTypes);
}

bool ParseTfTopic(const std::string& topic, std::string* parent, std::string* child) {
  const std::string prefix = GlobalTopicName(topic).substr(0, 4);
  if (prefix != "/tf:") return false;
  const std::string frames = GlobalTopicName(topic).substr(4);
  const size_t dot = frames.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == frames.size()) return false;
  *parent = TfFrameId(frames.substr(0, dot));
  *child = TfFrameId(frames.substr(dot + 1));
  return !parent->empty() && !child->empty();
}

std::string TfFrameId(const std::string& frame_id) {
  const size_t first = frame_id.find_first_not_of('/');
  return first == std::string::npos ? "" : frame_id.substr(first);
}

std::string TopicList(const std::map<std::string, std::string>& topics) {
  std::string s;
  for (const auto& [name, type] : topics) s += (s.empty() ? "" : ", ") + name + " (" + type + ")";
  return s.empty() ? std::string("no topics") : s;
}

std::string ChooseTrajectoryTopic(const std::string& path,
                                  const std::map<std::string, std::string>& topics,
                                  const std::string& requested) {
  if (!requested.empty()) {
    const auto it = FindTopic(topics, requested);
    if (it == topics.end()) {
      throw Error(path + ": no topic '" + requested + "'; it has " + TopicList(topics));
    }
    if (!IsPoseType(it->second)) {
      throw Error(path + ": topic '" + it->first + "' holds " + it->second +
                  ", not one eva reads a trajectory from (nav_msgs/Odometry, "
                  "geometry_msgs/PoseStamped, PoseWithCovarianceStamped, TransformStamped, "
                  "PointStamped, px4_msgs/VehicleOdometry, or TF as /tf:PARENT.CHILD)");
    }
    return it->first;
  }
  for (const char* wanted :
       {kPoseTypes[0], kPoseTypes[1], kPoseTypes[2], kPx4Odometry, kPointStamped}) {
    std::vector<std::string> found;
    for (const auto& [name, type] : topics) {
      if (type == wanted) found.push_back(name);
    }
    if (found.size() > 1) {
      std::string names;
      for (const auto& n : found) names += (names.empty() ? "" : ", ") + n;
      throw Error(path + ": several " + std::string(wanted) + " topics (" + names +
                  "); choose one with --topic");
    }
    if (found.size() == 1) return found[0];
  }
  throw Error(path +
              ": no nav_msgs/Odometry, geometry_msgs/PoseStamped, PoseWithCovarianceStamped, "
              "px4_msgs/VehicleOdometry or geometry_msgs/PointStamped topic; it has " +
              TopicList(topics) + " (TF: --topic /tf:PARENT.CHILD)");
}

Trajectory PoseTrajectory(std::vector<LoggedPose> poses, const std::string& type,
                          RowValidator* validator, std::vector<EstimatorReset>* resets) {
  const auto stamp = [](const LoggedPose& p) {
    return p.pose.stamp_s != 0.0 ? p.pose.stamp_s : p.log_time_s;
  };
  std::stable_sort(poses.begin(), poses.end(),
                   [&](const LoggedPose& a, const LoggedPose& b) { return stamp(a) < stamp(b); });
  Trajectory trajectory;
  trajectory.has_orientation = type != kPointStamped;  // Whose orientation is the identity.
  if (type == "nav_msgs/Odometry" ||
      (type == kPx4Odometry && std::all_of(poses.begin(), poses.end(), [](const LoggedPose& p) {
         return p.pose.has_velocity;
       }))) {
    trajectory.has_velocity = true;
    trajectory.velocity_source = "logged";
  }
  int last_reset_counter = -1;  // The last kept sample's.
  for (const LoggedPose& p : poses) {
    const PoseMessage& m = p.pose;
    TrajectorySample s;
    s.t_s = stamp(p);
    s.position_m = m.position_m;
    const Eigen::Quaterniond& q = m.orientation;
    if (!Finite(s.position_m) || !std::isfinite(q.norm()) || !Finite(m.velocity_mps) ||
        !std::isfinite(s.t_s)) {
      validator->Reject(p.index, "NaN or infinite value");
      continue;
    }
    if (q.norm() < 1e-6) {
      validator->Reject(p.index, "the orientation quaternion is zero");
      continue;
    }
    s.orientation = q.normalized();
    if (trajectory.has_velocity) {
      s.velocity_mps = m.velocity_in_world ? m.velocity_mps : s.orientation * m.velocity_mps;
    }
    if (!validator->AcceptStamp(p.index, s.t_s, s.t_s)) continue;
    if (resets != nullptr && last_reset_counter >= 0 && m.reset_counter != last_reset_counter) {
      resets->push_back({s.t_s, "any", Eigen::Vector3d::Constant(std::nan(""))});
    }
    last_reset_counter = m.reset_counter;
    trajectory.samples.push_back(s);
  }
  return trajectory;
}

std::vector<std::string> TfTopics(const std::string& path,
                                  const std::map<std::string, std::string>& topics, bool required) {
  std::vector<std::string> names;
  for (const char* name : {"/tf", "/tf_static"}) {
    const auto it = FindTopic(topics, name);
    if (it != topics.end()) names.push_back(it->first);
  }
  if (names.empty() && required) throw Error(path + ": no /tf topic; it has " + TopicList(topics));
  return names;
}

std::vector<LogTfEdge> TfEdges(const TfRecording& tf) {
  std::map<std::pair<std::string, std::string>, LogTfEdge> edges;
  for (const bool fixed : {false, true}) {
    for (const FrameTransform& t : fixed ? tf.fixed : tf.dynamic) {
      LogTfEdge& e = edges[{t.parent, t.child}];
      e.parent = t.parent;
      e.child = t.child;
      e.fixed = fixed;
      ++e.count;
    }
  }
  std::vector<LogTfEdge> out;
  for (const auto& [key, e] : edges) out.push_back(e);
  return out;
}

Trajectory ComposeTfChain(const std::string& path, const TfRecording& tf, const std::string& parent,
                          const std::string& child) {
  // Each frame's parent edge, and the samples of every dynamic edge.
  std::map<std::string, std::string> parent_of;
  std::map<std::string, std::vector<const FrameTransform*>> dynamic;
  std::map<std::string, const FrameTransform*> fixed;
  std::set<std::string> frames;
  for (const FrameTransform& t : tf.fixed) {
    parent_of.emplace(t.child, t.parent);
    fixed[t.child] = &t;  // The latest.
    frames.insert(t.parent);
    frames.insert(t.child);
  }
  for (const FrameTransform& t : tf.dynamic) {
    if (fixed.count(t.child) != 0) continue;
    parent_of.emplace(t.child, t.parent);
    if (parent_of[t.child] == t.parent) dynamic[t.child].push_back(&t);
    frames.insert(t.parent);
    frames.insert(t.child);
  }
  for (auto& [name, samples] : dynamic) {
    std::stable_sort(
        samples.begin(), samples.end(),
        [](const FrameTransform* a, const FrameTransform* b) { return a->stamp_s < b->stamp_s; });
  }
  const auto list = [&] {
    std::string s;
    for (const auto& f : frames) s += (s.empty() ? "" : ", ") + f;
    return s.empty() ? std::string("none") : s;
  };
  // The frames from each end up to the root.
  const auto up = [&](const std::string& from) {
    std::vector<std::string> chain = {from};
    while (parent_of.count(chain.back()) != 0 && chain.size() <= frames.size()) {
      chain.push_back(parent_of.at(chain.back()));
    }
    return chain;
  };
  if (frames.count(parent) == 0 || frames.count(child) == 0) {
    throw Error(path + ": no TF frame '" + (frames.count(parent) == 0 ? parent : child) +
                "'; the bag's TF holds the frames " + list());
  }
  const std::vector<std::string> from_child = up(child), from_parent = up(parent);
  std::string ancestor;
  for (const std::string& f : from_child) {
    if (std::find(from_parent.begin(), from_parent.end(), f) != from_parent.end()) {
      ancestor = f;
      break;
    }
  }
  if (ancestor.empty()) {
    throw Error(path + ": the TF chain from '" + parent + "' to '" + child +
                "' does not connect; the bag's TF holds the frames " + list());
  }
  // Edges (named by their child frame) from the ancestor down to each end.
  const auto edges = [&](const std::vector<std::string>& chain) {
    std::vector<std::string> e;
    for (const std::string& f : chain) {
      if (f == ancestor) break;
      e.push_back(f);
    }
    std::reverse(e.begin(), e.end());
    return e;
  };
  const std::vector<std::string> to_child = edges(from_child), to_parent = edges(from_parent);
  // The chain's last dynamic edge, in order from PARENT to CHILD.
  std::string clock;
  for (auto it = to_parent.begin(); it != to_parent.end(); ++it) {
    if (dynamic.count(*it) != 0) clock = *it;
  }
  for (const std::string& e : to_child) {
    if (dynamic.count(e) != 0) clock = e;
  }
  if (clock.empty()) {
    throw Error(path + ": the TF chain from '" + parent + "' to '" + child +
                "' holds no dynamic transform (only /tf_static)");
  }
  const auto pose = [&](const std::vector<std::string>& chain, double t) {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    for (const std::string& e : chain) {
      const FrameTransform f = dynamic.count(e) != 0 ? At(dynamic.at(e), t) : *fixed.at(e);
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      step.linear() = f.rotation.normalized().toRotationMatrix();
      step.translation() = f.translation;
      x = x * step;
    }
    return x;
  };
  Trajectory trajectory;
  trajectory.has_orientation = true;
  for (const FrameTransform* stamp : dynamic.at(clock)) {
    const double t = stamp->stamp_s;
    if (!trajectory.samples.empty() && t <= trajectory.samples.back().t_s) continue;
    const Eigen::Isometry3d x = pose(to_parent, t).inverse() * pose(to_child, t);
    TrajectorySample s;
    s.t_s = t;
    s.position_m = x.translation();
    s.orientation = Eigen::Quaterniond(x.linear()).normalized();
    if (!s.position_m.allFinite()) continue;
    trajectory.samples.push_back(s);
  }
  return trajectory;
}

Trajectory ReadBagTrajectory(
    const std::string& path, const std::map<std::string, std::string>& topics,
    const std::string& requested, TrajectoryReadSummary* summary,
    const std::function<TfRecording()>& read_tf,
    const std::function<Trajectory(const std::string&, const std::string&)>& read_topic) {
  std::string parent, child;
  if (ParseTfTopic(requested, &parent, &child)) {
    summary->topic = requested;
    summary->message_type = "tf2_msgs/TFMessage";
    Trajectory chain = ComposeTfChain(path, read_tf(), parent, child);
    summary->rows = static_cast<int64_t>(chain.size());  // The chain's poses.
    return chain;
  }
  const std::string chosen = ChooseTrajectoryTopic(path, topics, requested);
  summary->topic = chosen;
  summary->message_type = topics.at(chosen);
  return read_topic(chosen, summary->message_type);
}

}  // namespace eva::internal

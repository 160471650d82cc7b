// Trajectories (and a flight's plans) as ROS 2 MCAP files: nav_msgs/msg/
// Odometry on the trajectory's topic and, with plans, nav_msgs/msg/Path on
// /eva/plan, in the frame "world" (mcap.h, cdr.h). Reading is ros2_bag.h's.
#include <cmath>
#include <cstdio>

#include "cdr.h"
#include "eva/common/error.h"
#include "log_formats.h"
#include "mcap.h"

namespace eva::internal {
namespace {

uint64_t Nanoseconds(double t_s) {
  return t_s <= 0.0 ? 0 : static_cast<uint64_t>(std::llround(t_s * 1e9));
}

}  // namespace

void WriteMcap(const std::string& path, const Trajectory& trajectory, const std::string& topic,
               const std::vector<TimedPath>& paths) {
  std::vector<McapTopic> topics = {{topic, "nav_msgs/msg/Odometry", OdometrySchema()}};
  if (!paths.empty()) topics.push_back({"/eva/plan", "nav_msgs/msg/Path", PathSchema()});
  McapWriter writer(topics);
  // Messages in order of log time: the plans interleaved with the flight.
  size_t next_plan = 0;
  const auto plans_until = [&](double t_s) {
    for (; next_plan < paths.size() && paths[next_plan].t_s <= t_s; ++next_plan) {
      const TimedPath& p = paths[next_plan];
      std::vector<StampedPose> poses;
      for (size_t k = 0; k < p.positions_m.size(); ++k) {
        StampedPose pose;
        pose.stamp_s = k < p.times_s.size() ? p.times_s[k] : p.t_s;
        pose.position_m = p.positions_m[k];
        poses.push_back(pose);
      }
      writer.Add(1, Nanoseconds(p.t_s), EncodeCdrPath(p.t_s, poses, "world"));
    }
  };
  for (const TrajectorySample& s : trajectory.samples) {
    plans_until(s.t_s);
    StampedPose pose{s.t_s, s.position_m, s.orientation};
    const Eigen::Vector3d body_velocity = s.orientation.conjugate() * s.velocity_mps;
    writer.Add(0, Nanoseconds(s.t_s), EncodeCdrOdometry(pose, body_velocity, "world", "base_link"));
  }
  plans_until(HUGE_VAL);
  const std::string bytes = writer.Finish();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw Error(path + ": cannot write");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) throw Error(path + ": write error");
}

}  // namespace eva::internal

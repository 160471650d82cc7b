// ROS 2 bags, internal to the log layer: a bag folder (metadata.yaml and the
// .db3 or .mcap files it names), a single sqlite3 file (.db3, through
// Debian's libsqlite3: its `topics` and `messages` tables) or a single MCAP
// file (mcap.h). Messages are CDR (cdr.h); the trajectory follows the rules
// of pose_messages.h, TF included.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "eva/log/log_info.h"
#include "eva/log/trajectory_io.h"
#include "log/row_validator.h"

namespace eva::internal {

struct Ros2Topic {
  std::string name;
  std::string type;           // ROS1 spelling ("nav_msgs/Odometry").
  std::string serialization;  // "cdr".
};

class Ros2Bag {
 public:
  // Throws eva::Error naming the file: not a bag, a missing file, no
  // `messages` table, an MCAP file cut short (unless keep_truncated:
  // mcap.h), ...
  explicit Ros2Bag(const std::string& path, bool keep_truncated = false);
  ~Ros2Bag();

  const std::map<std::string, Ros2Topic>& topics() const { return topics_; }
  // Every message of `topics` in order of log time (nanoseconds).
  void ForEachMessage(const std::set<std::string>& topics,
                      const std::function<void(const std::string& topic, int64_t log_time_ns,
                                               std::string_view)>& visit);
  // Per topic: count, first and last log times.
  std::vector<LogTopicInfo> TopicInfo();
  // With keep_truncated: one line per file cut short, naming it and where.
  std::vector<std::string> Truncations() const;

  struct Storage;  // One .db3 or .mcap file (ros2_bag.cc).

 private:
  std::string path_;
  std::vector<std::unique_ptr<Storage>> files_;
  std::map<std::string, Ros2Topic> topics_;
};

Trajectory ReadRos2Bag(const std::string& path, const TrajectoryReadOptions& options,
                       RowValidator* validator, TrajectoryReadSummary* summary);

}  // namespace eva::internal

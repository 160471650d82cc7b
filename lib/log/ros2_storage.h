// rosbag2's storage plugins as eva reads them, internal to the log layer:
// one storage file of a ROS 2 bag, sqlite3 (.db3, through Debian's
// libsqlite3: its `topics` and `messages` tables) or MCAP (mcap.h), behind
// one interface, as rosbag2's storage plugins are. The bag (ros2_bag.h)
// reads its files through it, whichever their storage.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "decompression.h"

namespace eva::internal {

struct Ros2Topic {
  std::string name;
  std::string type;           // ROS1 spelling ("nav_msgs/Odometry").
  std::string serialization;  // "cdr".
};

// A topic's messages in one storage file.
struct StoredTopicStats {
  int64_t count = 0;
  int64_t first_ns = 0, last_ns = 0;  // Log times.
  bool compressed = false;            // Its first message is a zstd frame.
};

class Ros2Storage {
 public:
  virtual ~Ros2Storage() = default;
  virtual std::vector<Ros2Topic> Topics() = 0;
  // The messages of `topics` (all when empty), in order of log time, or in
  // the order stored when !in_time_order.
  virtual void ForEach(
      const std::set<std::string>& topics, bool in_time_order,
      const std::function<void(const std::string&, int64_t, std::string_view)>& visit) = 0;
  // Per topic with messages: their count, log times and compression; this
  // default reads every message.
  virtual std::map<std::string, StoredTopicStats> Stats() {
    std::map<std::string, StoredTopicStats> stats;
    ForEach({}, false, [&](const std::string& topic, int64_t t_ns, std::string_view data) {
      StoredTopicStats& s = stats[topic];
      if (s.count == 0) s.compressed = IsZstd(data);
      s.first_ns = s.count == 0 ? t_ns : std::min(s.first_ns, t_ns);
      s.last_ns = s.count == 0 ? t_ns : std::max(s.last_ns, t_ns);
      ++s.count;
    });
    return stats;
  }
  virtual const std::string& path() const = 0;
  // "" for a complete file, else where it was cut short.
  virtual std::string Truncation() const { return ""; }
};

// Throw eva::Error naming the file `name`: not a readable sqlite3 file, no
// `topics` or `messages` table; not an MCAP file, or one cut short (unless
// keep_truncated: mcap.h).
std::unique_ptr<Ros2Storage> OpenSqliteStorage(const std::string& path, const std::string& name);
std::unique_ptr<Ros2Storage> OpenMcapStorage(const std::string& path, bool keep_truncated,
                                             const std::string& name);

}  // namespace eva::internal

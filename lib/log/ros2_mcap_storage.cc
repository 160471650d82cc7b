// The MCAP storage of ROS 2 bags (ros2_storage.h).
#include <algorithm>

#include "mcap.h"
#include "pose_messages.h"
#include "ros2_storage.h"

namespace eva::internal {
namespace {

class McapStorage : public Ros2Storage {
 public:
  McapStorage(const std::string& path, bool keep_truncated, const std::string& name)
      : mcap_(path, keep_truncated, name) {}

  std::vector<Ros2Topic> Topics() override {
    std::vector<Ros2Topic> topics;
    for (const auto& [id, c] : mcap_.channels()) {
      topics.push_back({c.topic, Ros1TypeName(c.schema_name), c.message_encoding});
    }
    return topics;
  }

  void ForEach(
      const std::set<std::string>& topics, bool in_time_order,
      const std::function<void(const std::string&, int64_t, std::string_view)>& visit) override {
    std::set<uint16_t> ids;
    for (const auto& [id, c] : mcap_.channels()) {
      if (topics.empty() || topics.count(c.topic) != 0) ids.insert(id);
    }
    if (ids.empty()) return;
    if (!in_time_order) {
      mcap_.ForEachMessage(ids, [&](const McapMessage& m) {
        visit(mcap_.channels().at(m.channel_id).topic, static_cast<int64_t>(m.log_time_ns), m.data);
      });
      return;
    }
    // Chunks may overlap in time: the messages asked for (a pose topic's,
    // small) are copied and sorted.
    struct Copy {
      uint16_t channel;
      int64_t t;
      std::string data;
    };
    std::vector<Copy> messages;
    mcap_.ForEachMessage(ids, [&](const McapMessage& m) {
      messages.push_back({m.channel_id, static_cast<int64_t>(m.log_time_ns), std::string(m.data)});
    });
    std::stable_sort(messages.begin(), messages.end(),
                     [](const Copy& a, const Copy& b) { return a.t < b.t; });
    for (const Copy& m : messages) visit(mcap_.channels().at(m.channel).topic, m.t, m.data);
  }
  std::string Truncation() const override {
    if (!mcap_.truncated()) return "";
    const std::string size = std::to_string(mcap_.size());
    if (mcap_.truncated_at() == mcap_.size()) {
      return "cut short after its data (" + size + " bytes; its summary is lost)";
    }
    const std::string at = std::to_string(mcap_.truncated_at());
    if (mcap_.truncated_in_chunk()) {
      return "cut short in the chunk at byte " + at + " of " + size +
             " (its messages before the cut are read, what follows is lost)";
    }
    return "cut short at byte " + at + " of " + size + " (what follows is lost)";
  }
  const std::string& path() const override { return mcap_.path(); }

 private:
  McapReader mcap_;
};

}  // namespace

std::unique_ptr<Ros2Storage> OpenMcapStorage(const std::string& path, bool keep_truncated,
                                             const std::string& name) {
  return std::make_unique<McapStorage>(path, keep_truncated, name);
}

}  // namespace eva::internal

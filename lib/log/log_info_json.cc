#include "eva/log/log_info_json.h"

#include <algorithm>

namespace eva {

nlohmann::json LogInfoJson(const LogInfo& info) {
  nlohmann::json j;
  j["path"] = info.path;
  j["format"] = info.format;
  j["start_s"] = info.start_s;
  j["end_s"] = info.end_s;
  j["duration_s"] = info.end_s - info.start_s;
  j["topics"] = nlohmann::json::array();
  for (const LogTopicInfo& t : info.topics) {
    nlohmann::json o = {{"name", t.name},
                        {"count", t.count},
                        {"first_s", t.first_s},
                        {"last_s", t.last_s},
                        {"rate_hz", t.RateHz()}};
    if (!t.type.empty()) o["type"] = t.type;
    if (t.multi_id >= 0) {
      o["multi_id"] = t.multi_id;
      o["message_size"] = t.message_size;
      o["total_bytes"] = t.message_size * t.count;
    }
    j["topics"].push_back(o);
  }
  for (const auto& [key, value] : info.info) j["info"][key] = value;
  for (const LogTfEdge& e : info.tf_edges) {
    j["tf"].push_back({{"parent", e.parent},
                       {"child", e.child},
                       {"count", e.count},
                       {"static", e.fixed},
                       {"topic", "/tf:" + e.parent + "." + e.child}});
  }
  if (info.format == "ulog") {
    int64_t total = 0, max = 0;
    for (int d : info.dropouts_ms) {
      total += d;
      max = std::max<int64_t>(max, d);
    }
    j["dropouts"] = {{"count", info.dropouts_ms.size()}, {"total_ms", total}, {"max_ms", max}};
    j["messages"] = info.messages;
    j["parameters"] = info.parameters;
    j["corrupt_messages"] = info.corrupt_messages;
  }
  return j;
}

}  // namespace eva

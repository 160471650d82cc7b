// Topic names as ROS resolves them: a relative name ("groundtruth") and the
// global one ("/groundtruth") name the same topic in a bag recorded in the
// root namespace, so a topic asked for matches with or without the leading
// slash.
#pragma once

#include <map>
#include <string>

namespace eva::internal {

inline std::string GlobalTopicName(const std::string& name) {
  return !name.empty() && name[0] == '/' ? name : "/" + name;
}

// The entry of `topics` (name -> anything) that names the same topic as
// `wanted`, or end().
template <typename T>
typename std::map<std::string, T>::const_iterator FindTopic(const std::map<std::string, T>& topics,
                                                            const std::string& wanted) {
  const auto exact = topics.find(wanted);
  if (exact != topics.end()) return exact;
  for (auto it = topics.begin(); it != topics.end(); ++it) {
    if (GlobalTopicName(it->first) == GlobalTopicName(wanted)) return it;
  }
  return topics.end();
}

}  // namespace eva::internal

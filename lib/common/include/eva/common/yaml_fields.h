// Reading typed fields of eva's YAML files (scenarios, planner
// configurations, suites) with messages that name the file, the field and
// its line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>

#include "eva/common/error.h"

namespace eva::internal {

// "path: field 'name' (line N)".
std::string YamlWhere(const std::string& path, const YAML::Node& node, const std::string& field);
// Loads a YAML file; throws eva::Error naming the file and the parser's
// message (with its line) when it is missing or not valid YAML.
YAML::Node LoadYamlFile(const std::string& path);
double ReadYamlNumber(const std::string& path, const YAML::Node& node, const std::string& field);
int ReadYamlInteger(const std::string& path, const YAML::Node& node, const std::string& field);
bool ReadYamlBool(const std::string& path, const YAML::Node& node, const std::string& field);
std::string ReadYamlString(const std::string& path, const YAML::Node& node,
                           const std::string& field);
Eigen::Vector3d ReadYamlVector(const std::string& path, const YAML::Node& node,
                               const std::string& field);
// `parent` must be a mapping holding `field` (eva::Error otherwise).
YAML::Node RequireYamlField(const std::string& path, const YAML::Node& parent,
                            const std::string& field);

// Runs `read()`, turning any yaml-cpp exception it lets through (a subscript
// of a scalar, a key that is itself a mapping, ...) into an eva::Error naming
// the file: the readers check what they expect, this catches what they did
// not foresee (found by fuzzing: a scalar where a mapping was expected).
template <typename Read>
auto GuardYaml(const std::string& path, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    throw Error(path + ": malformed YAML (" + e.what() + ")");
  }
}

}  // namespace eva::internal

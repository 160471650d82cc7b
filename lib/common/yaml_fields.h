// Reading typed fields of eva's YAML files (scenarios, planner
// configurations, suites) with messages that name the file, the field and
// its line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>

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
YAML::Node RequireYamlField(const std::string& path, const YAML::Node& parent,
                            const std::string& field);

}  // namespace eva::internal

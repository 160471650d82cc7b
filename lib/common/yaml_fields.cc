#include "eva/common/yaml_fields.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "eva/common/error.h"

namespace eva::internal {

std::string YamlWhere(const std::string& path, const YAML::Node& node, const std::string& field) {
  std::ostringstream s;
  s << path << ": field '" << field << "'";
  if (node.Mark().line >= 0) s << " (line " << node.Mark().line + 1 << ")";
  return s.str();
}

YAML::Node LoadYamlFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": not valid YAML: " + e.what());
  }
}

double ReadYamlNumber(const std::string& path, const YAML::Node& node, const std::string& field) {
  double v;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw Error(YamlWhere(path, node, field) + " must be a number");
  }
  if (!std::isfinite(v)) throw Error(YamlWhere(path, node, field) + " must be finite");
  return v;
}

int ReadYamlInteger(const std::string& path, const YAML::Node& node, const std::string& field) {
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    throw Error(YamlWhere(path, node, field) + " must be an integer");
  }
}

bool ReadYamlBool(const std::string& path, const YAML::Node& node, const std::string& field) {
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    throw Error(YamlWhere(path, node, field) + " must be true or false");
  }
}

std::string ReadYamlString(const std::string& path, const YAML::Node& node,
                           const std::string& field) {
  if (!node.IsScalar()) throw Error(YamlWhere(path, node, field) + " must be a string");
  return node.as<std::string>();
}

Eigen::Vector3d ReadYamlVector(const std::string& path, const YAML::Node& node,
                               const std::string& field) {
  if (!node.IsSequence() || node.size() != 3) {
    throw Error(YamlWhere(path, node, field) + " must be a list of 3 numbers [x, y, z]");
  }
  Eigen::Vector3d v;
  for (int a = 0; a < 3; ++a) v[a] = ReadYamlNumber(path, node[a], field);
  return v;
}

YAML::Node RequireYamlField(const std::string& path, const YAML::Node& parent,
                            const std::string& field) {
  if (!parent.IsMap()) {
    const int line = parent.Mark().line;
    throw Error(path + (line >= 0 ? ":" + std::to_string(line + 1) : std::string()) +
                ": expected a mapping with the field '" + field + "'");
  }
  const YAML::Node node = parent[field];
  if (!node) throw Error(path + ": missing field '" + field + "'");
  return node;
}

}  // namespace eva::internal

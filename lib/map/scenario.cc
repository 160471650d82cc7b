#include "eva/map/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "eva/common/error.h"

namespace eva {
namespace {

std::string Where(const std::string& path, const YAML::Node& node, const std::string& field) {
  std::ostringstream s;
  s << path << ": field '" << field << "'";
  if (node.Mark().line >= 0) s << " (line " << node.Mark().line + 1 << ")";
  return s.str();
}

double ReadNumber(const std::string& path, const YAML::Node& node, const std::string& field) {
  double v;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw Error(Where(path, node, field) + " must be a number");
  }
  if (!std::isfinite(v)) throw Error(Where(path, node, field) + " must be finite");
  return v;
}

Eigen::Vector3d ReadVector(const std::string& path, const YAML::Node& node,
                           const std::string& field) {
  if (!node.IsSequence() || node.size() != 3) {
    throw Error(Where(path, node, field) + " must be a list of 3 numbers [x, y, z]");
  }
  Eigen::Vector3d v;
  for (int a = 0; a < 3; ++a) v[a] = ReadNumber(path, node[a], field);
  return v;
}

YAML::Node Require(const std::string& path, const YAML::Node& parent, const std::string& field) {
  const YAML::Node node = parent[field];
  if (!node) throw Error(path + ": missing field '" + field + "'");
  return node;
}

std::string FormatVector(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(10);
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

}  // namespace

std::string Scenario::MapPath() const {
  namespace fs = std::filesystem;
  const fs::path p(map);
  if (p.is_absolute() || source_path.empty()) return map;
  return (fs::path(source_path).parent_path() / p).string();
}

Scenario ReadScenario(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw Error(path + ": a scenario must be a YAML mapping");
  Scenario s;
  s.source_path = path;
  s.name = root["name"] ? root["name"].as<std::string>("") : "";
  const YAML::Node map = Require(path, root, "map");
  if (!map.IsScalar() || map.as<std::string>().empty()) {
    throw Error(Where(path, map, "map") + " must be a file path");
  }
  s.map = map.as<std::string>();
  s.start_m = ReadVector(path, Require(path, root, "start"), "start");
  s.goal_m = ReadVector(path, Require(path, root, "goal"), "goal");
  if (const YAML::Node b = root["bounds"]) {
    const Eigen::Vector3d lo = ReadVector(path, Require(path, b, "min"), "bounds.min");
    const Eigen::Vector3d hi = ReadVector(path, Require(path, b, "max"), "bounds.max");
    for (int a = 0; a < 3; ++a) {
      if (!(hi[a] > lo[a])) {
        throw Error(Where(path, b, "bounds") + " has no volume along " + std::string(1, "xyz"[a]));
      }
    }
    s.bounds = Eigen::AlignedBox3d(lo, hi);
  }
  if (const YAML::Node r = root["resolution"]) {
    const double res = ReadNumber(path, r, "resolution");
    if (res <= 0.0) throw Error(Where(path, r, "resolution") + " must be positive");
    s.resolution_m = res;
  }
  if (const YAML::Node g = root["generator"]) {
    if (!g.IsMap()) throw Error(Where(path, g, "generator") + " must be a mapping");
    for (const auto& kv : g)
      s.generator[kv.first.as<std::string>()] = kv.second.as<std::string>("");
  }
  return s;
}

std::string ScenarioToYaml(const Scenario& s) {
  std::ostringstream out;
  out.precision(10);
  out << "# eva scenario: a map, its bounds and resolution, a start and a goal (metres).\n";
  if (!s.name.empty()) out << "name: " << s.name << "\n";
  out << "map: " << s.map << "\n";
  if (s.bounds) {
    out << "bounds: {min: " << FormatVector(s.bounds->min())
        << ", max: " << FormatVector(s.bounds->max()) << "}\n";
  }
  if (s.resolution_m) out << "resolution: " << *s.resolution_m << "\n";
  out << "start: " << FormatVector(s.start_m) << "\n";
  out << "goal: " << FormatVector(s.goal_m) << "\n";
  if (!s.generator.empty()) {
    out << "generator:\n";
    for (const auto& [k, v] : s.generator) out << "  " << k << ": " << v << "\n";
  }
  return out.str();
}

}  // namespace eva

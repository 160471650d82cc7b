#include "eva/map/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "eva/common/error.h"
#include "eva/common/yaml_fields.h"

namespace eva {
namespace {

using internal::ReadYamlNumber;
using internal::ReadYamlVector;
using internal::RequireYamlField;
using internal::YamlWhere;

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

namespace {

Scenario ReadScenarioFile(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  if (!root.IsMap()) throw Error(path + ": a scenario must be a YAML mapping");
  Scenario s;
  s.source_path = path;
  s.name = root["name"] ? root["name"].as<std::string>("") : "";
  const YAML::Node map = RequireYamlField(path, root, "map");
  if (!map.IsScalar() || map.as<std::string>().empty()) {
    throw Error(YamlWhere(path, map, "map") + " must be a file path");
  }
  s.map = map.as<std::string>();
  s.start_m = ReadYamlVector(path, RequireYamlField(path, root, "start"), "start");
  s.goal_m = ReadYamlVector(path, RequireYamlField(path, root, "goal"), "goal");
  if (const YAML::Node b = root["bounds"]) {
    const Eigen::Vector3d lo = ReadYamlVector(path, RequireYamlField(path, b, "min"), "bounds.min");
    const Eigen::Vector3d hi = ReadYamlVector(path, RequireYamlField(path, b, "max"), "bounds.max");
    for (int a = 0; a < 3; ++a) {
      if (!(hi[a] > lo[a])) {
        throw Error(YamlWhere(path, b, "bounds") + " has no volume along " +
                    std::string(1, "xyz"[a]));
      }
    }
    s.bounds = Eigen::AlignedBox3d(lo, hi);
  }
  if (const YAML::Node r = root["resolution"]) {
    const double res = ReadYamlNumber(path, r, "resolution");
    if (res <= 0.0) throw Error(YamlWhere(path, r, "resolution") + " must be positive");
    s.resolution_m = res;
  }
  if (const YAML::Node g = root["generator"]) {
    if (!g.IsMap()) throw Error(YamlWhere(path, g, "generator") + " must be a mapping");
    for (const auto& kv : g)
      s.generator[kv.first.as<std::string>()] = kv.second.as<std::string>("");
  }
  return s;
}

}  // namespace

Scenario ReadScenario(const std::string& path) {
  return internal::GuardYaml(path, [&] { return ReadScenarioFile(path); });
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

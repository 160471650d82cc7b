// Scenario: a planning problem on a map, as a small YAML file.
//
//   name: forest-0.16-seed1
//   map: forest.pcd                  # relative to the YAML file's folder
//   bounds: {min: [-20, -2.5, 0], max: [20, 2.5, 3]}   # metres, optional
//   resolution: 0.1                  # metres, optional
//   start: [-19, 0, 1]
//   goal: [19, 0, 1]
//   generator: {kind: forest, seed: 1, density: 0.16}  # optional, free-form
//
// ReadScenario throws eva::Error naming the file, the field and (where the
// YAML parser knows it) the line for a missing or malformed field, a NaN or
// infinite number, or bounds without volume.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>

namespace eva {

struct Scenario {
  std::string name;
  std::string map;  // Path as written; see MapPath().
  std::optional<Eigen::AlignedBox3d> bounds;
  std::optional<double> resolution_m;
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_m = Eigen::Vector3d::Zero();
  std::map<std::string, std::string> generator;  // Key -> value, as written.
  std::string source_path;                       // The YAML file it was read from (empty if none).

  // The map's path, resolved against the folder of source_path.
  std::string MapPath() const;
};

Scenario ReadScenario(const std::string& path);
std::string ScenarioToYaml(const Scenario& scenario);

}  // namespace eva

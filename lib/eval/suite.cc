#include "eva/eval/suite.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "eva/common/error.h"
#include "eva/common/yaml_fields.h"
#include "eva/map/map_loader.h"
#include "eva/sim/flight_config.h"
#include "eva/sim/flight_config_yaml.h"

namespace eva {
namespace {

// A suite's worlds are dense grids, each flown with its whole true field and
// lower bound: a world over this budget (MapLoadOptions' default) is refused.
constexpr double kSuiteWorldBudgetBytes = 4e9;

using internal::ReadYamlInteger;
using internal::ReadYamlNumber;
using internal::ReadYamlString;
using internal::ReadYamlVector;
using internal::YamlWhere;

void CheckKeys(const std::string& path, const YAML::Node& node, const std::string& what,
               const std::set<std::string>& allowed) {
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw Error(YamlWhere(path, kv.first, what + "." + key) + ": unknown field (" + list + ")");
    }
  }
}

MapGeneratorOptions ReadGenerator(const std::string& path, const YAML::Node& g,
                                  const std::string& field, MapKind* kind) {
  if (!g.IsMap()) throw Error(YamlWhere(path, g, field) + " must be a mapping");
  CheckKeys(path, g, field,
            {"kind",        "density",        "size",         "resolution",       "min_radius",
             "max_radius",  "min_gap",        "clear_radius", "gate_width",       "gate_height",
             "gate_offset", "wall_thickness", "ring_radius",  "ring_tube_radius", "gap_width",
             "gap_offset",  "block_distance", "route_length", "route_heading",    "band_width",
             "lane_width",  "start",          "goal"});
  const YAML::Node k = internal::RequireYamlField(path, g, "kind");
  try {
    *kind = ParseMapKind(ReadYamlString(path, k, field + ".kind"));
  } catch (const Error& e) {
    throw Error(YamlWhere(path, k, field + ".kind") + ": " + e.what());
  }
  MapGeneratorOptions o;
  const auto number = [&](const char* key, double* out) {
    if (const YAML::Node n = g[key]) *out = ReadYamlNumber(path, n, field + "." + key);
  };
  number("density", &o.density_per_m2);
  number("resolution", &o.resolution_m);
  number("min_radius", &o.min_radius_m);
  number("max_radius", &o.max_radius_m);
  number("min_gap", &o.min_gap_m);
  number("clear_radius", &o.clear_radius_m);
  number("gate_width", &o.gate_width_m);
  number("gate_height", &o.gate_height_m);
  number("gate_offset", &o.gate_offset_m);
  number("wall_thickness", &o.wall_thickness_m);
  number("ring_radius", &o.ring_radius_m);
  number("ring_tube_radius", &o.ring_tube_radius_m);
  number("gap_width", &o.gap_width_m);
  number("gap_offset", &o.gap_offset_m);
  number("block_distance", &o.block_distance_m);
  number("route_length", &o.route_length_m);
  number("route_heading", &o.route_heading_deg);
  number("band_width", &o.band_width_m);
  number("lane_width", &o.lane_width_m);
  if (const YAML::Node n = g["size"]) o.size_m = ReadYamlVector(path, n, field + ".size");
  if (const YAML::Node n = g["start"]) o.start_m = ReadYamlVector(path, n, field + ".start");
  if (const YAML::Node n = g["goal"]) o.goal_m = ReadYamlVector(path, n, field + ".goal");
  std::string error;
  if (!o.IsValid(*kind, &error)) throw Error(YamlWhere(path, g, field) + ": " + error);
  return o;
}

SuiteScenario ReadScenarioEntry(const std::string& path, const YAML::Node& s, int index) {
  const std::string field = "scenarios[" + std::to_string(index) + "]";
  if (!s.IsMap()) throw Error(YamlWhere(path, s, field) + " must be a mapping");
  CheckKeys(path, s, field,
            {"name", "generator", "map", "bounds", "resolution", "start", "goal", "sensing",
             "vehicle", "noise", "config", "paper_flight_time_s"});
  SuiteScenario sc;
  sc.name = ReadYamlString(path, internal::RequireYamlField(path, s, "name"), field + ".name");
  const YAML::Node g = s["generator"], m = s["map"];
  if (static_cast<bool>(g) == static_cast<bool>(m)) {
    throw Error(YamlWhere(path, s, field) + ": give exactly one of 'generator' and 'map'");
  }
  if (g) {
    MapKind kind;
    sc.generator_options = ReadGenerator(path, g, field + ".generator", &kind);
    sc.generator = kind;
  } else {
    const std::string file = ReadYamlString(path, m, field + ".map");
    const std::filesystem::path p(file);
    sc.map_path = p.is_absolute() ? file : (std::filesystem::path(path).parent_path() / p).string();
  }
  if (const YAML::Node n = s["start"]) sc.start_m = ReadYamlVector(path, n, field + ".start");
  if (const YAML::Node n = s["goal"]) sc.goal_m = ReadYamlVector(path, n, field + ".goal");
  if (!g && (!sc.start_m || !sc.goal_m)) {
    throw Error(YamlWhere(path, s, field) + ": a map file needs 'start' and 'goal'");
  }
  if (const YAML::Node n = s["resolution"]) {
    sc.resolution_m = ReadYamlNumber(path, n, field + ".resolution");
  }
  if (const YAML::Node b = s["bounds"]) {
    const Eigen::Vector3d lo =
        ReadYamlVector(path, internal::RequireYamlField(path, b, "min"), field + ".bounds.min");
    const Eigen::Vector3d hi =
        ReadYamlVector(path, internal::RequireYamlField(path, b, "max"), field + ".bounds.max");
    sc.bounds = Eigen::AlignedBox3d(lo, hi);
  }
  try {
    if (const YAML::Node n = s["sensing"]) {
      sc.options.sensing.mode = ParseSensingMode(ReadYamlString(path, n, field + ".sensing"));
    }
    if (const YAML::Node n = s["vehicle"]) {
      sc.options.vehicle = ParseVehicleKind(ReadYamlString(path, n, field + ".vehicle"));
    }
  } catch (const Error& e) {
    throw Error(YamlWhere(path, s, field) + ": " + e.what());
  }
  if (const YAML::Node n = s["noise"]) {
    CheckKeys(path, n, field + ".noise", {"position_m", "velocity_mps"});
    if (const YAML::Node v = n["position_m"]) {
      sc.options.quadrotor.position_noise_m = ReadYamlNumber(path, v, field + ".noise.position_m");
    }
    if (const YAML::Node v = n["velocity_mps"]) {
      sc.options.quadrotor.velocity_noise_mps =
          ReadYamlNumber(path, v, field + ".noise.velocity_mps");
    }
  }
  if (const YAML::Node c = s["config"]) internal::ApplyFlightConfigNode(c, path, &sc.options);
  if (const YAML::Node n = s["paper_flight_time_s"]) {
    if (!n.IsMap()) {
      throw Error(YamlWhere(path, n, field + ".paper_flight_time_s") +
                  " must map variant names to seconds");
    }
    for (const auto& entry : n) {
      const std::string variant = entry.first.as<std::string>();
      sc.paper_flight_time_s[variant] =
          ReadYamlNumber(path, entry.second, field + ".paper_flight_time_s." + variant);
    }
  }
  std::string error;
  if (!sc.options.IsValid(&error)) throw Error(YamlWhere(path, s, field) + ": " + error);
  return sc;
}

}  // namespace

namespace {

Suite ReadSuiteFile(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  if (!root.IsMap()) throw Error(path + ": a suite must be a YAML mapping");
  CheckKeys(path, root, "suite", {"name", "seeds", "scenarios", "variants", "logs"});
  Suite suite;
  suite.source_path = path;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    suite.text = text.str();
  }
  suite.name = root["name"] ? ReadYamlString(path, root["name"], "name")
                            : std::filesystem::path(path).stem().string();
  if (const YAML::Node n = root["seeds"]) {
    suite.seeds = ReadYamlInteger(path, n, "seeds");
    if (suite.seeds < 1) throw Error(YamlWhere(path, n, "seeds") + " must be at least 1");
  }
  const YAML::Node scenarios = internal::RequireYamlField(path, root, "scenarios");
  if (!scenarios.IsSequence() || scenarios.size() == 0) {
    throw Error(YamlWhere(path, scenarios, "scenarios") + " must be a non-empty list");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < scenarios.size(); ++i) {
    suite.scenarios.push_back(ReadScenarioEntry(path, scenarios[i], static_cast<int>(i)));
    if (!names.insert(suite.scenarios.back().name).second) {
      throw Error(YamlWhere(path, scenarios[i], "scenarios") + ": the name '" +
                  suite.scenarios.back().name + "' appears twice");
    }
  }
  const YAML::Node variants = root["variants"];
  if (!variants) {
    suite.variants.push_back({"eva", ""});
  } else {
    if (!variants.IsSequence() || variants.size() == 0) {
      throw Error(YamlWhere(path, variants, "variants") + " must be a non-empty list");
    }
    names.clear();
    for (size_t i = 0; i < variants.size(); ++i) {
      const std::string field = "variants[" + std::to_string(i) + "]";
      const YAML::Node v = variants[i];
      if (!v.IsMap()) throw Error(YamlWhere(path, v, field) + " must be a mapping");
      CheckKeys(path, v, field, {"name", "config"});
      SuiteVariant variant;
      variant.name =
          ReadYamlString(path, internal::RequireYamlField(path, v, "name"), field + ".name");
      if (const YAML::Node c = v["config"]) {
        // Validated now, against the first scenario's options.
        FlightOptions probe = suite.scenarios.front().options;
        internal::ApplyFlightConfigNode(c, path, &probe);
        YAML::Emitter out;
        out << YAML::Flow << c;
        variant.config_yaml = out.c_str();
      }
      if (!names.insert(variant.name).second) {
        throw Error(YamlWhere(path, v, field) + ": the name '" + variant.name + "' appears twice");
      }
      suite.variants.push_back(variant);
    }
  }
  if (const YAML::Node logs = root["logs"]) {
    if (!logs.IsSequence()) throw Error(YamlWhere(path, logs, "logs") + " must be a list");
    for (size_t i = 0; i < logs.size(); ++i) {
      const std::string field = "logs[" + std::to_string(i) + "]";
      const YAML::Node l = logs[i];
      if (!l.IsMap()) throw Error(YamlWhere(path, l, field) + " must be a mapping");
      CheckKeys(path, l, field, {"name", "path", "format", "topic"});
      SuiteLog log;
      log.name = ReadYamlString(path, internal::RequireYamlField(path, l, "name"), field + ".name");
      const std::string file =
          ReadYamlString(path, internal::RequireYamlField(path, l, "path"), field + ".path");
      const std::filesystem::path p(file);
      log.path = p.is_absolute() ? file : (std::filesystem::path(path).parent_path() / p).string();
      if (const YAML::Node f = l["format"]) log.format = ReadYamlString(path, f, field + ".format");
      if (const YAML::Node t = l["topic"]) log.topic = ReadYamlString(path, t, field + ".topic");
      suite.logs.push_back(log);
    }
  }
  return suite;
}

}  // namespace

Suite ReadSuite(const std::string& path) {
  return internal::GuardYaml(path, [&] { return ReadSuiteFile(path); });
}

std::vector<SuiteRun> SuiteRuns(const Suite& suite, int seeds,
                                const std::vector<std::string>& variants, int shard_k,
                                int shard_n) {
  if (seeds < 1) throw Error("--seeds must be at least 1");
  if (shard_n < 1 || shard_k < 1 || shard_k > shard_n) {
    throw Error("--shard K/N needs 1 <= K <= N");
  }
  std::set<int> chosen;
  for (const std::string& name : variants) {
    int found = -1;
    for (size_t v = 0; v < suite.variants.size(); ++v) {
      if (suite.variants[v].name == name) found = static_cast<int>(v);
    }
    if (found < 0) {
      std::string list;
      for (const auto& v : suite.variants) list += (list.empty() ? "" : ", ") + v.name;
      throw Error(suite.source_path + ": no variant '" + name + "' (it has " + list + ")");
    }
    chosen.insert(found);
  }
  std::vector<SuiteRun> runs;
  int index = 0;
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    for (size_t v = 0; v < suite.variants.size(); ++v) {
      for (int seed = 1; seed <= seeds; ++seed, ++index) {
        if (!chosen.empty() && chosen.count(static_cast<int>(v)) == 0) continue;
        if (index % shard_n != shard_k - 1) continue;
        runs.push_back(
            {index, static_cast<int>(s), static_cast<int>(v), static_cast<uint32_t>(seed)});
      }
    }
  }
  return runs;
}

FlightOptions SuiteRunOptions(const Suite& suite, const SuiteRun& run) {
  FlightOptions o = suite.scenarios[run.scenario].options;
  const std::string& config = suite.variants[run.variant].config_yaml;
  if (!config.empty()) {
    ApplyFlightConfigText(
        config, suite.source_path + " (variant " + suite.variants[run.variant].name + ")", &o);
  }
  o.quadrotor.seed = run.seed;
  return o;
}

SuiteWorld SuiteWorlds::Make(const SuiteRun& run) {
  const SuiteScenario& sc = suite_->scenarios[run.scenario];
  SuiteWorld w;
  if (sc.generator) {
    MapGeneratorOptions o = sc.generator_options;
    o.seed = run.seed;
    const GeneratedMap map = GenerateMap(*sc.generator, o, sc.name + ".pcd");
    // Suites fly dense worlds (each with its whole true field and bound).
    GridSpec::FromBounds(map.scenario.bounds->min(), map.scenario.bounds->max(),
                         *map.scenario.resolution_m)
        .CheckMemoryBudget(kSuiteWorldBudgetBytes, suite_->source_path + ": scenario " + sc.name);
    w.map = GeneratedMapGrid(map, 0.0);
    w.start_m = sc.start_m.value_or(map.scenario.start_m);
    w.goal_m = sc.goal_m.value_or(map.scenario.goal_m);
    return w;
  }
  std::shared_ptr<const OccupancyGrid> grid;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& slot = files_[sc.map_path];
    if (!slot) {
      MapLoadOptions load;
      load.inflation_radius_m = 0.0;
      load.bounds = sc.bounds;
      load.resolution_m = sc.resolution_m;
      load.max_dense_voxels = std::numeric_limits<int64_t>::max();
      load.memory_budget_bytes = kSuiteWorldBudgetBytes;
      slot = std::make_shared<const OccupancyGrid>(LoadMap(sc.map_path, load).grid);
    }
    grid = slot;
  }
  w.map = *grid;
  w.start_m = *sc.start_m;
  w.goal_m = *sc.goal_m;
  return w;
}

}  // namespace eva

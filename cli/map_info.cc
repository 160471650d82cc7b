// eva map info MAP: what was read, the grid, and its distance field.
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "map_options.h"

namespace eva::cli {
namespace {

void Run(const MapArguments& args, bool json) {
  const MapWithField m = LoadMapWithField(args);
  const MapLoadSummary& s = m.map.summary;
  const GridSpec& spec = m.map.grid.spec();
  nlohmann::json j;
  j["path"] = s.path;
  j["format"] = s.format;
  j["points"] = s.points;
  j["skipped_points"] = s.skipped_points;
  j["outside_bounds"] = s.outside_bounds;
  j["bounds_min"] = Vec3Json(spec.origin_m);
  j["bounds_max"] = Vec3Json(spec.MaxCorner());
  j["bounds_source"] = s.bounds_source;
  j["resolution"] = spec.resolution_m;
  j["dims"] = {spec.dims.x(), spec.dims.y(), spec.dims.z()};
  j["voxels"] = spec.NumVoxels();
  j["occupied_before_inflation"] = s.occupied_before_inflation;
  j["inflation_radius"] = args.inflation_radius_m;
  j["occupied_voxels"] = m.esdf_summary.occupied_voxels;
  j["load_ms"] = s.load_ms;
  j["read_ms"] = s.read_ms;
  j["voxelize_ms"] = s.voxelize_ms;
  j["inflate_ms"] = s.inflate_ms;
  j["esdf_ms"] = m.esdf_summary.build_ms;  // The distance transform alone (Esdf::Compute).
  j["min_distance"] = m.esdf_summary.min_distance_m;
  j["max_distance"] = m.esdf_summary.max_distance_m;
  if (s.format == "octomap") j["source_resolution"] = s.source_resolution_m;
  if (s.format == "mesh") j["filled_voxels"] = s.filled_voxels;
  if (json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  const char* unit = s.format == "pcd" ? "points" : s.format == "mesh" ? "triangles" : "leaves";
  std::cout << std::fixed << std::setprecision(3);
  std::cout << "map              " << s.path << " (" << s.format << ")\n"
            << "read             " << s.points << " " << unit << ", " << s.skipped_points
            << " non-finite skipped, " << s.outside_bounds << " outside the bounds\n"
            << "bounds           [" << spec.origin_m.transpose() << "] .. ["
            << spec.MaxCorner().transpose() << "] m (" << s.bounds_source << ")\n"
            << "grid             " << spec.DimsString() << " = " << spec.NumVoxels()
            << " voxels at " << spec.resolution_m << " m\n"
            << "occupied         " << s.occupied_before_inflation << " voxels, "
            << m.esdf_summary.occupied_voxels << " after inflation by " << args.inflation_radius_m
            << " m\n"
            << "distance         " << m.esdf_summary.min_distance_m << " .. "
            << m.esdf_summary.max_distance_m << " m\n"
            << "time             read " << s.read_ms << " ms, voxelize " << s.voxelize_ms
            << " ms, inflate " << s.inflate_ms << " ms (load " << s.load_ms << " ms); ESDF "
            << m.esdf_summary.build_ms << " ms\n";
}

}  // namespace

void AddMapInfo(CLI::App* parent) {
  auto* cmd = parent->add_subcommand("info", "Read a map and report its grid and distance field");
  auto args = std::make_shared<MapArguments>();
  auto json = std::make_shared<bool>(false);
  args->Register(cmd);
  cmd->add_flag("--json", *json, "Print one JSON object on stdout");
  cmd->callback([args, json] { Run(*args, *json); });
}

}  // namespace eva::cli

#include "eva/app/map_info.h"

#include <iomanip>
#include <sstream>

#include "eva/app/fly.h"
#include "eva/common/error.h"

namespace eva {
namespace {

// A sparse map's occupied voxels after inflation (its field is only made in
// a flight's window).
// Throws eva::Error when it would pass the memory budget.
int64_t InflatedCount(const Map& map) {
  SparseOccupancy inflated = *map.true_sparse();
  const double budget = map.memory_budget_bytes();
  const int64_t max_blocks = static_cast<int64_t>(budget / SparseOccupancy::BlockBytes(1));
  if (!inflated.Inflate(map.inflation_radius_m(), max_blocks)) {
    std::ostringstream msg;
    msg << map.summary().path << ": its inflation by " << map.inflation_radius_m()
        << " m could need more than " << BlocksOverBudget(max_blocks, budget);
    throw Error(msg.str());
  }
  return inflated.CountOccupied();
}

}  // namespace

nlohmann::json MapInfoJson(const Map& map) {
  const MapLoadSummary s = map.summary();
  const GridSpec& spec = map.spec();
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
  j["inflation_radius"] = map.inflation_radius_m();
  j["storage"] = s.storage;
  j["blocks"] = s.blocks;
  j["map_bytes"] = s.map_bytes;
  j["file_bytes"] = s.file_bytes;
  j["read_mb_per_s"] = s.ReadMegabytesPerSecond();
  if (map.is_sparse()) {
    j["occupied_voxels"] = InflatedCount(map);
    for (const char* key : {"esdf_ms", "min_distance", "max_distance"}) j[key] = nullptr;
  } else {
    const EsdfSummary& field = map.field_summary();
    j["occupied_voxels"] = field.occupied_voxels;
    j["esdf_ms"] = field.build_ms;  // The distance transform alone (Esdf::Compute).
    j["min_distance"] = field.min_distance_m;
    j["max_distance"] = field.max_distance_m;
  }
  const MapLoadSummary made = map.summary();  // With the inflation, once made.
  j["load_ms"] = made.load_ms;
  j["read_ms"] = made.read_ms;
  j["voxelize_ms"] = made.voxelize_ms;
  j["inflate_ms"] = made.inflate_ms;
  if (s.format == "octomap") j["source_resolution"] = s.source_resolution_m;
  if (s.format == "mesh") j["filled_voxels"] = s.filled_voxels;
  return j;
}

std::string MapInfoText(const Map& map) {
  const nlohmann::json j = MapInfoJson(map);
  const MapLoadSummary s = map.summary();
  const GridSpec& spec = map.spec();
  const char* unit = s.format == "pcd" ? "points" : s.format == "mesh" ? "triangles" : "leaves";
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  out << "map              " << s.path << " (" << s.format << ", " << s.file_bytes / 1e6 << " MB)\n"
      << "read             " << s.points << " " << unit << ", " << s.skipped_points
      << " non-finite skipped, " << s.outside_bounds << " outside the bounds\n"
      << "bounds           [" << spec.origin_m.transpose() << "] .. ["
      << spec.MaxCorner().transpose() << "] m (" << s.bounds_source << ")\n"
      << "grid             " << spec.DimsString() << " = " << spec.NumVoxels() << " voxels at "
      << spec.resolution_m << " m\n"
      << "storage          " << s.storage;
  if (map.is_sparse()) out << ", " << s.blocks << " blocks of 16^3 voxels";
  out << ", " << s.map_bytes / 1e6 << " MB\n"
      << "occupied         " << s.occupied_before_inflation << " voxels, "
      << j["occupied_voxels"].get<int64_t>() << " after inflation by " << map.inflation_radius_m()
      << " m\n";
  if (map.is_sparse()) {
    out << "distance         not computed (a sparse map's field is made in a flight's window)\n";
  } else {
    out << "distance         " << j["min_distance"].get<double>() << " .. "
        << j["max_distance"].get<double>() << " m\n";
  }
  out << "time             read " << j["read_ms"].get<double>() << " ms, voxelize "
      << j["voxelize_ms"].get<double>() << " ms (" << s.ReadMegabytesPerSecond()
      << " MB/s), inflate " << j["inflate_ms"].get<double>() << " ms (load "
      << j["load_ms"].get<double>() << " ms)";
  if (!map.is_sparse()) out << "; ESDF " << j["esdf_ms"].get<double>() << " ms";
  out << "\n";
  return out.str();
}

}  // namespace eva

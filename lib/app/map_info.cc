#include "eva/app/map_info.h"

#include <iomanip>
#include <sstream>

#include "eva/app/fly.h"

namespace eva {

nlohmann::json MapInfoJson(const Map& map) {
  const EsdfSummary& field = map.field_summary();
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
  j["occupied_voxels"] = field.occupied_voxels;
  j["load_ms"] = s.load_ms;
  j["read_ms"] = s.read_ms;
  j["voxelize_ms"] = s.voxelize_ms;
  j["inflate_ms"] = s.inflate_ms;
  j["esdf_ms"] = field.build_ms;  // The distance transform alone (Esdf::Compute).
  j["min_distance"] = field.min_distance_m;
  j["max_distance"] = field.max_distance_m;
  if (s.format == "octomap") j["source_resolution"] = s.source_resolution_m;
  if (s.format == "mesh") j["filled_voxels"] = s.filled_voxels;
  return j;
}

std::string MapInfoText(const Map& map) {
  const EsdfSummary& field = map.field_summary();
  const MapLoadSummary s = map.summary();
  const GridSpec& spec = map.spec();
  const char* unit = s.format == "pcd" ? "points" : s.format == "mesh" ? "triangles" : "leaves";
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  out << "map              " << s.path << " (" << s.format << ")\n"
      << "read             " << s.points << " " << unit << ", " << s.skipped_points
      << " non-finite skipped, " << s.outside_bounds << " outside the bounds\n"
      << "bounds           [" << spec.origin_m.transpose() << "] .. ["
      << spec.MaxCorner().transpose() << "] m (" << s.bounds_source << ")\n"
      << "grid             " << spec.DimsString() << " = " << spec.NumVoxels() << " voxels at "
      << spec.resolution_m << " m\n"
      << "occupied         " << s.occupied_before_inflation << " voxels, " << field.occupied_voxels
      << " after inflation by " << map.inflation_radius_m() << " m\n"
      << "distance         " << field.min_distance_m << " .. " << field.max_distance_m << " m\n"
      << "time             read " << s.read_ms << " ms, voxelize " << s.voxelize_ms
      << " ms, inflate " << s.inflate_ms << " ms (load " << s.load_ms << " ms); ESDF "
      << field.build_ms << " ms\n";
  return out.str();
}

}  // namespace eva

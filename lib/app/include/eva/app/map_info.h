// What a map holds, as `eva map info` reports it (and Python's Map.info):
// what was read, the grid, the occupancy before and after inflation, the
// field's range and the times.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "eva/app/map.h"

namespace eva {

// path, format, points, skipped_points, outside_bounds, bounds_min,
// bounds_max, bounds_source, resolution, dims, voxels,
// occupied_before_inflation, inflation_radius, storage ("dense" or
// "sparse"), blocks, map_bytes, file_bytes, read_mb_per_s (the file over
// its read and voxelize time), occupied_voxels, load_ms, read_ms,
// voxelize_ms, inflate_ms, esdf_ms, min_distance, max_distance (and
// source_resolution for an OctoMap, filled_voxels for a mesh). Makes a dense
// map's field if it is not made yet; a sparse map's field keys are null.
nlohmann::json MapInfoJson(const Map& map);
// The same for a terminal, one line a subject.
std::string MapInfoText(const Map& map);

}  // namespace eva

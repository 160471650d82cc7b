// Command-line options shared by the commands that load a map.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eva/map/esdf.h"
#include "eva/map/map_loader.h"

namespace eva::cli {

struct MapArguments {
  std::string path;
  double resolution_m = 0.1;  // Used only when --resolution is given.
  CLI::Option* resolution_option = nullptr;
  double inflation_radius_m = 0.1;
  std::vector<double> bounds;  // xmin ymin zmin xmax ymax zmax, or empty.
  bool fill = false;
  double max_memory_gb = 4.0;
  double margin_m = 1.0;  // Around the points the grid must hold (RegisterMargin).

  // Registers the map (positional MAP, or --map when not `positional`) and
  // the loading options on `app`.
  void Register(CLI::App* app, bool positional = true);
  // --margin, for the commands whose grid must hold a start, a goal or a log.
  void RegisterMargin(CLI::App* app);
  MapLoadOptions ToOptions() const;
};

nlohmann::json Vec3Json(const Eigen::Vector3d& v);  // [x, y, z]
// The index of the first of `points` outside the grid, if any, and a
// sentence for it: "(x, y, z) lies outside [x0, x1] x [y0, y1] x [z0, z1]".
struct OutsidePoint {
  size_t index = 0;
  std::string sentence;
};
std::optional<OutsidePoint> FirstOutside(const std::vector<Eigen::Vector3d>& points,
                                         const GridSpec& spec);
// The grid's bounds and what set them (MapLoadSummary::bounds_source):
// {"min": [...], "max": [...], "source": ...}.
nlohmann::json MapBoundsJson(const LoadedMap& map);

// A loaded map with its field, as the map commands need it.
struct MapWithField {
  LoadedMap map;
  Esdf esdf;
  EsdfSummary esdf_summary;
};

// Loads the map and computes its ESDF, printing progress on stderr. Without
// bounds, the grid holds `contain_points` with the margin around each.
MapWithField LoadMapWithField(const MapArguments& args,
                              const std::vector<Eigen::Vector3d>& contain_points = {});

}  // namespace eva::cli

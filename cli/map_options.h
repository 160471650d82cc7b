// Command-line options shared by the commands that load a map.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "eva/app/map.h"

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
  // Throws eva::Error naming the option that is invalid.
  MapLoadOptions ToOptions() const;
  // The map file with these options, for a use case to load.
  MapSource Source() const;
};

// The map loaded for a map command (info, query, slice), without points to
// hold; prints what was loaded on stderr.
Map LoadMapPrinting(const MapArguments& args);
// "eva: loaded PATH (FORMAT, DIMS voxels at RES m)" on stderr.
void PrintLoaded(const Map& map);

}  // namespace eva::cli

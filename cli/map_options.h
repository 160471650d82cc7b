// Command-line options shared by the commands that load a map.
#pragma once

#include <CLI/CLI.hpp>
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

  // Registers the map (positional MAP, or --map when not `positional`) and
  // the loading options on `app`.
  void Register(CLI::App* app, bool positional = true);
  MapLoadOptions ToOptions() const;
};

// A loaded map with its field, as the map commands need it.
struct MapWithField {
  LoadedMap map;
  Esdf esdf;
  EsdfSummary esdf_summary;
};

// Loads the map and computes its ESDF, printing progress on stderr.
MapWithField LoadMapWithField(const MapArguments& args);

}  // namespace eva::cli

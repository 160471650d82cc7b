#include "eva/app/map.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"

namespace eva {

struct Map::Contents {
  OccupancyGrid true_grid;
  double inflation_radius_m = 0.0;
  MapLoadSummary summary;
  std::optional<Scenario> scenario;
  // Made once, on first use.
  std::once_flag once;
  std::optional<OccupancyGrid> inflated;
  std::optional<Esdf> field;
  EsdfSummary field_summary;
  double inflate_ms = 0.0;
  std::atomic<bool> made{false};
};

Map::Map(std::shared_ptr<Contents> contents) : contents_(std::move(contents)) {}

Map::Map(OccupancyGrid true_grid, double inflation_radius_m, MapLoadSummary summary,
         std::optional<Scenario> scenario)
    : contents_(std::make_shared<Contents>()) {
  if (!std::isfinite(inflation_radius_m) || inflation_radius_m < 0.0) {
    throw Error("inflation radius must be zero or a positive number of metres");
  }
  contents_->true_grid = std::move(true_grid);
  contents_->inflation_radius_m = inflation_radius_m;
  contents_->summary = std::move(summary);
  contents_->scenario = std::move(scenario);
}

Map Map::Load(const std::string& path, const MapLoadOptions& options) {
  MapLoadOptions as_read = options;
  std::string error;
  if (!as_read.IsValid(&error)) throw Error(path + ": " + error);
  as_read.inflation_radius_m = 0.0;  // Kept, applied to the field only.
  LoadedMap loaded = LoadMap(path, as_read);
  return Map(std::move(loaded.grid), options.inflation_radius_m, std::move(loaded.summary),
             std::move(loaded.scenario));
}

const OccupancyGrid& Map::true_grid() const { return contents_->true_grid; }
double Map::inflation_radius_m() const { return contents_->inflation_radius_m; }
const std::optional<Scenario>& Map::scenario() const { return contents_->scenario; }

const Map::Contents& Map::Made() const {
  Contents& c = *contents_;
  std::call_once(c.once, [&c] {
    const auto start = std::chrono::steady_clock::now();
    OccupancyGrid inflated = c.true_grid;
    inflated.Inflate(c.inflation_radius_m);
    c.inflate_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    c.field = Esdf::Compute(inflated, &c.field_summary);
    c.inflated = std::move(inflated);
    c.made = true;
  });
  return c;
}

const OccupancyGrid& Map::inflated_grid() const { return *Made().inflated; }
const Esdf& Map::field() const { return *Made().field; }
const EsdfSummary& Map::field_summary() const { return Made().field_summary; }

MapLoadSummary Map::summary() const {
  MapLoadSummary s = contents_->summary;
  if (contents_->made) {
    s.inflate_ms = contents_->inflate_ms;
    s.load_ms = s.read_ms + s.voxelize_ms + s.inflate_ms;
  }
  return s;
}

Map MapSource::Resolve(const std::vector<Eigen::Vector3d>& contain_points) const {
  if (map) return *map;
  if (path.empty()) throw Error("no map given (a map file, a scenario or a loaded map)");
  MapLoadOptions o = options;
  o.contain_points.insert(o.contain_points.end(), contain_points.begin(), contain_points.end());
  return Map::Load(path, o);
}

double MapSource::inflation_radius_m() const {
  return map ? map->inflation_radius_m() : options.inflation_radius_m;
}

std::optional<Scenario> MapSource::FindScenario() const {
  if (map) return map->scenario();
  const std::string ext = LowerCase(std::filesystem::path(path).extension().string());
  if (ext == ".yaml" || ext == ".yml") return eva::ReadScenario(path);
  return std::nullopt;
}

std::optional<OutsidePoint> FirstOutside(const std::vector<Eigen::Vector3d>& points,
                                         const GridSpec& spec) {
  for (size_t i = 0; i < points.size(); ++i) {
    if (spec.Contains(points[i])) continue;
    const Eigen::Vector3d& p = points[i];
    const Eigen::Vector3d lo = spec.origin_m, hi = spec.MaxCorner();
    char point[120], bounds[160];
    std::snprintf(point, sizeof(point), "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
    std::snprintf(bounds, sizeof(bounds), "[%.2f, %.2f] x [%.2f, %.2f] x [%.2f, %.2f]", lo.x(),
                  hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
    return OutsidePoint{i, point, bounds, std::string(point) + " lies outside " + bounds};
  }
  return std::nullopt;
}

}  // namespace eva

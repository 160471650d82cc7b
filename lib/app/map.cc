#include "eva/app/map.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <mutex>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"

namespace eva {

struct Map::Contents {
  // The true map as given (one of the two), and the other form, made once.
  std::optional<OccupancyGrid> true_grid;
  std::shared_ptr<const SparseOccupancy> true_sparse;
  bool sparse = false;
  double memory_budget_bytes = 0.0;  // For a sparse map's dense forms.
  double inflation_radius_m = 0.0;
  MapLoadSummary summary;
  std::optional<Scenario> scenario;
  std::once_flag grid_once, sparse_once, field_once;
  // The field, made once, on first use.
  std::optional<OccupancyGrid> inflated;
  std::optional<Esdf> field;
  EsdfSummary field_summary;
  double inflate_ms = 0.0;
  std::atomic<bool> made{false};
};

namespace {

void CheckInflation(double inflation_radius_m) {
  if (!std::isfinite(inflation_radius_m) || inflation_radius_m < 0.0) {
    throw Error("inflation radius must be zero or a positive number of metres");
  }
}

}  // namespace

Map::Map(std::shared_ptr<Contents> contents) : contents_(std::move(contents)) {}

Map::Map(OccupancyGrid true_grid, double inflation_radius_m, MapLoadSummary summary,
         std::optional<Scenario> scenario)
    : contents_(std::make_shared<Contents>()) {
  CheckInflation(inflation_radius_m);
  contents_->true_grid = std::move(true_grid);
  contents_->inflation_radius_m = inflation_radius_m;
  contents_->summary = std::move(summary);
  contents_->scenario = std::move(scenario);
}

Map::Map(SparseOccupancy true_map, double inflation_radius_m, double memory_budget_bytes,
         MapLoadSummary summary, std::optional<Scenario> scenario)
    : contents_(std::make_shared<Contents>()) {
  CheckInflation(inflation_radius_m);
  contents_->true_sparse = std::make_shared<const SparseOccupancy>(std::move(true_map));
  contents_->sparse = true;
  contents_->memory_budget_bytes = memory_budget_bytes;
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
  if (loaded.sparse) {
    return Map(std::move(*loaded.sparse), options.inflation_radius_m, options.memory_budget_bytes,
               std::move(loaded.summary), std::move(loaded.scenario));
  }
  return Map(std::move(loaded.grid), options.inflation_radius_m, std::move(loaded.summary),
             std::move(loaded.scenario));
}

bool Map::is_sparse() const { return contents_->sparse; }

double Map::memory_budget_bytes() const {
  return contents_->sparse ? contents_->memory_budget_bytes
                           : std::numeric_limits<double>::infinity();
}

const GridSpec& Map::spec() const {
  return contents_->sparse ? contents_->true_sparse->spec() : contents_->true_grid->spec();
}

std::shared_ptr<const SparseOccupancy> Map::true_sparse() const {
  Contents& c = *contents_;
  std::call_once(c.sparse_once, [&c] {
    if (!c.sparse) {
      c.true_sparse =
          std::make_shared<const SparseOccupancy>(SparseOccupancy::FromGrid(*c.true_grid));
    }
  });
  return c.true_sparse;
}

const Map::Contents& Map::WithGrid() const {
  Contents& c = *contents_;
  std::call_once(c.grid_once, [&c] {
    if (!c.sparse) return;
    const GridSpec& spec = c.true_sparse->spec();
    spec.CheckMemoryBudget(c.memory_budget_bytes,
                           c.summary.path + " (held sparse, asked for its dense grid)");
    c.true_sparse->CopyInto(&c.true_grid.emplace(spec));
  });
  return c;
}

const OccupancyGrid& Map::true_grid() const { return *WithGrid().true_grid; }
double Map::inflation_radius_m() const { return contents_->inflation_radius_m; }
const std::optional<Scenario>& Map::scenario() const { return contents_->scenario; }

const Map::Contents& Map::Made() const {
  Contents& c = *contents_;
  const OccupancyGrid& grid = true_grid();
  std::call_once(c.field_once, [&c, &grid] {
    const auto start = std::chrono::steady_clock::now();
    OccupancyGrid inflated = grid;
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

#include "eva/map/map_generators.h"

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <sstream>

#include "eva/common/error.h"
#include "eva/map/grid_spec.h"
#include "eva/map/obstacle_geometry.h"

namespace eva {
namespace {

// A solid: its bounding box and an inside test (world frame, metres).
struct Solid {
  Eigen::Vector3d min_m, max_m;
  std::function<bool(const Eigen::Vector3d&)> contains;
};

Solid Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return {lo, hi, [lo, hi](const Eigen::Vector3d& p) {
            return (p.array() >= lo.array()).all() && (p.array() < hi.array()).all();
          }};
}

Solid Pillar(const Eigen::Vector2d& centre, double radius, double height) {
  return {Eigen::Vector3d(centre.x() - radius, centre.y() - radius, 0.0),
          Eigen::Vector3d(centre.x() + radius, centre.y() + radius, height),
          [centre, radius](const Eigen::Vector3d& p) {
            return (p.head<2>() - centre).squaredNorm() <= radius * radius;
          }};
}

// Uniform in [0, 1) from the 32-bit output of mt19937: the same on every
// standard library, unlike std::uniform_real_distribution.
double Uniform01(std::mt19937& rng) { return static_cast<double>(rng()) / 4294967296.0; }

std::string Num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::vector<Solid> Forest(const MapGeneratorOptions& o, const Eigen::Vector3d& start,
                          const Eigen::Vector3d& goal, std::map<std::string, std::string>* params) {
  const int count = static_cast<int>(std::lround(o.density_per_m2 * o.size_m.x() * o.size_m.y()));
  std::mt19937 rng(o.seed);
  std::vector<Eigen::Vector3d> placed;  // x, y, radius.
  const int64_t max_tries = 2000LL * std::max(count, 1);
  int64_t tries = 0;
  while (static_cast<int>(placed.size()) < count) {
    if (++tries > max_tries) {
      std::ostringstream msg;
      msg << "forest: could place only " << placed.size() << " of " << count
          << " pillars with min_gap " << o.min_gap_m << " m; lower --density or the radii";
      throw Error(msg.str());
    }
    const double r = o.min_radius_m + (o.max_radius_m - o.min_radius_m) * Uniform01(rng);
    const Eigen::Vector2d c(-0.5 * o.size_m.x() + r + (o.size_m.x() - 2 * r) * Uniform01(rng),
                            -0.5 * o.size_m.y() + r + (o.size_m.y() - 2 * r) * Uniform01(rng));
    if ((c - start.head<2>()).norm() < o.clear_radius_m + r) continue;
    if ((c - goal.head<2>()).norm() < o.clear_radius_m + r) continue;
    bool clear = true;
    for (const auto& q : placed) {
      if ((c - q.head<2>()).norm() < r + q.z() + o.min_gap_m) {
        clear = false;
        break;
      }
    }
    if (clear) placed.emplace_back(c.x(), c.y(), r);
  }
  std::vector<Solid> solids;
  for (const auto& q : placed) solids.push_back(Pillar(q.head<2>(), q.z(), o.size_m.z()));
  (*params)["density"] = Num(o.density_per_m2);
  (*params)["pillars"] = std::to_string(count);
  (*params)["min_radius"] = Num(o.min_radius_m);
  (*params)["max_radius"] = Num(o.max_radius_m);
  (*params)["min_gap"] = Num(o.min_gap_m);
  (*params)["clear_radius"] = Num(o.clear_radius_m);
  return solids;
}

std::vector<Solid> Gate(const MapGeneratorOptions& o, std::map<std::string, std::string>* params) {
  const double hx = 0.5 * o.wall_thickness_m, w = 0.5 * o.size_m.y(), h = o.size_m.z();
  const double g0 = o.gate_offset_m - 0.5 * o.gate_width_m,
               g1 = o.gate_offset_m + 0.5 * o.gate_width_m;
  std::vector<Solid> solids = {
      Box({-hx, -w, 0.0}, {hx, g0, h}),              // Left of the opening.
      Box({-hx, g1, 0.0}, {hx, w, h}),               // Right of the opening.
      Box({-hx, g0, o.gate_height_m}, {hx, g1, h}),  // Above it.
  };
  (*params)["gate_width"] = Num(o.gate_width_m);
  (*params)["gate_height"] = Num(o.gate_height_m);
  (*params)["gate_offset"] = Num(o.gate_offset_m);
  (*params)["wall_thickness"] = Num(o.wall_thickness_m);
  return solids;
}

std::vector<Solid> Ring(const MapGeneratorOptions& o, const Eigen::Vector3d& start,
                        std::map<std::string, std::string>* params) {
  const double big = o.ring_radius_m, tube = o.ring_tube_radius_m;
  const Eigen::Vector2d centre(start.y(), start.z());  // In the plane x = 0.
  Solid ring{Eigen::Vector3d(-tube, centre.x() - big - tube, centre.y() - big - tube),
             Eigen::Vector3d(tube, centre.x() + big + tube, centre.y() + big + tube),
             [centre, big, tube](const Eigen::Vector3d& p) {
               const double radial = (Eigen::Vector2d(p.y(), p.z()) - centre).norm() - big;
               return radial * radial + p.x() * p.x() <= tube * tube;
             }};
  (*params)["ring_radius"] = Num(big);
  (*params)["ring_tube_radius"] = Num(tube);
  return {ring};
}

std::vector<Solid> Gap(const MapGeneratorOptions& o, std::map<std::string, std::string>* params) {
  const double hx = 0.5 * o.wall_thickness_m, w = 0.5 * o.size_m.y(), h = o.size_m.z();
  const double g0 = o.gap_offset_m - 0.5 * o.gap_width_m, g1 = o.gap_offset_m + 0.5 * o.gap_width_m;
  const double bx0 = hx + o.block_distance_m;
  std::vector<Solid> solids = {
      Box({-hx, -w, 0.0}, {hx, g0, h}),
      Box({-hx, g1, 0.0}, {hx, w, h}),
      Box({bx0, o.gap_offset_m - 0.5 * o.block_size_m.y(), 0.0},
          {bx0 + o.block_size_m.x(), o.gap_offset_m + 0.5 * o.block_size_m.y(), h}),
  };
  (*params)["gap_width"] = Num(o.gap_width_m);
  (*params)["gap_offset"] = Num(o.gap_offset_m);
  (*params)["block_distance"] = Num(o.block_distance_m);
  (*params)["wall_thickness"] = Num(o.wall_thickness_m);
  return solids;
}

// The world box's walls, floor and ceiling, wall_thickness_m thick, inside it.
std::vector<Solid> Room(const MapGeneratorOptions& o, const Eigen::Vector3d& lo,
                        const Eigen::Vector3d& hi, std::map<std::string, std::string>* params) {
  const double t = o.wall_thickness_m;
  std::vector<Solid> solids = {
      Box(lo, {hi.x(), hi.y(), lo.z() + t}),  // Floor.
      Box({lo.x(), lo.y(), hi.z() - t}, hi),  // Ceiling.
      Box(lo, {lo.x() + t, hi.y(), hi.z()}),  // Walls: -x,
      Box({hi.x() - t, lo.y(), lo.z()}, hi),  // +x,
      Box(lo, {hi.x(), lo.y() + t, hi.z()}),  // -y,
      Box({lo.x(), hi.y() - t, lo.z()}, hi),  // +y.
  };
  (*params)["wall_thickness"] = Num(t);
  return solids;
}

// The band world (map_generators.h): pillars placed in band coordinates (u
// along the route, v across), each kept min_gap_m from the others found
// through a hash of cells one pillar spacing wide, then rasterized pillar by
// pillar onto the lattice of the band's aligned bounds: no grid of the
// band's box (a 3 km diagonal one has billions of voxels).
GeneratedMap Band(const MapGeneratorOptions& o) {
  const double height = o.size_m.z(), res = o.resolution_m;
  const double z_fly = std::min(1.0, 0.5 * height);
  const Eigen::Vector3d start = o.start_m.allFinite() ? o.start_m : Eigen::Vector3d(0, 0, z_fly);
  const double heading = o.route_heading_deg * M_PI / 180.0;
  Eigen::Vector3d along(std::cos(heading), std::sin(heading), 0.0);
  double length = o.route_length_m;
  if (o.goal_m.allFinite()) {
    const Eigen::Vector3d d = o.goal_m - start;
    length = d.head<2>().norm();
    if (!(length > 0.0)) throw Error("band: the goal must lie away from the start");
    along = Eigen::Vector3d(d.x(), d.y(), 0.0) / length;
  }
  const Eigen::Vector3d goal = o.goal_m.allFinite() ? o.goal_m : start + length * along;
  const Eigen::Vector2d u_dir = along.head<2>(), v_dir(-u_dir.y(), u_dir.x());
  const double w = 0.5 * o.band_width_m;
  const int count = static_cast<int>(std::lround(o.density_per_m2 * length * o.band_width_m));
  const double cell = 2.0 * o.max_radius_m + o.min_gap_m + 1e-9;
  const auto key = [cell](const Eigen::Vector2d& p) {
    return std::make_pair(static_cast<int64_t>(std::floor(p.x() / cell)),
                          static_cast<int64_t>(std::floor(p.y() / cell)));
  };
  std::map<std::pair<int64_t, int64_t>, std::vector<Eigen::Vector3d>> cells;
  std::vector<Eigen::Vector3d> placed;  // x, y, radius.
  std::mt19937 rng(o.seed);
  const int64_t max_tries = 2000LL * std::max(count, 1);
  for (int64_t tries = 0; static_cast<int>(placed.size()) < count;) {
    if (++tries > max_tries) {
      std::ostringstream msg;
      msg << "band: could place only " << placed.size() << " of " << count
          << " pillars with min_gap " << o.min_gap_m << " m; lower --density or the radii";
      throw Error(msg.str());
    }
    const double r = o.min_radius_m + (o.max_radius_m - o.min_radius_m) * Uniform01(rng);
    const double u = length * Uniform01(rng);
    const double v = -w + r + (2.0 * (w - r)) * Uniform01(rng);
    if (std::abs(v) < 0.5 * o.lane_width_m + r) continue;
    const Eigen::Vector2d c = start.head<2>() + u * u_dir + v * v_dir;
    if ((c - start.head<2>()).norm() < o.clear_radius_m + r) continue;
    if ((c - goal.head<2>()).norm() < o.clear_radius_m + r) continue;
    const auto [cx, cy] = key(c);
    bool clear = true;
    for (int64_t dx = -1; dx <= 1 && clear; ++dx) {
      for (int64_t dy = -1; dy <= 1 && clear; ++dy) {
        const auto it = cells.find({cx + dx, cy + dy});
        if (it == cells.end()) continue;
        for (const Eigen::Vector3d& q : it->second) {
          if ((c - q.head<2>()).norm() < r + q.z() + o.min_gap_m) clear = false;
        }
      }
    }
    if (!clear) continue;
    placed.emplace_back(c.x(), c.y(), r);
    cells[{cx, cy}].push_back(placed.back());
  }
  // The band's box, aligned to the resolution.
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& end : {start, goal}) {
    for (double side : {-w, w}) {
      const Eigen::Vector2d p = end.head<2>() + side * v_dir;
      box.extend(Eigen::Vector3d(p.x(), p.y(), 0.0));
      box.extend(Eigen::Vector3d(p.x(), p.y(), height));
    }
  }
  const Eigen::Vector3d lo = (box.min() / res).array().floor().matrix() * res;
  const Eigen::Vector3d hi = (box.max() / res).array().ceil().matrix() * res;
  GeneratedMap out;
  for (const Eigen::Vector3d& q : placed) {
    const Eigen::Vector2d c = q.head<2>();
    const double r = q.z();
    const auto first = [&](double at, int axis) {
      return static_cast<int64_t>(std::floor((at - lo[axis]) / res));
    };
    const int64_t k_end = static_cast<int64_t>(std::llround((hi.z() - lo.z()) / res));
    for (int64_t i = first(c.x() - r, 0); i <= first(c.x() + r, 0); ++i) {
      for (int64_t j = first(c.y() - r, 1); j <= first(c.y() + r, 1); ++j) {
        const Eigen::Vector2d centre(lo.x() + (i + 0.5) * res, lo.y() + (j + 0.5) * res);
        if ((centre - c).squaredNorm() > r * r) continue;
        for (int64_t k = 0; k < k_end; ++k) {
          const double z = lo.z() + (k + 0.5) * res;
          if (z < height) out.points.emplace_back(centre.x(), centre.y(), z);
        }
      }
    }
  }
  out.obstacles = static_cast<int>(placed.size());
  Scenario& s = out.scenario;
  s.generator["kind"] = "band";
  s.generator["seed"] = std::to_string(o.seed);
  s.generator["density"] = Num(o.density_per_m2);
  s.generator["pillars"] = std::to_string(count);
  s.generator["route_length"] = Num(length);
  s.generator["route_heading"] = Num(std::atan2(u_dir.y(), u_dir.x()) * 180.0 / M_PI);
  s.generator["band_width"] = Num(o.band_width_m);
  s.generator["lane_width"] = Num(o.lane_width_m);
  s.generator["min_radius"] = Num(o.min_radius_m);
  s.generator["max_radius"] = Num(o.max_radius_m);
  s.generator["min_gap"] = Num(o.min_gap_m);
  s.bounds = Eigen::AlignedBox3d(lo, hi);
  s.resolution_m = res;
  s.start_m = start;
  s.goal_m = goal;
  std::ostringstream name;
  name << "band-" << Num(length) << "m-d" << o.density_per_m2 << "-s" << o.seed;
  s.name = name.str();
  if (!s.bounds->contains(start) || !s.bounds->contains(goal)) {
    throw Error("band: start and goal must lie inside the band");
  }
  return out;
}

}  // namespace

MapKind ParseMapKind(const std::string& name) {
  if (name == "forest") return MapKind::kForest;
  if (name == "gate") return MapKind::kGate;
  if (name == "ring") return MapKind::kRing;
  if (name == "gap") return MapKind::kGap;
  if (name == "room") return MapKind::kRoom;
  if (name == "band") return MapKind::kBand;
  throw Error("unknown map kind '" + name + "' (expected forest, gate, ring, gap, room or band)");
}

std::string MapKindName(MapKind kind) {
  switch (kind) {
    case MapKind::kForest:
      return "forest";
    case MapKind::kGate:
      return "gate";
    case MapKind::kRing:
      return "ring";
    case MapKind::kGap:
      return "gap";
    case MapKind::kRoom:
      return "room";
    case MapKind::kBand:
      return "band";
  }
  return "";
}

bool MapGeneratorOptions::IsValid(MapKind kind, std::string* error) const {
  std::ostringstream msg;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const bool pillars = kind == MapKind::kForest || kind == MapKind::kBand;
  const double footprint_width =
      kind == MapKind::kBand ? band_width_m : std::min(size_m.x(), size_m.y());
  if (!positive(size_m.x()) || !positive(size_m.y()) || !positive(size_m.z())) {
    msg << "size must be three positive numbers of metres";
  } else if (!positive(resolution_m)) {
    msg << "resolution must be a positive number of metres, got " << resolution_m;
  } else if (pillars &&
             (!std::isfinite(density_per_m2) || density_per_m2 < 0.0 || density_per_m2 > 10.0)) {
    msg << "density must be between 0 and 10 obstacles per m^2, got " << density_per_m2;
  } else if (pillars && (!positive(min_radius_m) || !(max_radius_m >= min_radius_m) ||
                         !std::isfinite(max_radius_m) || 2 * max_radius_m >= footprint_width)) {
    msg << "pillar radii must satisfy 0 < min <= max < half the footprint's width";
  } else if (pillars && (!std::isfinite(min_gap_m) || min_gap_m < 0.0 ||
                         !std::isfinite(clear_radius_m) || clear_radius_m < 0.0)) {
    msg << "min gap and clear radius must be zero or positive";
  } else if (kind == MapKind::kBand &&
             (!positive(route_length_m) || route_length_m > 1e5 || !positive(band_width_m) ||
              !std::isfinite(route_heading_deg) || !std::isfinite(lane_width_m) ||
              lane_width_m < 0.0 || lane_width_m >= band_width_m)) {
    msg << "band: the route length (at most 100 km) and band width must be positive, the "
           "heading finite, and the lane narrower than the band";
  } else if ((kind == MapKind::kGate && (!positive(gate_width_m) || !positive(gate_height_m))) ||
             (kind == MapKind::kGap && !positive(gap_width_m)) ||
             ((kind == MapKind::kGate || kind == MapKind::kGap || kind == MapKind::kRoom) &&
              !positive(wall_thickness_m))) {
    msg << "gate/gap width, height and wall thickness must be positive";
  } else if (kind == MapKind::kRing &&
             (!positive(ring_tube_radius_m) || !(ring_radius_m > ring_tube_radius_m))) {
    msg << "ring radius must exceed its tube radius, both positive";
  } else if (kind == MapKind::kGap &&
             (!positive(block_size_m.x()) || !positive(block_size_m.y()) ||
              !std::isfinite(block_distance_m) || block_distance_m < 0.0)) {
    msg << "gap block size must be positive and its distance zero or positive";
  } else {
    return true;
  }
  if (error != nullptr) *error = msg.str();
  return false;
}

GeneratedMap GenerateMap(MapKind kind, const MapGeneratorOptions& o,
                         const std::string& map_file_name) {
  std::string error;
  if (!o.IsValid(kind, &error)) throw Error(MapKindName(kind) + ": " + error);
  if (kind == MapKind::kBand) {
    GeneratedMap band = Band(o);
    if (band.points.empty()) throw Error("band: the generated map holds no obstacle");
    band.scenario.map = map_file_name;
    return band;
  }
  const Eigen::Vector3d lo(-0.5 * o.size_m.x(), -0.5 * o.size_m.y(), 0.0);
  const Eigen::Vector3d hi(0.5 * o.size_m.x(), 0.5 * o.size_m.y(), o.size_m.z());
  const double z_fly = std::min(1.0, 0.5 * o.size_m.z());
  const Eigen::Vector3d start =
      o.start_m.allFinite() ? o.start_m : Eigen::Vector3d(lo.x() + 1.0, 0.0, z_fly);
  const Eigen::Vector3d goal =
      o.goal_m.allFinite() ? o.goal_m : Eigen::Vector3d(hi.x() - 1.0, 0.0, z_fly);
  const Eigen::AlignedBox3d world(lo, hi);
  if (!world.contains(start) || !world.contains(goal)) {
    throw Error(MapKindName(kind) + ": start and goal must lie inside the map");
  }

  GeneratedMap out;
  Scenario& s = out.scenario;
  s.generator["kind"] = MapKindName(kind);
  s.generator["seed"] = std::to_string(o.seed);
  std::vector<Solid> solids;
  switch (kind) {
    case MapKind::kForest:
      solids = Forest(o, start, goal, &s.generator);
      break;
    case MapKind::kGate:
      solids = Gate(o, &s.generator);
      break;
    case MapKind::kRing:
      solids = Ring(o, start, &s.generator);
      break;
    case MapKind::kGap:
      solids = Gap(o, &s.generator);
      break;
    case MapKind::kRoom:
      solids = Room(o, lo, hi, &s.generator);
      break;
    case MapKind::kBand:
      break;  // Generated above.
  }
  out.obstacles = static_cast<int>(solids.size());

  const GridSpec spec = GridSpec::FromBounds(lo, hi, o.resolution_m);
  std::vector<uint8_t> inside(spec.NumVoxels(), 0);
  for (const Solid& solid : solids) {
    const Eigen::Vector3i vlo = spec.VoxelOf(solid.min_m).cwiseMax(0);
    const Eigen::Vector3i vhi =
        spec.VoxelOf(solid.max_m).cwiseMin(spec.dims - Eigen::Vector3i::Ones());
    for (int k = vlo.z(); k <= vhi.z(); ++k)
      for (int j = vlo.y(); j <= vhi.y(); ++j)
        for (int i = vlo.x(); i <= vhi.x(); ++i) {
          const Eigen::Vector3i v(i, j, k);
          if (solid.contains(spec.Centre(v))) inside[spec.Index(v)] = 1;
        }
  }
  for (int64_t idx = 0; idx < spec.NumVoxels(); ++idx) {
    if (inside[idx]) out.points.push_back(spec.Centre(spec.VoxelOfIndex(idx)));
  }
  if (out.points.empty()) throw Error(MapKindName(kind) + ": the generated map holds no obstacle");

  std::ostringstream name;
  name << MapKindName(kind);
  if (kind == MapKind::kForest) name << "-d" << o.density_per_m2;
  name << "-s" << o.seed;
  s.name = name.str();
  s.map = map_file_name;
  s.bounds = world;
  s.resolution_m = o.resolution_m;
  s.start_m = start;
  s.goal_m = goal;
  return out;
}

}  // namespace eva

namespace eva {

OccupancyGrid GeneratedMapGrid(const GeneratedMap& map, double inflation_radius_m) {
  const Scenario& s = map.scenario;
  OccupancyGrid grid(GridSpec::FromBounds(s.bounds->min(), s.bounds->max(), *s.resolution_m));
  ObstacleGeometry obstacles;
  obstacles.points = map.points;
  Rasterize(obstacles, &grid);
  grid.Inflate(inflation_radius_m);
  return grid;
}

}  // namespace eva

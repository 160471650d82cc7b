#include "eva/sim/sensing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "band_world.h"
#include "eva/common/error.h"
#include "eva/map/map_generators.h"
#include "eva/sim/flight.h"
#include "test_util.h"
#include "window_interior.h"

namespace eva {
namespace {

OccupancyGrid Forest() {
  MapGeneratorOptions o;
  o.size_m = {12.0, 5.0, 3.0};
  o.density_per_m2 = 0.3;
  o.seed = 4;
  return GeneratedMapGrid(GenerateMap(MapKind::kForest, o, "forest.pcd"), 0.0);
}

// Range sensing over a short range, as the tests below use it.
SensingOptions ShortRange() {
  SensingOptions o;
  o.mode = SensingMode::kRange;
  o.range_m = 3.0;
  o.max_height_difference_m = 0.8;
  return o;
}

// The view of range sensing, written out independently of Sensor: within
// range and height difference in the front half-space, or within `near_m`.
bool InViewBruteForce(const Eigen::Vector3d& d, double heading, const SensingOptions& o,
                      double near_m) {
  return (d.norm() <= o.range_m && std::abs(d.z()) <= o.max_height_difference_m &&
          d.x() * std::cos(heading) + d.y() * std::sin(heading) >= 0.0) ||
         d.norm() <= near_m;
}

TEST(Sensing, FullModeKnowsTheInflatedMap) {
  const OccupancyGrid truth = Forest();
  SensingOptions o;
  o.mode = SensingMode::kFull;
  Sensor sensor(truth, o);
  OccupancyGrid inflated = truth;
  inflated.Inflate(o.inflation_radius_m);
  EXPECT_EQ(sensor.known_map().cells(), inflated.cells());
  EXPECT_EQ(sensor.known_esdf().values(), Esdf::Compute(inflated).values());
  EXPECT_FALSE(sensor.Sense({0, 0, 1}, 0.0).map_changed);
}

// Range mode reveals exactly the obstacle voxels within range, in the front
// half-space and within the height difference (brute force over the true
// map), inflates them like OccupancyGrid::Inflate, and keeps them.
TEST(Sensing, RangeModeRevealsWhatIsInViewAndAccumulates) {
  const OccupancyGrid truth = Forest();
  const GridSpec& spec = truth.spec();
  const SensingOptions o = ShortRange();
  Sensor sensor(truth, o);
  EXPECT_EQ(sensor.known_map().CountOccupied(), 0);
  OccupancyGrid expected(spec);
  const std::vector<std::pair<Eigen::Vector3d, double>> poses = {
      {{-5.0, 0.0, 1.0}, 0.0}, {{-2.0, 0.5, 1.2}, 0.4}, {{1.0, -0.5, 1.0}, M_PI}};
  for (const auto& [position, heading] : poses) {
    const SensingUpdate update = sensor.Sense(position, heading);
    int64_t revealed = 0;
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
      if (!truth.IsOccupied(i) || expected.IsOccupied(i)) continue;
      if (InViewBruteForce(spec.Centre(spec.VoxelOfIndex(i)) - position, heading, o, 0.0)) {
        expected.SetOccupied(i);
        ++revealed;
      }
    }
    EXPECT_EQ(update.revealed_voxels, revealed);
    OccupancyGrid inflated = expected;
    inflated.Inflate(o.inflation_radius_m);
    EXPECT_EQ(sensor.known_map().cells(), inflated.cells());
    // The field: exact for free voxels nearer than the update radius.
    const Esdf reference = Esdf::Compute(inflated);
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
      if (inflated.IsOccupied(i)) {
        ASSERT_LT(sensor.known_esdf().At(i), 0.0f);
      } else if (reference.At(i) < o.esdf_update_radius_m) {
        ASSERT_NEAR(sensor.known_esdf().At(i), reference.At(i), 1e-5);
      } else {
        ASSERT_GE(sensor.known_esdf().At(i), o.esdf_update_radius_m - 1e-5);
      }
    }
  }
  EXPECT_GT(expected.CountOccupied(), 100);
  EXPECT_LT(expected.CountOccupied(), truth.CountOccupied());
}

// With unknown_is_occupied, the local map is the known obstacles plus every
// voxel never seen: seen means in view (as above) or within the near range
// all around, from any of the poses so far (brute force). The near ball
// reveals obstacles too. The local field is exact within the update radius
// (both signs: seen space removes "obstacles"); the known map and field are
// those of the same obstacles as always.
TEST(Sensing, UnknownAsOccupiedKeepsUnseenSpaceOccupiedForTheLocalPlanner) {
  const OccupancyGrid truth = Forest();
  const GridSpec& spec = truth.spec();
  SensingOptions o = ShortRange();
  o.unknown_is_occupied = true;
  o.near_range_m = 1.0;
  Sensor sensor(truth, o);
  EXPECT_EQ(sensor.local_map().CountOccupied(), spec.NumVoxels());
  EXPECT_EQ(sensor.unseen_voxels(), spec.NumVoxels());
  std::vector<uint8_t> seen(spec.NumVoxels(), 0);
  OccupancyGrid revealed(spec);
  const std::vector<std::pair<Eigen::Vector3d, double>> poses = {
      {{-5.0, 0.0, 1.0}, 0.0}, {{-2.0, 0.5, 1.2}, 0.4}, {{1.0, -0.5, 1.0}, M_PI}};
  for (const auto& [position, heading] : poses) {
    sensor.Sense(position, heading);
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
      if (!InViewBruteForce(spec.Centre(spec.VoxelOfIndex(i)) - position, heading, o,
                            o.near_range_m)) {
        continue;
      }
      seen[i] = 1;
      if (truth.IsOccupied(i)) revealed.SetOccupied(i);
    }
    OccupancyGrid known = revealed;
    known.Inflate(o.inflation_radius_m);
    EXPECT_EQ(sensor.known_map().cells(), known.cells());
    OccupancyGrid local = known;
    int64_t unseen = 0;
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
      if (!seen[i]) local.SetOccupied(i);
      unseen += !seen[i];
    }
    EXPECT_EQ(sensor.unseen_voxels(), unseen);
    ASSERT_EQ(sensor.local_map().cells(), local.cells());
    const Esdf reference = Esdf::Compute(local);
    const double r = o.esdf_update_radius_m;
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
      const float value = sensor.local_esdf().At(i);
      if (std::abs(reference.At(i)) < r) {
        ASSERT_NEAR(value, reference.At(i), 1e-5) << i;
      } else if (reference.At(i) > 0.0f) {
        ASSERT_GE(value, r - 1e-5) << i;
      } else {
        ASSERT_LE(value, -r + 1e-5) << i;
      }
    }
  }
  // Some space seen, most of the grid not.
  EXPECT_GT(sensor.unseen_voxels(), spec.NumVoxels() / 4);
  EXPECT_LT(sensor.unseen_voxels(), spec.NumVoxels() * 3 / 4);
}

// Incremental sensing stays exact over a whole flight: the poses of a range
// sensing flight across a forest, sensed again one by one, and after every
// step the known field against a full recomputation of the known map (free
// voxels nearer than the update radius bit for bit, farther ones at least
// the radius, occupied ones negative and, where newly revealed, bit for bit
// when shallower than the radius), and the same for the local field of
// unknown_is_occupied (both signs).
TEST(Sensing, FieldAfterEverySensingStepOfAFlightEqualsAFullRecomputation) {
  MapGeneratorOptions g;
  g.size_m = {16.0, 5.0, 3.0};
  g.density_per_m2 = 0.35;
  g.seed = 2;
  const GeneratedMap map = GenerateMap(MapKind::kForest, g, "forest.pcd");
  const OccupancyGrid truth = GeneratedMapGrid(map, 0.0);
  const GridSpec& spec = truth.spec();
  FlightOptions flight;
  flight.sensing.mode = SensingMode::kRange;
  const FlightLog log = Fly(truth, map.scenario.start_m, map.scenario.goal_m, flight);
  ASSERT_GT(log.summary.flight_time_s, 3.0);
  SensingOptions o = flight.sensing;
  o.unknown_is_occupied = true;
  Sensor sensor(truth, o);
  const double r = o.esdf_update_radius_m;
  int steps = 0, changed_steps = 0;
  int64_t newly_occupied_checked = 0;
  double next_t = 0.0;
  for (const TrajectorySample& sample : log.flown.samples) {
    if (sample.t_s + 1e-9 < next_t) continue;
    next_t += o.period_s;
    const std::vector<float> before = sensor.known_esdf().values();
    const SensingUpdate update = sensor.Sense(sample.position_m, YawOf(sample.orientation));
    ++steps;
    changed_steps += update.map_changed;
    const Esdf known = Esdf::Compute(sensor.known_map());
    const Esdf local = Esdf::Compute(sensor.local_map());
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
      const float value = sensor.known_esdf().At(i), truth_value = known.At(i);
      if (truth_value > 0.0f) {
        if (truth_value < r) {
          ASSERT_EQ(value, truth_value) << "step " << steps << " free voxel " << i;
        } else {
          ASSERT_GE(value, r) << "step " << steps << " free voxel " << i;
        }
      } else {
        ASSERT_LT(value, 0.0f) << "step " << steps << " occupied voxel " << i;
        if (before[i] > 0.0f && -truth_value < r) {
          ASSERT_EQ(value, truth_value) << "step " << steps << " new voxel " << i;
          ++newly_occupied_checked;
        }
      }
      const float local_value = sensor.local_esdf().At(i), local_truth = local.At(i);
      if (std::abs(local_truth) < r) {
        ASSERT_EQ(local_value, local_truth) << "step " << steps << " local voxel " << i;
      } else {
        ASSERT_GE(std::abs(local_value), r) << "step " << steps << " local voxel " << i;
        ASSERT_EQ(local_value > 0.0f, local_truth > 0.0f) << "step " << steps << " voxel " << i;
      }
    }
  }
  // A flight's worth of steps, most of them revealing something.
  EXPECT_GT(steps, 40);
  EXPECT_GT(changed_steps, steps / 2);
  EXPECT_GT(newly_occupied_checked, 1000);
}

// A window moving along a long world holds, after every sensing step and
// every move, the known map of the same sensor over the whole world, voxel
// for voxel, and its field wherever that is below the update radius and the
// nearest obstacle lies in the window; with unknown_is_occupied, the local
// map and field too. In both modes, the window moved in x and y.
TEST(Sensing, AMovingWindowHoldsWhatTheWholeMapsSensorKnows) {
  const MapGeneratorOptions g = test::Band(30.0, 20.0, 8.0, 0.25, 3);
  const GeneratedMap map = GenerateMap(MapKind::kBand, g, "band.pcd");
  const OccupancyGrid truth = GeneratedMapGrid(map, 0.0);
  const auto world = std::make_shared<const SparseOccupancy>(SparseOccupancy::FromGrid(truth));
  const GridSpec& spec = truth.spec();
  for (const SensingMode mode : {SensingMode::kRange, SensingMode::kFull}) {
    SensingOptions o = ShortRange();
    o.mode = mode;
    o.esdf_update_radius_m = 0.8;
    o.unknown_is_occupied = mode == SensingMode::kRange;
    Sensor whole(truth, o);
    GridSpec window = spec;
    window.dims = {100, 80, spec.dims.z()};
    Eigen::Vector3i at = Eigen::Vector3i::Zero();
    Sensor moving(world, window, o);
    const int pad = 10;  // Voxels: the radius and one.
    int moves = 0;
    int64_t compared = 0;
    for (double u = 0.5; u < 29.0; u += 0.25) {
      const Eigen::Vector3d p =
          map.scenario.start_m + u * (map.scenario.goal_m - map.scenario.start_m).normalized();
      const double heading = g.route_heading_deg * M_PI / 180.0;
      // The window follows every 2 m, as a flight's does.
      const Eigen::Vector3i wanted =
          (spec.VoxelOf(p) - window.dims / 2).cwiseMax(0).cwiseMin(spec.dims - window.dims);
      if ((wanted - at).cwiseAbs().maxCoeff() >= 20) {
        moving.ShiftWindow(wanted - at);
        at = wanted;
        ++moves;
      }
      whole.Sense(p, heading);
      moving.Sense(p, heading);
      ASSERT_EQ(moving.known_map().spec().dims, window.dims);
      ASSERT_LT((moving.known_map().spec().origin_m - window.Shifted(at).origin_m).norm(), 1e-9);
      for (int k = 0; k < window.dims.z(); ++k)
        for (int j = 0; j < window.dims.y(); ++j)
          for (int i = 0; i < window.dims.x(); ++i) {
            const Eigen::Vector3i v(i, j, k), w = v + at;
            ASSERT_EQ(moving.known_map().IsOccupied(v), whole.known_map().IsOccupied(w))
                << "u " << u << " at " << v.transpose() << " window at " << at.transpose()
                << " moves " << moves;
            if (o.unknown_is_occupied) {
              ASSERT_EQ(moving.local_map().IsOccupied(v), whole.local_map().IsOccupied(w))
                  << "u " << u << " local at " << v.transpose();
            }
          }
      for (int k = 0; k < window.dims.z(); ++k)
        for (int j = 0; j < window.dims.y(); ++j)
          for (int i = 0; i < window.dims.x(); ++i) {
            const Eigen::Vector3i v(i, j, k), w = v + at;
            if (!test::InWindowInterior(v, at, window.dims, spec.dims, pad)) continue;
            const float expected = whole.known_esdf().At(w);
            if (std::abs(expected) < o.esdf_update_radius_m) {
              ASSERT_EQ(moving.known_esdf().At(v), expected)
                  << "u " << u << " at " << v.transpose();
              ++compared;
            }
            const float local = whole.local_esdf().At(w);
            if (o.unknown_is_occupied && std::abs(local) < o.esdf_update_radius_m) {
              ASSERT_EQ(moving.local_esdf().At(v), local)
                  << "u " << u << " local at " << v.transpose() << " moves " << moves;
            }
          }
    }
    EXPECT_GE(moves, 5) << SensingModeName(mode);
    EXPECT_GT(compared, 10000) << SensingModeName(mode);
    EXPECT_EQ(moving.unrevealed_voxels(), whole.unrevealed_voxels());
  }
}

TEST(Sensing, RejectsInvalidOptions) {
  SensingOptions o;
  o.range_m = -1.0;
  EXPECT_THROW(Sensor(Forest(), o), Error);
  EXPECT_EQ(ParseSensingMode("range"), SensingMode::kRange);
  EXPECT_THROW(ParseSensingMode("lidar"), Error);
}

}  // namespace
}  // namespace eva

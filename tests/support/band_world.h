// The options of a band world (map_generators.h) for the tests: a route of
// `length_m` along `heading_deg` in a band of `width_m`, pillars at
// `density` per m^2.
#pragma once

#include <cstdint>
#include <tuple>

#include "eva/map/map_generators.h"

namespace eva::test {

inline MapGeneratorOptions Band(double length_m, double heading_deg, double width_m, double density,
                                uint32_t seed, double lane_m = 0.0) {
  MapGeneratorOptions o;
  std::tie(o.route_length_m, o.route_heading_deg, o.band_width_m, o.density_per_m2,
           o.lane_width_m) = std::make_tuple(length_m, heading_deg, width_m, density, lane_m);
  o.seed = seed;
  return o;
}

}  // namespace eva::test

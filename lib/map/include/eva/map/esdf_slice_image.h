// RenderEsdfSlice: a picture of the signed distance field on the horizontal
// plane z = z_m.
//
// Each pixel shows the interpolated distance at its centre: free space in a
// perceptually uniform colour map (viridis) from 0 m to the scale's top
// (clipped above), obstacles (distance <= 0) in dark grey. x grows to the
// right, y upwards. A strip below the map holds the colour bar with its scale
// in metres and the slice height, and a legend entry for each overlay.
// Overlays are polylines (paths, trajectories) drawn in their colour,
// projected onto the plane (z ignored), with a square at their first point.
// Throws eva::Error when z_m lies outside the grid or an option is invalid.
#pragma once

#include <string>
#include <vector>

#include "eva/common/rgb_image.h"
#include "eva/map/esdf.h"
#include "eva/map/esdf_interpolator.h"

namespace eva {

struct SliceOverlay {
  std::vector<Eigen::Vector3d> polyline_m;
  Rgb colour;
  std::string label;
};

struct SliceImageOptions {
  double z_m = 1.0;             // Height of the slice.
  double max_distance_m = 0.0;  // Top of the colour scale; 0: the slice's maximum.
  int pixels_per_voxel = 0;     // 0: automatic (map about 1000 px wide, 1 to 8 per voxel).
  Interpolation interpolation = Interpolation::kTricubic;
  std::vector<SliceOverlay> overlays;
};

RgbImage RenderEsdfSlice(const Esdf& esdf, const SliceImageOptions& options);

// The colour of the map for a normalized value in [0, 1] (viridis).
Rgb ColourMap(double t);

}  // namespace eva

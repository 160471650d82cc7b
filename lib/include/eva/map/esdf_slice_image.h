// RenderEsdfSlice: a picture of the signed distance field on the horizontal
// plane z = z_m.
//
// Each pixel shows the interpolated distance at its centre: free space in a
// perceptually uniform colour map (viridis) from 0 m to the scale's top
// (clipped above), obstacles (distance <= 0) in dark grey. x grows to the
// right, y upwards. A strip below the map holds the colour bar with its scale
// in metres and the slice height. Throws eva::Error when z_m lies outside the
// grid or an option is invalid.
#pragma once

#include "eva/common/rgb_image.h"
#include "eva/map/esdf.h"
#include "eva/map/esdf_interpolator.h"

namespace eva {

struct SliceImageOptions {
  double z_m = 1.0;             // Height of the slice.
  double max_distance_m = 0.0;  // Top of the colour scale; 0: the slice's maximum.
  int pixels_per_voxel = 0;     // 0: automatic (map about 1000 px wide, 1 to 8 per voxel).
  Interpolation interpolation = Interpolation::kTricubic;
};

RgbImage RenderEsdfSlice(const Esdf& esdf, const SliceImageOptions& options);

// The colour of the map for a normalized value in [0, 1] (viridis).
Rgb ColourMap(double t);

}  // namespace eva

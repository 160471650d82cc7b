#include "eva/map/esdf_slice_image.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "eva/common/error.h"

namespace eva {
namespace {

const Rgb kObstacle{60, 60, 60};
const Rgb kInk{20, 20, 20};

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

Rgb ColourMap(double t) {
  // Viridis sampled at nine evenly spaced points, linearly interpolated.
  static const double kStops[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
                                      {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
                                      {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 8.0;
  const int i = std::min(static_cast<int>(t), 7);
  const double f = t - i;
  Rgb c;
  c.r = static_cast<uint8_t>(std::lround(kStops[i][0] + f * (kStops[i + 1][0] - kStops[i][0])));
  c.g = static_cast<uint8_t>(std::lround(kStops[i][1] + f * (kStops[i + 1][1] - kStops[i][1])));
  c.b = static_cast<uint8_t>(std::lround(kStops[i][2] + f * (kStops[i + 1][2] - kStops[i][2])));
  return c;
}

RgbImage RenderEsdfSlice(const Esdf& esdf, const SliceImageOptions& options) {
  const GridSpec& spec = esdf.spec();
  const double z_lo = spec.origin_m.z(), z_hi = spec.MaxCorner().z();
  if (!std::isfinite(options.z_m) || options.z_m < z_lo || options.z_m >= z_hi) {
    throw Error("slice height z = " + Fixed(options.z_m, 3) + " m lies outside the map's [" +
                Fixed(z_lo, 3) + ", " + Fixed(z_hi, 3) + ") m");
  }
  if (!std::isfinite(options.max_distance_m) || options.max_distance_m < 0.0) {
    throw Error("colour scale maximum must be zero (automatic) or positive");
  }
  if (options.pixels_per_voxel < 0 || options.pixels_per_voxel > 64) {
    throw Error("pixels per voxel must be between 1 and 64 (0: automatic)");
  }
  const int nx = spec.dims.x(), ny = spec.dims.y();
  const int scale = options.pixels_per_voxel > 0 ? options.pixels_per_voxel
                                                 : std::clamp(1000 / std::max(nx, 1), 1, 8);
  const int map_w = nx * scale, map_h = ny * scale;

  // Sample the field at pixel centres.
  const EsdfInterpolator interp(esdf, options.interpolation);
  std::vector<double> d(static_cast<size_t>(map_w) * map_h);
  double top = 0.0;
  for (int py = 0; py < map_h; ++py) {
    for (int px = 0; px < map_w; ++px) {
      const Eigen::Vector3d p(spec.origin_m.x() + (px + 0.5) / scale * spec.resolution_m,
                              spec.origin_m.y() + (map_h - py - 0.5) / scale * spec.resolution_m,
                              options.z_m);
      const double v = interp.Distance(p);
      d[static_cast<size_t>(py) * map_w + px] = v;
      top = std::max(top, v);
    }
  }
  if (options.max_distance_m > 0.0) top = options.max_distance_m;
  if (top <= 0.0) top = spec.resolution_m;

  const int margin = 10, bar_h = 14, strip_h = 64;
  const int width = std::max(map_w + 2 * margin, 520);
  RgbImage image(width, map_h + 2 * margin + strip_h);
  for (int py = 0; py < map_h; ++py)
    for (int px = 0; px < map_w; ++px) {
      const double v = d[static_cast<size_t>(py) * map_w + px];
      image.Set(margin + px, margin + py, v <= 0.0 ? kObstacle : ColourMap(v / top));
    }

  // Overlays: 2-pixel lines between consecutive points, a square at the start.
  const auto to_pixel = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector2d(
        margin + (p.x() - spec.origin_m.x()) / spec.resolution_m * scale,
        margin + map_h - (p.y() - spec.origin_m.y()) / spec.resolution_m * scale);
  };
  for (const SliceOverlay& overlay : options.overlays) {
    for (size_t i = 0; i + 1 < overlay.polyline_m.size(); ++i) {
      const Eigen::Vector2d a = to_pixel(overlay.polyline_m[i]),
                            b = to_pixel(overlay.polyline_m[i + 1]);
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).lpNorm<Eigen::Infinity>())));
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / steps);
        image.FillRect(static_cast<int>(std::floor(q.x())) - 1,
                       static_cast<int>(std::floor(q.y())) - 1, 2, 2, overlay.colour);
      }
    }
    if (!overlay.polyline_m.empty()) {
      const Eigen::Vector2d s0 = to_pixel(overlay.polyline_m.front());
      image.FillRect(static_cast<int>(s0.x()) - 3, static_cast<int>(s0.y()) - 3, 7, 7,
                     overlay.colour);
    }
  }

  // Legend: colour bar, ticks at 0, top/2, top; the slice height; obstacles.
  const int bar_x = margin, bar_y = map_h + 2 * margin, bar_w = std::min(width - 2 * margin, 400);
  for (int x = 0; x < bar_w; ++x) {
    image.FillRect(bar_x + x, bar_y, 1, bar_h, ColourMap(static_cast<double>(x) / (bar_w - 1)));
  }
  for (int t = 0; t <= 2; ++t) {
    const int x = bar_x + (bar_w - 1) * t / 2;
    image.FillRect(x, bar_y + bar_h, 1, 4, kInk);
    const std::string label = Fixed(top * t / 2.0, 2);
    const int w = RgbImage::TextWidth(label);
    image.DrawText(std::clamp(x - w / 2, 0, width - w), bar_y + bar_h + 6, label, kInk);
  }
  const int text_y = bar_y + bar_h + 20;
  int x = bar_x;
  x += image.DrawText(x, text_y, "distance [m] at z = " + Fixed(options.z_m, 2) + " m   ", kInk);
  image.FillRect(x, text_y, 7, 7, kObstacle);
  x += 10 + image.DrawText(x + 10, text_y, "obstacle   ", kInk);
  for (const SliceOverlay& overlay : options.overlays) {
    image.FillRect(x, text_y + 3, 14, 2, overlay.colour);
    x += 18 + image.DrawText(x + 18, text_y, overlay.label + "   ", kInk);
  }
  return image;
}

}  // namespace eva

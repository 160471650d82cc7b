#include "eva/map/esdf_slice_image.h"

#include <gtest/gtest.h>

#include <fstream>

#include "eva/common/error.h"
#include "test_util.h"

namespace eva {
namespace {

uint32_t BigEndian32(const std::string& bytes, size_t at) {
  return (uint32_t(uint8_t(bytes[at])) << 24) | (uint32_t(uint8_t(bytes[at + 1])) << 16) |
         (uint32_t(uint8_t(bytes[at + 2])) << 8) | uint32_t(uint8_t(bytes[at + 3]));
}

TEST(EsdfSliceImageTest, ColoursObstaclesAndDistancesAndWritesAValidPng) {
  // One pillar through the middle of a 4 x 2 x 1 m box.
  const GridSpec spec = GridSpec::FromBounds({0, 0, 0}, {4, 2, 1}, 0.1);
  OccupancyGrid grid(spec);
  for (int k = 0; k < spec.dims.z(); ++k) grid.SetOccupied({20, 10, k});
  const Esdf esdf = Esdf::Compute(grid);
  SliceImageOptions o;
  o.z_m = 0.5;
  o.pixels_per_voxel = 4;
  o.max_distance_m = 1.0;
  const RgbImage image = RenderEsdfSlice(esdf, o);
  EXPECT_EQ(image.width(), 520);  // The legend's minimum width; the map is 160 px.
  EXPECT_EQ(image.height(), 20 * 4 + 20 + 64);
  // Map pixel (px, py) sits at image (10 + px, 10 + py); y is flipped.
  const auto pixel_at = [&](double x, double y) {
    return image.At(10 + static_cast<int>(x / 0.1 * 4), 10 + static_cast<int>((2.0 - y) / 0.1 * 4));
  };
  const Rgb obstacle = pixel_at(2.05, 1.05);
  EXPECT_EQ(obstacle.r, 60);
  EXPECT_EQ(obstacle.g, 60);
  const Rgb far = pixel_at(0.1, 0.1);  // Beyond 1 m: the top of the scale.
  const Rgb top = ColourMap(1.0);
  EXPECT_EQ(far.r, top.r);
  EXPECT_EQ(far.b, top.b);
  const Rgb near = pixel_at(2.35, 1.05);  // About 0.25 m away.
  const Rgb expected = ColourMap(0.25);
  EXPECT_NEAR(near.g, expected.g, 12);

  // An overlay is drawn where its points are.
  SliceImageOptions with_path = o;
  with_path.overlays.push_back({{{0.5, 0.5, 0.5}, {3.5, 0.5, 0.5}}, {255, 0, 0}, "path"});
  const RgbImage drawn = RenderEsdfSlice(esdf, with_path);
  const int row = 10 + static_cast<int>((2.0 - 0.5) / 0.1 * 4);
  const Rgb on_path = drawn.At(10 + static_cast<int>(2.0 / 0.1 * 4), row - 1);
  EXPECT_EQ(on_path.r, 255);
  EXPECT_EQ(on_path.g, 0);
  const Rgb off_path = drawn.At(10 + static_cast<int>(2.0 / 0.1 * 4), row - 20);
  EXPECT_NE(off_path.r == 255 && off_path.g == 0, true);

  const std::string path = test::ScratchDir("slice_png") + "/s.png";
  image.WritePng(path, false);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(bytes, 16), static_cast<uint32_t>(image.width()));
  EXPECT_EQ(BigEndian32(bytes, 20), static_cast<uint32_t>(image.height()));
  EXPECT_THROW(image.WritePng(path, false), Error);  // Existing file kept.
}

TEST(EsdfSliceImageTest, RefusesASliceOutsideTheMap) {
  const GridSpec spec = GridSpec::FromBounds({0, 0, 0}, {1, 1, 1}, 0.1);
  OccupancyGrid grid(spec);
  grid.SetOccupied({5, 5, 5});
  const Esdf esdf = Esdf::Compute(grid);
  SliceImageOptions o;
  o.z_m = 1.5;
  EXPECT_THROW(RenderEsdfSlice(esdf, o), Error);
  o.z_m = std::nan("");
  EXPECT_THROW(RenderEsdfSlice(esdf, o), Error);
}

}  // namespace
}  // namespace eva

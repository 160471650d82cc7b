// eva map slice MAP --z Z --out slice.png: a picture of the ESDF at a height.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "eva/app/points_csv.h"
#include "eva/common/atomic_file.h"
#include "eva/map/esdf_slice_image.h"
#include "map_options.h"

namespace eva::cli {
namespace {

struct SliceArguments {
  MapArguments map;
  SliceImageOptions image;
  std::string interpolation = "tricubic";
  std::vector<std::string> paths;
  std::string out;
  bool force = false;
};

// Distinct colours for overlaid paths.
Rgb OverlayColour(size_t i) {
  static const Rgb kColours[] = {{230, 30, 30}, {0, 220, 255}, {255, 140, 0}, {255, 0, 255}};
  return kColours[i % 4];
}

void Run(const SliceArguments& args) {
  CheckOutputPath(args.out, args.force);  // Before the work, not after.
  SliceImageOptions options = args.image;
  options.interpolation = ParseInterpolation(args.interpolation);
  for (size_t i = 0; i < args.paths.size(); ++i) {
    options.overlays.push_back({ReadPointsCsv(args.paths[i]), OverlayColour(i),
                                std::filesystem::path(args.paths[i]).stem().string()});
  }
  const Map map = LoadMapPrinting(args.map);
  const RgbImage image = RenderEsdfSlice(map.field(), options);
  image.WritePng(args.out, args.force);
  std::cerr << "eva: wrote " << args.out << " (" << image.width() << " x " << image.height()
            << " px)\n";
}

}  // namespace

void AddMapSlice(CLI::App* parent) {
  auto* cmd = parent->add_subcommand("slice", "Draw the ESDF on a horizontal plane as a PNG");
  auto args = std::make_shared<SliceArguments>();
  args->map.Register(cmd);
  cmd->add_option("--z", args->image.z_m, "Height of the slice (metres)")->required();
  cmd->add_option("--out", args->out, "Output PNG file")->required();
  cmd->add_option("--max-distance", args->image.max_distance_m,
                  "Top of the colour scale in metres (default: the slice's maximum)");
  cmd->add_option("--pixels-per-voxel", args->image.pixels_per_voxel,
                  "Pixels per voxel (default: automatic)");
  cmd->add_option("--interp", args->interpolation, "tricubic or trilinear")->capture_default_str();
  cmd->add_option("--path", args->paths,
                  "CSV of points to draw over the slice (x,y,z columns; repeatable)");
  cmd->add_flag("--force", args->force, "Overwrite an existing output file");
  cmd->callback([args] { Run(*args); });
}

}  // namespace eva::cli

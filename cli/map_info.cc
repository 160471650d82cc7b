// eva map info MAP: what was read, the grid, and its distance field.
#include "eva/app/map_info.h"

#include <iostream>
#include <memory>

#include "commands.h"
#include "map_options.h"

namespace eva::cli {
namespace {

void Run(const MapArguments& args, bool json) {
  const Map map = LoadMapPrinting(args);
  if (json) {
    std::cout << MapInfoJson(map).dump(2) << "\n";
  } else {
    std::cout << MapInfoText(map);
  }
}

}  // namespace

void AddMapInfo(CLI::App* parent) {
  auto* cmd = parent->add_subcommand("info", "Read a map and report its grid and distance field");
  auto args = std::make_shared<MapArguments>();
  auto json = std::make_shared<bool>(false);
  args->Register(cmd);
  cmd->add_flag("--json", *json, "Print one JSON object on stdout");
  cmd->callback([args, json] { Run(*args, *json); });
}

}  // namespace eva::cli

// OctoMap files, binary (.bt) or full (.ot) as the first byte chooses:
// eva/map/octomap_loader.h.
#include "eva/map/octomap_loader.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string suffix = (data[0] & 1) != 0 ? ".ot" : ".bt";
  return eva::fuzz::ParseFile(data + 1, size - 1, suffix, [](const std::string& path) {
    eva::OctomapReadSummary summary;
    eva::ReadOctomapOccupiedBoxes(path, &summary);
  });
}

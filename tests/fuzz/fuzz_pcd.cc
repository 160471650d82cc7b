// PCD point clouds (PCL's reader, eva's checks): eva/map/pcd_io.h.
#include "eva/map/pcd_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return eva::fuzz::ParseFile(data, size, ".pcd", [](const std::string& path) {
    eva::PcdReadSummary summary;
    eva::ReadPcdPoints(path, &summary);
  });
}

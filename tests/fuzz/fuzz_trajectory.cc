// Flight logs, with the bad-row policy on (skip and count):
// eva/log/trajectory_io.h. Built once per format (CMakeLists.txt):
// EVA_FUZZ_FORMAT is eva's CSV, TUM, EuRoC or a ROS1 bag, EVA_FUZZ_SUFFIX
// the file's extension.
#include "eva/log/trajectory_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return eva::fuzz::ParseFile(data, size, EVA_FUZZ_SUFFIX, [](const std::string& path) {
    eva::TrajectoryReadOptions options;
    options.format = eva::TrajectoryFormat::EVA_FUZZ_FORMAT;
    options.skip_bad_rows = true;
    eva::ReadTrajectory(path, options);
  });
}

// Flight logs, with the bad-row policy on (skip and count), and what `eva log
// info` reads of them: eva/log/trajectory_io.h, eva/log/log_info.h. Built
// once per format of the log-format table (CMakeLists.txt): EVA_FUZZ_FORMAT
// is its name; the input is written with the format's extension.
#include "eva/log/log_info.h"
#include "eva/log/trajectory_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string suffix = eva::LogFormatExtension(EVA_FUZZ_FORMAT);
  return eva::fuzz::ParseFile(data, size, suffix, [](const std::string& path) {
    eva::TrajectoryReadOptions options;
    options.format = EVA_FUZZ_FORMAT;
    options.skip_bad_rows = true;
    try {
      eva::ReadTrajectory(path, options);
    } catch (const eva::Error&) {
    }
    eva::ReadLogInfo(path, EVA_FUZZ_FORMAT);
  });
}

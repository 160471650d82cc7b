// eva's YAML inputs, the kind chosen by the first byte: scenarios
// (eva/map/scenario.h), suites (eva/eval/suite.h) and planner configurations
// (eva/sim/flight_config.h).
#include "eva/eval/suite.h"
#include "eva/map/scenario.h"
#include "eva/sim/flight_config.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  switch (data[0] % 3) {
    case 0:
      return eva::fuzz::ParseFile(data + 1, size - 1, ".yaml",
                                  [](const std::string& path) { eva::ReadScenario(path); });
    case 1:
      return eva::fuzz::ParseFile(data + 1, size - 1, ".yaml",
                                  [](const std::string& path) { eva::ReadSuite(path); });
    default:
      try {
        eva::FlightOptions options;
        eva::ApplyFlightConfigText(std::string(reinterpret_cast<const char*>(data + 1), size - 1),
                                   "input.yaml", &options);
      } catch (const eva::Error&) {
      }
      return 0;
  }
}

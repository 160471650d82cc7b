// A program of the map layer that calls the sim layer above it. Built
// against eva_map alone it must not compile, for the sim layer's headers are
// not among map's include roots (ctest: layers.upward_call_fails_to_compile);
// against eva_sim it compiles and links (layers.upward_call_links_with_its_layer),
// which shows the failure comes from the layer and not from the program.
#include <cstdio>

#include "eva/sim/flight.h"

int main() {
  std::puts(eva::VehicleKindName(eva::VehicleKind::kIdeal).c_str());
  return 0;
}

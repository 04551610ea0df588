// Fuzz target: a scenario (acquisition/sim/scenario.h) for the elbow rig,
// then a simulator built from it (which sizes itself from the scenario).
#include "acquisition/sim/scenario.h"
#include "acquisition/sim/simulator.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace magdot;
  fuzz::refused_or_parsed([&] {
    const sim::Scenario sc = sim::parse_scenario(load_yaml_text(fuzz::text(data, size), "fuzz.yaml"), "fuzz.yaml",
                                                 fuzz::elbow_rig());
    const sim::Simulator simulator(fuzz::elbow_rig(), sc);
    (void)simulator.frames_per_unit();
  });
  return 0;
}

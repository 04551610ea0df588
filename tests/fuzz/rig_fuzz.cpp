// Fuzz target: the rig file (common/rig.h), with its body tree.
#include "common/kinematics.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  magdot::fuzz::refused_or_parsed([&] {
    const magdot::Rig rig = magdot::parse_rig(magdot::fuzz::text(data, size), "fuzz.yaml");
    if (rig.document["body"]) magdot::build_body(rig, magdot::default_geometry(rig));
  });
  return 0;
}

// Fuzz target: an MCAP file's raw frames (dds/mcap_frames.h over
// mcap/mcap.h), read against the elbow rig as `magdot replay` reads them.
#include "dds/mcap_frames.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  magdot::fuzz::MemoryFile file(data, size);
  magdot::fuzz::refused_or_parsed([&] {
    magdot::dds::McapFrameSource source(file.path(), magdot::fuzz::elbow_rig());
    magdot::UnitFrame f;
    while (source.next(f)) {
    }
  });
  return 0;
}

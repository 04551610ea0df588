// Fuzz target: a raw recording (common/recording.h) read against the elbow
// rig, frame by frame, as replay and the acquisition read it.
#include "common/recording.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace magdot;
  const fuzz::MemoryFile file(data, size);
  fuzz::refused_or_parsed([&] {
    RawRecordingReader reader(file.path(), &fuzz::elbow_rig());
    UnitFrame f;
    while (reader.next(f)) {
    }
  });
  return 0;
}

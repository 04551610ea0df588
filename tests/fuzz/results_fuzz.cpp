// Fuzz target: the results CSVs (common/results_csv.h): angles and truth
// (one format), and magnet poses; the same bytes through each.
#include "common/results_csv.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace magdot;
  const fuzz::MemoryFile file(data, size);
  fuzz::refused_or_parsed([&] { read_angles(file.path()); });
  fuzz::refused_or_parsed([&] { read_poses(file.path()); });
  return 0;
}

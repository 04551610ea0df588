#pragma once
// The documented maxima of every input (docs/limits.md): checked before any
// allocation or conversion they govern, so that a bad value is a refusal
// naming its file, line and key, never a swap, an overflow or a hang.
#include <cstddef>

#include "common/build_info.h"

namespace magdot::limits {

inline constexpr long kMaxCsvLineBytes = 1L << 20;  // one line of a CSV file
inline constexpr long kMaxYamlBytes = 16L << 20;    // a rig, scenario or calibration file
inline constexpr int kMaxYamlDepth = 64;            // mappings and lists within each other
// Any time span of a scenario (its duration, a motion segment, a period, a
// calibration recording): one day.
inline constexpr double kMaxDuration_s = 86400.0;
inline constexpr long kMaxCycles = 1000000;         // repetitions of one motion segment
// Samples a reader queue holds, and so the most a queue can lose at once.
inline constexpr size_t kMaxQueuedSamples = 100000;
inline constexpr size_t kMaxIdLength = build_info::kMaxIdLength;  // every id (SPEC §3), as on the DDS topics

}  // namespace magdot::limits

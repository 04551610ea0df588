#pragma once
// One MagDot unit in the emulator: the firmware's core (Sampler, driver)
// running against the register model of its sensors, whose fields come
// from the project's simulator frame by frame, stamped by the unit's own
// clock (an offset and a drift), with faults injected at given times.
#include <cstdint>
#include <string>
#include <vector>

#include "common/recording.h"
#include "core/sampler.h"
#include "emulator/mlx90393_model.h"

namespace magdot::firmware::emulator {

struct Fault {
  enum Kind { kNoAnswer, kReset, kFlip } kind = kNoAnswer;
  int sensor = 0;
  double at_s = 0;
  bool done = false;
};
// "no-answer:SENSOR@T", "reset:SENSOR@T" or "flip:SENSOR@T" (a bit of the
// sensor's register 0 flipped); throws magdot::Error naming the option.
Fault parse_fault(const std::string& text);

struct UnitClock {
  double offset_s = 0.0;  // the unit's clock at simulator time 0
  double drift_ppm = 0.0;
  uint64_t stamp_us(double t_s) const;
};

class EmulatedUnit {
 public:
  EmulatedUnit(const SamplerConfig& config, const UnitClock& clock, std::vector<Fault> faults);
  // False when a sensor did not take its settings at power-on.
  bool power_on() { return sampler_.init(); }
  // The frame the unit sends for the simulator's frame `f`: its bytes on the wire.
  const std::vector<uint8_t>& sample(const UnitFrame& f);
  const Sampler& sampler() const { return sampler_; }
  EmulatedBoard& board() { return board_; }

 private:
  EmulatedBoard board_;
  Sampler sampler_;
  UnitClock clock_;
  std::vector<Fault> faults_;
  std::vector<uint8_t> wire_;
};

}  // namespace magdot::firmware::emulator

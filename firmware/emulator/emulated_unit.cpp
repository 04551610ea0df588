#include "emulator/emulated_unit.h"

#include <cmath>

#include "common/error.h"

namespace magdot::firmware::emulator {

Fault parse_fault(const std::string& text) {
  Fault f;
  const auto colon = text.find(':'), at = text.find('@');
  auto bad = [&](const std::string& why) { fail("", 0, "--fault", "'" + text + "': " + why); };
  if (colon == std::string::npos || at == std::string::npos || at < colon) bad("expected KIND:SENSOR@SECONDS");
  const std::string kind = text.substr(0, colon);
  if (kind == "no-answer") f.kind = Fault::kNoAnswer;
  else if (kind == "reset") f.kind = Fault::kReset;
  else if (kind == "flip") f.kind = Fault::kFlip;
  else bad("unknown kind '" + kind + "' (no-answer, reset, flip)");
  try {
    size_t used = 0;
    const std::string sensor = text.substr(colon + 1, at - colon - 1), time = text.substr(at + 1);
    f.sensor = std::stoi(sensor, &used);
    if (used != sensor.size()) bad("sensor '" + sensor + "' is not a number");
    f.at_s = std::stod(time, &used);
    if (used != time.size() || !std::isfinite(f.at_s) || f.at_s < 0) bad("time '" + time + "' is not seconds >= 0");
  } catch (const std::logic_error&) {
    bad("expected KIND:SENSOR@SECONDS");
  }
  if (f.sensor < 0 || f.sensor >= static_cast<int>(protocol::kMaxSensors)) bad("no sensor " + std::to_string(f.sensor));
  return f;
}

uint64_t UnitClock::stamp_us(double t_s) const {
  const double us = (t_s + offset_s) * (1.0 + drift_ppm * 1e-6) * 1e6;
  return us > 0 ? static_cast<uint64_t>(std::llround(us)) : 0;
}

EmulatedUnit::EmulatedUnit(const SamplerConfig& config, const UnitClock& clock, std::vector<Fault> faults)
    : board_(config.sensors), sampler_(board_, board_, config), clock_(clock), faults_(std::move(faults)) {
  wire_.reserve(protocol::kMaxWireFrame);
}

const std::vector<uint8_t>& EmulatedUnit::sample(const UnitFrame& f) {
  for (Fault& fault : faults_) {
    if (fault.done || f.t_s < fault.at_s || fault.sensor >= board_.sensors()) continue;
    fault.done = true;
    Mlx90393Model& chip = board_.chip(fault.sensor);
    if (fault.kind == Fault::kNoAnswer) chip.stop_answering(true);
    else if (fault.kind == Fault::kReset) chip.reset_by_itself();
    else chip.flip_register_bit(protocol::mlx90393::kReg0, 4);  // GAIN_SEL's lowest bit
  }
  for (const SensorReading& r : f.readings)
    if (r.sensor < board_.sensors()) board_.chip(r.sensor).set_field(r.b_uT.x(), r.b_uT.y(), r.b_uT.z(), r.temp_C);
  board_.set_time_us(clock_.stamp_us(f.t_s));
  wire_.resize(protocol::kMaxWireFrame);
  wire_.resize(sampler_.sample(wire_.data(), wire_.size()));
  return wire_;
}

}  // namespace magdot::firmware::emulator

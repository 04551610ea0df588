#include "core/sampler.h"

namespace magdot::firmware {

Sampler::Sampler(SpiBus& bus, Clock& clock, const SamplerConfig& config)
    // Built in place, one per chip-select: the core has no heap.
    : clock_(clock),
      config_(config),
      chips_{{bus, 0},  {bus, 1},  {bus, 2},  {bus, 3},  {bus, 4},  {bus, 5},  {bus, 6},  {bus, 7},
             {bus, 8},  {bus, 9},  {bus, 10}, {bus, 11}, {bus, 12}, {bus, 13}, {bus, 14}, {bus, 15},
             {bus, 16}, {bus, 17}, {bus, 18}, {bus, 19}, {bus, 20}, {bus, 21}, {bus, 22}, {bus, 23},
             {bus, 24}, {bus, 25}, {bus, 26}, {bus, 27}, {bus, 28}, {bus, 29}, {bus, 30}, {bus, 31}} {
  if (config_.sensors < 0) config_.sensors = 0;
  if (config_.sensors > static_cast<int>(protocol::kMaxSensors)) config_.sensors = protocol::kMaxSensors;
}

bool Sampler::reinit(int i) {
  ++reinits_;
  pending_flags_ |= protocol::kFlagReinitialised;
  ready_[i] = chips_[i].configure(config_.settings) == Answer::kOk;
  return ready_[i];
}

bool Sampler::init() {
  bool all = true;
  for (int i = 0; i < config_.sensors; ++i) all = reinit(i) && all;
  reinits_ = 0;
  pending_flags_ &= static_cast<uint8_t>(~protocol::kFlagReinitialised);
  return all;
}

std::size_t Sampler::sample(uint8_t* out, std::size_t cap) {
  const uint64_t start = clock_.now_us();
  const uint64_t period = 1'000'000u / (config_.rate_hz ? config_.rate_hz : 1);
  uint8_t flags = 0;
  if (seq_ > 0 && start - last_start_us_ > period + period / 2) flags |= protocol::kFlagOverrun;
  last_start_us_ = start;

  // One sensor's registers read back per frame: a flipped bit is found
  // within sensors × verify_every frames.
  if (config_.sensors > 0 && config_.verify_every > 0 && seq_ % config_.verify_every == 0) {
    const int i = static_cast<int>(verify_next_++ % static_cast<uint32_t>(config_.sensors));
    if (ready_[i] && chips_[i].verify(config_.settings) != Answer::kOk) ready_[i] = false;
  }
  bool started[protocol::kMaxSensors] = {};
  for (int i = 0; i < config_.sensors; ++i) {
    if (!ready_[i] && !reinit(i)) continue;
    Answer a = chips_[i].start_measurement();
    // A chip that reset by itself lost its settings: configure, start again.
    if (a == Answer::kReset && reinit(i)) a = chips_[i].start_measurement();
    started[i] = a == Answer::kOk;
    if (!started[i]) ready_[i] = false;
  }
  clock_.wait_until_us(start + conversion_wait_us(config_.settings));
  for (int i = 0; i < config_.sensors; ++i) {
    protocol::SensorSample& s = samples_[i];
    if (!started[i]) {
      // Its last answer, marked in error: the host sees why it is missing.
      s = protocol::SensorSample{static_cast<uint8_t>(chips_[i].last_status() | protocol::mlx90393::kStatusError)};
      flags |= protocol::kFlagSensorFault;
      continue;
    }
    Measurement m;
    const Answer a = chips_[i].read_measurement(m);
    s = protocol::SensorSample{m.status, m.x, m.y, m.z, m.t};
    if (a != Answer::kOk || !protocol::sample_valid(s)) {
      flags |= protocol::kFlagSensorFault;
      ready_[i] = false;
    }
  }
  // Re-initialisations of this frame are told in it.
  flags |= pending_flags_;
  pending_flags_ = 0;
  protocol::FrameHeader h;
  h.flags = flags;
  h.unit_id = config_.unit_id;
  h.seq = seq_++;
  h.t_us = start;
  h.sensor_count = static_cast<uint8_t>(config_.sensors);
  h.settings = config_.settings;
  h.rate_hz = config_.rate_hz;
  return protocol::encode_frame(h, samples_, out, cap);
}

}  // namespace magdot::firmware

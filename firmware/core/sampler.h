#pragma once
// The unit's sampling: at each tick start all sensors (SM), wait their
// conversion time, read them in turn (RM), re-initialise a sensor that
// reset, failed or lost its settings, and encode the frame for the wire.
#include <cstddef>
#include <cstdint>

#include "core/mlx90393_driver.h"
#include "core/ports.h"
#include "magdot/protocol/frame.h"

namespace magdot::firmware {

// The SPI link's cost of one sensor's SM and RM (8 MHz, chip-select and
// DMA set-up included), and the margin on the chips' conversion time for
// their internal oscillator.
inline constexpr uint32_t kSpiHz = 8'000'000;
inline constexpr uint32_t kTransferOverhead_us = 5;
inline constexpr uint32_t kConversionMarginPercent = 10;

constexpr uint32_t transfer_us(uint32_t bytes) { return kTransferOverhead_us + (bytes * 8u * 1'000'000u + kSpiHz - 1) / kSpiHz; }
// Starting and reading `sensors` chips: SM is 2 bytes, RM 10.
constexpr uint32_t readout_us(int sensors) { return static_cast<uint32_t>(sensors) * (transfer_us(2) + transfer_us(10)); }
constexpr uint32_t conversion_wait_us(const protocol::mlx90393::Settings& s) {
  return protocol::mlx90393::conversion_us(s) * (100 + kConversionMarginPercent) / 100;
}
// One frame's time: every chip started, the conversion waited, every chip read.
constexpr uint32_t frame_time_us(const protocol::mlx90393::Settings& s, int sensors) {
  return conversion_wait_us(s) + readout_us(sensors);
}

// The settings of the MagDot paper (Sec. 4.2: GAIN_SEL 7, HALLCONF 0xC,
// RES 0: 0.150/0.150/0.242 µT per LSB) with the most averaging (OSR,
// DIG_FILT) whose frame time fits one period at `rate_hz`; `ok` false
// when none does.
constexpr protocol::mlx90393::Settings settings_for_rate(uint32_t rate_hz, int sensors, bool& ok) {
  protocol::mlx90393::Settings best;
  ok = false;
  const uint32_t period_us = rate_hz ? 1'000'000u / rate_hz : 0;
  for (uint8_t osr = 0; osr < 4; ++osr)
    for (uint8_t df = 0; df < 8; ++df) {
      protocol::mlx90393::Settings s;
      s.osr = osr, s.dig_filt = df;
      if (!protocol::mlx90393::filter_permitted(s) || frame_time_us(s, sensors) > period_us) continue;
      if (!ok || protocol::mlx90393::axis_conversion_us(s) > protocol::mlx90393::axis_conversion_us(best)) best = s;
      ok = true;
    }
  return best;
}

inline constexpr int kUnitSensors = 10;  // the MagDot unit: two layers of five

struct SamplerConfig {
  uint16_t unit_id = 1;
  int sensors = kUnitSensors;
  uint16_t rate_hz = 16;
  protocol::mlx90393::Settings settings;
  // Frames between read-backs of one sensor's registers (round robin).
  uint32_t verify_every = 16;
};

class Sampler {
 public:
  Sampler(SpiBus& bus, Clock& clock, const SamplerConfig& config);
  // Configures every sensor; false if any did not take its settings.
  bool init();
  // Samples one frame and encodes it into `out` (kMaxWireFrame bytes);
  // returns its length on the wire.
  std::size_t sample(uint8_t* out, std::size_t cap);
  uint32_t reinitialisations() const { return reinits_; }
  uint32_t seq() const { return seq_; }

 private:
  bool reinit(int i);

  Clock& clock_;
  SamplerConfig config_;
  Mlx90393 chips_[protocol::kMaxSensors];
  bool ready_[protocol::kMaxSensors] = {};
  protocol::SensorSample samples_[protocol::kMaxSensors] = {};
  uint32_t seq_ = 0, reinits_ = 0, verify_next_ = 0;
  uint64_t last_start_us_ = 0;
  uint8_t pending_flags_ = protocol::kFlagBoot;
};

}  // namespace magdot::firmware

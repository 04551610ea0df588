// The unit's firmware: start the crystals, configure the ten sensors, then
// at every tick of the unit's clock sample one frame and send it to the
// host (firmware/PROTOCOL.md). The rate is set at build time
// (MAGDOT_RATE_HZ); the settings are the most averaging that fits it.
#include "core/sampler.h"
#include "nrf52/board.h"

namespace {

constexpr uint16_t kRate = MAGDOT_RATE_HZ;
constexpr bool fits() {
  bool ok = false;
  magdot::firmware::settings_for_rate(kRate, magdot::firmware::kUnitSensors, ok);
  return ok;
}
static_assert(fits(), "no MLX90393 settings fit ten sensors at MAGDOT_RATE_HZ");

}  // namespace

int main() {
  using namespace magdot;
  nrf52::start_clocks();
  static nrf52::SpimBus bus;
  static nrf52::RtcClock clock;
  static nrf52::UartLink link;
  firmware::SamplerConfig config;
  config.unit_id = nrf52::hardware_id();
  config.rate_hz = kRate;
  bool ok = false;
  config.settings = firmware::settings_for_rate(kRate, firmware::kUnitSensors, ok);
  static firmware::Sampler sampler(bus, clock, config);
  // A sensor that does not come up is retried every frame and marked in
  // each frame's status until it does.
  sampler.init();
  link.buffer()[0] = protocol::kDelimiter;  // a clean frame boundary for the host
  link.send(1);
  const uint64_t period_us = 1'000'000u / kRate;
  uint64_t due = clock.now_us();
  for (;;) {
    link.send(sampler.sample(link.buffer(), protocol::kMaxWireFrame));
    due += period_us;
    // Behind (a sensor retried at length): skip to the next tick, which the
    // frame's overrun flag reports.
    const uint64_t now = clock.now_us();
    if (now > due) due = now + period_us - (now - due) % period_us;
    clock.wait_until_us(due);
  }
}

#pragma once
// The MagDot board around the nRF52832 (Raytac MDBT42Q module): ten
// MLX90393 on SPIM0 with one GPIO chip-select each, the host on UARTE0 at
// 1 Mbaud (a USB-serial bridge), RTC1 on the 32.768 kHz crystal as the
// unit's clock and sampling tick.
#include <cstddef>
#include <cstdint>

#include "core/ports.h"
#include "core/sampler.h"

namespace magdot::nrf52 {

// The board's wiring (P0 pin numbers).
inline constexpr uint8_t kPinSck = 25, kPinMosi = 23, kPinMiso = 24, kPinUartTx = 18;
inline constexpr uint8_t kPinCs[firmware::kUnitSensors] = {2, 3, 4, 5, 26, 27, 28, 29, 30, 31};

// Starts the crystals: HFXO for the SPI and UART clocks, LFXO for the RTC.
void start_clocks();

class SpimBus : public firmware::SpiBus {
 public:
  SpimBus();
  void transfer(int chip, const uint8_t* tx, uint8_t* rx, std::size_t n) override;
};

// The unit's microsecond clock: RTC1's 24-bit count of 32.768 kHz ticks,
// extended by its overflows.
class RtcClock : public firmware::Clock {
 public:
  RtcClock();
  uint64_t now_us() override;
  // Sleeps (WFI) until the compare interrupt at `t_us`.
  void wait_until_us(uint64_t t_us) override;

 private:
  uint64_t ticks();
  uint32_t overflows_ = 0, last_ = 0;
};

// Frames out on UARTE0 by EasyDMA, double-buffered: one goes out while the
// next is sampled.
class UartLink {
 public:
  UartLink();
  uint8_t* buffer() { return buf_[next_]; }
  // Sends `n` bytes of buffer(): waits for the previous frame's last byte,
  // then starts this one.
  void send(std::size_t n);

 private:
  void start(const uint8_t* p, std::size_t n);
  void finish();
  uint8_t buf_[2][protocol::kMaxWireFrame];
  int next_ = 0;
  const uint8_t* pending_ = nullptr;
  std::size_t pending_n_ = 0;
  bool busy_ = false;
};

// The unit's hardware id, from UICR.CUSTOMER[0] (1 when not written).
uint16_t hardware_id();

}  // namespace magdot::nrf52

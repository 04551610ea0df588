#pragma once
// What the firmware's core needs from the board: an SPI bus with one
// chip-select per sensor, and a microsecond clock. The nRF52832 port
// (firmware/nrf52) and the emulator (firmware/emulator) implement them.
// No virtual destructors: nothing here is ever deleted through a base.
#include <cstddef>
#include <cstdint>

namespace magdot::firmware {

class SpiBus {
 public:
  // Selects `chip`, clocks `n` bytes out of `tx` while reading `n` into
  // `rx` (full duplex, mode 3, MSB first), deselects.
  virtual void transfer(int chip, const uint8_t* tx, uint8_t* rx, std::size_t n) = 0;

 protected:
  ~SpiBus() = default;
};

class Clock {
 public:
  virtual uint64_t now_us() = 0;
  virtual void wait_until_us(uint64_t t_us) = 0;

 protected:
  ~Clock() = default;
};

}  // namespace magdot::firmware

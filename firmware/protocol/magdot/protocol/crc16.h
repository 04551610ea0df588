#pragma once
// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final
// XOR; check value 0x29B1 over "123456789"): the frame check of
// firmware/PROTOCOL.md. Bitwise, so the firmware carries no table.
#include <cstddef>
#include <cstdint>

namespace magdot::protocol {

inline constexpr uint16_t kCrcInit = 0xFFFF;

constexpr uint16_t crc16_ccitt_false(const uint8_t* data, std::size_t n, uint16_t crc = kCrcInit) {
  for (std::size_t i = 0; i < n; ++i) {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(data[i]) << 8));
    for (int b = 0; b < 8; ++b)
      crc = static_cast<uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
  }
  return crc;
}

}  // namespace magdot::protocol

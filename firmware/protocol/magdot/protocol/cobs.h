#pragma once
// Consistent Overhead Byte Stuffing (Cheshire and Baker, 1999): a frame
// without 0x00 bytes, so 0x00 delimits frames on the wire and a receiver
// that lost its place resynchronises at the next one (firmware/PROTOCOL.md).
#include <cstddef>
#include <cstdint>

namespace magdot::protocol {

// The longest encoding of n bytes: one code byte per 254 and one more.
constexpr std::size_t cobs_max_encoded(std::size_t n) { return n + n / 254 + 1; }

// Encodes `n` bytes into `out` (capacity `cap`, no delimiter added).
// Returns the encoded length, or 0 when `cap` is too small.
constexpr std::size_t cobs_encode(const uint8_t* in, std::size_t n, uint8_t* out, std::size_t cap) {
  if (cap < cobs_max_encoded(n)) return 0;
  std::size_t code_at = 0, o = 1;
  uint8_t code = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
      continue;
    }
    out[o++] = in[i];
    if (++code == 0xFF) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    }
  }
  out[code_at] = code;
  return o;
}

// Decodes `n` encoded bytes (no delimiter) into `out` (capacity `cap`).
// Returns the decoded length, or -1 when the input is not a COBS encoding
// (a 0x00 inside, a code running past the end) or does not fit.
constexpr long cobs_decode(const uint8_t* in, std::size_t n, uint8_t* out, std::size_t cap) {
  std::size_t i = 0, o = 0;
  while (i < n) {
    const uint8_t code = in[i++];
    if (code == 0 || i + code - 1 > n) return -1;
    for (uint8_t k = 1; k < code; ++k) {
      if (in[i] == 0 || o >= cap) return -1;
      out[o++] = in[i++];
    }
    if (code != 0xFF && i < n) {
      if (o >= cap) return -1;
      out[o++] = 0;
    }
  }
  return static_cast<long>(o);
}

}  // namespace magdot::protocol

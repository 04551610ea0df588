#pragma once
// One unit frame on the wire (firmware/PROTOCOL.md): a 24-byte header,
// 9 bytes per sensor, CRC-16/CCITT-FALSE, COBS-encoded and ended by 0x00.
// The firmware's encoder and the host's decoder both use this layout; it
// has no heap, no exceptions, and runs on the unit as on the host.
#include <cstddef>
#include <cstdint>

#include "magdot/protocol/cobs.h"
#include "magdot/protocol/crc16.h"
#include "magdot/protocol/mlx90393.h"

namespace magdot::protocol {

inline constexpr uint8_t kProtocolVersion = 1;
inline constexpr uint8_t kDelimiter = 0x00;
// Sensors a frame may carry (the rig's limit, SPEC §3).
inline constexpr std::size_t kMaxSensors = 32;
inline constexpr std::size_t kHeaderBytes = 24;
inline constexpr std::size_t kSensorBytes = 9;
inline constexpr std::size_t kCrcBytes = 2;

// Frame flags (header byte 1).
inline constexpr uint8_t kFlagSensorFault = 0x01;  // a sensor's status shows an error or no answer this frame
inline constexpr uint8_t kFlagReinitialised = 0x02;  // a sensor was configured anew since the last frame
inline constexpr uint8_t kFlagOverrun = 0x04;        // sampling missed its tick: the frame came late
inline constexpr uint8_t kFlagBoot = 0x08;           // the first frame since power-on (seq 0)

struct FrameHeader {
  uint8_t version = kProtocolVersion;
  uint8_t flags = 0;
  uint16_t unit_id = 0;      // the unit's hardware id (the rig's `hardware_id`)
  uint32_t seq = 0;          // per unit from power-on, wrapping at 2³²
  uint64_t t_us = 0;         // the unit's clock at the start of the measurement
  uint8_t sensor_count = 0;
  mlx90393::Settings settings;
  uint16_t rate_hz = 0;      // the unit's sampling rate
};

// One sensor: its status byte as read with RM, and its four output words.
struct SensorSample {
  uint8_t status = 0;
  uint16_t x = 0, y = 0, z = 0;  // the chip's words (signed_count() gives the count)
  uint16_t t = 0;
};

constexpr std::size_t raw_frame_bytes(std::size_t sensors) { return kHeaderBytes + kSensorBytes * sensors + kCrcBytes; }
inline constexpr std::size_t kMaxRawFrame = raw_frame_bytes(kMaxSensors);
// The most a frame takes on the wire, its delimiter included.
inline constexpr std::size_t kMaxWireFrame = cobs_max_encoded(kMaxRawFrame) + 1;

namespace detail {
constexpr void put16(uint8_t* p, uint16_t v) { p[0] = uint8_t(v), p[1] = uint8_t(v >> 8); }
constexpr void put32(uint8_t* p, uint32_t v) { put16(p, uint16_t(v)), put16(p + 2, uint16_t(v >> 16)); }
constexpr void put64(uint8_t* p, uint64_t v) { put32(p, uint32_t(v)), put32(p + 4, uint32_t(v >> 32)); }
constexpr uint16_t get16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
constexpr uint32_t get32(const uint8_t* p) { return get16(p) | (uint32_t(get16(p + 2)) << 16); }
constexpr uint64_t get64(const uint8_t* p) { return get32(p) | (uint64_t(get32(p + 4)) << 32); }
}  // namespace detail

// The unencoded frame (header, sensors, CRC) into `out`; returns its length,
// 0 when `cap` is too small or there are more than kMaxSensors.
constexpr std::size_t pack_frame(const FrameHeader& h, const SensorSample* s, uint8_t* out, std::size_t cap) {
  using namespace detail;
  const std::size_t n = raw_frame_bytes(h.sensor_count);
  if (h.sensor_count > kMaxSensors || cap < n) return 0;
  const mlx90393::Settings& st = h.settings;
  out[0] = h.version;
  out[1] = h.flags;
  put16(out + 2, h.unit_id);
  put32(out + 4, h.seq);
  put64(out + 8, h.t_us);
  out[16] = h.sensor_count;
  out[17] = st.gain_sel;
  out[18] = uint8_t((st.res[0] & 3) | ((st.res[1] & 3) << 2) | ((st.res[2] & 3) << 4));
  out[19] = uint8_t(st.hallconf | (st.tcmp_en ? 0x80 : 0));
  out[20] = uint8_t((st.osr & 3) | ((st.dig_filt & 7) << 2) | ((st.osr2 & 3) << 5));
  out[21] = 0;
  put16(out + 22, h.rate_hz);
  uint8_t* p = out + kHeaderBytes;
  for (std::size_t i = 0; i < h.sensor_count; ++i, p += kSensorBytes) {
    p[0] = s[i].status;
    put16(p + 1, s[i].x), put16(p + 3, s[i].y), put16(p + 5, s[i].z), put16(p + 7, s[i].t);
  }
  put16(p, crc16_ccitt_false(out, n - kCrcBytes));
  return n;
}

// The frame ready for the wire: packed, COBS-encoded, delimited. Returns
// the bytes written to `out`, 0 when `cap` is too small.
constexpr std::size_t encode_frame(const FrameHeader& h, const SensorSample* s, uint8_t* out, std::size_t cap) {
  uint8_t raw[kMaxRawFrame] = {};
  const std::size_t n = pack_frame(h, s, raw, sizeof raw);
  if (n == 0) return 0;
  const std::size_t e = cap > 0 ? cobs_encode(raw, n, out, cap - 1) : 0;
  if (e == 0) return 0;
  out[e] = kDelimiter;
  return e + 1;
}

enum class Unpacked : uint8_t { kOk, kTooShort, kBadCrc, kBadVersion, kBadLength };

// An unencoded frame back into its header and samples (`s` holds
// kMaxSensors). The CRC is checked first: a frame that fails it says
// nothing else about itself.
constexpr Unpacked unpack_frame(const uint8_t* in, std::size_t n, FrameHeader& h, SensorSample* s) {
  using namespace detail;
  if (n < raw_frame_bytes(0)) return Unpacked::kTooShort;
  if (crc16_ccitt_false(in, n - kCrcBytes) != get16(in + n - kCrcBytes)) return Unpacked::kBadCrc;
  if (in[0] != kProtocolVersion) return Unpacked::kBadVersion;
  if (in[16] > kMaxSensors || n != raw_frame_bytes(in[16])) return Unpacked::kBadLength;
  h.version = in[0];
  h.flags = in[1];
  h.unit_id = get16(in + 2);
  h.seq = get32(in + 4);
  h.t_us = get64(in + 8);
  h.sensor_count = in[16];
  h.settings.gain_sel = uint8_t(in[17] & 7);
  h.settings.res[0] = uint8_t(in[18] & 3), h.settings.res[1] = uint8_t((in[18] >> 2) & 3);
  h.settings.res[2] = uint8_t((in[18] >> 4) & 3);
  h.settings.hallconf = uint8_t(in[19] & 0x0F);
  h.settings.tcmp_en = (in[19] & 0x80) != 0;
  h.settings.osr = uint8_t(in[20] & 3), h.settings.dig_filt = uint8_t((in[20] >> 2) & 7);
  h.settings.osr2 = uint8_t((in[20] >> 5) & 3);
  h.rate_hz = get16(in + 22);
  const uint8_t* p = in + kHeaderBytes;
  for (std::size_t i = 0; i < h.sensor_count; ++i, p += kSensorBytes)
    s[i] = SensorSample{p[0], get16(p + 1), get16(p + 3), get16(p + 5), get16(p + 7)};
  return Unpacked::kOk;
}

// Whether a sensor's RM answer is a good measurement of T, X, Y, Z.
constexpr bool sample_valid(const SensorSample& s) {
  return s.status != mlx90393::kNoAnswer && !(s.status & mlx90393::kStatusError) &&
         (s.status & mlx90393::kStatusD) == mlx90393::data_length_bits(4);
}

}  // namespace magdot::protocol

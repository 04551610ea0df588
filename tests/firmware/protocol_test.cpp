// The wire protocol (firmware/PROTOCOL.md): CRC, COBS and the frame layout,
// and the data sheet facts the two ends share.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "common/sensor_model.h"
#include "core/sampler.h"
#include "magdot/protocol/frame.h"

namespace magdot::protocol {
namespace {

TEST(Protocol, Crc16CcittFalseHasItsCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(crc16_ccitt_false(reinterpret_cast<const uint8_t*>(check), 9), 0x29B1);
  EXPECT_EQ(crc16_ccitt_false(nullptr, 0), 0xFFFF);
}

TEST(Protocol, CobsRoundTripsAnyBytesWithoutAZeroInside) {
  std::mt19937 rng(7);
  for (size_t n : {0, 1, 2, 253, 254, 255, 256, 508, 600}) {
    for (int zeros : {0, 1, 2}) {
      std::vector<uint8_t> in(n);
      for (auto& b : in) b = static_cast<uint8_t>(zeros == 0 ? 1 + rng() % 255 : zeros == 1 ? rng() % 256 : 0);
      std::vector<uint8_t> enc(cobs_max_encoded(n)), dec(n + 1);
      const size_t e = cobs_encode(in.data(), n, enc.data(), enc.size());
      ASSERT_GT(e, 0u);
      for (size_t i = 0; i < e; ++i) ASSERT_NE(enc[i], 0) << "n " << n << " at " << i;
      const long d = cobs_decode(enc.data(), e, dec.data(), dec.size());
      ASSERT_EQ(d, static_cast<long>(n));
      dec.resize(n);
      EXPECT_EQ(dec, in);
    }
  }
  // Not an encoding: a zero inside, a code past the end.
  const uint8_t zero[] = {3, 1, 0}, past[] = {5, 1, 2};
  uint8_t out[8];
  EXPECT_EQ(cobs_decode(zero, 3, out, 8), -1);
  EXPECT_EQ(cobs_decode(past, 3, out, 8), -1);
  // Too small a buffer is refused, not overrun.
  const uint8_t ok[] = {4, 1, 2, 3};
  EXPECT_EQ(cobs_decode(ok, 4, out, 2), -1);
  EXPECT_EQ(cobs_encode(ok, 4, out, 4), 0u);
}

FrameHeader sample_header(uint8_t sensors) {
  FrameHeader h;
  h.flags = kFlagReinitialised;
  h.unit_id = 513;
  h.seq = 0xFFFFFFFEu;
  h.t_us = 0x0123456789ABCDEFull;
  h.sensor_count = sensors;
  h.settings.osr = 3, h.settings.dig_filt = 5, h.settings.res[2] = 1, h.settings.osr2 = 2;
  h.rate_hz = 16;
  return h;
}

TEST(Protocol, AFrameRoundTripsThroughTheWire) {
  for (uint8_t n : {0, 1, 10, 32}) {
    const FrameHeader h = sample_header(n);
    SensorSample s[kMaxSensors];
    for (int i = 0; i < n; ++i) s[i] = SensorSample{0x23, uint16_t(i * 1000), uint16_t(0x8000 + i), 0, uint16_t(46244 + i)};
    uint8_t wire[kMaxWireFrame];
    const size_t w = encode_frame(h, s, wire, sizeof wire);
    ASSERT_EQ(w > 0, true);
    EXPECT_EQ(wire[w - 1], kDelimiter);
    uint8_t raw[kMaxRawFrame];
    const long r = cobs_decode(wire, w - 1, raw, sizeof raw);
    ASSERT_EQ(r, static_cast<long>(raw_frame_bytes(n)));
    FrameHeader g;
    SensorSample t[kMaxSensors];
    ASSERT_EQ(unpack_frame(raw, static_cast<size_t>(r), g, t), Unpacked::kOk);
    EXPECT_EQ(g.flags, h.flags);
    EXPECT_EQ(g.unit_id, h.unit_id);
    EXPECT_EQ(g.seq, h.seq);
    EXPECT_EQ(g.t_us, h.t_us);
    EXPECT_EQ(g.sensor_count, n);
    EXPECT_EQ(mlx90393::reg2_value(g.settings), mlx90393::reg2_value(h.settings));
    EXPECT_EQ(mlx90393::reg0_value(g.settings), mlx90393::reg0_value(h.settings));
    EXPECT_EQ(g.rate_hz, 16);
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(t[i].status, s[i].status);
      EXPECT_EQ(t[i].x, s[i].x);
      EXPECT_EQ(t[i].y, s[i].y);
      EXPECT_EQ(t[i].t, s[i].t);
    }
    // Every single-bit error is caught by the CRC (or the length check).
    for (size_t byte = 0; byte < static_cast<size_t>(r); ++byte) {
      raw[byte] ^= 0x10;
      EXPECT_NE(unpack_frame(raw, static_cast<size_t>(r), g, t), Unpacked::kOk) << "byte " << byte;
      raw[byte] ^= 0x10;
    }
    EXPECT_NE(unpack_frame(raw, static_cast<size_t>(r) - 1, g, t), Unpacked::kOk);
  }
  // Ten sensors fit one BLE notification at an ATT MTU of 247 (244 bytes).
  EXPECT_LE(cobs_max_encoded(raw_frame_bytes(10)) + 1, 244u);
}

TEST(Protocol, ThePaperSettingsGiveTheSensorModelsResolution) {
  const mlx90393::Settings paper;  // GAIN_SEL 7, HALLCONF 0xC, RES 0
  const SensorModel model;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(mlx90393::lsb_uT(paper, a), model.resolution_uT[a], 1e-12) << a;
  // The output range at RES 0 is the sensor model's range, to one count.
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(32767 * mlx90393::lsb_uT(paper, a), model.range_uT[a], 6.0) << a;
  mlx90393::Settings coarse = paper;
  coarse.res[0] = 2;
  EXPECT_NEAR(mlx90393::lsb_uT(coarse, 0), 0.600, 1e-12);
  EXPECT_EQ(mlx90393::signed_count(mlx90393::output_word(-5, 2), 2), -5);
  EXPECT_EQ(mlx90393::signed_count(mlx90393::output_word(-5, 0), 0), -5);
  EXPECT_EQ(mlx90393::signed_count(mlx90393::output_word(40000, 0), 0), 32767);
  EXPECT_TRUE(mlx90393::count_saturated(32767, 0));
  EXPECT_NEAR(mlx90393::temperature_C(46244), 25.0, 1e-12);
  EXPECT_NEAR(mlx90393::temperature_C(46244 + 452), 35.0, 1e-12);
}

// The conversion-time budget of firmware/PROTOCOL.md, from the data sheet's
// formula: the most averaging that lets ten sensors run at 16 and 100 Hz.
TEST(Protocol, TenSensorsFitSixteenAndAHundredHertz) {
  bool ok = false;
  const auto s16 = firmware::settings_for_rate(16, firmware::kUnitSensors, ok);
  ASSERT_TRUE(ok);
  EXPECT_EQ(s16.osr, 3);
  EXPECT_EQ(s16.dig_filt, 5);
  EXPECT_EQ(mlx90393::axis_conversion_us(s16), 17475u);
  EXPECT_EQ(mlx90393::conversion_us(s16), 53380u);
  EXPECT_LE(firmware::frame_time_us(s16, 10), 62500u);
  const auto s100 = firmware::settings_for_rate(100, firmware::kUnitSensors, ok);
  ASSERT_TRUE(ok);
  EXPECT_EQ(s100.osr, 2);
  EXPECT_EQ(s100.dig_filt, 3);
  EXPECT_EQ(mlx90393::conversion_us(s100), 8836u);
  EXPECT_LE(firmware::frame_time_us(s100, 10), 10000u);
  // One step more averaging would not fit.
  mlx90393::Settings more = s100;
  more.dig_filt = 4;
  EXPECT_GT(firmware::frame_time_us(more, 10), 10000u);
  firmware::settings_for_rate(2000, firmware::kUnitSensors, ok);
  EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace magdot::protocol

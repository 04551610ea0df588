// The firmware's MLX90393 driver and sampler against the register-level
// model of the chip: every command, and the error, reset, no-answer and
// flipped-register paths.
#include <gtest/gtest.h>

#include <cmath>

#include "acquisition/serial/serial_source.h"
#include "common/rig.h"
#include "core/mlx90393_driver.h"
#include "core/sampler.h"
#include "emulator/mlx90393_model.h"
#include "support/test_support.h"

namespace magdot::firmware {
namespace {

namespace mlx = protocol::mlx90393;
using emulator::EmulatedBoard;

TEST(Mlx90393Driver, EveryCommandAgainstTheRegisterModel) {
  EmulatedBoard board(1);
  Mlx90393 chip(board, 0);
  auto& model = board.chip(0);
  // Power-on: the first answer carries the reset bit.
  EXPECT_EQ(chip.exit_mode(), Answer::kReset);
  EXPECT_EQ(chip.exit_mode(), Answer::kOk);
  EXPECT_EQ(chip.reset(), Answer::kOk);
  EXPECT_TRUE(chip.last_status() & mlx::kStatusRS);
  uint16_t v = 0;
  EXPECT_EQ(chip.read_register(mlx::kReg0, v), Answer::kOk);
  EXPECT_EQ(v, 0x007C);  // GAIN_SEL 7, HALLCONF 0xC
  EXPECT_EQ(chip.write_register(mlx::kReg2, 0x1234 & 0x1FFF), Answer::kOk);
  EXPECT_EQ(chip.read_register(mlx::kReg2, v), Answer::kOk);
  EXPECT_EQ(v, 0x1234 & 0x1FFF);
  EXPECT_EQ(chip.write_register(0x30, 1), Answer::kError);  // Melexis' area

  mlx::Settings s;
  s.osr = 3, s.dig_filt = 5;
  ASSERT_EQ(chip.configure(s), Answer::kOk);
  EXPECT_EQ(model.reg(mlx::kReg2), mlx::reg2_value(s));
  EXPECT_EQ(model.reg(mlx::kReg1), mlx::kCommModeSpi);
  model.set_field(100.05, -4000.0, 1.0, 37.0);
  board.set_time_us(1000);
  ASSERT_EQ(chip.start_measurement(), Answer::kOk);
  EXPECT_TRUE(chip.last_status() & mlx::kStatusSM);
  Measurement m;
  // Before the conversion time has passed: rejected.
  board.wait_until_us(1000 + mlx::conversion_us(s) - 1);
  EXPECT_EQ(chip.read_measurement(m), Answer::kError);
  board.wait_until_us(1000 + mlx::conversion_us(s));
  ASSERT_EQ(chip.read_measurement(m), Answer::kOk);
  EXPECT_EQ((m.status & mlx::kStatusD), 3);
  EXPECT_EQ(mlx::signed_count(m.x, 0), 667);  // 100.05 µT at 0.150 µT/LSB
  EXPECT_EQ(mlx::signed_count(m.y, 0), -26667);
  EXPECT_EQ(mlx::signed_count(m.z, 0), 4);
  EXPECT_NEAR(mlx::temperature_C(m.t), 37.0, 0.5 / mlx::kTempCountsPerC + 1e-9);
  // Read once: a second RM has nothing to read.
  EXPECT_EQ(chip.read_measurement(m), Answer::kError);
  for (uint8_t c : {mlx::kCmdEX, mlx::kCmdRT, mlx::kCmdRR, mlx::kCmdWR, mlx::kCmdSM, mlx::kCmdRM})
    EXPECT_GT(model.commands(c), 0) << int(c);
}

TEST(Mlx90393Driver, NoAnswerResetAndWrongLengthAreTold) {
  EmulatedBoard board(1);
  Mlx90393 chip(board, 0);
  const mlx::Settings s;
  ASSERT_EQ(chip.configure(s), Answer::kOk);
  board.chip(0).reset_by_itself();
  EXPECT_EQ(chip.start_measurement(), Answer::kReset);
  ASSERT_EQ(chip.configure(s), Answer::kOk);
  // A measurement of X, Y, Z only, read as T+XYZ: the D bits say 3 words.
  const uint8_t sm_xyz[2] = {mlx::kCmdSM | 0x0E, 0};
  uint8_t rx[10] = {};
  board.transfer(0, sm_xyz, rx, 2);
  board.wait_until_us(board.now_us() + 100000);
  Measurement m;
  EXPECT_EQ(chip.read_measurement(m), Answer::kBadLength);
  board.chip(0).flip_register_bit(mlx::kReg0, 4);
  EXPECT_EQ(chip.verify(s), Answer::kMismatch);
  board.chip(0).stop_answering(true);
  EXPECT_EQ(chip.start_measurement(), Answer::kNoAnswer);
  EXPECT_EQ(chip.configure(s), Answer::kNoAnswer);
  // No chip on a select: the pull-up answers.
  Mlx90393 absent(board, 5);
  EXPECT_EQ(absent.exit_mode(), Answer::kNoAnswer);
}

// A frame the sampler encodes, as the host decodes it.
struct Decoded {
  protocol::FrameHeader h;
  protocol::SensorSample s[protocol::kMaxSensors];
};
Decoded decode(const uint8_t* wire, size_t n) {
  Decoded d;
  uint8_t raw[protocol::kMaxRawFrame];
  const long r = protocol::cobs_decode(wire, n - 1, raw, sizeof raw);
  EXPECT_GT(r, 0);
  EXPECT_EQ(protocol::unpack_frame(raw, static_cast<size_t>(r), d.h, d.s), protocol::Unpacked::kOk);
  return d;
}

class SamplerTest : public ::testing::Test {
 protected:
  SamplerTest() : board(kUnitSensors), sampler(board, board, config()) {}
  static SamplerConfig config() {
    SamplerConfig c;
    c.unit_id = 2;
    bool ok = false;
    c.settings = settings_for_rate(16, kUnitSensors, ok);
    c.verify_every = 1;
    return c;
  }
  Decoded frame_at(uint64_t t_us) {
    for (int i = 0; i < kUnitSensors; ++i) board.chip(i).set_field(10.0 * i, -20.0 * i, 5000.0 + i, 30.0 + i);
    board.set_time_us(t_us);
    uint8_t wire[protocol::kMaxWireFrame];
    const size_t n = sampler.sample(wire, sizeof wire);
    EXPECT_GT(n, 0u);
    return decode(wire, n);
  }
  EmulatedBoard board;
  Sampler sampler;
};

TEST_F(SamplerTest, AFrameCarriesEverySensorAtTheUnitsClock) {
  ASSERT_TRUE(sampler.init());
  const Decoded d = frame_at(5'000'000);
  EXPECT_EQ(d.h.unit_id, 2);
  EXPECT_EQ(d.h.seq, 0u);
  EXPECT_EQ(d.h.t_us, 5'000'000u);
  EXPECT_EQ(d.h.flags, protocol::kFlagBoot);
  EXPECT_EQ(d.h.sensor_count, kUnitSensors);
  EXPECT_EQ(d.h.rate_hz, 16);
  // The conversion was waited out with the margin.
  EXPECT_EQ(board.now_us(), 5'000'000u + conversion_wait_us(config().settings));
  // As the host converts it.
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  acquisition::serial::DecodedFrame df;
  df.header = d.h;
  for (int i = 0; i < kUnitSensors; ++i) df.samples[i] = d.s[i];
  const auto c = acquisition::serial::convert_frame(df, rig, SensorModel{}, 5.0, "test");
  ASSERT_TRUE(c.ok) << c.message;
  EXPECT_EQ(c.frame.unit, "elbow_d");
  for (int i = 0; i < kUnitSensors; ++i) {
    EXPECT_NEAR(c.frame.readings[i].b_uT.x(), 10.0 * i, 0.075 + 1e-9);
    EXPECT_NEAR(c.frame.readings[i].b_uT.z(), 5000.0 + i, 0.121 + 1e-9);
    EXPECT_NEAR(c.frame.readings[i].temp_C, 30.0 + i, 0.012);
  }
  EXPECT_EQ(frame_at(5'062'500).h.flags, 0);
  EXPECT_EQ(frame_at(5'200'000).h.flags & protocol::kFlagOverrun, protocol::kFlagOverrun);
}

TEST_F(SamplerTest, ASensorThatResetsIsConfiguredAgainWithinTheFrame) {
  ASSERT_TRUE(sampler.init());
  frame_at(0);
  board.chip(3).reset_by_itself();
  const Decoded d = frame_at(62'500);
  EXPECT_EQ(d.h.flags & protocol::kFlagReinitialised, protocol::kFlagReinitialised);
  EXPECT_EQ(d.h.flags & protocol::kFlagSensorFault, 0);
  EXPECT_TRUE(protocol::sample_valid(d.s[3]));
  EXPECT_EQ(board.chip(3).reg(mlx::kReg2), mlx::reg2_value(config().settings));
  EXPECT_EQ(sampler.reinitialisations(), 1u);
}

TEST_F(SamplerTest, AFlippedRegisterIsFoundAndMended) {
  ASSERT_TRUE(sampler.init());
  board.chip(0).flip_register_bit(mlx::kReg0, 4);  // GAIN_SEL 7 → 6: every count off by 4/3
  // verify_every 1: sensor k is read back at frame k, and configured anew
  // before that frame's measurement.
  const Decoded d = frame_at(0);
  EXPECT_EQ(board.chip(0).reg(mlx::kReg0), mlx::reg0_value(config().settings));
  EXPECT_EQ(d.h.flags & protocol::kFlagReinitialised, protocol::kFlagReinitialised);
  EXPECT_EQ(mlx::signed_count(d.s[0].z, 0), 20661);  // 5000 µT at 0.242 µT/LSB: GAIN_SEL 7 again
  EXPECT_EQ(sampler.reinitialisations(), 1u);
}

TEST_F(SamplerTest, ASensorThatStopsAnsweringIsMarkedAndRetried) {
  ASSERT_TRUE(sampler.init());
  board.chip(7).stop_answering(true);
  Decoded d = frame_at(0);
  EXPECT_EQ(d.h.flags & protocol::kFlagSensorFault, protocol::kFlagSensorFault);
  EXPECT_FALSE(protocol::sample_valid(d.s[7]));
  EXPECT_EQ(d.s[7].status, mlx::kNoAnswer);
  for (int i = 0; i < kUnitSensors; ++i) {
    if (i != 7) {
      EXPECT_TRUE(protocol::sample_valid(d.s[i])) << i;
    }
  }
  // The host refuses the frame, naming the sensor.
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  acquisition::serial::DecodedFrame df;
  df.header = d.h;
  for (int i = 0; i < kUnitSensors; ++i) df.samples[i] = d.s[i];
  const auto c = acquisition::serial::convert_frame(df, rig, SensorModel{}, 0.0, "test");
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.reason, "sensor fault");
  EXPECT_NE(c.message.find("sensor 7 status 0xFF"), std::string::npos) << c.message;
  // Back again: configured anew and measured.
  board.chip(7).stop_answering(false);
  d = frame_at(62'500);
  EXPECT_TRUE(protocol::sample_valid(d.s[7]));
  EXPECT_EQ(d.h.flags & protocol::kFlagReinitialised, protocol::kFlagReinitialised);
}

}  // namespace
}  // namespace magdot::firmware

// The host's end of the serial link: the stream decoder's resynchronisation
// after corrupt, truncated and garbage bytes, and the units' clocks on one
// time base however far they drift.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "acquisition/serial/stream_decoder.h"
#include "acquisition/serial/unit_clocks.h"

namespace magdot::acquisition::serial {
namespace {

std::vector<uint8_t> wire_frame(uint32_t seq) {
  protocol::FrameHeader h;
  h.unit_id = 1;
  h.seq = seq;
  h.t_us = seq * 62500ull;
  h.sensor_count = 10;
  h.rate_hz = 16;
  protocol::SensorSample s[protocol::kMaxSensors];
  for (int i = 0; i < 10; ++i) s[i] = protocol::SensorSample{0x03, uint16_t(seq + i), 0, uint16_t(0x100 * i), 46244};
  std::vector<uint8_t> w(protocol::kMaxWireFrame);
  w.resize(protocol::encode_frame(h, s, w.data(), w.size()));
  return w;
}

struct Collected {
  std::vector<uint32_t> seqs;
  StreamDecoder decoder{[this](const DecodedFrame& d) { seqs.push_back(d.header.seq); }, false};
  void feed(const std::vector<uint8_t>& b) { decoder.feed(b.data(), b.size()); }
};

TEST(StreamDecoder, CorruptionCostsOnlyTheFrameItHits) {
  Collected c;
  std::mt19937 rng(3);
  std::vector<uint32_t> expected;
  long flipped_frames = 0;
  for (uint32_t seq = 0; seq < 2000; ++seq) {
    std::vector<uint8_t> w = wire_frame(seq);
    if (seq % 10 == 3) {  // one bit of one byte, anywhere in the frame (its delimiter too)
      w[rng() % w.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
      ++flipped_frames;
    } else {
      expected.push_back(seq);
    }
    // In pieces of any size, as a tty delivers them.
    for (size_t at = 0; at < w.size();) {
      const size_t n = std::min(w.size() - at, size_t(1 + rng() % 40));
      c.decoder.feed(w.data() + at, n);
      at += n;
    }
  }
  // A flipped delimiter merges two frames into one bad one: the neighbour
  // is lost too, never a good frame delivered wrong.
  for (uint32_t s : c.seqs) EXPECT_NE(s % 10, 3u) << s;
  EXPECT_GE(c.seqs.size(), expected.size() - 20);
  EXPECT_LE(c.seqs.size(), expected.size());
  const auto& k = c.decoder.counts();
  EXPECT_EQ(k.frames, c.seqs.size());
  EXPECT_EQ(k.crc_errors + k.malformed + k.overlong, k.resyncs);
  // A bit flipped to 0x00 splits its frame in two bad pieces.
  EXPECT_GE(k.resyncs, static_cast<uint64_t>(flipped_frames) - 20);
  EXPECT_LE(k.resyncs, static_cast<uint64_t>(flipped_frames) + 20);
}

TEST(StreamDecoder, GarbageTruncationAndJoiningMidStreamResyncOnTheNextFrame) {
  Collected c;
  std::mt19937 rng(5);
  std::vector<uint8_t> garbage(5000);
  for (auto& b : garbage) b = static_cast<uint8_t>(rng() % 255 + 1);  // no delimiter: an overlong run
  c.feed(garbage);
  c.feed({0});
  c.feed(wire_frame(1));
  std::vector<uint8_t> cut = wire_frame(2);
  cut.resize(cut.size() / 2);  // truncated: the rest never came
  cut.push_back(0);
  c.feed(cut);
  c.feed(wire_frame(3));
  ASSERT_EQ(c.seqs, (std::vector<uint32_t>{1, 3}));
  EXPECT_EQ(c.decoder.counts().overlong, 1u);
  EXPECT_EQ(c.decoder.counts().resyncs, 2u);

  // Opened in the middle of a frame: its tail is skipped, not an error.
  Collected late;
  late.decoder = StreamDecoder([&](const DecodedFrame& d) { late.seqs.push_back(d.header.seq); }, true);
  std::vector<uint8_t> tail = wire_frame(7);
  tail.erase(tail.begin(), tail.begin() + 30);
  late.feed(tail);
  late.feed(wire_frame(8));
  EXPECT_EQ(late.seqs, (std::vector<uint32_t>{8}));
  EXPECT_EQ(late.decoder.counts().resyncs, 0u);
}

// Two units 200 ppm apart over ten minutes, received with a jittery delay,
// now and then held up, two seconds of them in one burst: after the first second each frame lands on the
// reference's time base within 2.5 ms (the host's jitter, magnified by the
// speed-up, while the fit learns), within 0.5 ms after a minute. Without the fit their stamps part by 120 ms, far
// beyond the half period (31 ms at 16 Hz) that pairing allows.
TEST(UnitClocks, TwoUnitsTwoHundredPpmApartStayPairedForTenMinutes) {
  UnitClocks clocks;
  std::mt19937 rng(11);
  std::exponential_distribution<double> delay(1.0 / 0.0005);  // 0.5 ms on average
  std::uniform_real_distribution<double> u(0, 1);
  const double period = 1.0 / 16, speed = 10.0;  // an emulator at 10×: the host sees time 10× faster
  const double drift_a = 50e-6, drift_b = -150e-6, offset_a = 3.0, offset_b = 1234.5;
  double worst = 0, worst_settled = 0, worst_raw = 0;
  for (int k = 0; k < 16 * 600; ++k) {
    const double t = k * period;
    const uint64_t a_us = std::llround((t + offset_a) * (1 + drift_a) * 1e6);
    const uint64_t b_us = std::llround((t + offset_b) * (1 + drift_b) * 1e6);
    // A stall of the host: two seconds of frames wait in the port's buffer and come at once.
    auto host = [&] { return (t > 100 && t < 102 ? 102 : t) / speed + delay(rng) + (u(rng) < 0.01 ? 0.05 : 0.0); };
    const double ta = clocks.align("a", a_us, host());
    const double tb = clocks.align("b", b_us, host());
    if (k > 16) worst = std::max(worst, std::abs(tb - ta));
    if (k > 16 * 60) worst_settled = std::max(worst_settled, std::abs(tb - ta));
    // A host that only took away each unit's starting offset.
    worst_raw = std::max(worst_raw, std::abs((b_us * 1e-6 - offset_b) - (a_us * 1e-6 - offset_a)));
  }
  EXPECT_EQ(clocks.reference(), "a");
  EXPECT_LT(worst, 0.0025) << "s between the two units' times of one instant";
  EXPECT_LT(worst_settled, 0.0005) << "s, after the first minute";
  EXPECT_GT(worst_raw, 0.5 * period) << "the stamps alone part by more than pairing allows";
  EXPECT_NEAR(clocks.drift_ppm("b"), (drift_b - drift_a) * 1e6, 5.0);
}

}  // namespace
}  // namespace magdot::acquisition::serial

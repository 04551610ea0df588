// TimeOrderBuffer: unit streams interleaved in blocks come out in time order.
#include <gtest/gtest.h>

#include "pipeline/time_order.h"

namespace magdot::pipeline {
namespace {

UnitFrame frame(const std::string& unit, double t) {
  UnitFrame f;
  f.unit = unit;
  f.t_s = t;
  return f;
}

TEST(TimeOrderBuffer, BlocksOfEachUnitComeOutInTimeOrder) {
  std::vector<std::pair<std::string, double>> out;
  TimeOrderBuffer b({"p", "d"}, 0.0, 1000, [&](const UnitFrame& f) { out.emplace_back(f.unit, f.t_s); });
  // Ten frames of p, then ten of d offset by 1 ms, as a reader may take them.
  for (int i = 0; i < 10; ++i) b.push(frame("p", i * 0.1));
  EXPECT_TRUE(out.empty());  // d has not shown up: nothing can go yet
  for (int i = 0; i < 10; ++i) b.push(frame("d", i * 0.1 + 0.001));
  b.flush();
  ASSERT_EQ(out.size(), 20u);
  for (size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].first, i % 2 ? "d" : "p") << i;
    if (i > 0) {
      EXPECT_GE(out[i].second, out[i - 1].second);
    }
  }
  EXPECT_EQ(b.late(), 0);
}

TEST(TimeOrderBuffer, AQuietUnitDoesNotHoldTheOthersForever) {
  long n = 0;
  TimeOrderBuffer b({"p", "d"}, 0.0, 5, [&](const UnitFrame&) { ++n; });
  for (int i = 0; i < 8; ++i) b.push(frame("p", i));
  EXPECT_EQ(n, 3);  // held at most five
  EXPECT_EQ(b.pending(), 5u);
  b.push(frame("d", 0.5));  // a straggler, older than what went out
  b.flush();
  EXPECT_EQ(n, 9);
  EXPECT_EQ(b.late(), 1);
}

TEST(TimeOrderBuffer, OtherUnitsPassStraightThrough) {
  long n = 0;
  TimeOrderBuffer b({"p", "d"}, 0.0, 100, [&](const UnitFrame&) { ++n; });
  b.push(frame("p", 1));
  b.push(frame("x", 2));
  EXPECT_EQ(n, 1);
}

TEST(TimeOrderBuffer, TheWindowWaitsForFramesThatComeBehind) {
  std::vector<double> out;
  TimeOrderBuffer b({"p"}, 0.3, 1000, [&](const UnitFrame& f) { out.push_back(f.t_s); });
  for (double t : {0.0, 0.1, 0.3, 0.2, 0.4, 0.6, 0.5}) b.push(frame("p", t));
  EXPECT_EQ(out, (std::vector<double>{0.0, 0.1, 0.2, 0.3}));
  b.flush();
  EXPECT_EQ(out, (std::vector<double>{0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6}));
  EXPECT_EQ(b.late(), 0);
}

TEST(TimeOrderBuffer, WithoutAUnitListItLearnsTheUnits) {
  std::vector<std::string> out;
  // The window also covers a unit whose first frame comes after others'.
  TimeOrderBuffer b({}, 1.0, 100, [&](const UnitFrame& f) { out.push_back(f.unit); });
  b.push(frame("p", 1));
  b.push(frame("p", 2));
  b.push(frame("d", 1.5));
  b.flush();
  EXPECT_EQ(out, (std::vector<std::string>{"p", "d", "p"}));
  EXPECT_EQ(b.late(), 0);
}

}  // namespace
}  // namespace magdot::pipeline

#include "body_model/cadence.h"

#include <gtest/gtest.h>

namespace magdot::body_model {
namespace {

using Clock = Cadence::Clock;
using std::chrono::milliseconds;

const std::vector<std::string> kJoints{"hip", "knee", "ankle"};

// Frame k of every joint at 50 Hz, in the order given.
void frame(Cadence& c, uint64_t k, const std::vector<std::string>& order, Clock::time_point now, uint64_t session = 7) {
  for (const auto& j : order) c.reading(j, 0.02 * double(k), session, k, now);
}

TEST(Cadence, OneBeatPerFrameOfThePacingJointWhateverTheOrder) {
  Cadence c(kJoints, 0.1);
  const auto t0 = Clock::now();
  // The other joints' frames run ahead of the pacing joint's, and behind.
  frame(c, 0, {"knee", "hip"}, t0);
  EXPECT_FALSE(c.due(t0));  // the ankle has not reached frame 0
  frame(c, 0, {"ankle"}, t0);
  frame(c, 1, {"knee", "ankle"}, t0);
  auto b = c.due(t0);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->seq, 0u);
  EXPECT_EQ(b->session, 7u);
  EXPECT_DOUBLE_EQ(b->t_s, 0.0);
  EXPECT_FALSE(c.due(t0));  // frame 1 waits for the pacing joint
  frame(c, 1, {"hip"}, t0);
  frame(c, 2, {"hip"}, t0);
  b = c.due(t0);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->seq, 1u);
  EXPECT_FALSE(c.due(t0));
}

TEST(Cadence, ABeatWaitsAtMostMaxWaitForASlowJoint) {
  Cadence c(kJoints, 0.1);
  const auto t0 = Clock::now();
  frame(c, 0, {"hip", "knee"}, t0);
  EXPECT_FALSE(c.due(t0 + milliseconds(90)));
  const auto b = c.due(t0 + milliseconds(110));
  ASSERT_TRUE(b);
  EXPECT_EQ(b->seq, 0u);
  // The ankle's late frame 0 makes no second beat.
  frame(c, 0, {"ankle"}, t0 + milliseconds(120));
  EXPECT_FALSE(c.due(t0 + milliseconds(400)));
}

TEST(Cadence, AQuietPacingJointIsNumberedOnByItsFramePeriod) {
  Cadence c(kJoints, 0.1);
  auto now = Clock::now();
  for (uint64_t k = 0; k < 2; ++k) {
    frame(c, k, kJoints, now);
    ASSERT_TRUE(c.due(now));
  }
  // The hip goes quiet; the others go on to frame 10. Silent for less than
  // kPacingQuiet, it is only late: no beat yet.
  for (uint64_t k = 2; k <= 10; ++k) frame(c, k, {"knee", "ankle"}, now);
  EXPECT_FALSE(c.due(now + milliseconds(150)));
  const auto quiet = now + Cadence::kPacingQuiet + milliseconds(10);
  const auto b = c.due(quiet);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->seq, 10u);
  EXPECT_NEAR(b->t_s, 0.2, 1e-12);
  EXPECT_EQ(b->session, 7u);
  // Quiet now, the hip is numbered on every max_wait, not every kPacingQuiet.
  for (uint64_t k = 11; k <= 15; ++k) frame(c, k, {"knee", "ankle"}, quiet);
  EXPECT_FALSE(c.due(quiet + milliseconds(50)));
  const auto b2 = c.due(quiet + milliseconds(110));
  ASSERT_TRUE(b2);
  EXPECT_EQ(b2->seq, 15u);
  // The hip's own frames after it resume the numbering; earlier ones are past.
  now = quiet + milliseconds(200);
  frame(c, 9, {"hip"}, now);
  frame(c, 16, kJoints, now);
  const auto next = c.due(now);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->seq, 16u);
  EXPECT_FALSE(c.due(now + milliseconds(500)));
}

// The pacing joint's angles coming later than the others' by more than
// max_wait but less than kPacingQuiet (seen at full speed): every frame of
// it still makes its own beat, in order, none passed over.
TEST(Cadence, ALatePacingJointStillMakesItsOwnBeats) {
  Cadence c(kJoints, 0.1);
  auto now = Clock::now();
  frame(c, 0, kJoints, now);
  ASSERT_EQ(c.due(now)->seq, 0u);
  for (uint64_t k = 1; k <= 20; ++k) frame(c, k, {"knee", "ankle"}, now);
  for (int ms = 50; ms <= 400; ms += 50) EXPECT_FALSE(c.due(now + milliseconds(ms))) << ms << " ms";
  now += milliseconds(400);
  std::vector<uint64_t> beats;
  for (uint64_t k = 1; k <= 20; ++k) {
    frame(c, k, {"hip"}, now);
    while (const auto b = c.due(now)) beats.push_back(b->seq);
  }
  ASSERT_EQ(beats.size(), 20u);
  for (uint64_t k = 1; k <= 20; ++k) EXPECT_EQ(beats[k - 1], k);
}

// At the stream's start too: the pacing joint's silence counts from the
// first reading of any joint.
TEST(Cadence, APacingJointLateAtTheStartStillMakesTheFirstBeats) {
  Cadence c(kJoints, 0.1);
  const auto t0 = Clock::now();
  for (uint64_t k = 0; k <= 5; ++k) frame(c, k, {"knee", "ankle"}, t0);
  EXPECT_FALSE(c.due(t0 + milliseconds(300)));
  for (uint64_t k = 0; k <= 5; ++k) frame(c, k, {"hip"}, t0 + milliseconds(300));
  for (uint64_t k = 0; k <= 5; ++k) EXPECT_EQ(c.due(t0 + milliseconds(300))->seq, k);
  // Never coming, it is taken for quiet after kPacingQuiet.
  Cadence d(kJoints, 0.1);
  for (uint64_t k = 0; k <= 5; ++k) frame(d, k, {"knee", "ankle"}, t0);
  EXPECT_FALSE(d.due(t0 + Cadence::kPacingQuiet - milliseconds(10)));
  EXPECT_EQ(d.due(t0 + Cadence::kPacingQuiet + milliseconds(10))->seq, 5u);
}

TEST(Cadence, ANewSessionStartsAfresh) {
  Cadence c(kJoints, 0.1);
  const auto now = Clock::now();
  frame(c, 100, kJoints, now, 1);
  ASSERT_EQ(c.due(now)->seq, 100u);
  c.restart();
  frame(c, 0, kJoints, now, 2);
  const auto b = c.due(now);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->seq, 0u);
  EXPECT_EQ(b->session, 2u);
}

TEST(Cadence, HoldsABoundedNumberOfBeats) {
  Cadence c(kJoints, 10.0);
  const auto now = Clock::now();
  for (uint64_t k = 0; k < Cadence::kMaxPending + 5; ++k) frame(c, k, {"hip", "knee"}, now);
  size_t out = 0;
  while (c.due(now)) ++out;
  EXPECT_EQ(out, 5u);
}

}  // namespace
}  // namespace magdot::body_model

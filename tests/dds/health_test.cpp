// `magdot health`'s verdict on a status sample, and the verb on a domain
// where the service is not running.
#include <gtest/gtest.h>
#include <unistd.h>

#include "dds/status.h"
#include "support/test_support.h"

namespace magdot::dds {
namespace {

msg::Status status_at(int64_t stamp_ns) {
  msg::Status s;
  s.service("tracking");
  s.stamp_ns(stamp_ns);
  s.received(100);
  s.published(100);
  return s;
}

TEST(Health, AFreshStatusWithoutLossIsHealthy) {
  const int64_t now = 1'000'000'000'000;
  const Health h = assess_health(status_at(now - 2'000'000'000), now, 5.0);
  EXPECT_TRUE(h.healthy) << h.reason;
  EXPECT_NEAR(h.age_s, 2.0, 1e-9);
}

TEST(Health, AStaleStatusOrALossIsNot) {
  const int64_t now = 1'000'000'000'000;
  Health h = assess_health(status_at(now - 6'000'000'000), now, 5.0);
  EXPECT_FALSE(h.healthy);
  EXPECT_NE(h.reason.find("stale"), std::string::npos) << h.reason;
  msg::Status lost = status_at(now);
  lost.lost(3);
  h = assess_health(lost, now, 5.0);
  EXPECT_FALSE(h.healthy);
  EXPECT_EQ(h.reason, "lost=3 dropped=0");
  msg::Status dropped = status_at(now);
  dropped.dropped(1);
  EXPECT_FALSE(assess_health(dropped, now, 5.0).healthy);
}

TEST(Health, AServiceThatIsNotRunningFailsTheCheckInOneLine) {
  const std::string domain = std::to_string(200 + ::getpid() % 30);
  const test::RunResult r = test::run_magdot({"health", "tracking", "--timeout", "1", "--domain", domain});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "magdot: tracking: no status within 1 s\n");
}

}  // namespace
}  // namespace magdot::dds

// The DDS helper with real Fast DDS participants on this host: topics carry
// every sample of a stream in order, late joiners get the latched
// calibration, and conversions refuse what does not fit the rig.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "common/error.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/service.h"
#include "dds/status.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include "magdot_idl/magdotPubSubTypes.h"
#include "support/test_support.h"

namespace magdot::dds {
namespace {

using std::chrono::milliseconds;

// A domain of its own per test process, so parallel test runs do not meet.
int test_domain() { return 100 + static_cast<int>(::getpid() % 100); }

TEST(Dds, LatchedCalibrationReachesALateJoiner) {
  Node a("test-a", test_domain());
  Writer<msg::CalibrationDocPubSubType> w(a, kCalibrationTopic, Durability::kLatched);
  msg::CalibrationDoc doc;
  doc.rig("elbow");
  doc.source("cal.yaml");
  doc.yaml(std::string(20000, 'x'));  // larger than one small buffer
  ASSERT_TRUE(w.write(doc));
  Node b("test-b", test_domain());
  Reader<msg::CalibrationDocPubSubType> r(b, kCalibrationTopic, Durability::kLatched);
  const auto got = r.pop(milliseconds(10000));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->yaml().size(), 20000u);
  EXPECT_EQ(got->source(), "cal.yaml");
}

TEST(Dds, StreamDeliversEverySampleInOrder) {
  Node a("test-a", test_domain()), b("test-b", test_domain());
  Writer<msg::UnitFramePubSubType> w(a, kRawTopic);
  Reader<msg::UnitFramePubSubType> r(b, kRawTopic);
  ASSERT_TRUE(w.wait_for_readers(1, milliseconds(10000)));
  constexpr int kN = 3000;
  for (int i = 0; i < kN; ++i) {
    msg::UnitFrame f;
    f.unit(i % 2 ? "elbow_d" : "elbow_p");
    f.seq(i);
    f.readings().resize(10);
    ASSERT_TRUE(w.write(f));
  }
  for (int i = 0; i < kN; ++i) {
    const auto f = r.pop(milliseconds(10000));
    ASSERT_TRUE(f.has_value()) << "sample " << i;
    EXPECT_EQ(f->seq(), static_cast<uint64_t>(i));
  }
  EXPECT_EQ(r.received(), kN);
  EXPECT_EQ(r.lost(), 0);
}

TEST(SequenceGaps, CountsWhatNeverCameNotWhatCameLate) {
  SequenceGaps g;
  for (unsigned long long s : {0, 1, 3, 2, 4, 7}) EXPECT_TRUE(g.feed("a", 1, s));  // 2 late, 5 and 6 missing
  g.feed("b", 1, 10);
  EXPECT_EQ(g.missing(), 2u);
  EXPECT_EQ(g.reordered(), 1u);
  EXPECT_EQ(g.joined_after(), 10u);  // b's stream was running before this reader came
  // The source restarted: a new session numbers from 0 again; the old
  // session's account is kept, the new one starts clean.
  g.feed("a", 2, 0);
  g.feed("a", 2, 1);
  EXPECT_EQ(g.missing(), 2u);
  EXPECT_EQ(g.sessions(), 3u);  // a's two, b's one
}

TEST(SequenceGaps, RefusesJumpsNoSourceCouldMake) {
  SequenceGaps g;
  const auto t0 = SequenceGaps::Clock::now();
  ASSERT_TRUE(g.feed("a", 1, 0, t0));
  EXPECT_FALSE(g.feed("a", 1, 1'000'000'000, t0 + milliseconds(20)));
  EXPECT_FALSE(g.feed("a", 1, ~0ull, t0 + milliseconds(20)));  // near 2^64: no wrap-around
  EXPECT_EQ(g.missing(), 0u);
  // A real loss of a few frames stays a gap.
  ASSERT_TRUE(g.feed("a", 1, 6, t0 + milliseconds(40)));
  EXPECT_EQ(g.missing(), 5u);
  // After a long silence a large, plausible jump is a gap too.
  ASSERT_TRUE(g.feed("a", 1, 6 + 300'000, t0 + std::chrono::seconds(10)));
  EXPECT_EQ(g.missing(), 5u + 299'999u);
}

TEST(Counters, EverySampleInOneBucket) {
  Counters c;
  c.received = 10;
  c.published = 6;
  c.consumed = 1;
  c.refuse("test", "readings", "a partial frame");
  c.dropped_by["at stop"] = 1;
  c.lost_after["unpaired"] = 1;
  c.lost_before["gap"] = 3;  // never received: outside the balance
  EXPECT_EQ(c.unaccounted(), 0);
  EXPECT_EQ(c.lost(), 4u);
  const std::string line = format_counters("test", c);
  EXPECT_NE(line.find("refused=1"), std::string::npos) << line;
  EXPECT_NE(line.find("refused.readings=1"), std::string::npos) << line;
  EXPECT_NE(line.find("lost.gap=3"), std::string::npos) << line;
  EXPECT_NE(line.find("unaccounted=0"), std::string::npos) << line;
  c.received = 11;
  EXPECT_EQ(c.unaccounted(), 1);
}

// A stop never waits for a reader that does not take: a recorder that is
// stopped (SIGSTOP) acknowledges nothing, and what it had not acknowledged
// by the deadline is counted.
TEST(Dds, CloseCountsWhatNoReaderAcknowledged) {
  const std::string d = std::to_string(test_domain());
  test::Process echo("magdot", {"echo", kRawTopic, "--domain", d, "--timeout", "120", "--out", "/dev/null"});
  Node a("test-a", test_domain());
  Writer<msg::UnitFramePubSubType> w(a, kRawTopic);
  ASSERT_TRUE(w.wait_for_readers(1, milliseconds(20000)));
  msg::UnitFrame f;
  f.unit("elbow_p");
  f.readings().resize(10);
  ASSERT_TRUE(w.write(f));
  ASSERT_TRUE(w.flush(milliseconds(20000)));  // an answering reader acknowledges
  // All of this within the stopped reader's lease (kLeaseDuration, 1 s at
  // the least after its last announcement), after which it would be taken
  // for dead and unmatched: about 0.3 s.
  ASSERT_TRUE(echo.pause());
  // The history holds kStreamDepth unacknowledged samples of an instance;
  // beyond that a write waits its patience, then gives the sample up, counted.
  constexpr milliseconds kPatience{150};
  w.set_patience(kPatience);
  for (int i = 0; i < kStreamDepth; ++i) EXPECT_TRUE(w.write(f)) << i;
  const auto t_write = std::chrono::steady_clock::now();
  EXPECT_FALSE(w.write(f));
  EXPECT_GE(std::chrono::steady_clock::now() - t_write, kPatience);
  EXPECT_EQ(w.unsent(), 1);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(w.close(kPatience), kStreamDepth);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
  echo.signal(SIGCONT);
  EXPECT_EQ(echo.finish(true).exit_code, 0);
}

// FASTRTPS_DEFAULT_PROFILES_FILE reaches the participant: the shipped
// example profile's unicast-only discovery and lease take effect. (Each test
// runs in a process of its own, so the variable is read afresh.)
TEST(Dds, ProfileFileSetsTheParticipant) {
  const test::EnvForScope profile("FASTRTPS_DEFAULT_PROFILES_FILE", MAGDOT_SOURCE_DIR "/deploy/profiles/initial_peers.xml");
  Node n("test-profile", test_domain());
  const auto qos = n.participant()->get_qos();
  const auto& b = qos.wire_protocol().builtin;
  ASSERT_EQ(b.initialPeersList.size(), 1u);
  EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::ip_to_string(*b.initialPeersList.begin()), "127.0.0.1");
  EXPECT_EQ(b.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_TRUE(b.metatrafficMulticastLocatorList.empty());
  EXPECT_EQ(b.discovery_config.leaseDuration.seconds, 5);  // the profile's, not the project's default
  EXPECT_EQ(qos.name().to_string(), "test-profile");     // the node still names itself
}

TEST(Dds, WithoutAProfileTheProjectLeaseApplies) {
  Node n("test-default", test_domain());
  const auto& d = n.participant()->get_qos().wire_protocol().builtin.discovery_config;
  EXPECT_DOUBLE_EQ(d.leaseDuration.to_ns() * 1e-6, static_cast<double>(kLeaseDuration.count()));
  EXPECT_DOUBLE_EQ(d.leaseDuration_announcementperiod.to_ns() * 1e-6, static_cast<double>(kAnnouncementPeriod.count()));
}

// The transports a node's participant was given.
struct Transports {
  bool builtin = false;  // Fast DDS's own (UDP and shared memory)
  int udp = 0, shm = 0, other = 0;
  std::vector<std::string> udp_whitelist;  // the first UDP transport's
  uint32_t udp_receive_buffer = 0;         // the first UDP transport's
};

Transports transports_of(const Node& n) {
  namespace rtps = eprosima::fastdds::rtps;
  Transports t;
  const auto qos = n.participant()->get_qos();
  t.builtin = qos.transport().use_builtin_transports;
  for (const auto& d : qos.transport().user_transports) {
    if (const auto* u = dynamic_cast<const rtps::UDPv4TransportDescriptor*>(d.get())) {
      if (t.udp++ == 0) {
        t.udp_whitelist = u->interfaceWhiteList;
        t.udp_receive_buffer = u->receiveBufferSize;
      }
    } else if (dynamic_cast<const rtps::SharedMemTransportDescriptor*>(d.get())) {
      ++t.shm;
    } else {
      ++t.other;
    }
  }
  return t;
}

// Without a profile, Fast DDS's own transports (UDP and shared memory);
// MAGDOT_TRANSPORT=udp leaves UDP alone.
TEST(Dds, WithoutAProfileMagdotTransportUdpLeavesUdpAlone) {
  const test::EnvForScope no_profile("FASTRTPS_DEFAULT_PROFILES_FILE", std::nullopt);  // before this process's first node
  std::optional<test::EnvForScope> transport(std::in_place, "MAGDOT_TRANSPORT", std::nullopt);
  EXPECT_TRUE(transports_of(Node("test-default", test_domain())).builtin);
  transport.emplace("MAGDOT_TRANSPORT", "udp");
  const Transports t = transports_of(Node("test-udp", test_domain()));
  EXPECT_FALSE(t.builtin);
  EXPECT_EQ(t.udp, 1);
  EXPECT_EQ(t.shm, 0);
  EXPECT_EQ(t.other, 0);
}

// A profile's own transports stand (the suite's: UDP on 127.0.0.1 and
// shared memory); MAGDOT_TRANSPORT=udp takes shared memory out of them and
// keeps the profile's UDP; any other value is refused, named.
TEST(Dds, MagdotTransportUdpTakesSharedMemoryOutOfAProfile) {
  const test::EnvForScope suite("FASTRTPS_DEFAULT_PROFILES_FILE", MAGDOT_SOURCE_DIR "/tests/support/fastdds_loopback.xml");
  std::optional<test::EnvForScope> transport(std::in_place, "MAGDOT_TRANSPORT", std::nullopt);
  const Transports profile = transports_of(Node("test-profile", test_domain()));
  EXPECT_FALSE(profile.builtin);
  EXPECT_EQ(profile.udp, 1);
  EXPECT_EQ(profile.shm, 1);
  transport.emplace("MAGDOT_TRANSPORT", "udp");
  const Transports udp = transports_of(Node("test-udp", test_domain()));
  EXPECT_FALSE(udp.builtin);
  EXPECT_EQ(udp.udp, 1);
  EXPECT_EQ(udp.shm, 0);
  EXPECT_EQ(udp.udp_whitelist, std::vector<std::string>{"127.0.0.1"});
  transport.emplace("MAGDOT_TRANSPORT", "tcp");
  try {
    Node bad("test-tcp", test_domain());
    ADD_FAILURE() << "MAGDOT_TRANSPORT=tcp accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MAGDOT_TRANSPORT"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'tcp'"), std::string::npos) << e.what();
  }
}

// The receive buffers of this process's UDP sockets, as the kernel holds
// them (SO_RCVBUF: twice what was granted).
std::vector<int> udp_receive_buffers() {
  std::vector<int> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) {
    const int fd = std::atoi(e.path().filename().c_str());
    int type = 0, size = 0;
    socklen_t len = sizeof type;
    sockaddr_storage addr{};
    socklen_t alen = sizeof addr;
    if (::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &alen) != 0 || addr.ss_family != AF_INET) continue;
    len = sizeof size;
    if (::getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, &len) == 0) out.push_back(size);
  }
  return out;
}

// The most Linux grants a socket's receive buffer (net.core.rmem_max; 0
// when unread).
long receive_buffer_limit() {
  long bytes = 0;
  std::ifstream("/proc/sys/net/core/rmem_max") >> bytes;
  return bytes;
}

// Every UDP transport of a profile (here the suite's, shared memory taken
// out) asks for kUdpReceiveBufferBytes, and its receiving sockets get them,
// up to net.core.rmem_max: at Linux's default a reader of every stream overflowed.
TEST(Dds, UdpSocketsGetTheReceiveBufferTheBodyNeeds) {
  const test::EnvForScope suite("FASTRTPS_DEFAULT_PROFILES_FILE", MAGDOT_SOURCE_DIR "/tests/support/fastdds_loopback.xml");
  const test::EnvForScope udp("MAGDOT_TRANSPORT", "udp");
  const std::vector<int> before = udp_receive_buffers();
  Node n("test-buffers", test_domain());
  const Transports t = transports_of(n);
  ASSERT_EQ(t.udp, 1);
  ASSERT_EQ(t.shm + t.other, 0);
  EXPECT_EQ(t.udp_receive_buffer, kUdpReceiveBufferBytes);
  const long rmem_max = receive_buffer_limit();
  ASSERT_GT(rmem_max, 0);
  const int granted = 2 * static_cast<int>(std::min<long>(kUdpReceiveBufferBytes, rmem_max));
  const std::vector<int> after = udp_receive_buffers();
  ASSERT_GT(after.size(), before.size()) << "the participant opened no UDP socket";
  EXPECT_EQ(std::count(after.begin(), after.end(), granted) - std::count(before.begin(), before.end(), granted), 2)
      << "its two receiving sockets (discovery, data) should hold " << granted << " bytes";
}

// A peer whose DDS Security handshake does not finish is told of once,
// after kHandshakeStall, and only on a secured participant; one that
// authenticated, or left, is not.
TEST(DdsPeers, AHandshakeLeftPendingIsToldOnceAfterItsTime) {
  namespace rtps = eprosima::fastrtps::rtps;
  const rtps::RTPSParticipantAllocationAttributes allocation;
  auto seen = [&](Peers& peers, uint8_t id, const std::string& name, bool present = true) {
    rtps::ParticipantProxyData data(allocation);
    data.m_guid.guidPrefix.value[0] = id;
    data.m_guid.entityId = rtps::c_EntityId_RTPSParticipant;
    data.m_participantName = name;
    rtps::ParticipantDiscoveryInfo info(data);
    info.status = present ? rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT
                          : rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT;
    peers.on_participant_discovery(nullptr, std::move(info));
    return data.m_guid;
  };
  Peers secured(true), open(false);
  seen(secured, 1, "magdot-acquisition");
  const rtps::GUID_t authenticated = seen(secured, 2, "magdot-tracking");
  rtps::ParticipantAuthenticationInfo ok;
  ok.status = rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
  ok.guid = authenticated;
  secured.onParticipantAuthentication(nullptr, std::move(ok));
  seen(secured, 3, "magdot-echo");
  seen(secured, 3, "magdot-echo", false);
  seen(open, 1, "magdot-acquisition");
  const auto now = std::chrono::steady_clock::now();
  EXPECT_TRUE(secured.stalled_handshakes(now, kHandshakeStall).empty()) << "told before its time";
  const auto later = now + kHandshakeStall;
  EXPECT_EQ(secured.stalled_handshakes(later, kHandshakeStall), std::vector<std::string>{"magdot-acquisition"});
  EXPECT_TRUE(secured.stalled_handshakes(later, kHandshakeStall).empty()) << "told twice";
  EXPECT_TRUE(open.stalled_handshakes(later, kHandshakeStall).empty()) << "no handshake on an open participant";
  EXPECT_NE(secured.report(kRawTopic, 0).find("magdot-acquisition (authentication pending), magdot-tracking, "
                                              "magdot-echo (gone)"),
            std::string::npos)
      << secured.report(kRawTopic, 0);
}

// Linux holds a socket's receive buffer to net.core.rmem_max without a
// word: a participant whose UDP transports ask for more says so, once.
TEST(Dds, AReceiveBufferHeldBelowWhatWasAskedIsNamed) {
  const long rmem_max = receive_buffer_limit();
  ASSERT_GT(rmem_max, 0);
  auto echo_err = [](const std::string& profile) {
    const test::EnvForScope p("FASTRTPS_DEFAULT_PROFILES_FILE", profile.c_str());
    const test::EnvForScope udp("MAGDOT_TRANSPORT", "udp");
    const test::EnvForScope domain("MAGDOT_DOMAIN", std::to_string(test_domain()).c_str());
    return test::Process("magdot", {"echo", "magdot/status", "--timeout", "0.2", "--out", "/dev/null"})
        .finish(false, 60)
        .err;
  };
  const std::string note = "UDP receive buffers held to " + std::to_string(rmem_max) + " bytes by net.core.rmem_max";
  // The suite's profile: the default ask, kUdpReceiveBufferBytes.
  const std::string as_shipped = echo_err(MAGDOT_SOURCE_DIR "/tests/support/fastdds_loopback.xml");
  EXPECT_EQ(as_shipped.find(note) != std::string::npos, rmem_max < static_cast<long>(kUdpReceiveBufferBytes))
      << as_shipped;
  // A profile that asks for twice what Linux grants.
  std::ifstream in(MAGDOT_SOURCE_DIR "/tests/support/fastdds_loopback.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string type = "<type>UDPv4</type>";
  const std::string asked = std::to_string(2 * rmem_max);
  ASSERT_NE(xml.find(type), std::string::npos);
  xml.insert(xml.find(type) + type.size(), "<receiveBufferSize>" + asked + "</receiveBufferSize>");
  const std::string profile = test::scratch_dir("dds_buffers") + "/asks_more.xml";
  std::ofstream(profile) << xml;
  const std::string err = echo_err(profile);
  EXPECT_NE(err.find(note + " (asked for " + asked + ")"), std::string::npos) << err;
  EXPECT_EQ(err.find(note), err.rfind(note)) << "said more than once:\n" << err;
}

// The sockets this process's descriptors in `fd_dir` hold, as `ls -l` names them.
std::vector<std::string> sockets_in(const std::string& fd_dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(fd_dir)) {
    std::error_code ec;
    const std::string target = std::filesystem::read_symlink(e.path(), ec).string();
    if (!ec && target.rfind("socket:", 0) == 0) out.push_back(target);
  }
  return out;
}

// A process a test starts (a service, as a benchmark starts them) holds
// none of the test's DDS sockets: held, they stayed bound while it lived.
TEST(Dds, AProcessATestStartsHoldsNoneOfItsSockets) {
  Node n("test-inherit", test_domain());
  const std::vector<std::string> mine = sockets_in("/proc/self/fd");
  ASSERT_FALSE(mine.empty()) << "the participant opened no socket";
  test::Process child("/bin/sh", {"-c", "ls -l /proc/$$/fd"});
  const test::RunResult r = child.finish(false, 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& s : mine) EXPECT_EQ(r.out.find(s), std::string::npos) << s << " inherited:\n" << r.out;
}

// Waits until what `node` has seen of the others (Peers::report, for
// `topic`) holds `text`; false after 60 s.
bool report_comes_to(const Node& node, const std::string& topic, const std::string& text) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (node.peers().report(topic, 0).find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return true;
}

// Fast DDS 2.9's shared memory after a crash (node.cpp,
// choose_participant_index): a participant made after a process was killed
// takes none of the ports that process left behind, where Fast DDS alone
// takes the first again and can be left deaf to the peers that wrote there.
TEST(Dds, AParticipantMadeAfterACrashTakesNoPortTheDeadOneLeft) {
  if (!std::filesystem::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
  auto ports = [](const std::set<std::string>& entries) {  // the port segments alone
    std::set<std::string> out;
    for (const auto& e : entries)
      if (e.rfind("fastrtps_port", 0) == 0 && e.find('_', 13) == std::string::npos) out.insert(e);
    return out;
  };
  Node watcher("test-watcher", test_domain());
  const test::SharedMemoryLeftovers leftovers;
  test::Process dead(test::build_dir() + "/bin/magdot",
                     {"echo", "magdot/skeleton", "--domain", std::to_string(test_domain())});
  ASSERT_TRUE(report_comes_to(watcher, kSkeletonTopic, "magdot-echo")) << "magdot echo was not seen on the domain";
  dead.signal(SIGKILL);
  dead.finish(false, 60);
  const std::set<std::string> left = ports(leftovers.since());
  ASSERT_FALSE(left.empty()) << "the killed process left no shared-memory port behind";
  const std::set<std::string> before = test::shared_memory_entries();
  Node after("test-after-crash", test_domain());
  std::set<std::string> made;
  for (const auto& e : ports(test::shared_memory_entries()))
    if (!before.count(e)) made.insert(e);
  EXPECT_EQ(made.size(), 1u) << "the participant made after the crash took the port the dead one left ("
                             << *left.begin() << "), or none";
}

// A wait for readers that fails says what the participant saw: no one,
// then a reader of the topic that asks for more than the writer offers
// (the latched durability of a stream: discovered, never matched).
TEST(Dds, AFailedWaitForReadersSaysWhatItSaw) {
  Node a("test-waiting-writer", test_domain());
  Writer<msg::UnitFramePubSubType> w(a, kRawTopic);
  ServiceOptions o;
  o.wait_subscribers = 1;
  o.wait_timeout_s = 0.2;
  auto reason = [&] {
    try {
      wait_for_subscribers(w, o, kRawTopic);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(the wait did not fail)");
  };
  const std::string alone = reason();
  EXPECT_NE(alone.find("no other participant seen"), std::string::npos) << alone;
  Node b("test-demanding-reader", test_domain());
  Reader<msg::UnitFramePubSubType> r(b, kRawTopic, Durability::kLatched);
  report_comes_to(a, kRawTopic, "discovered: 1");
  const std::string why = reason();
  EXPECT_NE(why.find("fewer than 1 readers of magdot/raw"), std::string::npos) << why;
  EXPECT_NE(why.find("participants seen: test-demanding-reader;"), std::string::npos) << why;
  EXPECT_NE(why.find("readers of magdot/raw discovered: 1 (one discovered and not matched asks for incompatible QoS"),
            std::string::npos)
      << why;
}

TEST(DdsConvert, SessionsAndNumbersTravelWithTheFrame) {
  UnitFrame f;
  f.unit = "a";
  f.readings = {{0, {1, 2, 3}, 35, 0.4, 0}};
  const msg::UnitFrame m = raw_frame_msg(f, 77, 5, SensorModel{});
  EXPECT_EQ(m.session(), 77u);
  EXPECT_EQ(m.seq(), 5u);
  EXPECT_NE(new_session_id(), 0u);
  EXPECT_NE(new_session_id(), new_session_id());
}

const char* kRig = R"(units:
  - id: a
    sensors_mm: [[0, 0, 0], [10, 0, 0]]
    magnet: {position_mm: [0, 0, 5], moment_dir: [0, 0, 1], moment_Am2: 0.2}
joints: []
)";

TEST(DdsConvert, FrameRoundTripsThroughTheCalibratedTopic) {
  const Rig rig = parse_rig(kRig, "rig.yaml");
  UnitFrame f;
  f.unit = "a";
  f.t_s = 12.0625;
  f.readings = {{0, {1.5, -2.25, 3.0}, 35.5, 0.45, 0}, {1, {100.0, 0.0, -7.0}, 35.0, 0.6, 4}};
  const UnitFrame g = from_msg(calibrated_frame_msg(f, 1, 7), rig, kCalibratedTopic);
  EXPECT_DOUBLE_EQ(g.t_s, 12.0625);
  ASSERT_EQ(g.readings.size(), 2u);
  EXPECT_EQ(g.readings[1].clipped_axes, 4);
  EXPECT_FLOAT_EQ(static_cast<float>(g.readings[0].sigma_uT), 0.45f);
  EXPECT_DOUBLE_EQ(g.readings[0].b_uT.y(), -2.25);
}

TEST(DdsConvert, RefusesWhatTheRigDoesNotHave) {
  const Rig rig = parse_rig(kRig, "rig.yaml");
  msg::UnitFrame m;
  m.unit("nobody");
  m.readings().resize(1);
  EXPECT_THROW(from_msg(m, rig, kRawTopic), Error);
  m.unit("a");
  m.readings()[0].sensor(2);
  try {
    from_msg(m, rig, kRawTopic);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  m.readings().resize(2);
  m.readings()[0].sensor(1);
  m.readings()[1].sensor(1);
  EXPECT_THROW(from_msg(m, rig, kRawTopic), Error);
  m.readings().clear();
  EXPECT_THROW(from_msg(m, rig, kRawTopic), Error);
  // A frame holds exactly its unit's sensors: one of two is refused, by name.
  m.readings().resize(1);
  m.readings()[0].sensor(0);
  try {
    from_msg(m, rig, kRawTopic);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "readings");
    EXPECT_NE(std::string(e.what()).find("1 of its 2 sensors"), std::string::npos) << e.what();
  }
  m.readings().resize(3);
  EXPECT_THROW(from_msg(m, rig, kRawTopic), Error);
}

}  // namespace
}  // namespace magdot::dds

// Cyclone DDS backend against real Cyclone on loopback UDP. Domains 150 (single process) and
// 151 (this binary re-executed as an echo peer, so samples really cross the UDP stack and
// the unicast discovery configuration is exercised).

#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "process.hpp"
#include "test_support.hpp"
#include "transport/cyclonedds/cyclonedds_xml.hpp"
#include "wait.hpp"

extern char** environ;

namespace teleop::transport {
namespace {

using namespace std::chrono_literals;
using test::EventLog;
using test::eventually;
using test::loopback_config;

constexpr std::uint32_t kDomain = 150;
constexpr std::uint32_t kEchoDomain = 151;

Qos reliable_qos(std::int32_t depth) {
  Qos q;
  q.reliability = Reliability::kReliable;
  q.max_blocking_time = 100ms;
  q.history = HistoryKind::kKeepLast;
  q.depth = depth;
  return q;
}

// --- configuration -------------------------------------------------------------------------

TEST(CycloneXml, LoopbackProfileIsUnicastOnLoopbackWithoutShm) {
  ParticipantConfig c = loopback_config(kDomain, "xml");
  const std::string xml = cyclonedds::domain_config(c);
  EXPECT_NE(xml.find("<NetworkInterface address=\"127.0.0.1\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos) << xml;
  // Default dds.max_pairs 10: 24 slots, indexes 0..23 (Cyclone picks one below the maximum).
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>24</MaxAutoParticipantIndex>"),
            std::string::npos);
  c.max_pairs = 16;
  EXPECT_NE(cyclonedds::domain_config(c).find("<MaxAutoParticipantIndex>36</MaxAutoParticipantIndex>"),
            std::string::npos);
  EXPECT_NE(xml.find("<LeaseDuration>10 s</LeaseDuration>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<SharedMemory><Enable>false</Enable></SharedMemory>"), std::string::npos);
  EXPECT_EQ(xml.find("XmitLossiness"), std::string::npos) << "no loss asked for";
}

TEST(CycloneXml, PeersInterfacesLossAndUserOverrideAppear) {
  ParticipantConfig c;
  c.peers = {"10.0.0.2", "10.0.0.3"};
  c.interfaces = {"10.0.0.1", "eth0"};
  c.wire_drop_probability = 0.25;
  c.cyclonedds_config = "file:///etc/override.xml";
  const std::string xml = cyclonedds::domain_config(c);
  EXPECT_NE(xml.find("<NetworkInterface address=\"10.0.0.1\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<NetworkInterface name=\"eth0\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Peer address=\"10.0.0.3\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<XmitLossiness>250</XmitLossiness>"), std::string::npos) << xml;
  const std::string tail = ",file:///etc/override.xml";
  ASSERT_GE(xml.size(), tail.size());
  EXPECT_EQ(xml.substr(xml.size() - tail.size()), tail) << "user config must come last";
}

TEST(CycloneXml, MulticastDiscoveryWhenNoPeers) {
  ParticipantConfig c;
  const std::string xml = cyclonedds::domain_config(c);
  EXPECT_EQ(xml.find("AllowMulticast"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("<Peers>"), std::string::npos) << xml;
}

TEST(CycloneXml, LossinessIsPerThousand) {
  EXPECT_EQ(cyclonedds::xmit_lossiness_permille(0.0), 0);
  EXPECT_EQ(cyclonedds::xmit_lossiness_permille(0.1), 100);
  EXPECT_EQ(cyclonedds::xmit_lossiness_permille(1.0), 1000);
  EXPECT_EQ(cyclonedds::xmit_lossiness_permille(0.0001), 1) << "small loss must not vanish";
  EXPECT_THROW(cyclonedds::xmit_lossiness_permille(1.5), std::invalid_argument);
  EXPECT_THROW(cyclonedds::xmit_lossiness_permille(-0.1), std::invalid_argument);
}

TEST(CycloneXml, BadPeerIsNamed) {
  ParticipantConfig c;
  c.peers = {"127.0.0.1\"/><Evil"};
  try {
    cyclonedds::domain_config(c);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'peers'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("offset 9"), std::string::npos) << e.what();
  }
}

TEST(CycloneParticipant, BadUserXmlThrowsNamingTheDomain) {
  ParticipantConfig c = loopback_config(kDomain + 40, "bad");  // a domain no other test uses
  c.cyclonedds_config = "<CycloneDDS><Domain><NoSuchElement>1</NoSuchElement></Domain></CycloneDDS>";
  try {
    auto p = make_participant(c);
    FAIL() << "expected runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("create domain 190"), std::string::npos) << e.what();
  }
}

TEST(CycloneParticipant, ConflictingConfigInOneDomainIsRefused) {
  auto a = make_participant(loopback_config(kDomain, "a"));
  ParticipantConfig lossy = loopback_config(kDomain, "b");
  lossy.wire_drop_probability = 0.5;
  EXPECT_THROW(make_participant(lossy), std::invalid_argument);
  EXPECT_NO_THROW(make_participant(loopback_config(kDomain, "c")));  // same config is fine
}

TEST(CycloneParticipant, TopicSharedByWriterAndReaderButNotAcrossTypes) {
  auto p = make_participant(loopback_config(kDomain, "topics"));
  EXPECT_EQ(p->vendor(), Vendor::kCycloneDds);
  auto pub = p->create_publisher<msgs::Ping>("test/shared", reliable_qos(4));
  auto sub = p->create_subscriber<msgs::Ping>("test/shared", reliable_qos(4));
  EXPECT_TRUE(eventually([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  ASSERT_TRUE(pub->publish(test::sample_ping(1)));
  msgs::Ping got;
  EXPECT_TRUE(eventually([&] { return sub->take(got); }));
  EXPECT_EQ(got, test::sample_ping(1));
  try {
    p->create_subscriber<msgs::Feedback>("test/shared", reliable_qos(4));
    FAIL() << "expected a type clash";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("teleop_msgs::Ping"), std::string::npos) << e.what();
  }
}

// --- round trip ------------------------------------------------------------------------------

template <class T>
void round_trip(const std::string& topic, const T& sent) {
  auto tx = make_participant(loopback_config(kDomain, "tx"));
  auto rx = make_participant(loopback_config(kDomain, "rx"));
  auto pub = tx->create_publisher<T>(topic, reliable_qos(4));
  auto sub = rx->create_subscriber<T>(topic, reliable_qos(4));
  ASSERT_TRUE(eventually([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }))
      << topic;
  const auto before_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::steady_clock::now().time_since_epoch())
                             .count();
  ASSERT_TRUE(pub->publish(sent));
  ASSERT_TRUE(sub->wait(5s)) << "no data_available on " << topic;
  T got{};
  SampleInfo info;
  ASSERT_TRUE(eventually([&] { return sub->take(got, &info); }));
  EXPECT_EQ(got, sent) << topic;
  EXPECT_NE(info.writer_id, 0u);
  EXPECT_GT(info.source_stamp_ns, 0);
  EXPECT_GE(info.receive_stamp_ns, before_ns);
  EXPECT_FALSE(sub->take(got)) << "exactly one sample was written";
}

TEST(CycloneRoundTrip, Reference) {
  const auto s = test::sample_reference(11);
  round_trip<msgs::Reference>("teleop/v7/reference", s);
}
TEST(CycloneRoundTrip, Feedback) {
  const auto s = test::sample_feedback(12);
  round_trip<msgs::Feedback>("teleop/v7/feedback", s);
}
TEST(CycloneRoundTrip, VehicleState) {
  const auto s = test::sample_state(13);
  round_trip<msgs::VehicleState>("teleop/v7/vehicle_state", s);
}
TEST(CycloneRoundTrip, Ping) {
  const auto s = test::sample_ping(14);
  round_trip<msgs::Ping>("teleop/v7/ping", s);
}

// Field by field, so a failure names the field rather than just "not equal".
TEST(CycloneRoundTrip, ReferenceFieldByField) {
  auto p = make_participant(loopback_config(kDomain, "fields"));
  auto pub = p->create_publisher<msgs::Reference>("test/fields", reliable_qos(4));
  auto sub = p->create_subscriber<msgs::Reference>("test/fields", reliable_qos(4));
  ASSERT_TRUE(eventually([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  const auto s = test::sample_reference(5);
  ASSERT_TRUE(pub->publish(s));
  msgs::Reference r;
  ASSERT_TRUE(eventually([&] { return sub->take(r); }));
  EXPECT_EQ(r.header.vehicle_id, 7u);
  EXPECT_EQ(r.header.sequence_number, 5u);
  EXPECT_EQ(r.header.stamp_ns, s.header.stamp_ns);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.p_ref_W[i], s.p_ref_W[i]) << "p_ref_W[" << i << "]";
    EXPECT_EQ(r.v_ref_S[i], s.v_ref_S[i]) << "v_ref_S[" << i << "]";
    EXPECT_EQ(r.w_ref_S[i], s.w_ref_S[i]) << "w_ref_S[" << i << "]";
  }
  for (int i = 0; i < 4; ++i) EXPECT_EQ(r.q_W_Sref[i], s.q_W_Sref[i]) << "q_W_Sref[" << i << "]";
  EXPECT_EQ(r.mode, msgs::Mode::kTrack);
  EXPECT_EQ(r.anchor_id, 42u);
}

// --- QoS really applied ----------------------------------------------------------------------

TEST(CycloneQos, DeadlineMissedOnBothSidesWhenTheWriterStops) {
  Qos q;  // best effort, keep last 1
  q.deadline = 20ms;
  EventLog writer_events, reader_events;
  auto tx = make_participant(loopback_config(kDomain, "dl_tx"));
  auto rx = make_participant(loopback_config(kDomain, "dl_rx"));
  auto pub = tx->create_publisher<msgs::Reference>("test/deadline", q, writer_events.handler());
  auto sub = rx->create_subscriber<msgs::Reference>("test/deadline", q, reader_events.handler());
  ASSERT_TRUE(eventually([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  for (int i = 1; i <= 20; ++i) {
    pub->publish(test::sample_reference(i));
    std::this_thread::sleep_for(2ms);
  }
  msgs::Reference r;
  int taken = 0;
  while (sub->take(r)) ++taken;
  EXPECT_GT(taken, 0);
  // Writer now silent: both sides must report, repeatedly, within generous time.
  EXPECT_TRUE(eventually([&] { return reader_events.count(EventKind::kDeadlineMissed) >= 2; }, 5s));
  EXPECT_TRUE(eventually([&] { return writer_events.count(EventKind::kDeadlineMissed) >= 2; }, 5s));
  const auto missed = reader_events.of(EventKind::kDeadlineMissed);
  ASSERT_FALSE(missed.empty());
  EXPECT_EQ(missed.back().topic, "test/deadline");
  EXPECT_GE(missed.back().total_count, 2);
}

TEST(CycloneQos, ReliableReaderBestEffortWriterIsIncompatibleAndNothingFlows) {
  Qos writer_qos;  // best effort
  Qos reader_qos = reliable_qos(4);
  EventLog writer_events, reader_events;
  auto tx = make_participant(loopback_config(kDomain, "inc_tx"));
  auto rx = make_participant(loopback_config(kDomain, "inc_rx"));
  auto sub = rx->create_subscriber<msgs::Feedback>("test/incompatible", reader_qos,
                                                   reader_events.handler());
  auto pub = tx->create_publisher<msgs::Feedback>("test/incompatible", writer_qos,
                                                  writer_events.handler());
  ASSERT_TRUE(eventually([&] { return reader_events.count(EventKind::kIncompatibleQos) >= 1; }));
  ASSERT_TRUE(eventually([&] { return writer_events.count(EventKind::kIncompatibleQos) >= 1; }));
  const auto ev = reader_events.of(EventKind::kIncompatibleQos).front();
  EXPECT_NE(ev.detail.find("reliability"), std::string::npos) << ev.detail;
  EXPECT_NE(writer_events.of(EventKind::kIncompatibleQos).front().detail.find("reliability"),
            std::string::npos);
  EXPECT_EQ(pub->matched_count(), 0);
  EXPECT_EQ(sub->matched_count(), 0);
  for (int i = 1; i <= 5; ++i) pub->publish(test::sample_feedback(i));
  std::this_thread::sleep_for(200ms);
  msgs::Feedback f;
  EXPECT_FALSE(sub->take(f));
}

TEST(CycloneQos, KeepLastDepthIsHonoured) {
  auto tx = make_participant(loopback_config(kDomain, "kl_tx"));
  auto rx = make_participant(loopback_config(kDomain, "kl_rx"));
  auto pub = tx->create_publisher<msgs::VehicleState>("test/keep_last", reliable_qos(10));
  auto sub = rx->create_subscriber<msgs::VehicleState>("test/keep_last", reliable_qos(3));
  ASSERT_TRUE(eventually([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  for (int i = 1; i <= 10; ++i) ASSERT_TRUE(pub->publish(test::sample_state(i)));
  ASSERT_TRUE(sub->wait(5s));
  std::this_thread::sleep_for(300ms);  // let every sample land before taking
  std::vector<std::uint64_t> seqs;
  msgs::VehicleState s;
  while (sub->take(s)) seqs.push_back(s.header.sequence_number);
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{8, 9, 10}));
}

TEST(CycloneQos, KeepAllAndTransientLocalLateJoiner) {
  Qos q = reliable_qos(1);
  q.history = HistoryKind::kKeepAll;
  q.durability = Durability::kTransientLocal;
  auto tx = make_participant(loopback_config(kDomain, "tl_tx"));
  auto pub = tx->create_publisher<msgs::Ping>("test/transient", q);
  for (int i = 1; i <= 5; ++i) ASSERT_TRUE(pub->publish(test::sample_ping(i)));
  auto rx = make_participant(loopback_config(kDomain, "tl_rx"));
  auto sub = rx->create_subscriber<msgs::Ping>("test/transient", q);
  std::vector<std::uint64_t> seqs;
  msgs::Ping p;
  EXPECT_TRUE(eventually([&] {
    while (sub->take(p)) seqs.push_back(p.header.sequence_number);
    return seqs.size() >= 5;
  }));
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{1, 2, 3, 4, 5}));
}

// --- across processes, over UDP ---------------------------------------------------------------

// Child side: once both of its ends have matched (its own view), says so in the ready file
// $TELEOP_CYC_ECHO_READY, then echoes every Ping back as a pong until the stop request or 15 s.
TEST(CycloneEchoPeer, Run) {
  const char* role = std::getenv("TELEOP_CYC_ECHO_CHILD");
  const char* ready_path = std::getenv("TELEOP_CYC_ECHO_READY");
  if (!role || !ready_path) GTEST_SKIP() << "only runs as the child of CycloneProcesses tests";
  auto p = make_participant(loopback_config(kEchoDomain, "echo"));
  Qos q;  // best effort, keep last 1
  q.depth = 64;
  auto pings = p->create_subscriber<msgs::Ping>("test/ping", q);
  auto pongs = p->create_publisher<msgs::Ping>("test/pong", q);
  const std::string unmatched = testing::wait_matched_and_signal(
      {{"test/ping", "reader", [&] { return pings->matched_count(); }},
       {"test/pong", "writer", [&] { return pongs->matched_count(); }}},
      testing::kDiscoveryBound, ready_path);
  ASSERT_EQ(unmatched, "") << "echo child";
  const auto end = std::chrono::steady_clock::now() + 15s;
  msgs::Ping ping;
  while (std::chrono::steady_clock::now() < end) {
    pings->wait(50ms);
    while (pings->take(ping)) {
      if (ping.header.sequence_number == 0) return;  // stop request
      msgs::Ping pong = ping;
      pong.echo_sequence = ping.header.sequence_number;
      pong.echo_stamp_ns = ping.header.stamp_ns;
      pongs->publish(pong);
    }
  }
}

pid_t spawn_echo_child(const std::string& ready_path) {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0) throw std::runtime_error("readlink /proc/self/exe failed");
  self[n] = '\0';
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  env_strings.emplace_back("TELEOP_CYC_ECHO_CHILD=1");
  env_strings.emplace_back("TELEOP_CYC_ECHO_READY=" + ready_path);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::string filter = "--gtest_filter=CycloneEchoPeer.Run";
  char* argv[] = {self, filter.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, self, nullptr, nullptr, argv, envp.data()) != 0)
    throw std::runtime_error("posix_spawn of the echo child failed");
  return pid;
}

int reap(pid_t pid) {
  int status = 0;
  for (int i = 0; i < 200; ++i) {  // 10 s
    if (waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(50ms);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return status;
}

// Sends `count` pings at ~2 ms spacing to a child process and counts the pongs.
int ping_child(double drop_probability, int count) {
  const std::string ready_path = testing::make_temp_dir("cyc-echo") + "/echo.ready.yaml";
  const pid_t child = spawn_echo_child(ready_path);
  ParticipantConfig c = loopback_config(kEchoDomain, "pinger");
  c.wire_drop_probability = drop_probability;
  int pongs_received = 0;
  {
    auto p = make_participant(c);
    Qos q;
    q.depth = 64;
    auto pub = p->create_publisher<msgs::Ping>("test/ping", q);
    auto sub = p->create_subscriber<msgs::Ping>("test/pong", q);
    // Discovery over unicast loopback (and through our own loss, if any), both sides: ours,
    // then the child's own view in its ready file. Only then are pings counted.
    EXPECT_EQ(testing::wait_matched({{"test/ping", "writer", [&] { return pub->matched_count(); }},
                                     {"test/pong", "reader", [&] { return sub->matched_count(); }}},
                                    testing::kDiscoveryBound),
              "")
        << "pinger";
    EXPECT_EQ(testing::wait_ready(ready_path, "the echo child", testing::kDiscoveryBound), "");
    msgs::Ping pong;
    for (int i = 1; i <= count; ++i) {
      pub->publish(test::sample_ping(i));
      std::this_thread::sleep_for(2ms);
      while (sub->take(pong)) {
        EXPECT_EQ(pong.echo_sequence, pong.header.sequence_number);
        ++pongs_received;
      }
    }
    // The last pongs: a round trip on loopback takes < 1 ms idle; 1 s is a loaded machine
    // (with loss, the lost ones never come and the wait runs to its bound).
    testing::wait_until(
        [&] {
          while (sub->take(pong)) ++pongs_received;
          return pongs_received >= count;
        },
        1000ms);
    msgs::Ping stop{};
    for (int i = 0; i < 20; ++i) {  // best effort, and maybe lossy: say it often
      pub->publish(stop);
      std::this_thread::sleep_for(5ms);
    }
  }
  const int status = reap(child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "echo child status " << status;
  return pongs_received;
}

TEST(CycloneProcesses, EchoOverLoopbackUdp) {
  const int n = 200;
  const int pongs = ping_child(0.0, n);
  std::printf("pongs without loss: %d of %d\n", pongs, n);
  // Best effort on loopback: nearly all come back; allow a few for a noisy machine.
  EXPECT_GE(pongs, n * 9 / 10);
  EXPECT_LE(pongs, n);
}

TEST(CycloneProcesses, XmitLossinessDropsOutgoingPackets) {
  const int n = 400;
  const int pongs = ping_child(0.3, n);  // only the pings (our side) are lossy
  std::printf("pongs with 30 %% ping loss: %d of %d\n", pongs, n);
  // Expect ~70 % back on an idle machine. Under load best effort loses more on top (42 %
  // came back once with load average 17 on 2 cores), so the bounds only say: some pings are
  // lost on the wire, and the link is not dead.
  EXPECT_GT(pongs, n * 20 / 100);
  EXPECT_LT(pongs, n * 90 / 100);
}

}  // namespace
}  // namespace teleop::transport

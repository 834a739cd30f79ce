// Cyclone DDS only (the neutral contract is ../contract_test.cpp): the domain XML we generate,
// participant setup, and real Cyclone on loopback UDP across processes with the vendor's
// loss hook. Domains 150 (single process) and 151 (this binary re-executed as an echo peer, so
// samples really cross the UDP stack and the unicast discovery configuration is exercised).

#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

#include "process.hpp"
#include "transport/cyclonedds/cyclonedds_xml.hpp"
#include "transport_test_support.hpp"

extern char** environ;

namespace teleop::transport {
namespace {

using namespace std::chrono_literals;
using testing::wait_until;

constexpr std::uint32_t kDomain = 150;
constexpr std::uint32_t kEchoDomain = 151;

ParticipantConfig loopback_config(std::uint32_t domain_id, const char* name) {
  return test::loopback_config(Vendor::kCycloneDds, domain_id, name);
}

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
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  ASSERT_TRUE(pub->publish(test::sample_ping(1)));
  msgs::Ping got;
  EXPECT_TRUE(wait_until([&] { return sub->take(got); }, test::kDeliveryBound));
  EXPECT_EQ(got, test::sample_ping(1));
  try {
    p->create_subscriber<msgs::Feedback>("test/shared", reliable_qos(4));
    FAIL() << "expected a type clash";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("teleop_msgs::Ping"), std::string::npos) << e.what();
  }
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

// Sends `count` pings at ~2 ms spacing and counts their pongs.
int count_pongs(Publisher<msgs::Ping>& pub, Subscriber<msgs::Ping>& sub, int count) {
  const auto last = static_cast<std::uint64_t>(count);
  int pongs = 0;
  bool marker_back = false;
  msgs::Ping pong;
  const auto drain = [&] {
    while (sub.take(pong)) {
      EXPECT_EQ(pong.echo_sequence, pong.header.sequence_number);
      pongs += pong.header.sequence_number <= last;
      marker_back = marker_back || pong.header.sequence_number > last;
    }
  };
  for (std::uint64_t i = 1; i <= last; ++i) {
    pub.publish(test::sample_ping(i));
    std::this_thread::sleep_for(2ms);  // stimulus: the ping rate
    drain();
  }
  // The tail: pongs come back in order, so once a marker ping's pong is back, every pong that
  // will ever come has. The marker is re-sent every poll (best effort, maybe lossy); a round
  // trip on loopback takes < 1 ms idle, kDeliveryBound covers a loaded machine.
  EXPECT_TRUE(wait_until(
      [&] {
        pub.publish(test::sample_ping(last + 1));
        drain();
        return marker_back;
      },
      test::kDeliveryBound))
      << "the marker ping never came back";
  return pongs;
}

// Asks the echo child to stop (sequence 0), again every poll (best effort, maybe lossy) until
// it has exited, 10 s at most; then kills it. Returns its wait status.
int stop_child(pid_t child, Publisher<msgs::Ping>& pub) {
  int status = 0;
  const bool exited = wait_until(
      [&] {
        pub.publish(msgs::Ping{});
        return waitpid(child, &status, WNOHANG) == child;
      },
      10s);
  if (!exited) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
  }
  return status;
}

// Pings a child process that echoes them (CycloneEchoPeer.Run); returns the pongs counted.
int ping_child(double drop_probability, int count) {
  const std::string ready_path = testing::make_temp_dir("cyc-echo") + "/echo.ready.yaml";
  const pid_t child = spawn_echo_child(ready_path);
  ParticipantConfig c = loopback_config(kEchoDomain, "pinger");
  c.wire_drop_probability = drop_probability;
  auto p = make_participant(c);
  Qos q;
  q.depth = 64;
  auto pub = p->create_publisher<msgs::Ping>("test/ping", q);
  auto sub = p->create_subscriber<msgs::Ping>("test/pong", q);
  // Discovery over unicast loopback (and through our own loss, if any), both sides: ours,
  // then the child's own view in its ready file. Only then are pings counted.
  EXPECT_EQ(test::wait_matched(*pub, *sub), "") << "pinger";
  EXPECT_EQ(testing::wait_ready(ready_path, "the echo child", testing::kDiscoveryBound), "");
  const int pongs = count_pongs(*pub, *sub, count);
  const int status = stop_child(child, *pub);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "echo child status " << status;
  return pongs;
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

// The transport contract, one suite for every backend: in-process, Fast DDS and Cyclone DDS
// (the DDS ones over loopback UDP between two participants of this process). Every case
// waits until both sides of each stream have matched before its first phase, and waits on
// events (a sample taken, an event reported) with a stated bound, never on a fixed delay.
// ctest runs one entry per backend (transport_contract_<backend>, filter */<backend>).
// What only one vendor has (XML profiles, wire loss, malformed payloads, liveliness,
// lifespan) stays in fastdds/ and cyclonedds/.

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "transport_test_support.hpp"

namespace teleop::transport {
namespace {

using namespace std::chrono_literals;
using test::EventLog;
using test::kDeliveryBound;
using testing::kDiscoveryBound;
using testing::wait_until;

struct Backend {
  const char* name;
  Vendor vendor;
  std::uint32_t domain_id;  // dedicated to this binary: Fast DDS 100..149, Cyclone 150..199
  bool has_deadline;        // in-process has no timers: no deadline events
  bool has_source_stamp;    // in-process stamps nothing: SampleInfo::source_stamp_ns == 0
};

const Backend kBackends[] = {
    {"inproc", Vendor::kInProc, 60, false, false},
    {"fastdds", Vendor::kFastDds, 105, true, true},
    {"cyclonedds", Vendor::kCycloneDds, 153, true, true},
};

std::int64_t system_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Field by field, so a failure names the field rather than just "not equal".
#define EXPECT_FIELD(f) EXPECT_EQ(got.f, sent.f) << #f
void expect_fields(const msgs::SampleHeader& got, const msgs::SampleHeader& sent) {
  EXPECT_FIELD(vehicle_id);
  EXPECT_FIELD(sequence_number);
  EXPECT_FIELD(stamp_ns);
}
void expect_fields(const msgs::Reference& got, const msgs::Reference& sent) {
  expect_fields(got.header, sent.header);
  EXPECT_FIELD(p_WSref);
  EXPECT_FIELD(q_WSref);
  EXPECT_FIELD(v_ref_Sref);
  EXPECT_FIELD(w_ref_Sref);
  EXPECT_FIELD(mode);
  EXPECT_FIELD(anchor_id);
  EXPECT_FIELD(passivity_energy_J);
}
void expect_fields(const msgs::Feedback& got, const msgs::Feedback& sent) {
  expect_fields(got.header, sent.header);
  EXPECT_FIELD(wrench_ext_S);
  EXPECT_FIELD(in_contact);
  EXPECT_FIELD(echo_sequence);
  EXPECT_FIELD(echo_stamp_ns);
  EXPECT_FIELD(echo_held_ns);
  EXPECT_FIELD(passivity_energy_J);
}
void expect_fields(const msgs::VehicleState& got, const msgs::VehicleState& sent) {
  expect_fields(got.header, sent.header);
  EXPECT_FIELD(p_WS);
  EXPECT_FIELD(q_WS);
  EXPECT_FIELD(v_W);
  EXPECT_FIELD(w_S);
  EXPECT_FIELD(wrench_ext_S);
  EXPECT_FIELD(mode);
  EXPECT_FIELD(anchor_id);
  EXPECT_FIELD(references_valid);
  EXPECT_FIELD(references_rejected);
  EXPECT_FIELD(reference_timeouts);
  EXPECT_FIELD(deadline_missed);
  EXPECT_FIELD(p_WSref);
  EXPECT_FIELD(q_WSref);
}
void expect_fields(const msgs::Ping& got, const msgs::Ping& sent) {
  expect_fields(got.header, sent.header);
  EXPECT_FIELD(echo_sequence);
  EXPECT_FIELD(echo_stamp_ns);
}
#undef EXPECT_FIELD

// Takes every sample there is, appending the sequence numbers, until `last` was taken or
// `bound` passed.
template <class T>
std::vector<std::uint64_t> take_until(Subscriber<T>& sub, std::uint64_t last, std::chrono::milliseconds bound) {
  std::vector<std::uint64_t> seqs;
  T got{};
  wait_until(
      [&] {
        while (sub.take(got)) seqs.push_back(got.header.sequence_number);
        return !seqs.empty() && seqs.back() == last;
      },
      bound);
  return seqs;
}

class Contract : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    tx_ = make_participant(config("contract_tx"));
    rx_ = make_participant(config("contract_rx"));
    ASSERT_EQ(tx_->vendor(), GetParam().vendor);
  }
  ParticipantConfig config(const std::string& name) const {
    return test::loopback_config(GetParam().vendor, GetParam().domain_id, name);
  }
  static std::string topic(const std::string& clause) { return "test/contract/" + clause; }

  template <class T>
  void round_trip(const T& sent);
  template <class T>
  void second_writer_has_another_id(const std::string& topic, const T& sent, Subscriber<T>& sub,
                                    std::uint64_t first_writer_id);

  std::unique_ptr<Participant> tx_;
  std::unique_ptr<Participant> rx_;
};

// One reliable publish arrives once, field-exact, with the sample info filled in; a second
// sample of the same writer carries the same writer id.
template <class T>
void Contract::round_trip(const T& sent) {
  const std::string t = topic(std::string(msgs::MessageTraits<T>::kShortName));
  auto sub = rx_->create_subscriber<T>(t, state_qos());
  auto pub = tx_->create_publisher<T>(t, state_qos());
  ASSERT_EQ(test::wait_matched(*pub, *sub), "") << t;
  const std::int64_t before_system = system_ns(), before_steady = steady_ns();
  ASSERT_TRUE(pub->publish(sent));
  ASSERT_TRUE(sub->wait(kDeliveryBound)) << t << ": no data available";
  T got{};
  SampleInfo info;
  ASSERT_TRUE(wait_until([&] { return sub->take(got, &info); }, kDeliveryBound)) << t << ": no sample";
  expect_fields(got, sent);
  EXPECT_TRUE(got == sent) << t << ": operator== disagrees with the fields";
  EXPECT_NE(info.writer_id, 0u);
  if (GetParam().has_source_stamp) {
    // The writer's system clock at write, on this same host: 5 s of slack for a stall.
    EXPECT_GE(info.source_stamp_ns, before_system - 5'000'000'000LL);
    EXPECT_LE(info.source_stamp_ns, system_ns() + 5'000'000'000LL);
  } else {
    EXPECT_EQ(info.source_stamp_ns, 0);
  }
  EXPECT_GE(info.receive_stamp_ns, before_steady);
  EXPECT_FALSE(sub->take(got)) << t << ": one publish, one sample";

  T second = sent;
  second.header.sequence_number += 1;
  ASSERT_TRUE(pub->publish(second));
  SampleInfo info2;
  ASSERT_TRUE(wait_until([&] { return sub->take(got, &info2); }, kDeliveryBound));
  EXPECT_EQ(got.header.sequence_number, second.header.sequence_number);
  EXPECT_EQ(info2.writer_id, info.writer_id);
  EXPECT_GE(info2.receive_stamp_ns, info.receive_stamp_ns);
  second_writer_has_another_id(t, sent, *sub, info.writer_id);
}

template <class T>
void Contract::second_writer_has_another_id(const std::string& t, const T& sent, Subscriber<T>& sub,
                                            std::uint64_t first_writer_id) {
  auto other = tx_->create_publisher<T>(t, state_qos());
  ASSERT_TRUE(wait_until([&] { return sub.matched_count() == 2 && other->matched_count() == 1; }, kDiscoveryBound))
      << t << ": second writer not matched (reader: " << sub.matched_count()
      << " writers, writer: " << other->matched_count() << " readers)";
  ASSERT_TRUE(other->publish(sent));
  T got{};
  SampleInfo info;
  ASSERT_TRUE(wait_until([&] { return sub.take(got, &info); }, kDeliveryBound));
  EXPECT_NE(info.writer_id, first_writer_id);
}

TEST_P(Contract, RoundTripReference) { round_trip(test::sample_reference(11)); }
TEST_P(Contract, RoundTripFeedback) { round_trip(test::sample_feedback(12)); }
TEST_P(Contract, RoundTripVehicleState) { round_trip(test::sample_state(13)); }
TEST_P(Contract, RoundTripPing) { round_trip(test::sample_ping(14)); }

// A writer and a reader of one participant on one topic match and deliver.
TEST_P(Contract, WriterAndReaderOfOneParticipantMatch) {
  auto sub = tx_->create_subscriber<msgs::Reference>(topic("local"), state_qos());
  auto pub = tx_->create_publisher<msgs::Reference>(topic("local"), state_qos());
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  ASSERT_TRUE(pub->publish(test::sample_reference(5)));
  msgs::Reference got;
  ASSERT_TRUE(wait_until([&] { return sub->take(got); }, kDeliveryBound));
  expect_fields(got, test::sample_reference(5));
}

// wait() times out without data and wakes when a (best effort) sample arrives.
TEST_P(Contract, WaitTimesOutWithoutDataAndWakesOnData) {
  auto sub = rx_->create_subscriber<msgs::Ping>(topic("wait"), high_rate_qos());
  auto pub = tx_->create_publisher<msgs::Ping>(topic("wait"), high_rate_qos());
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  EXPECT_FALSE(sub->wait(50ms));
  // Best effort may lose one: publish again every 100 ms wait, at most 50 times (5 s).
  bool woke = false;
  for (int i = 0; i < 50 && !woke; ++i) {
    ASSERT_TRUE(pub->publish(test::sample_ping(1)));
    woke = sub->wait(100ms);
  }
  ASSERT_TRUE(woke);
  msgs::Ping got;
  ASSERT_TRUE(sub->take(got));
  EXPECT_TRUE(got == test::sample_ping(1));
}

// The writer's PublicationMatched event carries the current count; when the writer goes the
// reader's SubscriptionMatched says 0.
TEST_P(Contract, MatchedEventsCarryTheCurrentCount) {
  EventLog reader_events, writer_events;
  auto sub = rx_->create_subscriber<msgs::Ping>(topic("matched"), state_qos(), reader_events.handler());
  {
    auto pub = tx_->create_publisher<msgs::Ping>(topic("matched"), state_qos(), writer_events.handler());
    ASSERT_EQ(test::wait_matched(*pub, *sub), "");
    ASSERT_TRUE(wait_until([&] { return writer_events.count(EventKind::kPublicationMatched) > 0; }, kDeliveryBound));
    EXPECT_EQ(writer_events.of(EventKind::kPublicationMatched).back().current_count, 1);
  }
  ASSERT_TRUE(wait_until([&] { return sub->matched_count() == 0; }, kDiscoveryBound));
  ASSERT_TRUE(wait_until(
      [&] {
        const auto m = reader_events.of(EventKind::kSubscriptionMatched);
        return !m.empty() && m.back().current_count == 0;
      },
      kDeliveryBound))
      << "the reader was not told its writer went";
}

// Deadline missed is reported on both sides, once per period, while the writer is silent.
TEST_P(Contract, DeadlineMissedOnBothSidesWhenTheWriterStops) {
  if (!GetParam().has_deadline) GTEST_SKIP() << GetParam().name << " has no timers, so no deadline";
  Qos q = high_rate_qos();
  q.deadline = 30ms;
  EventLog reader_events, writer_events;
  auto sub = rx_->create_subscriber<msgs::Ping>(topic("deadline"), q, reader_events.handler());
  auto pub = tx_->create_publisher<msgs::Ping>(topic("deadline"), q, writer_events.handler());
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  // Samples flow: one every 2 ms (the stimulus: far inside the 30 ms deadline) until 20 taken.
  msgs::Ping got;
  int received = 0;
  for (std::uint64_t i = 1; i <= 2000 && received < 20; ++i) {
    pub->publish(test::sample_ping(i));
    std::this_thread::sleep_for(2ms);  // stimulus: the publishing period
    while (sub->take(got)) ++received;
  }
  ASSERT_GE(received, 20);
  const int reader_before = reader_events.count(EventKind::kDeadlineMissed);
  const int writer_before = writer_events.count(EventKind::kDeadlineMissed);
  // Silence now: three more periods (90 ms idle) each reported; 5 s bound for a loaded machine.
  EXPECT_TRUE(wait_until([&] { return reader_events.count(EventKind::kDeadlineMissed) >= reader_before + 3; }, 5s))
      << "reader deadline events: " << reader_events.count(EventKind::kDeadlineMissed);
  EXPECT_TRUE(wait_until([&] { return writer_events.count(EventKind::kDeadlineMissed) >= writer_before + 3; }, 5s))
      << "writer deadline events: " << writer_events.count(EventKind::kDeadlineMissed);
  for (const EventLog* log : {&reader_events, &writer_events}) {
    const auto missed = log->of(EventKind::kDeadlineMissed);
    ASSERT_FALSE(missed.empty());
    EXPECT_EQ(missed.back().topic, topic("deadline"));
    EXPECT_GE(missed.back().total_count, 3);
  }
}

// Both sides report the incompatibility naming `policy`, neither matches.
template <class T>
void expect_incompatible(const Publisher<T>& pub, const Subscriber<T>& sub, const EventLog& writer_events,
                         const EventLog& reader_events, const std::string& policy) {
  ASSERT_TRUE(wait_until(
      [&] {
        return reader_events.count(EventKind::kIncompatibleQos) > 0 &&
               writer_events.count(EventKind::kIncompatibleQos) > 0;
      },
      kDiscoveryBound))
      << "incompatible QoS events, reader: " << reader_events.count(EventKind::kIncompatibleQos)
      << ", writer: " << writer_events.count(EventKind::kIncompatibleQos);
  for (const EventLog* log : {&reader_events, &writer_events}) {
    const Event e = log->of(EventKind::kIncompatibleQos).front();
    EXPECT_NE(e.detail.find(policy), std::string::npos) << "detail '" << e.detail << "' does not name " << policy;
    EXPECT_EQ(e.topic, sub.topic());
  }
  EXPECT_EQ(pub.matched_count(), 0);
  EXPECT_EQ(sub.matched_count(), 0);
}

// A reliable reader refuses a best effort writer: reported on both sides, and no sample
// reaches it, even once one has provably reached its participant (a compatible witness
// reader there took it).
TEST_P(Contract, ReliableReaderAndBestEffortWriterAreIncompatibleAndNothingFlows) {
  EventLog reader_events, writer_events;
  auto sub = rx_->create_subscriber<msgs::Feedback>(topic("incompatible"), state_qos(), reader_events.handler());
  auto pub = tx_->create_publisher<msgs::Feedback>(topic("incompatible"), high_rate_qos(), writer_events.handler());
  expect_incompatible(*pub, *sub, writer_events, reader_events, "reliability");
  auto witness = rx_->create_subscriber<msgs::Feedback>(topic("incompatible"), high_rate_qos());
  ASSERT_EQ(test::wait_matched(*pub, *witness), "");
  msgs::Feedback got;
  // Best effort may lose one: publish every 5 ms until the witness has one, 5 s at most.
  ASSERT_TRUE(wait_until(
      [&] {
        pub->publish(test::sample_feedback(1));
        return witness->take(got);
      },
      kDeliveryBound))
      << "no sample reached the witness";
  EXPECT_FALSE(sub->take(got)) << "data flowed between incompatible endpoints";
}

// A transient-local reader refuses a volatile writer: reported on both sides.
TEST_P(Contract, TransientLocalReaderAndVolatileWriterAreIncompatible) {
  Qos tl = state_qos();
  tl.durability = Durability::kTransientLocal;
  EventLog reader_events, writer_events;
  auto pub = tx_->create_publisher<msgs::Ping>(topic("durability"), state_qos(), writer_events.handler());
  for (std::uint64_t i = 1; i <= 3; ++i) ASSERT_TRUE(pub->publish(test::sample_ping(i)));
  auto sub = rx_->create_subscriber<msgs::Ping>(topic("durability"), tl, reader_events.handler());
  expect_incompatible(*pub, *sub, writer_events, reader_events, "durability");
  msgs::Ping got;
  EXPECT_FALSE(sub->take(got));
}

// KEEP_LAST depth 3 on the reader keeps the newest three of ten a deeper writer sent.
TEST_P(Contract, KeepLastDepthKeepsTheNewest) {
  Qos writer_q = state_qos();
  writer_q.depth = 10;
  Qos reader_q = state_qos();
  reader_q.depth = 3;
  auto sub = rx_->create_subscriber<msgs::VehicleState>(topic("keep_last"), reader_q);
  // The witness keeps all ten: once it has the tenth, so has the reader under test (both in
  // one participant, fed by the same receive of each sample), without taking from it early.
  auto witness = rx_->create_subscriber<msgs::VehicleState>(topic("keep_last"), writer_q);
  auto pub = tx_->create_publisher<msgs::VehicleState>(topic("keep_last"), writer_q);
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 2 && witness->matched_count() == 1; }, kDiscoveryBound))
      << "witness not matched";
  for (std::uint64_t i = 1; i <= 10; ++i) ASSERT_TRUE(pub->publish(test::sample_state(i)));
  const auto witnessed = take_until(*witness, 10, kDeliveryBound);
  ASSERT_EQ(witnessed.size(), 10u) << "reliable: the witness gets all ten";
  std::vector<std::uint64_t> seqs;
  msgs::VehicleState got;
  while (sub->take(got)) seqs.push_back(got.header.sequence_number);
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{8, 9, 10}));
}

// A transient-local writer hands a reader that joins after the writes its history: the
// newest `depth` of KEEP_LAST, everything of KEEP_ALL, in order.
TEST_P(Contract, TransientLocalLateJoinerGetsTheHistory) {
  struct Case {
    const char* stream;
    HistoryKind history;
    std::vector<std::uint64_t> expected;
  };
  for (const Case& c : {Case{"late_keep_last", HistoryKind::kKeepLast, {4, 5}},
                        Case{"late_keep_all", HistoryKind::kKeepAll, {1, 2, 3, 4, 5}}}) {
    Qos q = state_qos();
    q.durability = Durability::kTransientLocal;
    q.history = c.history;
    q.depth = 2;  // KEEP_LAST only
    auto pub = tx_->create_publisher<msgs::Ping>(topic(c.stream), q);
    for (std::uint64_t i = 1; i <= 5; ++i) ASSERT_TRUE(pub->publish(test::sample_ping(i)));
    auto sub = rx_->create_subscriber<msgs::Ping>(topic(c.stream), q);
    ASSERT_EQ(test::wait_matched(*pub, *sub), "") << c.stream;
    EXPECT_EQ(take_until(*sub, 5, kDeliveryBound), c.expected) << c.stream;
  }
}

// A volatile writer replays nothing to a late reader: the first sample it takes is the
// first written after matching (reliable, in order, so an old one would come before it).
TEST_P(Contract, VolatileLateJoinerGetsOnlyNewSamples) {
  auto pub = tx_->create_publisher<msgs::Ping>(topic("late_volatile"), state_qos());
  for (std::uint64_t i = 1; i <= 3; ++i) ASSERT_TRUE(pub->publish(test::sample_ping(i)));
  auto sub = rx_->create_subscriber<msgs::Ping>(topic("late_volatile"), state_qos());
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  ASSERT_TRUE(pub->publish(test::sample_ping(4)));
  EXPECT_EQ(take_until(*sub, 4, kDeliveryBound), (std::vector<std::uint64_t>{4}))
      << "a volatile writer replayed old samples";
}

INSTANTIATE_TEST_SUITE_P(Backends, Contract, ::testing::ValuesIn(kBackends),
                         [](const ::testing::TestParamInfo<Backend>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace teleop::transport

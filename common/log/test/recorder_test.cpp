// Recorder: round trip through a real file, schema contents, failure handling, overflow.
#include "log/recorder.hpp"

#include <gtest/gtest.h>

#include <map>

#include <chrono>
#include <thread>

#include "log/reader.hpp"
#include "temp_dir.hpp"
#include "test_samples.hpp"
#include "wait.hpp"

namespace teleop::log {
namespace {

using namespace std::chrono_literals;

struct Expected {
  std::vector<msgs::Reference> reference;
  std::vector<msgs::Feedback> feedback;
  std::vector<msgs::VehicleState> state;
  std::vector<msgs::Ping> ping;
  std::vector<signals::Pose> pose;
  std::vector<signals::Twist> twist;
  std::vector<signals::Wrench> wrench;
  std::vector<signals::ModeSignal> mode;
  std::vector<signals::Counters> counters;
  std::vector<signals::LinkCounters> link;
};

template <class T>
void expect_channel(Reader& reader, const std::string& topic, const std::vector<T>& expected) {
  std::size_t i = 0;
  const std::size_t n = reader.for_each<T>(topic, [&](const T& sample, const MessageView& m) {
    ASSERT_LT(i, expected.size());
    EXPECT_EQ(sample, expected[i]) << topic << " sample " << i;
    EXPECT_EQ(m.log_time_ns, 1000 * i + 1);
    EXPECT_EQ(m.publish_time_ns, 1000 * i + 2);
    EXPECT_EQ(m.sequence, i + 1);
    ++i;
  });
  EXPECT_EQ(n, expected.size()) << topic;
}

TEST(Recorder, EveryTypeIsReadBackFieldByField) {
  test::TempDir dir;
  const std::string path = dir.file("all.mcap");
  test::SampleMaker make(3);
  Expected e;
  {
    auto rec = Recorder::open(path);
    auto c_ref = rec->add_channel<msgs::Reference>("station/reference");
    auto c_fb = rec->add_channel<msgs::Feedback>("vehicle/feedback");
    auto c_state = rec->add_channel<msgs::VehicleState>("vehicle/state");
    auto c_ping = rec->add_channel<msgs::Ping>("link/ping");
    auto c_pose = rec->add_channel<signals::Pose>("station/handle_pose",
                                                  {{"parent_frame", "M"}, {"child_frame", "H"}});
    auto c_twist = rec->add_channel<signals::Twist>("vehicle/twist", {{"frame", "S"}});
    auto c_wrench = rec->add_channel<signals::Wrench>("station/human_wrench", {{"frame", "M"}});
    auto c_mode = rec->add_channel<signals::ModeSignal>("vehicle/mode");
    auto c_counters = rec->add_channel<signals::Counters>("vehicle/counters", {{"names", "a,b"}});
    auto c_link = rec->add_channel<signals::LinkCounters>("link/downlink");
    for (std::uint64_t i = 0; i < 60; ++i) {
      const auto t = static_cast<std::int64_t>(1000 * i + 1);
      e.reference.push_back(make.reference(i + 1));
      ASSERT_TRUE(rec->record(c_ref, e.reference.back(), t, t + 1));
      e.feedback.push_back(make.feedback(i + 1));
      ASSERT_TRUE(rec->record(c_fb, e.feedback.back(), t, t + 1));
      e.state.push_back(make.vehicle_state(i + 1));
      ASSERT_TRUE(rec->record(c_state, e.state.back(), t, t + 1));
      e.ping.push_back(make.ping(i + 1));
      ASSERT_TRUE(rec->record(c_ping, e.ping.back(), t, t + 1));
      e.pose.push_back(make.pose());
      ASSERT_TRUE(rec->record(c_pose, e.pose.back(), t, t + 1));
      e.twist.push_back(make.twist());
      ASSERT_TRUE(rec->record(c_twist, e.twist.back(), t, t + 1));
      e.wrench.push_back(make.wrench());
      ASSERT_TRUE(rec->record(c_wrench, e.wrench.back(), t, t + 1));
      e.mode.push_back(make.mode());
      ASSERT_TRUE(rec->record(c_mode, e.mode.back(), t, t + 1));
      e.counters.push_back(make.counters());
      ASSERT_TRUE(rec->record(c_counters, e.counters.back(), t, t + 1));
      e.link.push_back(make.link_counters());
      ASSERT_TRUE(rec->record(c_link, e.link.back(), t, t + 1));
    }
    EXPECT_TRUE(rec->close());
    const auto stats = rec->stats();
    EXPECT_EQ(stats.recorded, 600u);
    EXPECT_EQ(stats.dropped, 0u);
    EXPECT_EQ(stats.flushed, 600u);
    EXPECT_FALSE(stats.failed);
  }

  Reader reader(path);
  const FileSummary& s = reader.summary();
  EXPECT_TRUE(s.complete);
  EXPECT_TRUE(s.has_summary);
  EXPECT_FALSE(s.torn_tail);
  EXPECT_EQ(s.valid_end, s.file_size);
  EXPECT_TRUE(s.statistics_present);
  EXPECT_TRUE(s.statistics_match);
  EXPECT_EQ(s.message_count, 600u);
  EXPECT_EQ(s.start_time_ns, 1u);
  EXPECT_EQ(s.end_time_ns, 59001u);
  ASSERT_EQ(s.channels.size(), 10u);
  EXPECT_EQ(s.schemas.size(), 10u);
  EXPECT_EQ(s.channels[0].schema_name, "teleop_msgs::Reference");
  EXPECT_EQ(s.channels[4].schema_name, "teleop_signals::Pose");
  EXPECT_EQ(s.channels[4].metadata.at("child_frame"), "H");
  for (const auto& c : s.channels) {
    EXPECT_EQ(c.message_count, 60u) << c.topic;
    EXPECT_EQ(c.message_encoding, "cdr");
  }

  expect_channel(reader, "station/reference", e.reference);
  expect_channel(reader, "vehicle/feedback", e.feedback);
  expect_channel(reader, "vehicle/state", e.state);
  expect_channel(reader, "link/ping", e.ping);
  expect_channel(reader, "station/handle_pose", e.pose);
  expect_channel(reader, "vehicle/twist", e.twist);
  expect_channel(reader, "station/human_wrench", e.wrench);
  expect_channel(reader, "vehicle/mode", e.mode);
  expect_channel(reader, "vehicle/counters", e.counters);
  expect_channel(reader, "link/downlink", e.link);

  // Wrong type or topic is a clear error, not a misread.
  EXPECT_THROW(reader.for_each<msgs::Ping>("station/reference",
                                           [](const msgs::Ping&, const MessageView&) {}),
               std::runtime_error);
  EXPECT_THROW(reader.for_each<msgs::Ping>("nope", [](const msgs::Ping&, const MessageView&) {}),
               std::runtime_error);
}

TEST(Recorder, SchemasAreTheEmbeddedIdlAndOneSchemaPerType) {
  test::TempDir dir;
  const std::string path = dir.file("schemas.mcap");
  {
    auto rec = Recorder::open(path);
    rec->add_channel<msgs::Reference>("a/reference");
    rec->add_channel<msgs::Reference>("b/reference");
    rec->add_channel<signals::Wrench>("a/wrench");
  }
  Reader reader(path);
  const auto& s = reader.summary();
  ASSERT_EQ(s.schemas.size(), 2u);
  EXPECT_EQ(s.schemas[0].name, "teleop_msgs::Reference");
  EXPECT_EQ(s.schemas[0].encoding, "omgidl");
  EXPECT_EQ(s.schemas[0].data, std::string(idl_text(IdlSource::kMessages)));
  EXPECT_NE(s.schemas[0].data.find("struct Reference {"), std::string::npos);
  EXPECT_EQ(s.schemas[1].name, "teleop_signals::Wrench");
  EXPECT_NE(s.schemas[1].data.find("struct Wrench {"), std::string::npos);
  ASSERT_EQ(s.channels.size(), 3u);
  EXPECT_EQ(s.channels[0].schema_id, s.channels[1].schema_id);
}

TEST(Recorder, UnwritableFolderGivesAClearMessage) {
  test::TempDir dir;
  const std::string path = dir.file("no/such/folder/x.mcap");
  try {
    Recorder::open(path);
    FAIL() << "open succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'" + path + "'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
}

TEST(Recorder, BadOptionsNameTheOption) {
  test::TempDir dir;
  RecorderOptions o;
  o.flush_interval = 200ms;
  try {
    Recorder::open(dir.file("x.mcap"), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'flush_interval' = 200 ms must be in (0, 100] ms"),
              std::string::npos)
        << e.what();
  }
  o.flush_interval = 50ms;
  o.chunk_size = 100;
  try {
    Recorder::open(dir.file("x.mcap"), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "recorder: 'chunk_size' = 100 must be in [4096, 67108864] bytes");
  }
  o.chunk_size = RecorderOptions{}.chunk_size;
  o.ring_capacity = 1;
  EXPECT_THROW(Recorder::open(dir.file("x.mcap"), o), std::invalid_argument);
  auto rec = Recorder::open(dir.file("y.mcap"));
  rec->add_channel<msgs::Ping>("p");
  EXPECT_THROW(rec->add_channel<msgs::Ping>("p"), std::invalid_argument);
}

TEST(Recorder, FullDiskSetsFailedAndRecordKeepsReturning) {
  RecorderOptions o;
  o.flush_interval = 5ms;
  auto rec = Recorder::open("/dev/full", o);
  auto ch = rec->add_channel<msgs::Feedback>("vehicle/feedback");
  msgs::Feedback f;
  std::uint64_t accepted = 0;
  // Records every 1 ms poll until the writer thread's first flush (5 ms) has failed; 10 s
  // covers a stalled writer thread.
  testing::wait_until(
      [&] {
        if (rec->failed()) return true;  // before recording: no refused call counted here
        accepted += rec->record(ch, f, 1, 1) ? 1 : 0;
        return false;
      },
      10s, 1ms);
  ASSERT_TRUE(rec->failed());
  const auto stats = rec->stats();
  EXPECT_NE(stats.failure.find("write to '/dev/full' failed: No space left on device"),
            std::string::npos)
      << stats.failure;
  EXPECT_EQ(stats.flushed, 0u);
  // After the failure record() refuses at once; a generous bound: 100000 calls well under 5 s.
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 100000; ++i) EXPECT_FALSE(rec->record(ch, f, 2, 2));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  EXPECT_EQ(rec->stats().refused_after_failure, 100000u);
  EXPECT_FALSE(rec->close());
  EXPECT_EQ(rec->stats().recorded, accepted);
}

TEST(Recorder, RingOverflowIsCountedNeverSilent) {
  test::TempDir dir;
  const std::string path = dir.file("overflow.mcap");
  RecorderOptions o;
  o.ring_capacity = 4;
  std::uint64_t recorded = 0;
  {
    auto rec = Recorder::open(path, o);
    auto ch = rec->add_channel<msgs::Ping>("link/ping");
    test::SampleMaker make(1);
    for (std::uint64_t i = 1; i <= 20000; ++i) rec->record(ch, make.ping(i), 1, 1);
    rec->close();
    const auto stats = rec->stats();
    EXPECT_GT(stats.dropped, 0u);
    EXPECT_EQ(stats.dropped + stats.recorded, 20000u);
    recorded = stats.recorded;
  }
  Reader reader(path);
  EXPECT_EQ(reader.summary().message_count, recorded);
}

TEST(Recorder, AFullChunkIsClosedBeforeTheFlushInterval) {
  test::TempDir dir;
  const std::string path = dir.file("chunks.mcap");
  RecorderOptions o;
  o.flush_interval = 100ms;
  o.chunk_size = 4096;
  o.ring_capacity = 4096;
  {
    auto rec = Recorder::open(path, o);
    auto ch = rec->add_channel<msgs::Ping>("link/ping");
    test::SampleMaker make(4);
    for (std::uint64_t i = 1; i <= 2000; ++i) {
      ASSERT_TRUE(rec->record(ch, make.ping(i), static_cast<std::int64_t>(i), 0));
    }
    ASSERT_TRUE(rec->close());
  }
  // Messages per chunk (a message's offset is its chunk's).
  std::map<std::uint64_t, std::uint64_t> per_chunk;
  std::uint64_t record_size = 0;
  Reader reader(path);
  reader.for_each_message([&](const MessageView& m) {
    ++per_chunk[m.offset];
    record_size = mcap::kRecordPrefix + 22 + m.size;  // Ping: fixed size
  });
  // The size bound closes a chunk at the first message that reaches 4096 bytes. Only a
  // timed close or close() itself ends a chunk short: recording the 2000 samples takes far
  // less than the 100 ms interval, so at most one timed close falls inside it.
  const std::uint64_t full = (4096 + record_size - 1) / record_size;
  std::uint64_t short_chunks = 0;
  for (const auto& [offset, n] : per_chunk) {
    EXPECT_LE(n, full) << "chunk at " << offset;
    short_chunks += n < full;
  }
  EXPECT_LE(short_chunks, 2u) << per_chunk.size() << " chunks of at most " << full;
  EXPECT_GE(per_chunk.size(), 2000 / full);
  EXPECT_EQ(reader.summary().chunk_count, per_chunk.size());
  EXPECT_TRUE(reader.summary().statistics_match);
}

TEST(Recorder, DataReachesTheFileWithinTheFlushIntervalWithoutClose) {
  test::TempDir dir;
  const std::string path = dir.file("open.mcap");
  RecorderOptions o;
  o.flush_interval = 20ms;
  auto rec = Recorder::open(path, o);
  auto ch = rec->add_channel<msgs::Ping>("link/ping");
  test::SampleMaker make(2);
  for (std::uint64_t i = 1; i <= 10; ++i) ASSERT_TRUE(rec->record(ch, make.ping(i), 5, 5));
  // One 20 ms flush interval idle; 5 s covers a stalled writer thread.
  testing::wait_until([&] { return rec->stats().flushed >= 10; }, 5s);
  EXPECT_EQ(rec->stats().flushed, 10u);
  Reader reader(path);
  const auto& s = reader.summary();
  EXPECT_EQ(s.message_count, 10u);
  EXPECT_TRUE(s.torn_tail);  // still open: no footer yet
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(s.valid_end, s.file_size);
  rec->close();
}

}  // namespace
}  // namespace teleop::log

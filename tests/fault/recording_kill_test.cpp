// SIGKILL while recording, at random times (seeded, several seeds):
//  * fault_record_writer announces every flush (stdout, unbuffered): every record up to the
//    last announced flush must be read back, in order, without a gap, and the only defect
//    the reader may find is one torn tail;
//  * the vehicle service itself (20 channels at 1 kHz): every channel's MCAP sequence runs
//    without a gap and the last sample is within the flush bound of the kill;
// and `teleop-log recover` turns each torn file into a complete one holding the same records.
#include <signal.h>

#include <cstdio>
#include <random>
#include <sstream>
#include <thread>

#include "fault_support.hpp"

namespace teleop::fault {
namespace {

using namespace std::chrono_literals;

// The recorder write()s at least every 50 ms; 100 ms more for a writer thread woken late on
// a loaded machine.
constexpr std::int64_t kLogLossBoundNs = 150 * kMs;

struct RecoverCheck {
  std::uint64_t messages = 0;
  bool complete = false;
};

// Runs `teleop-log recover IN --out OUT` and reads OUT back.
RecoverCheck recover_with_cli(const std::string& in, const std::string& out, const std::string& dir) {
  testing::ChildProcess cli(teleop_log_binary(), {"recover", in, "--out", out}, dir + "/recover.out");
  const int rc = cli.wait(30s);
  EXPECT_EQ(rc, 0) << cli.output();
  RecoverCheck c;
  if (rc != 0) return c;
  log::Reader reader(out);
  c.messages = reader.summary().message_count;
  c.complete = reader.summary().complete && reader.summary().has_summary && reader.summary().statistics_match;
  return c;
}

std::uint64_t last_announced_flush(const std::string& output) {
  std::istringstream in(output);
  std::string line;
  std::uint64_t n = 0;
  while (std::getline(in, line))
    if (line.rfind("flushed=", 0) == 0) n = std::stoull(line.substr(8));
  return n;
}

TEST(RecordingKill, EveryFlushedRecordSurvivesAndRecovers) {
  for (const unsigned seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    const int kill_after_ms = std::uniform_int_distribution<int>(150, 1500)(rng);
    const TestDir test_dir("fault-reckill-" + std::to_string(seed));
    const std::string& dir = test_dir.path();
    const std::string file = dir + "/counter.mcap";
    testing::ChildProcess writer(record_writer_binary(), {file, "--rate-hz", "2000", "--seconds", "30"},
                                 dir + "/writer.out");
    // Kill relative to the first record, not to the fork.
    for (int i = 0; i < 500 && writer.output().find("started") == std::string::npos; ++i)
      std::this_thread::sleep_for(2ms);
    std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms));
    writer.signal(SIGKILL);
    ASSERT_EQ(writer.wait(2000ms), 128 + SIGKILL);
    const std::uint64_t flushed = last_announced_flush(writer.output());

    log::Reader reader(file);
    std::uint64_t counters = 0, poses = 0, messages = 0;
    bool in_order = true;
    ASSERT_NO_THROW(reader.for_each_message([&](const log::MessageView& m) {
      ++messages;
      if (m.channel.topic == "fault/counter") {
        in_order = in_order && m.decode<log::signals::Counters>().values[0] == counters;
        ++counters;
      } else if (m.channel.topic == "fault/pose") {
        in_order = in_order && m.decode<log::signals::Pose>().p[0] == 2.0 * static_cast<double>(poses);
        ++poses;
      }
    }));
    const auto& s = reader.summary();
    std::printf("[figures] record kill seed %u after %d ms: last announced flush %llu records, file holds %llu "
                "(%llu counters), torn tail %s at byte %llu of %llu\n",
                seed, kill_after_ms, static_cast<unsigned long long>(flushed),
                static_cast<unsigned long long>(messages), static_cast<unsigned long long>(counters),
                s.torn_tail ? "yes" : "no", static_cast<unsigned long long>(s.valid_end),
                static_cast<unsigned long long>(s.file_size));
    EXPECT_GT(flushed, 100u) << "nothing flushed before the kill: the case proves nothing";
    EXPECT_GE(messages, flushed) << "records announced as flushed are missing";
    EXPECT_TRUE(in_order) << "records out of order or with a gap";
    EXPECT_FALSE(s.complete);
    EXPECT_GT(s.chunk_count, 0u);  // the recorder writes chunks only
    // A kill between two write()s leaves no partial record: torn_tail only says "no footer".
    EXPECT_LE(s.file_size - s.valid_end, 64u * 1024u) << "more than one torn record at the tail";

    const RecoverCheck r = recover_with_cli(file, dir + "/recovered.mcap", dir);
    EXPECT_TRUE(r.complete) << "teleop-log recover did not make a complete file";
    EXPECT_EQ(r.messages, messages);
  }
}

TEST(RecordingKill, VehicleLogHasNoGapAndRecovers) {
  for (const unsigned seed : {11u, 12u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    const int kill_after_ms = std::uniform_int_distribution<int>(1000, 2500)(rng);
    const TestDir test_dir("fault-vehkill-" + std::to_string(seed));
    const std::string& dir = test_dir.path();
    const ServiceRun run = fault_run(seed % 2 ? "fastdds" : "cyclonedds", 29, 30, dir, "vehicle");
    auto vehicle = integration::start(Service::kVehicle, run);
    std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms));
    ASSERT_TRUE(vehicle->running()) << vehicle->output();
    const std::int64_t t_kill = monotonic_ns();
    vehicle->signal(SIGKILL);
    ASSERT_EQ(vehicle->wait(2000ms), 128 + SIGKILL);

    log::Reader reader(run.log);
    std::map<std::string, std::pair<std::uint32_t, std::uint64_t>> last;  // topic -> (sequence, count)
    std::uint64_t gaps = 0, messages = 0;
    std::int64_t last_mode_ns = 0;
    ASSERT_NO_THROW(reader.for_each_message([&](const log::MessageView& m) {
      ++messages;
      auto& [seq, count] = last[m.channel.topic];
      if (count > 0 && m.sequence != seq + 1) ++gaps;
      seq = m.sequence;
      ++count;
      if (m.channel.topic == "vehicle/mode") last_mode_ns = static_cast<std::int64_t>(m.log_time_ns);
    }));
    const auto& s = reader.summary();
    std::printf("[figures] vehicle kill seed %u after %d ms: %llu messages on %zu channels, %llu sequence gaps, "
                "last vehicle/mode sample %.1f ms before the kill, torn tail %s\n",
                seed, kill_after_ms, static_cast<unsigned long long>(messages), last.size(),
                static_cast<unsigned long long>(gaps), (t_kill - last_mode_ns) * 1e-6, s.torn_tail ? "yes" : "no");
    EXPECT_FALSE(s.complete);
    EXPECT_TRUE(s.torn_tail);
    EXPECT_EQ(gaps, 0u) << "a record in the middle of the file is missing";
    EXPECT_GT(last["vehicle/mode"].second, 500u);
    EXPECT_LT(t_kill - last_mode_ns, kLogLossBoundNs);

    const RecoverCheck r = recover_with_cli(run.log, dir + "/recovered.mcap", dir);
    EXPECT_TRUE(r.complete);
    EXPECT_EQ(r.messages, messages);
  }
}

}  // namespace
}  // namespace teleop::fault

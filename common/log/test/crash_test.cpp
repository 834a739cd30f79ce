// SIGKILL a recording process at random points between chunk writes: every chunk written
// before the kill is read back intact, the torn tail is detected, and recover() yields a
// complete, indexed file that the reference reader (@mcap/core) accepts.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "crash_samples.hpp"
#include "log/reader.hpp"
#include "log/recorder.hpp"
#include "node_check.hpp"
#include "temp_dir.hpp"

namespace teleop::log {
namespace {

// Starts the writer, waits until it has announced `flushes` chunk writes, SIGKILLs it;
// returns the last "flushed N" it printed (lines already in the pipe at the kill count: they
// were printed before it). The kill lands at a random point of the writer's flush cycle.
std::uint64_t run_and_kill(const std::string& path, const char* compression, int flushes) {
  int fds[2];
  if (::pipe(fds) != 0) return 0;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execl(TELEOP_LOG_CRASH_WRITER, TELEOP_LOG_CRASH_WRITER, path.c_str(), compression, nullptr);
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string text;
  auto read_some = [&](int timeout_ms) {
    pollfd p{fds[0], POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    char buffer[4096];
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n <= 0) return false;
    text.append(buffer, static_cast<std::size_t>(n));
    return true;
  };
  auto lines = [&] {
    int n = 0;
    for (char ch : text) n += ch == '\n';
    return n;
  };
  // 10 s per line is far beyond the 50 ms flush interval: only a writer that stopped
  // flushing fails here.
  while (lines() < flushes && read_some(10000)) {
  }
  EXPECT_GE(lines(), flushes) << "the writer stopped announcing flushes";
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "writer exited early: " << status;
  while (read_some(0)) {
  }
  ::close(fds[0]);
  std::uint64_t last = 0;
  std::size_t pos = 0;
  while ((pos = text.find("flushed ", pos)) != std::string::npos) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a partial line: ignore
    last = std::stoull(text.substr(pos + 8, end - pos - 8));
    pos = end;
  }
  return last;
}

// Checks that the file's messages are exactly the writer's sequence, in order; returns how
// many there are.
std::uint64_t check_prefix(const std::string& path) {
  Reader reader(path);
  std::uint64_t k = 0;
  reader.for_each_message([&](const MessageView& m) {
    const std::uint64_t i = k / 2 + 1;
    if (k % 2 == 0) {
      EXPECT_EQ(m.channel.topic, "station/reference");
      EXPECT_EQ(m.decode<msgs::Reference>(), test::crash_reference(i)) << "message " << k;
    } else {
      EXPECT_EQ(m.channel.topic, "vehicle/feedback");
      EXPECT_EQ(m.decode<msgs::Feedback>(), test::crash_feedback(i)) << "message " << k;
    }
    EXPECT_EQ(m.log_time_ns, i * 1000000);
    ++k;
  });
  return k;
}

TEST(CrashSafety, SigkillBetweenChunkWritesLosesOnlyTheOpenChunk) {
  test::TempDir dir;
  const char* const compressions[] = {"zstd", "lz4", "none"};
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const char* compression = compressions[seed % 3];
    SCOPED_TRACE("seed " + std::to_string(seed) + ", " + compression);
    std::mt19937 rng(seed);
    const int flushes = 2 + static_cast<int>(rng() % 6);
    const std::string path = dir.file("crash" + std::to_string(seed) + ".mcap");
    const std::uint64_t flushed = run_and_kill(path, compression, flushes);
    ASSERT_GT(flushed, 0u);

    Reader reader(path);
    const FileSummary s = reader.summary();
    EXPECT_TRUE(s.torn_tail);
    EXPECT_FALSE(s.complete);
    EXPECT_FALSE(s.has_summary);
    EXPECT_EQ(s.compression, compression);
    // One chunk per announced flush at least (a line may be overtaken by the next write).
    EXPECT_GE(s.chunk_count, static_cast<std::uint64_t>(flushes));
    // Whatever follows the last complete chunk is one torn record, at most one chunk: the
    // 50 ms interval holds 100 messages, far below the 1 MiB chunk bound.
    EXPECT_LT(s.file_size - s.valid_end, RecorderOptions{}.chunk_size);
    const std::uint64_t found = check_prefix(path);
    EXPECT_GE(found, flushed) << "messages announced as written are missing";
    EXPECT_EQ(found, s.message_count);

    const std::string fixed = dir.file("crash" + std::to_string(seed) + ".recovered.mcap");
    const RecoverResult r = recover(path, fixed);
    EXPECT_TRUE(r.was_torn);
    EXPECT_EQ(r.messages, found);
    Reader again(fixed);
    const FileSummary t = again.summary();
    EXPECT_TRUE(t.complete);
    EXPECT_TRUE(t.has_summary);
    EXPECT_TRUE(t.statistics_match);  // messages and chunks
    EXPECT_EQ(t.compression, compression);
    EXPECT_EQ(check_prefix(fixed), found);

    if (test::node_available()) {
      const auto result = test::run_mcap_check(fixed);
      ASSERT_EQ(result.exit_code, 0) << result.output;
      const std::string n = std::to_string((found + 1) / 2), m = std::to_string(found / 2);
      EXPECT_NE(result.output.find("\"indexed\":true,\"complete\":true"), std::string::npos)
          << result.output;
      EXPECT_NE(result.output.find("\"messageCounts\":{\"station/reference\":" + n +
                                   ",\"vehicle/feedback\":" + m + "}"),
                std::string::npos)
          << result.output;
    }
  }
}

// A file cut inside a chunk (a kill during its write()) keeps every earlier chunk.
TEST(CrashSafety, RecoverKeepsEveryCompleteChunkOfACutFile) {
  test::TempDir dir;
  const std::string path = dir.file("cut.mcap");
  ASSERT_GT(run_and_kill(path, "zstd", 4), 0u);
  // A message's offset is its chunk's: find the last chunk and what precedes it.
  std::uint64_t last_chunk = 0, before_last = 0, total = 0;
  Reader(path).for_each_message([&](const MessageView& m) {
    if (m.offset != last_chunk) before_last = total;
    last_chunk = m.offset;
    ++total;
  });
  ASSERT_GT(before_last, 0u) << "needs two chunks at least";
  ASSERT_EQ(::truncate(path.c_str(), static_cast<off_t>(last_chunk + 100)), 0);
  Reader cut(path);
  const FileSummary s = cut.summary();
  EXPECT_TRUE(s.torn_tail);
  EXPECT_EQ(s.valid_end, last_chunk);
  EXPECT_EQ(s.message_count, before_last);
  EXPECT_EQ(check_prefix(path), before_last);
  const std::string fixed = dir.file("cut.recovered.mcap");
  EXPECT_EQ(recover(path, fixed).messages, before_last);
  EXPECT_EQ(check_prefix(fixed), before_last);
}

}  // namespace
}  // namespace teleop::log

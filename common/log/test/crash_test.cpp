// SIGKILL a recording process at random points: everything flushed before the kill is read
// back intact, the torn tail is detected, and recover() yields a complete file that the
// reference reader (@mcap/core) accepts.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <string>

#include "crash_samples.hpp"
#include "log/reader.hpp"
#include "node_check.hpp"
#include "temp_dir.hpp"

namespace teleop::log {
namespace {

// Starts the writer, lets it run `run_for`, SIGKILLs it; returns the last "flushed N" it
// printed (lines already in the pipe at the kill count: they were printed before it).
std::uint64_t run_and_kill(const std::string& path, std::chrono::milliseconds run_for) {
  int fds[2];
  if (::pipe(fds) != 0) return 0;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execl(TELEOP_LOG_CRASH_WRITER, TELEOP_LOG_CRASH_WRITER, path.c_str(), nullptr);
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
  const auto deadline = std::chrono::steady_clock::now() + run_for;
  while (std::chrono::steady_clock::now() < deadline) read_some(5);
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

TEST(CrashSafety, SigkillAtRandomPointsLosesNothingFlushed) {
  test::TempDir dir;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    const auto run_for = std::chrono::milliseconds(150 + rng() % 550);
    const std::string path = dir.file("crash" + std::to_string(seed) + ".mcap");
    const std::uint64_t flushed = run_and_kill(path, run_for);
    ASSERT_GT(flushed, 0u) << "the writer reported no flush in " << run_for.count() << " ms";

    Reader reader(path);
    const FileSummary s = reader.summary();
    EXPECT_TRUE(s.torn_tail);
    EXPECT_FALSE(s.complete);
    EXPECT_FALSE(s.has_summary);
    const std::uint64_t found = check_prefix(path);
    EXPECT_GE(found, flushed);
    EXPECT_EQ(found, s.message_count);

    const std::string fixed = dir.file("crash" + std::to_string(seed) + ".recovered.mcap");
    const RecoverResult r = recover(path, fixed);
    EXPECT_TRUE(r.was_torn);
    EXPECT_EQ(r.messages, found);
    Reader again(fixed);
    const FileSummary t = again.summary();
    EXPECT_TRUE(t.complete);
    EXPECT_TRUE(t.has_summary);
    EXPECT_TRUE(t.statistics_match);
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

// A torn file cut inside a record (not just between flushes) is recovered too.
TEST(CrashSafety, RecoverKeepsEveryCompleteRecordOfACutFile) {
  test::TempDir dir;
  const std::string path = dir.file("cut.mcap");
  const std::uint64_t flushed = run_and_kill(path, std::chrono::milliseconds(300));
  ASSERT_GT(flushed, 0u);
  Reader reader(path);
  const std::uint64_t size = reader.summary().file_size;
  ASSERT_EQ(::truncate(path.c_str(), static_cast<off_t>(size - 17)), 0);
  Reader cut(path);
  const FileSummary s = cut.summary();
  EXPECT_TRUE(s.torn_tail);
  EXPECT_LT(s.valid_end, size - 17);
  const std::uint64_t found = check_prefix(path);
  const std::string fixed = dir.file("cut.recovered.mcap");
  EXPECT_EQ(recover(path, fixed).messages, found);
  EXPECT_EQ(check_prefix(fixed), found);
}

}  // namespace
}  // namespace teleop::log

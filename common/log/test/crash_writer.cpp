// Test helper for log_crash_test: records at 1 kHz until killed and prints, after every
// chunk write it observes, "flushed N" (N = messages whose chunk reached the kernel).
// Samples are a pure function of their index so the test can check what it reads back.
//   usage: log_crash_writer FILE [COMPRESSION]   ("none", "zstd", "lz4"; default: the
//   recorder's default)
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "log/recorder.hpp"
#include "crash_samples.hpp"

int main(int argc, char** argv) {
  using namespace teleop;
  log::RecorderOptions options;
  if (argc < 2 || argc > 3 ||
      (argc == 3 && !log::mcap::parse_compression(argv[2], options.compression))) {
    std::fprintf(stderr, "usage: log_crash_writer FILE [none|zstd|lz4]\n");
    return 2;
  }
  auto rec = log::Recorder::open(argv[1], options);
  auto ref = rec->add_channel<msgs::Reference>("station/reference");
  auto fb = rec->add_channel<msgs::Feedback>("vehicle/feedback");
  std::uint64_t last_reported = 0;
  auto next = std::chrono::steady_clock::now();
  for (std::uint64_t i = 1; i <= 60000; ++i) {
    const auto t = static_cast<std::int64_t>(i) * 1000000;
    if (!rec->record(ref, log::test::crash_reference(i), t, t)) return 3;
    if (!rec->record(fb, log::test::crash_feedback(i), t, t)) return 3;
    const std::uint64_t flushed = rec->stats().flushed;
    if (flushed != last_reported) {
      char line[64];
      const int n = std::snprintf(line, sizeof(line), "flushed %llu\n",
                                  static_cast<unsigned long long>(flushed));
      if (::write(STDOUT_FILENO, line, static_cast<std::size_t>(n)) != n) return 4;
      last_reported = flushed;
    }
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
  return 0;
}

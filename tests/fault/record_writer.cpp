// fault_record_writer: records a counter at a steady rate with log::Recorder and announces,
// on stdout with an unbuffered write(2), every time the recorder says more samples reached
// the kernel ("flushed=N"). The fault suite SIGKILLs it at a random time: the last announced
// N is a lower bound on what the file must hold, in order, with no gap.
//
//   fault_record_writer FILE.mcap [--rate-hz 2000] [--seconds 30]
//
// Channel "fault/counter" (log::signals::Counters): values[0] = 0, 1, 2, ... and a second
// channel "fault/pose" every other sample, so the file interleaves two channels as a
// service's does.

#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "log/recorder.hpp"
#include "log/signals.hpp"

namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void announce(const char* text) {
  const std::size_t n = std::strlen(text);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(1, text + done, n - done);
    if (w <= 0) return;
    done += static_cast<std::size_t>(w);
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace teleop;
  if (argc < 2) {
    std::fprintf(stderr, "usage: fault_record_writer FILE.mcap [--rate-hz R] [--seconds S]\n");
    return 2;
  }
  const std::string path = argv[1];
  double rate_hz = 2000, seconds = 30;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--rate-hz") rate_hz = std::stod(argv[i + 1]);
    else if (k == "--seconds") seconds = std::stod(argv[i + 1]);
    else {
      std::fprintf(stderr, "fault_record_writer: unknown option '%s'\n", k.c_str());
      return 2;
    }
  }
  try {
    auto rec = log::Recorder::open(path);
    const auto counter = rec->add_channel<log::signals::Counters>("fault/counter");
    const auto pose = rec->add_channel<log::signals::Pose>("fault/pose", {{"frame", "W"}});
    const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz);
    const std::int64_t t0 = monotonic_ns();
    const auto n = static_cast<std::uint64_t>(seconds * rate_hz);
    std::uint64_t announced = 0;
    announce("started\n");
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::int64_t due = t0 + static_cast<std::int64_t>(i) * period_ns;
      timespec ts{due / 1000000000LL, due % 1000000000LL};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      log::signals::Counters c;
      c.stamp_ns = monotonic_ns();
      c.values[0] = i;
      if (!rec->record(counter, c, c.stamp_ns, c.stamp_ns)) {
        std::fprintf(stderr, "fault_record_writer: record %llu refused\n", static_cast<unsigned long long>(i));
        return 1;
      }
      if (i % 2 == 0) {
        log::signals::Pose p;
        p.stamp_ns = c.stamp_ns;
        p.p = {static_cast<double>(i), 0.0, 0.0};
        rec->record(pose, p, p.stamp_ns, p.stamp_ns);
      }
      const std::uint64_t flushed = rec->stats().flushed;
      if (flushed != announced) {
        char line[64];
        std::snprintf(line, sizeof line, "flushed=%llu\n", static_cast<unsigned long long>(flushed));
        announce(line);
        announced = flushed;
      }
    }
    rec->close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fault_record_writer: %s\n", e.what());
    return 1;
  }
  return 0;
}

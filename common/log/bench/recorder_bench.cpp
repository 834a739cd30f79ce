// Sustained write rate of the Recorder: N channels at 1 kHz each (small samples) for T s.
// Reports the CPU of producer + writer thread as % of one core, the time the producer
// spends inside record() (p50, p99, p99.9, max), drops, and file size per minute.
//   usage: log_recorder_bench [seconds=10] [channels=20] [file=/tmp/teleop_log_bench.mcap]
//                             [compression=zstd|lz4|none]
// Second mode, for real data: rewrites the messages of a recorded FILE into chunks of
// CHUNK_KIB KiB with each compression and reports size per minute of log time and the
// writer's CPU (chunking + compression + indexes) per minute of log time.
//   usage: log_recorder_bench --rechunk FILE [chunk_kib=140]
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>
#include <vector>

#include "log/reader.hpp"
#include "log/recorder.hpp"
#include "stats/percentiles.hpp"

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

struct Sample {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::vector<std::uint8_t> data;
};

// Writes `samples` through an mcap::Writer; returns the file size, adds the thread CPU.
std::uint64_t write_chunked(const teleop::log::FileSummary& s, const std::vector<Sample>& samples,
                            teleop::log::mcap::Compression compression, std::size_t chunk_size,
                            double& cpu) {
  const double cpu0 = thread_cpu_s();
  teleop::log::mcap::Writer w(compression, chunk_size);
  w.start(s.profile, s.library);
  for (const auto& schema : s.schemas) w.add_schema(schema.id, schema.name, schema.encoding, schema.data);
  for (const auto& c : s.channels) {
    w.add_channel(c.id, c.schema_id, c.topic, c.message_encoding, c.metadata);
  }
  for (const auto& m : samples) {
    w.add_message(m.channel, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
    if (w.pending().size() > (1u << 20)) w.consume_pending();
  }
  w.finish();
  w.consume_pending();
  cpu += thread_cpu_s() - cpu0;
  return w.bytes_produced();
}

int rechunk(const std::string& input, std::size_t chunk_kib) {
  using namespace teleop::log;
  Reader reader(input);
  std::vector<Sample> samples;
  reader.for_each_message([&](const MessageView& m) {
    samples.push_back({m.channel.id, m.sequence, m.log_time_ns, m.publish_time_ns,
                       std::vector<std::uint8_t>(m.data, m.data + m.size)});
  });
  const FileSummary s = reader.summary();
  const double minutes = 1e-9 * static_cast<double>(s.end_time_ns - s.start_time_ns) / 60.0;
  std::printf("log_recorder_bench --rechunk %s: %zu messages on %zu channels, %.2f min of log "
              "time, %.1f MB as read (%.1f MB/min)\n",
              input.c_str(), samples.size(), s.channels.size(), minutes, s.file_size / 1e6,
              s.file_size / 1e6 / minutes);
  for (auto c : {mcap::Compression::kNone, mcap::Compression::kLz4, mcap::Compression::kZstd}) {
    double cpu = 0;
    const int runs = 3;  // CPU: the mean of 3 runs (one run is ~0.1 s, near the clock's noise)
    std::uint64_t size = 0;
    for (int r = 0; r < runs; ++r) size = write_chunked(s, samples, c, chunk_kib * 1024, cpu);
    const auto name = mcap::compression_name(c);
    std::printf("  %-5s %9.1f MB  %6.1f MB/min  %.2fx smaller than unchunked  writer CPU %.0f ms "
                "per minute of log (%.2f %% of one core)\n",
                name.empty() ? "none" : std::string(name).c_str(), size / 1e6, size / 1e6 / minutes,
                static_cast<double>(s.file_size) / static_cast<double>(size),
                1e3 * cpu / runs / minutes, 100 * cpu / runs / (minutes * 60));
  }
  return 0;
}

// A realistic mix: a third each of Reference (140 B), Feedback (108 B), Wrench (60 B).
struct BenchChannels {
  std::vector<teleop::log::ChannelId<teleop::msgs::Reference>> refs;
  std::vector<teleop::log::ChannelId<teleop::msgs::Feedback>> fbs;
  std::vector<teleop::log::ChannelId<teleop::log::signals::Wrench>> wrenches;
};

BenchChannels add_channels(teleop::log::Recorder& rec, int channels) {
  using namespace teleop;
  BenchChannels b;
  for (int c = 0; c < channels; ++c) {
    const std::string topic = "bench/" + std::to_string(c);
    if (c % 3 == 0) b.refs.push_back(rec.add_channel<msgs::Reference>(topic));
    else if (c % 3 == 1) b.fbs.push_back(rec.add_channel<msgs::Feedback>(topic));
    else b.wrenches.push_back(rec.add_channel<log::signals::Wrench>(topic));
  }
  return b;
}

// Baseline: the same 1 kHz loop (sleep, clock reads) without record(), so the figure
// below can separate the recorder's cost from the loop's own wake-ups. CPU per second [s/s].
double bare_loop_cpu(int channels) {
  double baseline_cpu = 0;
  const int baseline_seconds = 3;
  std::thread([&] {
    const double cpu0 = thread_cpu_s();
    auto next = std::chrono::steady_clock::now();
    std::int64_t sink = 0;
    for (int k = 0; k < baseline_seconds * 1000; ++k) {
      for (int c = 0; c < channels; ++c) sink += now_ns() - now_ns();
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
    }
    baseline_cpu = (thread_cpu_s() - cpu0) / baseline_seconds;
    if (sink == 1) std::puts("");  // keeps the clock reads from being optimised out
  }).join();
  return baseline_cpu;
}

// The 1 kHz producer: every channel recorded each tick, each record() timed. Returns the
// producer thread's CPU time [s].
double produce(teleop::log::Recorder& rec, const BenchChannels& ch, std::size_t ticks,
               std::vector<std::uint32_t>& durations_ns) {
  using namespace teleop;
  double producer_cpu = 0;
  std::thread producer([&] {
    const double cpu0 = thread_cpu_s();
    msgs::Reference r;
    msgs::Feedback f;
    log::signals::Wrench w;
    auto next = std::chrono::steady_clock::now();
    auto timed = [&](auto channel, const auto& sample, std::int64_t t) {
      const std::int64_t a = now_ns();
      rec.record(channel, sample, t, t);
      durations_ns.push_back(static_cast<std::uint32_t>(now_ns() - a));
    };
    for (std::size_t k = 0; k < ticks; ++k) {
      const std::int64_t t = now_ns();
      r.header.sequence_number = f.header.sequence_number = k;
      r.p_WSref[0] = f.wrench_ext_S[0] = w.wrench[0] = static_cast<double>(k);
      w.stamp_ns = t;
      for (auto c : ch.refs) timed(c, r, t);
      for (auto c : ch.fbs) timed(c, f, t);
      for (auto c : ch.wrenches) timed(c, w, t);
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
    }
    producer_cpu = thread_cpu_s() - cpu0;
  });
  producer.join();
  return producer_cpu;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace teleop;
  if (argc > 2 && std::string(argv[1]) == "--rechunk") {
    return rechunk(argv[2], argc > 3 ? static_cast<std::size_t>(std::atoi(argv[3])) : 140);
  }
  const int seconds = argc > 1 ? std::atoi(argv[1]) : 10;
  const int channels = argc > 2 ? std::atoi(argv[2]) : 20;
  const std::string path = argc > 3 ? argv[3] : "/tmp/teleop_log_bench.mcap";
  log::RecorderOptions options;
  if (seconds <= 0 || channels <= 0 ||
      (argc > 4 && !log::mcap::parse_compression(argv[4], options.compression))) {
    std::fprintf(stderr, "usage: log_recorder_bench [seconds>0] [channels>0] [file] [zstd|lz4|none]\n"
                         "       log_recorder_bench --rechunk FILE [chunk_kib]\n");
    return 2;
  }

  auto rec = log::Recorder::open(path, options);
  const BenchChannels ch = add_channels(*rec, channels);
  const double baseline_cpu = bare_loop_cpu(channels);

  const std::size_t ticks = static_cast<std::size_t>(seconds) * 1000;
  std::vector<std::uint32_t> durations_ns;
  durations_ns.reserve(ticks * static_cast<std::size_t>(channels));
  const double process_cpu0 = process_cpu_s();
  const auto wall0 = std::chrono::steady_clock::now();

  const double producer_cpu = produce(*rec, ch, ticks, durations_ns);
  rec->close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double total_cpu = process_cpu_s() - process_cpu0;
  const auto stats = rec->stats();
  const double size = static_cast<double>(std::filesystem::file_size(path));

  const stats::Summary record_ns = stats::summarize(std::vector<double>(durations_ns.begin(), durations_ns.end()));
  const auto compression = log::mcap::compression_name(options.compression);
  std::printf("log_recorder_bench: %d channels x 1 kHz for %.1f s (%llu samples), chunks %s\n",
              channels, wall, static_cast<unsigned long long>(stats.recorded),
              compression.empty() ? "uncompressed" : std::string(compression).c_str());
  std::printf("  dropped             %llu\n", static_cast<unsigned long long>(stats.dropped));
  std::printf("  failed              %s\n", stats.failed ? stats.failure.c_str() : "no");
  std::printf("  CPU producer+writer %.2f %% of one core (producer thread %.2f %%, rest %.2f %%)\n",
              100 * total_cpu / wall, 100 * producer_cpu / wall,
              100 * (total_cpu - producer_cpu) / wall);
  std::printf("  CPU of the recorder %.2f %% of one core (producer+writer minus the bare 1 kHz "
              "loop, %.2f %%)\n",
              100 * (total_cpu / wall - baseline_cpu), 100 * baseline_cpu);
  std::printf("  record() time       p50 %.2f us, p99 %.2f us, p99.9 %.2f us, max %.2f us\n",
              record_ns.p50 / 1000.0, record_ns.p99 / 1000.0, record_ns.p999 / 1000.0, record_ns.max / 1000.0);
  std::printf("  file                %.1f MB, %.1f MB per minute\n", size / 1e6,
              size / 1e6 / wall * 60.0);
  std::filesystem::remove(path);
  return stats.dropped == 0 && !stats.failed ? 0 : 1;
}

// The cost and scale benchmark (docs/cost.md): N push-and-slide pairs on one domain, or
// across two network namespaces, each process's CPU per thread over a steady window.
//
//   build/tests/scale/scale_bench --pairs 8 --vendor cyclonedds [--vehicle-vendor V]
//       [--domain 227] [--max-pairs 16] [--no-record] [--netns] [--threads]
//       [--window-from 4] [--window 10] [--hog-at S] [--hog-for 2]
//       [--station-config OVERLAY] [--vehicle-config OVERLAY] [--scenario FILE] [--out DIR]
//   build/tests/scale/scale_bench --bare-loop 10    # the floor: an empty 1 kHz RealtimeLoop
//   build/tests/scale/scale_bench --bare-pair 10    # the floor of a pair: two wake-ups per ms, no DDS
//
// Exit 0 when every pair reached contact with 0 rejects, 1 otherwise, 2 on bad arguments.
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <memory>

#include <chrono>
#include <cstdio>
#include <thread>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "pairs.hpp"
#include "process.hpp"
#include "runtime/realtime_loop.hpp"

namespace {

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

double cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

// An empty step on the services' RealtimeLoop: what the 1 kHz wake-ups alone cost.
int bare_loop(double seconds) {
  teleop::runtime::RealtimeLoop loop({});
  const double c0 = cpu_s();
  const auto t0 = std::chrono::steady_clock::now();
  loop.start([](const teleop::runtime::Tick&) {});
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  loop.stop();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("bare 1 kHz loop: %.2f %% of one core over %.1f s (load avg %s); %s\n", 100.0 * (cpu_s() - c0) / wall,
              wall, load_average().c_str(), loop.stats().summary().c_str());
  return 0;
}

// The floor of a service's shape without DDS: two sides on loopback UDP, each a 1 kHz
// RealtimeLoop that sends one 256-byte datagram per tick to the other side (a Reference or a
// Feedback is 200-odd bytes on the wire), and a thread blocked in recv() that wakes per
// datagram: the two wake-ups per millisecond a service pays before any DDS work.
struct BareSide {
  int fd = -1;
  sockaddr_in addr{};
  std::atomic<std::uint64_t> received{0};
  std::thread rx;
};

void open_side(BareSide& s) {
  s.fd = socket(AF_INET, SOCK_DGRAM, 0);
  s.addr.sin_family = AF_INET;
  s.addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof s.addr;
  if (s.fd < 0 || bind(s.fd, reinterpret_cast<sockaddr*>(&s.addr), len) != 0 ||
      getsockname(s.fd, reinterpret_cast<sockaddr*>(&s.addr), &len) != 0)
    throw std::runtime_error("bare pair: no loopback UDP socket");
  s.rx = std::thread([&s] {
    std::array<char, 512> buf{};
    while (recv(s.fd, buf.data(), buf.size(), 0) > 1) s.received.fetch_add(1, std::memory_order_relaxed);
  });
}

void send_to(const BareSide& from, const BareSide& to, std::size_t bytes) {
  static const std::array<char, 256> payload{};
  sendto(from.fd, payload.data(), bytes, 0, reinterpret_cast<const sockaddr*>(&to.addr), sizeof to.addr);
}

int bare_pair(double seconds) {
  BareSide a, b;
  open_side(a);
  open_side(b);
  teleop::runtime::RealtimeLoop loop_a({}), loop_b({});
  const double c0 = cpu_s();
  const auto t0 = std::chrono::steady_clock::now();
  loop_a.start([&](const teleop::runtime::Tick&) { send_to(a, b, 256); });
  loop_b.start([&](const teleop::runtime::Tick&) { send_to(b, a, 256); });
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  loop_a.stop();
  loop_b.stop();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double pct = 100.0 * (cpu_s() - c0) / wall / 2.0;
  for (BareSide* s : {&a, &b}) {
    send_to(*s, *s, 1);  // stops its receive thread
    s->rx.join();
    close(s->fd);
  }
  std::printf("bare pair (1 kHz loop + UDP send, receive thread per datagram): %.2f %% of one core per side over "
              "%.1f s (load avg %s); datagrams received %llu / %llu; side A %s\n",
              pct, wall, load_average().c_str(), static_cast<unsigned long long>(a.received.load()),
              static_cast<unsigned long long>(b.received.load()), loop_a.stats().summary().c_str());
  return 0;
}

int usage(const char* why) {
  std::fprintf(stderr, "scale_bench: %s (see the comment at the top of tests/scale/scale_bench.cpp)\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using teleop::scale::PairsOptions;
  setenv("TELEOP_SOURCE_DIR", TELEOP_SOURCE_DIR, 0);
  setenv("TELEOP_BINARY_DIR", TELEOP_BINARY_DIR, 0);
  PairsOptions o;
  o.domain = 227;
  o.floor = true;
  bool threads = false;
  int max_pairs = 0;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--bare-loop") return bare_loop(std::stod(value()));
    if (a == "--bare-pair") return bare_pair(std::stod(value()));
    if (a == "--pairs") o.pairs = std::stoi(value());
    else if (a == "--vendor") o.station_vendor = o.vehicle_vendor = value();
    else if (a == "--vehicle-vendor") o.vehicle_vendor = value();
    else if (a == "--domain") o.domain = static_cast<std::uint32_t>(std::stoul(value()));
    else if (a == "--max-pairs") max_pairs = std::stoi(value());
    else if (a == "--no-record") o.record = false;
    else if (a == "--netns") o.netns = true;
    else if (a == "--threads") threads = true;
    else if (a == "--window-from") o.window_from_s = std::stod(value());
    else if (a == "--window") o.window_s = std::stod(value());
    else if (a == "--hog-at") o.hog_at_s = std::stod(value());
    else if (a == "--hog-for") o.hog_s = std::stod(value());
    else if (a == "--station-config") o.station_overlays.push_back(value());
    else if (a == "--vehicle-config") o.vehicle_overlays.push_back(value());
    else if (a == "--scenario") o.scenario = value();
    else if (a == "--out") out = value();
    else return usage(("unknown argument " + a).c_str());
  }
  if (o.pairs < 1) return usage("--pairs must be >= 1");
  o.dir = out.empty() ? teleop::testing::make_temp_dir("scale-bench") : out;
  std::filesystem::create_directories(o.dir);
  if (max_pairs > 0) {
    const std::string overlay = o.dir + "/max_pairs.yaml";
    std::ofstream(overlay) << "dds:\n  max_pairs: " << max_pairs << "\n";
    o.station_overlays.push_back(overlay);
    o.vehicle_overlays.push_back(overlay);
  }
  std::printf("scale_bench: %d pair(s), station %s, vehicle %s, domain %u%s, recording %s, load avg before: %s\n",
              o.pairs, o.station_vendor.c_str(), o.vehicle_vendor.c_str(), o.domain, o.netns ? " (two netns)" : "",
              o.record ? "on" : "off", load_average().c_str());
  std::fflush(stdout);
  const auto run = teleop::scale::run_pairs(o);
  std::printf("%s", teleop::scale::pair_table(run).c_str());
  if (threads) std::printf("%s", teleop::scale::thread_table(run).c_str());
  if (o.hog_at_s > 0) std::printf("hog: %.2f s of CPU\n%s", run.hog_cpu_s, teleop::scale::overload_table(run).c_str());
  std::printf("load avg after: %s; logs in %s\n", load_average().c_str(), o.dir.c_str());
  bool ok = true;
  for (const auto& r : run.pairs) ok = ok && r.station_rc == 0 && r.vehicle_rc == 0 && r.contact() && r.rejects() == 0;
  return ok ? 0 : 1;
}

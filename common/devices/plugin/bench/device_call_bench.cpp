// Call time of the real-device hooks as the 1 kHz thread sees them: PluginHapticDevice::read()
// + write() around the probe plugin (the host's timing, guarding and conversion included), and
// SpacenavDevice::read() while a stand-in spacenavd streams motion every 8 ms through the real
// libspnav. Paced at 1 kHz on an absolute deadline, like the service loop.
//   device_call_bench [seconds per case, default 10]
// Prints p50 / p99 / p99.9 / max per case [us].

#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "devices/plugin/plugin_haptic_device.hpp"
#include "devices/spacenav/spacenav_device.hpp"
#include "spacenavd_stand_in.hpp"
#include "stats/percentiles.hpp"

namespace {

using teleop::devices::HapticDevice;

// Runs `cycle` at 1 kHz for `seconds`, returns the duration of each call [us].
template <class Cycle>
std::vector<double> paced(double seconds, Cycle&& cycle) {
  const int n = static_cast<int>(seconds * 1000);
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(n));
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (int i = 0; i < n; ++i) {
    next.tv_nsec += 1000000;
    if (next.tv_nsec >= 1000000000) {
      next.tv_nsec -= 1000000000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    const auto start = std::chrono::steady_clock::now();
    cycle(i * 1e-3);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  return us;
}

void print(const char* name, const std::vector<double>& us) {
  const auto s = teleop::stats::summarize(us);
  std::printf("%-44s n=%zu p50=%.2f p99=%.2f p99.9=%.2f max=%.1f us\n", name, s.count, s.p50, s.p99, s.p999, s.max);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;

  teleop::devices::PluginConfig plugin;
  plugin.path = PROBE_PLUGIN;
  plugin.call_budget_us = 1e6;  // measuring, not judging
  plugin.config_yaml = "{mode: ok}";
  teleop::devices::PluginHapticDevice device(plugin, "bench", 1000.0);
  const teleop::math::Wrench zero = teleop::math::Wrench::Zero();
  print("plugin read()", paced(seconds, [&](double t) { device.read(t); }));
  print("plugin write()", paced(seconds, [&](double t) { device.write(t, zero); }));
  for (const auto& [key, value] : device.report().figures) std::printf("  host figure %s = %.2f\n", key.c_str(), value);

  const std::string socket = "/tmp/teleop_spnav_bench_" + std::to_string(::getpid()) + ".sock";
  teleop::devices::test::SpacenavdStandIn daemon(socket);
  ::setenv("SPNAV_SOCKET", socket.c_str(), 1);
  teleop::devices::SpacenavDevice spacemouse({}, "bench");
  daemon.await_client(std::chrono::seconds(2));
  std::atomic<bool> stop{false};
  std::thread feeder([&] {
    for (int i = 0; !stop; ++i) {
      daemon.motion({i % 350, 0, 0, 0, 0, 0});
      std::this_thread::sleep_for(std::chrono::milliseconds(8));
    }
  });
  print("spacenav read() (motion every 8 ms)", paced(seconds, [&](double t) { spacemouse.read(t); }));
  stop = true;
  feeder.join();
  return 0;
}

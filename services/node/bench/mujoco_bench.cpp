// Cost of the MuJoCo vehicle (platform.backend: mujoco, deploy/config/vehicle_mujoco.yaml,
// realism on) in the deployed lockstep loop, push-and-slide on the whiteboard:
//   * per 1 ms tick, the platform's read() + write(): MuJoCo step, tiltrotor allocation,
//     estimator, F/T (p50, p99.9; goal <= 100 us p99.9);
//   * the whole lockstep (station + vehicle nodes, links) against real time (goal >= 50x).
//   mujoco_bench     (the models and configs from TELEOP_SOURCE_DIR or the tree it was built from)

#include <chrono>
#include <cstdio>

#include "lockstep_host.hpp"
#include "stats/percentiles.hpp"

namespace teleop::service {
namespace {

using Clock = std::chrono::steady_clock;

// Times every read() and write() of the platform it wraps [us per tick].
class TimedPlatform final : public devices::VehiclePlatform {
 public:
  explicit TimedPlatform(std::unique_ptr<devices::VehiclePlatform> p) : p_(std::move(p)) { us_.reserve(70000); }
  devices::PlatformReading read(double t) override {
    const auto t0 = Clock::now();
    auto r = p_->read(t);
    tick_us_ = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    return r;
  }
  void write(double t, const devices::PlatformCommand& c) override {
    const auto t0 = Clock::now();
    p_->write(t, c);
    us_.push_back(tick_us_ + std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  std::optional<devices::PlatformTruth> truth() const override { return p_->truth(); }
  std::optional<devices::PlatformScene> scene() const override { return p_->scene(); }
  devices::DeviceReport report() const override { return p_->report(); }
  const std::vector<double>& us() const { return us_; }

 private:
  std::unique_ptr<devices::VehiclePlatform> p_;
  std::vector<double> us_;
  double tick_us_ = 0;
};

const char* kScenario = R"(
haptic:
  simulated:
    scenario:
      name: bench_push_slide
      duration_s: 60
      intents:
        - {start_s: 0.5, end_s: 6, kind: hold_displacement, axis: 0, value: 0.1, ramp_s: 0.5}
        - {start_s: 6, end_s: 25, kind: push, axis: 0, value: 6, ramp_s: 0.5}
        - {start_s: 25, end_s: 40, kind: push, direction: [1, 0, 0.7, 0, 0, 0], value: 6, ramp_s: 0.5}
        - {start_s: 40, end_s: 55, kind: push, direction: [1, 0, -0.7, 0, 0, 0], value: 6, ramp_s: 0.5}
        - {start_s: 55, end_s: 60, kind: hold_displacement, axis: 0, value: -0.1, ramp_s: 0.5}
)";

int run() {
  VehicleSetup vehicle = load_vehicle(deployed_config("vehicle", {deployed_layer("vehicle_mujoco.yaml")}), {});
  auto timed = std::make_unique<TimedPlatform>(std::move(vehicle.platform));
  TimedPlatform* t = timed.get();
  vehicle.platform = std::move(timed);
  StationSetup station = load_station(deployed_config("station", {{"bench.yaml", kScenario}}), {});
  LockstepHost host(std::move(station), std::move(vehicle), false);
  const auto t0 = Clock::now();
  host.run(70.0);
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const stats::Summary s = stats::summarize(t->us());
  const devices::DeviceReport r = host.vehicle().platform().report();
  std::printf("mujoco platform tick (read + write: MuJoCo step, allocation, estimator, F/T) [us]: %s mean=%.1f\n",
              stats::to_string(s).c_str(), s.mean);
  std::printf("lockstep: %.1f s virtual in %.2f s wall = %.1fx real time\n", host.time(), wall_s, host.time() / wall_s);
  std::printf("platform:");
  for (const auto& [k, v] : r.figures) std::printf(" %s=%.0f", k.c_str(), v);
  std::printf("\ngoals: p99.9 <= 100 us: %s; >= 50x real time: %s\n", s.p999 <= 100.0 ? "met" : "NOT met",
              host.time() / wall_s >= 50.0 ? "met" : "NOT met");
  return 0;
}

}  // namespace
}  // namespace teleop::service

int main() {
  try {
    return teleop::service::run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mujoco_bench: %s\n", e.what());
    return 2;
  }
}

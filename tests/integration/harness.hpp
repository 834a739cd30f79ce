#pragma once
// Acceptance-test harness for the two services: starts teleop-station / teleop-vehicle as
// real processes (real DDS over loopback) with their typed exit summaries (--summary, read with
// service::read_*_summary) and ready files (--ready, testing::wait_ready), and reads the
// signals they recorded (MCAP, common/log) back as time series, also while they run
// (wait_logged).
//
// Times: every log time is CLOCK_MONOTONIC [ns] of the recording process; all processes of
// a test run on one machine, so these times, monotonic_ns() here and the times of both
// services' logs are on one clock and can be subtracted directly.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "log/reader.hpp"
#include "log/signals.hpp"
#include "msgs/messages.hpp"
#include "process.hpp"
#include "wait.hpp"

namespace teleop::integration {

using testing::ChildProcess;

// Wall-time bound of a watchdog's action (hold, fade to zero) after the last fresh sample:
// the timeout, the tick that sees it and one more period for a loop that wakes late (absolute
// deadlines: a late tick is followed by on-time ones), plus what the acting tick's gap to the
// tick before it (`tick_gap_ns`) adds beyond one period: a loop that stalled on a loaded
// machine delays the action by its stall, which is the loop's lateness, not the watchdog's.
// That the tick before the action still saw a fresh sample is asserted on its own.
inline std::int64_t watchdog_bound_ns(std::int64_t timeout_ns, std::int64_t period_ns, std::int64_t tick_gap_ns) {
  return timeout_ns + 2 * period_ns + std::max<std::int64_t>(0, tick_gap_ns - period_ns);
}

// What one service run gets on its command line. Empty/zero fields are not passed.
struct ServiceRun {
  std::string vendor = "cyclonedds";  // fastdds | cyclonedds
  std::uint32_t domain = 60;          // 60..99: one per test so tests run in parallel
  std::uint32_t vehicle_id = 1;
  std::string config;    // "" = deploy/config/<service>.yaml of the source tree
  std::vector<std::string> overlays;  // --config layers after the base
  // The station's --scenario ("" = the config's). The vehicle's world is its own (--world,
  // "" = the config's); service_run() pairs a test scenario X.yaml with the world
  // X.world.yaml beside it when there is one.
  std::string scenario;
  std::string world;
  std::string summary;   // --summary FILE ("" = not passed); read back with read_*_summary
  std::string ready;     // --ready FILE ("" = not passed); wait on it with testing::wait_ready
  double duration_s = 0;  // 0 = not passed
  std::string log;        // MCAP path; "" = not passed
  std::string output;     // where stdout+stderr go (read back with ChildProcess::output())
};

enum class Service { kStation, kVehicle };

std::string service_binary(Service s);
std::vector<std::string> service_args(Service s, const ServiceRun& run);
std::unique_ptr<ChildProcess> start(Service s, const ServiceRun& run);
// The world beside a test scenario (X.yaml -> X.world.yaml), "" if there is none.
std::string world_of(const std::string& scenario);
// `vendor` on `domain` with `scenario` (and its world) for `duration_s` (0 = not passed), writing
// `<dir>/<name>.out` and, if `record`, `<dir>/<name>.mcap`; the deployed config.
ServiceRun service_run(const std::string& vendor, std::uint32_t domain, const std::string& scenario,
                       double duration_s, const std::string& dir, const std::string& name, bool record = true);

// CLOCK_MONOTONIC [ns], the clock the services stamp their logs with.
std::int64_t monotonic_ns();

// A recorded sample with the log time it was recorded at.
template <class T>
struct Stamped {
  std::int64_t log_ns;
  T value;
};

// One pass over a recording, collecting the channels asked for:
//   Recording rec(path);
//   auto& mode = rec.channel<log::signals::ModeSignal>("vehicle/mode");
//   rec.read();  // throws on garbage or a missing channel; a torn tail is fine
// The files are ~10 MB per 10 s of run: one pass instead of one per channel matters on a
// busy 2-core CI machine.
class Recording {
 public:
  explicit Recording(std::string path) : path_(std::move(path)) {}
  template <class T>
  std::vector<Stamped<T>>& channel(const std::string& topic) {
    auto series = std::make_shared<std::vector<Stamped<T>>>();
    handlers_[topic] = [series](const log::MessageView& m) {
      series->push_back({static_cast<std::int64_t>(m.log_time_ns), m.decode<T>()});
    };
    keep_.push_back(series);
    return *series;
  }
  void read();
  const log::FileSummary& summary() const { return summary_; }

 private:
  std::string path_;
  std::map<std::string, std::function<void(const log::MessageView&)>> handlers_;
  std::vector<std::shared_ptr<void>> keep_;
  log::FileSummary summary_;
};

// Waits for an event in the recording of a running service: polls `mcap` every 100 ms (the
// recorder writes a chunk at least every 50 ms; a torn tail is fine) until a sample of
// `topic` logged at or after `t_from` [ns, CLOCK_MONOTONIC] satisfies `want`. Its log time,
// or -1 if none within `bound`.
template <class T>
std::int64_t wait_logged(const std::string& mcap, const std::string& topic, const std::function<bool(const T&)>& want,
                         std::chrono::milliseconds bound, std::int64_t t_from = 0) {
  std::int64_t at = -1;
  testing::wait_until(
      [&] {
        try {
          Recording rec(mcap);
          const auto& series = rec.template channel<T>(topic);
          rec.read();
          for (const auto& x : series)
            if (x.log_ns >= t_from && want(x.value)) {
              at = x.log_ns;
              return true;
            }
        } catch (const std::exception&) {  // not written yet: no header, no channel
        }
        return false;
      },
      bound, std::chrono::milliseconds(100));
  return at;
}
// Bound for a pair to arm after both are up: discovery (testing::kDiscoveryBound) plus the
// station's arm (< 1.5 s).
constexpr std::chrono::milliseconds kArmBound{25000};

// Log time of the first station/mode or vehicle/mode sample in track, or -1.
std::int64_t first_track_ns(const std::vector<Stamped<log::signals::ModeSignal>>& mode);

// A point in the simulated operator's script, as an event: the scenario clock starts at the
// station's first arming (devices::SimulatedHapticDevice), so this waits for the first
// station/mode sample in track in the running station's recording `station_mcap` (within
// kArmBound), lets the script run to `scenario_s` of that clock (its own time, a point of the
// stimulus), then waits for a Feedback received at or after that point that satisfies `want`
// (within `slack`: the recorder's flush and a loaded machine). Its log time [ns,
// CLOCK_MONOTONIC]; "" in `failure` on success, else what did not happen.
struct ScenarioPoint {
  std::int64_t armed_ns = -1;  // the station's first arming: scenario time 0
  std::int64_t at_ns = -1;     // the Feedback found
  std::string failure;
};
ScenarioPoint wait_scenario_feedback(const std::string& station_mcap, std::uint32_t vehicle_id, double scenario_s,
                                     const std::function<bool(const msgs::Feedback&)>& want,
                                     std::chrono::milliseconds slack = std::chrono::milliseconds(5000));

// How the vehicle held between t0 and t1: every track -> hold switch must be explained by
// the watchdog (no valid reference received for > reference_timeout before it) or by a hold
// reference; anything else is a vehicle that drops out of track by itself. Stalls happen:
// on a loaded 2-core machine a process can be descheduled for > 100 ms, and then holding is
// exactly what the vehicle must do.
struct TrackReport {
  std::size_t track = 0, hold = 0;  // vehicle/mode samples in [t0, t1]
  int watchdog_holds = 0;           // after a reference gap > timeout
  int commanded_holds = 0;          // after a hold reference
  int unexplained_holds = 0;
  double max_reference_gap_ms = 0;  // largest gap between received references in [t0, t1]
  double track_fraction() const { return track + hold ? double(track) / double(track + hold) : 0.0; }
};
TrackReport track_report(const std::vector<Stamped<log::signals::ModeSignal>>& vehicle_mode,
                         const std::vector<Stamped<msgs::Reference>>& received, std::int64_t t0,
                         std::int64_t t1, double reference_timeout_s = 0.1);

// Mean of f(sample) over samples with log time in [t0, t1]; NaN if none.
template <class T>
double mean_over(const std::vector<Stamped<T>>& s, std::int64_t t0, std::int64_t t1,
                 const std::function<double(const T&)>& f) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto& x : s)
    if (x.log_ns >= t0 && x.log_ns <= t1) {
      sum += f(x.value);
      ++n;
    }
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

// A fresh temporary directory for one test's logs (~30 MB per pair run): removed when the
// test passed, kept (and its path printed) when it failed, to look at.
class TestDir {
 public:
  explicit TestDir(const std::string& tag);
  ~TestDir();
  TestDir(const TestDir&) = delete;
  TestDir& operator=(const TestDir&) = delete;
  const std::string& path() const { return path_; }
  operator const std::string&() const { return path_; }  // NOLINT: reads like a path

 private:
  std::string path_;
};
inline std::string operator+(const TestDir& d, const char* rest) { return d.path() + rest; }

// Scenario YAMLs of this suite (tests/integration/scenarios/<name>).
std::string scenario_path(const std::string& name);

// Reads a text file; writes one (throw on failure, naming the path).
std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& text);
// Replaces the one occurrence of `from` in `text` (throws if it is not there exactly once).
std::string replace_once(const std::string& text, const std::string& from, const std::string& to);

}  // namespace teleop::integration

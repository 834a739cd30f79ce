#pragma once
// What the fault-suite cases share on top of the integration harness (tests/integration/
// harness.hpp, linked, not copied): paths of the suite's helper programs, test configs
// written to a temp dir (deploy/config/*.yaml plus a `link:` section or a replaced line),
// and the searches every case makes in a vehicle's or station's recording (mode switches,
// the last reference before a time, gaps in a received stream).
//
// Times are CLOCK_MONOTONIC [ns] throughout, the clock of every log on this machine.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "config/yaml_map.hpp"
#include "harness.hpp"
#include "msgs/watchdog.hpp"

namespace teleop::fault {

using integration::monotonic_ns;
using integration::Recording;
using integration::Service;
using integration::ServiceRun;
using integration::Stamped;
using integration::TestDir;
using log::signals::ModeSignal;
using log::signals::Pose;
using log::signals::Wrench;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kPeriodNs = 1 * kMs;                // both loops run at 1 kHz
constexpr std::int64_t kReferenceTimeoutNs = msgs::kWatchdogTimeoutNs;  // vehicle.reference_timeout_s
constexpr std::int64_t kFeedbackTimeoutNs = msgs::kWatchdogTimeoutNs;   // station feedback.timeout_s
// The brief's bound for noticing a dead peer (kill -9), from the kill.
constexpr std::int64_t kPeerLossBoundNs = 200 * kMs;

inline std::string fault_scenario(const std::string& name) {
  return testing::source_path("tests/fault/scenarios/" + name);
}
inline std::string fake_peer_binary() { return FAULT_FAKE_PEER; }
inline std::string record_writer_binary() { return FAULT_RECORD_WRITER; }
inline std::string rogue_writer_binary() { return FAULT_ROGUE_WRITER; }
inline std::string teleop_log_binary() { return FAULT_TELEOP_LOG; }

inline std::string deploy_config(Service s) {
  return testing::source_path(s == Service::kStation ? "deploy/config/station.yaml" : "deploy/config/vehicle.yaml");
}

// deploy/config/<service>.yaml with `yaml_tail` appended (a top-level section such as
// `link:`), written to dir/name; returns the path.
inline std::string config_with(Service s, const std::string& dir, const std::string& name,
                               const std::string& yaml_tail) {
  const std::string path = dir + "/" + name;
  integration::write_text(path, integration::read_text(deploy_config(s)) + "\n" + yaml_tail);
  return path;
}

// A service of a fault case: `vendor` on `domain` with the suite's push_early scenario for
// `duration_s` (a cap where the test stops it), writing `<dir>/<name>.out` and, if `record`,
// `<dir>/<name>.mcap`.
inline ServiceRun fault_run(const std::string& vendor, std::uint32_t domain, double duration_s, const std::string& dir,
                            const std::string& name, bool record = true) {
  return integration::service_run(vendor, domain, fault_scenario("push_early.yaml"), duration_s, dir, name, record);
}

// A `link:` section that takes `stream` down for [start_s, start_s + duration_s) after the
// first sample its writer sent to a matched reader (common/link/README.md), and changes
// nothing else.
inline std::string outage_yaml(const std::string& stream, double start_s, double duration_s) {
  return "link:\n  impair:\n    " + stream + ":\n      enabled: true\n      outages: [{start_s: " +
         std::to_string(start_s) + ", duration_s: " + std::to_string(duration_s) + "}]\n";
}

inline double norm6(const std::array<double, 6>& w) {
  double s = 0;
  for (double x : w) s += x * x;
  return std::sqrt(s);
}
inline Eigen::Vector3d position(const Pose& p) { return {p.p[0], p.p[1], p.p[2]}; }
inline Eigen::Quaterniond rotation(const Pose& p) { return {p.q[0], p.q[1], p.q[2], p.q[3]}; }

constexpr std::uint8_t kHold = 0, kTrack = 1;

// Index of the first mode sample at or after index `from` and log time `t_from` that
// switches from `a` to `b` (the sample in `b`), or 0 if there is none.
inline std::size_t find_switch(const std::vector<Stamped<ModeSignal>>& mode, std::uint8_t a, std::uint8_t b,
                               std::int64_t t_from = 0, std::size_t from = 1) {
  for (std::size_t i = std::max<std::size_t>(from, 1); i < mode.size(); ++i)
    if (mode[i].log_ns >= t_from && mode[i - 1].value.mode == a && mode[i].value.mode == b) return i;
  return 0;
}

// Last sample with log time <= t, or nullptr.
template <class T>
const Stamped<T>* last_at_or_before(const std::vector<Stamped<T>>& s, std::int64_t t) {
  const Stamped<T>* out = nullptr;
  for (const auto& x : s) {
    if (x.log_ns > t) break;
    out = &x;
  }
  return out;
}

// The first gap of at least `min_gap_ns` between consecutive samples after `t_from`:
// index of the sample after the gap, or 0.
template <class T>
std::size_t find_gap(const std::vector<Stamped<T>>& s, std::int64_t min_gap_ns, std::int64_t t_from) {
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i - 1].log_ns >= t_from && s[i].log_ns - s[i - 1].log_ns >= min_gap_ns) return i;
  return 0;
}

// How the vehicle went into hold after the reference stopped at some time: what the logs say
// about the watchdog. `hold_at` indexes the first hold sample (find_switch(.., 1, 0)).
struct HoldFigures {
  std::int64_t last_ref_ns = 0;        // last valid reference received before the hold
  std::int64_t hold_latency_ns = 0;    // hold sample - last_ref
  std::int64_t last_track_age_ns = 0;  // last track sample - last_ref
  std::int64_t tick_gap_ns = 0;        // between the last track and the first hold sample
};
inline HoldFigures hold_figures(const std::vector<Stamped<ModeSignal>>& mode,
                                const std::vector<Stamped<msgs::Reference>>& received, std::size_t hold_at) {
  HoldFigures f;
  const auto* last = last_at_or_before(received, mode[hold_at].log_ns);
  if (!last) return f;
  f.last_ref_ns = last->log_ns;
  f.hold_latency_ns = mode[hold_at].log_ns - last->log_ns;
  f.last_track_age_ns = mode[hold_at - 1].log_ns - last->log_ns;
  f.tick_gap_ns = mode[hold_at].log_ns - mode[hold_at - 1].log_ns;
  return f;
}

// The reference the vehicle tracks, across a re-arm at mode/ref_pose index `rearm_at` (both
// channels are recorded once per cycle, so indices match): the step at the switch and the
// largest distance from the held pose over the first 10 ms.
struct RearmFigures {
  double jump_m = 0, jump_deg = 0, jump10_m = 0;
  double drift_while_holding_m = 0;  // the held reference must not move
};
inline RearmFigures rearm_figures(const std::vector<Stamped<Pose>>& ref_pose, std::size_t hold_at,
                                  std::size_t rearm_at) {
  RearmFigures f;
  const Pose& held = ref_pose[rearm_at - 1].value;
  for (std::size_t i = hold_at; i < rearm_at; ++i)
    f.drift_while_holding_m = std::max(f.drift_while_holding_m, (position(ref_pose[i].value) - position(held)).norm());
  const Pose& first = ref_pose[rearm_at].value;
  f.jump_m = (position(first) - position(held)).norm();
  f.jump_deg = rotation(first).angularDistance(rotation(held)) * 180.0 / M_PI;
  for (std::size_t i = rearm_at; i < ref_pose.size() && ref_pose[i].log_ns < ref_pose[rearm_at].log_ns + 10 * kMs;
       ++i)
    f.jump10_m = std::max(f.jump10_m, (position(ref_pose[i].value) - position(held)).norm());
  return f;
}

// How the station's rendered interaction feedback went after the last Feedback received at
// t_last_fb (until t_next_fb, the next one, or the end of the log).
// The station's fade: gain 1 up to feedback_ramp_start (2 ms), then linear to 0 at the timeout.
// Below 0.9 of the full wrench (what `gradual` looks for) from ramp_start + 10 % of the ramp on,
// so only ticks at an age in [kRampVisibleNs, timeout) can show a ramp; a loop that stalls
// through that whole window has none.
constexpr std::int64_t kRampVisibleNs = 2 * kMs + (kFeedbackTimeoutNs - 2 * kMs) / 10 + kMs;
struct FadeFigures {
  double before_N = 0;           // |interaction| on the last tick <= t_last_fb
  std::int64_t zero_after_ns = -1;  // first exactly-zero tick - t_last_fb, -1 if never
  std::int64_t tick_gap_ns = 0;     // between the zero tick and the tick before it
  double after_max_N = 0;        // largest |interaction| from the zero tick to t_next_fb
  std::size_t ramp_ticks = 0;    // ticks whose age could show the ramp (kRampVisibleNs, below)
  bool monotone = true;          // never grew between t_last_fb and the zero tick
  bool gradual = false;          // some tick strictly between full and zero (a ramp, not a cliff)
};
inline FadeFigures fade_figures(const std::vector<Stamped<Wrench>>& interaction, std::int64_t t_last_fb,
                                std::int64_t t_next_fb) {
  FadeFigures f;
  double prev = -1;
  std::int64_t t_zero = -1, t_prev = t_last_fb;
  for (const auto& w : interaction) {
    const double n = norm6(w.value.wrench);
    if (w.log_ns <= t_last_fb) {
      f.before_N = n;
      t_prev = w.log_ns;
      continue;
    }
    if (w.log_ns >= t_next_fb) break;
    const std::int64_t age = w.log_ns - t_last_fb;
    f.ramp_ticks += age >= kRampVisibleNs && age < kFeedbackTimeoutNs;
    if (t_zero < 0) {
      if (prev >= 0 && n > prev + 1e-6 * (1 + prev)) f.monotone = false;
      if (n > 0 && n < 0.9 * f.before_N) f.gradual = true;
      if (n == 0.0) {
        t_zero = w.log_ns;
        f.zero_after_ns = t_zero - t_last_fb;
        f.tick_gap_ns = t_zero - t_prev;
      }
      prev = n;
      t_prev = w.log_ns;
    } else {
      f.after_max_N = std::max(f.after_max_N, n);
    }
  }
  return f;
}

// The fade was a ramp, not a step, judged when some tick's age could show it (ramp_ticks).
inline void expect_ramp(const FadeFigures& f, const char* what) {
  if (f.ramp_ticks > 0) {
    EXPECT_TRUE(f.gradual) << what << ": the feedback stepped to zero instead of ramping";
  } else {
    std::printf("[figures] %s: the station loop stalled through the whole ramp (tick gap %.1f ms): no tick to "
                "show it\n", what, f.tick_gap_ns * 1e-6);
  }
}

// fault_fake_peer's --summary file: its phases (clock-jump modes) and its counts.
struct PeerPhase {
  double offset_s = 0;
  std::int64_t start_ns = 0, last_publish_ns = 0;
  std::uint64_t published = 0;
};
struct PeerSummary {
  std::vector<PeerPhase> phases;
  std::map<std::string, std::int64_t> counts;
};
inline PeerSummary read_peer_summary(const std::string& path) {
  const auto root = config::Map::load_file(path);
  PeerSummary s;
  for (const auto& m : root.list("phases")) {
    s.phases.push_back({m.required<double>("offset_s"), m.required<std::int64_t>("start_ns"),
                        m.required<std::int64_t>("last_publish_ns"), m.required<std::uint64_t>("published")});
    m.finish();
  }
  const auto counts = root.child("counts");
  for (const auto& k : counts.keys()) s.counts[k] = counts.required<std::int64_t>(k);
  counts.finish();
  root.finish();
  return s;
}

}  // namespace teleop::fault

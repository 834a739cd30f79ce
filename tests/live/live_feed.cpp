// A 1 kHz producer for the live-view tests: records, through service::SessionLog with the
// live view on (port 0: any free port), what the vehicle records for a push against the
// wall -- Feedback with a contact force that ramps to the push, and the vehicle pose moving
// toward the wall and then sliding along it. The motion is scripted here, so a test can
// check what a client decodes against known values (see kPush_N, the pose script). It also
// records the Foxglove-native channels a node records for the 3D panel, at the rates
// docs/live.md gives: vehicle/tf (FrameTransforms W->S, W->Sref, S->tip) at 100 Hz, the
// contact force arrow at 50 Hz, the wall and the tool rod at 1 Hz.
//
//   live_feed --duration S [--rate-hz R] [--log FILE] [--clients N] [--backlog-limit BYTES]
// --clients N: the script starts once N clients have connected or been refused (30 s
// timeout), so a slow-starting client still sees the whole push.
// stdout: "port N" once the server listens, then one JSON line at exit:
//   {"cycles", "late_p99_us", "late_p999_us", "cpu_s", "wall_s", "recorded", "dropped",
//    "live": {accepted, refused, ...}}   (cpu_s: the whole process, loop + writer + network)

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "foxglove_scene.hpp"
#include "session_log.hpp"
#include "stats/percentiles.hpp"
#include "transport/transport.hpp"

namespace {

using namespace teleop;

constexpr double kPush_N = 8.0;            // contact force reached at the end of the ramp [N]
constexpr double kApproach_mps = 0.5;      // x speed before contact [m/s]
constexpr double kContactAt_s = 1.0;       // contact starts; force ramps over kRamp_s
constexpr double kRamp_s = 1.0;
constexpr double kSlide_mps = 0.1;         // y speed in contact [m/s]
const math::Vec3 kTip_S(0.6, 0, 0);        // tool tip in S [m]
const math::Vec3 kWallNormal_W = -math::Vec3::UnitX();  // wall face at x = 0.5 + 0.6 m
const math::Vec3 kWallPoint_W(1.1, 0, 0);

std::int64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1'000'000'000LL + t.tv_nsec;
}

// X_WS along the script at time t since start [s].
math::SE3 pose_at(double t) {
  math::SE3 X;
  X.R = math::Mat3::Identity();
  X.p = math::Vec3(kApproach_mps * std::min(t, kContactAt_s), kSlide_mps * std::max(0.0, t - kContactAt_s), 1.0);
  return X;
}

// Contact force along x_S [N]: 0 before contact, ramps to kPush_N, then holds.
double force_at(double t) { return kPush_N * std::clamp((t - kContactAt_s) / kRamp_s, 0.0, 1.0); }

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 3.0;
  live::LiveConfig live;
  live.enabled = true;
  live.port = 0;
  std::string log_path;
  std::uint64_t clients = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--duration") duration_s = std::stod(argv[i + 1]);
    else if (k == "--rate-hz") live.rate_hz = std::stod(argv[i + 1]);
    else if (k == "--log") log_path = argv[i + 1];
    else if (k == "--clients") clients = std::stoull(argv[i + 1]);
    else if (k == "--backlog-limit") live.max_client_backlog_bytes = std::stoull(argv[i + 1]);
    else {
      std::fprintf(stderr, "live_feed: unknown option '%s'\n", k.c_str());
      return 2;
    }
  }
  service::SessionLog slog(log_path, live, "live_feed");
  if (!slog.live_server()) return 1;
  const auto ch_fb = slog.channel<msgs::Feedback>(transport::topic_name(1, "feedback") + "/sent");
  const auto ch_pose = slog.channel<log::signals::Pose>("vehicle/pose_W", {{"frame", "W"}});
  const auto ch_contact = slog.channel<log::signals::Wrench>("vehicle/wrench_ext_S", {{"frame", "S at CoM"}});
  const auto ch_tf = slog.channel<log::foxglove::FrameTransforms>("vehicle/tf");
  const auto ch_arrow = slog.channel<log::foxglove::SceneUpdate>("vehicle/scene/contact_force");
  // Latched, as the vehicle node records it: once, before any client has subscribed.
  const auto ch_wall = slog.channel<log::foxglove::SceneUpdate>("vehicle/scene/structure",
                                                                {{log::kLatchingKey, log::kLatchingOn}});
  const auto ch_tool = slog.channel<log::foxglove::SceneUpdate>("vehicle/scene/tool");
  std::printf("port %u\n", static_cast<unsigned>(slog.live_server()->port()));
  std::fflush(stdout);
  for (int waited_ms = 0; waited_ms < 30'000; waited_ms += 10) {
    const auto s = slog.live_server()->stats();
    if (s.accepted + s.refused >= clients) break;
    timespec ten_ms{0, 10'000'000};
    nanosleep(&ten_ms, nullptr);
  }

  const std::int64_t period = 1'000'000, start = now_ns();
  rusage usage_start{};
  getrusage(RUSAGE_SELF, &usage_start);
  const auto cycles = static_cast<std::int64_t>(duration_s * 1000.0);
  std::vector<std::int64_t> late_ns;
  late_ns.reserve(static_cast<std::size_t>(cycles));
  for (std::int64_t k = 0; k < cycles; ++k) {
    const std::int64_t deadline = start + k * period;
    timespec ts{deadline / 1'000'000'000LL, deadline % 1'000'000'000LL};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    const std::int64_t now = now_ns();
    late_ns.push_back(now - deadline);
    const double t = static_cast<double>(k) * 1e-3;
    msgs::Feedback fb;
    fb.header = {1, static_cast<std::uint64_t>(k + 1), now};
    fb.wrench_ext_S[0] = force_at(t);
    fb.in_contact = t >= kContactAt_s;
    slog.record(ch_fb, fb, now, now);
    slog.pose(ch_pose, now, pose_at(t));
    slog.wrench(ch_contact, now, (math::Vec6() << force_at(t), 0, 0, 0, 0, 0).finished());
    if (k % 10 == 0) {
      log::foxglove::FrameTransforms tf;
      math::SE3 X_S_tip;
      X_S_tip.p = kTip_S;
      math::SE3 X_WSref = pose_at(t + 0.05);  // the reference leads the vehicle a little
      service::scene::add_transform(tf, service::scene::frame_transform(now, "W", "S", pose_at(t)));
      service::scene::add_transform(tf, service::scene::frame_transform(now, "W", "Sref", X_WSref));
      service::scene::add_transform(tf, service::scene::frame_transform(now, "S", "tip", X_S_tip));
      slog.record(ch_tf, tf, now, now);
    }
    // The wall pushes back on the tip: -x in S.
    if (k % 20 == 0) slog.record(ch_arrow, service::scene::wrench_arrow(now, kTip_S, math::Vec3(-force_at(t), 0, 0)), now, now);
    if (k == 0) slog.record(ch_wall, service::scene::wall(now, kWallNormal_W, kWallPoint_W), now, now);
    if (k % 1000 == 0) slog.record(ch_tool, service::scene::tool_rod(now, kTip_S), now, now);
  }
  slog.close();
  const double wall_s = 1e-9 * static_cast<double>(now_ns() - start);
  rusage usage_end{};
  getrusage(RUSAGE_SELF, &usage_end);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  const double cpu_s = seconds(usage_end.ru_utime) + seconds(usage_end.ru_stime) - seconds(usage_start.ru_utime) -
                       seconds(usage_start.ru_stime);
  std::vector<double> late_us(late_ns.size());
  std::transform(late_ns.begin(), late_ns.end(), late_us.begin(),
                 [](std::int64_t ns) { return 1e-3 * static_cast<double>(ns); });
  const stats::Summary late = stats::summarize(std::move(late_us));  // nearest-rank, exact
  const auto r = slog.recorder()->stats();
  const auto s = slog.live_server()->stats();
  std::printf(
      "{\"cycles\":%lld,\"late_p99_us\":%.1f,\"late_p999_us\":%.1f,\"cpu_s\":%.3f,\"wall_s\":%.3f,"
      "\"recorded\":%llu,\"dropped\":%llu,\"live\":{"
      "\"accepted\":%llu,\"refused\":%llu,\"dropped_slow\":%llu,\"dropped_misbehaving\":%llu,"
      "\"protocol_errors\":%llu,\"messages_sent\":%llu,\"queue_drops\":%llu}}\n",
      static_cast<long long>(cycles), late.p99, late.p999, cpu_s, wall_s,
      static_cast<unsigned long long>(r.recorded), static_cast<unsigned long long>(r.dropped),
      static_cast<unsigned long long>(s.accepted), static_cast<unsigned long long>(s.refused),
      static_cast<unsigned long long>(s.dropped_slow), static_cast<unsigned long long>(s.dropped_misbehaving),
      static_cast<unsigned long long>(s.protocol_errors), static_cast<unsigned long long>(s.messages_sent),
      static_cast<unsigned long long>(s.queue_drops));
  return 0;
}

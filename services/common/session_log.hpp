#pragma once
// A service's recording: an optional log::Recorder (no path, or a path that cannot be
// opened, means no recording -- control goes on and the status says so) and conversions
// from Eigen poses/twists/wrenches to the recorded signal types. record* calls are
// real-time safe (they only copy into the recorder's ring). With `live.enabled` the
// recorder's writer thread also feeds a live::LiveServer (Foxglove WebSocket); a port that
// cannot be bound disables only the live view. Live without a log path records to
// /dev/null, so the live view sees the same channels either way.

#include <cstdio>
#include <memory>
#include <string>

#include "live/live_config.hpp"
#include "live/live_server.hpp"
#include "log/recorder.hpp"
#include "log/signals.hpp"
#include "math/lie.hpp"
#include "passivity/tdpa.hpp"

namespace teleop::service {

// The passivity layer's step and port book-keeping as the recorded signal.
inline log::signals::PassivityPort passivity_signal(const passivity::PortStep& step, const passivity::PortState& port) {
  return {step.power_W, step.observed_J, step.damping, port.dissipated_J, port.energy_in_J, port.energy_out_J};
}

class SessionLog {
 public:
  // Never throws: a recorder that cannot open is reported on stderr and in status().
  explicit SessionLog(const std::string& path, const live::LiveConfig& live = {},
                      const std::string& name = "teleop", log::RecorderOptions options = {});
  bool active() const { return recorder_ != nullptr; }
  log::Recorder* recorder() { return recorder_.get(); }
  live::LiveServer* live_server() { return live_.get(); }

  template <class T>
  log::ChannelId<T> channel(const std::string& topic, const log::mcap::Metadata& meta = {}) {
    return recorder_ ? recorder_->add_channel<T>(topic, meta) : log::ChannelId<T>{};
  }
  template <class T>
  void record(log::ChannelId<T> ch, const T& sample, std::int64_t log_ns, std::int64_t publish_ns) {
    if (recorder_) recorder_->record(ch, sample, log_ns, publish_ns);
  }
  void pose(log::ChannelId<log::signals::Pose> ch, std::int64_t t_ns, const math::SE3& X) {
    if (!recorder_) return;
    log::signals::Pose p;
    p.stamp_ns = t_ns;
    for (int i = 0; i < 3; ++i) p.p[i] = X.p[i];
    math::quat_to_wxyz(math::Quat(X.R).normalized(), p.q);
    recorder_->record(ch, p, t_ns, t_ns);
  }
  void twist(log::ChannelId<log::signals::Twist> ch, std::int64_t t_ns, const math::Vec6& v) {
    if (!recorder_) return;
    log::signals::Twist s;
    s.stamp_ns = t_ns;
    for (int i = 0; i < 6; ++i) s.twist[i] = v[i];
    recorder_->record(ch, s, t_ns, t_ns);
  }
  // e = [e_p [m]; e_R [rad]].
  void pose_error(log::ChannelId<log::signals::PoseError> ch, std::int64_t t_ns, const math::Vec6& e) {
    if (!recorder_) return;
    log::signals::PoseError s;
    s.stamp_ns = t_ns;
    for (int i = 0; i < 3; ++i) s.e_p[i] = e[i], s.e_R[i] = e[3 + i];
    recorder_->record(ch, s, t_ns, t_ns);
  }
  void wrench(log::ChannelId<log::signals::Wrench> ch, std::int64_t t_ns, const math::Vec6& w) {
    if (!recorder_) return;
    log::signals::Wrench s;
    s.stamp_ns = t_ns;
    for (int i = 0; i < 6; ++i) s.wrench[i] = w[i];
    recorder_->record(ch, s, t_ns, t_ns);
  }
  // "recording to x.mcap: 123 samples, 0 dropped" / "not recording (...)", then the live
  // view's line: "; live view on 127.0.0.1:8765: 1 client, 500 sent, 0 dropped clients".
  std::string status() const;
  void close();

 private:
  std::string recorder_status() const;
  std::string live_status() const;

  std::unique_ptr<live::LiveServer> live_;  // declared first: outlives the recorder feeding it
  std::unique_ptr<log::Recorder> recorder_;
  std::string path_;
  std::string open_error_;
  std::string live_where_, live_error_;
};

}  // namespace teleop::service

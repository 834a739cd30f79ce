#include "session_log.hpp"

namespace teleop::service {

SessionLog::SessionLog(const std::string& path, const live::LiveConfig& live,
                       const std::string& name, log::RecorderOptions options)
    : path_(path) {
  if (live.enabled) {
    live_where_ = live.bind + ":" + std::to_string(live.port);
    try {
      live_ = live::LiveServer::start(live, name);
      live_where_ = live.bind + ":" + std::to_string(live_->port());
      std::fprintf(stderr, "%s: live view (Foxglove WebSocket) on ws://%s\n", name.c_str(),
                   live_where_.c_str());
    } catch (const std::exception& e) {
      live_error_ = e.what();
      std::fprintf(stderr, "warning: %s (control continues without it)\n", e.what());
    }
  }
  if (path.empty() && !live_) return;
  options.sink = live_.get();
  try {
    recorder_ = log::Recorder::open(path.empty() ? "/dev/null" : path, options);
  } catch (const std::exception& e) {
    open_error_ = e.what();
    std::fprintf(stderr, "warning: recording disabled: %s (control continues)\n", e.what());
  }
}

std::string SessionLog::recorder_status() const {
  if (!recorder_ || path_.empty()) {
    return open_error_.empty() ? "not recording" : "not recording (" + open_error_ + ")";
  }
  const auto s = recorder_->stats();
  std::string out = "recording to " + path_ + ": " + std::to_string(s.recorded) + " samples, " +
                    std::to_string(s.dropped) + " dropped";
  if (s.failed) out += ", FAILED: " + s.failure;
  return out;
}

std::string SessionLog::live_status() const {
  if (!live_error_.empty()) return "; live view off (" + live_error_ + ")";
  if (!live_) return "";
  const auto s = live_->stats();
  return "; live view on " + live_where_ + ": " + std::to_string(s.clients) + " clients, " +
         std::to_string(s.messages_sent) + " sent, " +
         std::to_string(s.dropped_slow + s.dropped_misbehaving) + " dropped clients";
}

std::string SessionLog::status() const { return recorder_status() + live_status(); }

void SessionLog::close() {
  if (recorder_) recorder_->close();
}

}  // namespace teleop::service

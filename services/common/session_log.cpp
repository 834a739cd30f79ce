#include "session_log.hpp"

namespace teleop::service {

SessionLog::SessionLog(const std::string& path) : path_(path) {
  if (path.empty()) return;
  try {
    recorder_ = log::Recorder::open(path);
  } catch (const std::exception& e) {
    open_error_ = e.what();
    std::fprintf(stderr, "warning: recording disabled: %s (control continues)\n", e.what());
  }
}

std::string SessionLog::status() const {
  if (!recorder_) {
    return open_error_.empty() ? "not recording" : "not recording (" + open_error_ + ")";
  }
  const auto s = recorder_->stats();
  std::string out = "recording to " + path_ + ": " + std::to_string(s.recorded) + " samples, " +
                    std::to_string(s.dropped) + " dropped";
  if (s.failed) out += ", FAILED: " + s.failure;
  return out;
}

void SessionLog::close() {
  if (recorder_) recorder_->close();
}

}  // namespace teleop::service

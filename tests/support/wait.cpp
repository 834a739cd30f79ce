#include "wait.hpp"

#include <sys/stat.h>

#include <thread>

#include "process.hpp"

namespace teleop::testing {

namespace {
std::string seconds(std::chrono::milliseconds d) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f s", d.count() * 1e-3);
  return b;
}
bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}
}  // namespace

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds bound,
                std::chrono::milliseconds interval) {
  const auto end = std::chrono::steady_clock::now() + bound;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(interval);
  }
  return done();
}

std::string wait_matched(const std::vector<LocalEnd>& ends, std::chrono::milliseconds bound) {
  const auto all = [&] {
    for (const auto& e : ends)
      if (e.matched() < 1) return false;
    return true;
  };
  if (wait_until(all, bound)) return "";
  std::string out = "within " + seconds(bound) + ", not matched on this side:";
  for (const auto& e : ends)
    if (const int n = e.matched(); n < 1)
      out += " " + e.stream + " (" + e.side + ": " + std::to_string(n) +
             (e.side == "writer" ? " readers)" : " writers)");
  return out;
}

std::string wait_matched_and_signal(const std::vector<LocalEnd>& ends, std::chrono::milliseconds bound,
                                    const std::string& ready_path) {
  std::string failure = wait_matched(ends, bound);
  std::vector<service::StreamEnd> view;
  for (const auto& e : ends) view.push_back({e.stream, e.side, e.matched()});
  service::ReadyFile ready(ready_path, [&view] { return view; });
  ready.update();
  return failure;
}

namespace {
// `want` of the ready file's current status (nullptr: no file yet).
std::string wait_file(const std::string& path, const std::string& who, const std::string& what,
                      std::chrono::milliseconds bound, ChildProcess* child,
                      const std::function<bool(const service::ReadyStatus*)>& want) {
  const auto seen = [&] {
    if (!exists(path)) return want(nullptr);
    const service::ReadyStatus s = service::read_ready(path);
    return want(&s);
  };
  bool child_gone = false;
  const bool ok = wait_until(
      [&] {
        if (seen()) return true;
        child_gone = child && !child->running();
        return child_gone;
      },
      bound);
  if (ok && (!child_gone || seen())) return "";
  std::string out = who + (child_gone ? " exited before " : " did not report ") + what + " within " + seconds(bound);
  // A child still running: what it is doing (stuck in a wait, or never scheduled).
  const std::string doing = child && !child_gone ? "; " + child->describe() : "";
  if (!exists(path)) return out + " (no ready file " + path + ")" + doing;
  const std::string unmatched = service::read_ready(path).unmatched();
  return out + (unmatched.empty() ? "" : "; not matched on its side: " + unmatched) + doing;
}
}  // namespace

std::string wait_ready(const std::string& ready_path, const std::string& who, std::chrono::milliseconds bound,
                       ChildProcess* child) {
  return wait_file(ready_path, who, "every stream matched", bound, child,
                   [](const service::ReadyStatus* s) { return s && s->all_matched; });
}

std::string wait_up(const std::string& ready_path, const std::string& who, std::chrono::milliseconds bound,
                    ChildProcess* child) {
  return wait_file(ready_path, who, "its endpoints up", bound, child,
                   [](const service::ReadyStatus* s) { return s != nullptr; });
}

namespace {
// The matched count of `stream` in a ready file's status, -1 when it has none (or no file).
int matched_of(const service::ReadyStatus* s, const std::string& stream) {
  if (!s) return -1;
  for (const auto& e : s->streams)
    if (e.stream == stream) return e.matched;
  return -1;
}
}  // namespace

std::string wait_stream(const std::string& ready_path, const std::string& who, const std::string& stream,
                        int at_least, std::chrono::milliseconds bound, ChildProcess* child) {
  return wait_file(ready_path, who, stream + " matched with " + std::to_string(at_least) + " peers", bound, child,
                   [&](const service::ReadyStatus* s) { return matched_of(s, stream) >= at_least; });
}

std::string wait_stream_at_most(const std::string& ready_path, const std::string& who, const std::string& stream,
                                int at_most, std::chrono::milliseconds bound, ChildProcess* child) {
  return wait_file(ready_path, who, stream + " back to at most " + std::to_string(at_most) + " matched peers", bound,
                   child, [&](const service::ReadyStatus* s) {
                     const int n = matched_of(s, stream);
                     return n >= 0 && n <= at_most;
                   });
}

}  // namespace teleop::testing

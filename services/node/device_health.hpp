#pragma once
// A device's health as the node's thread sees it each cycle, read by the host's thread: the
// fault count for the exit summary, and a notice to print when the health changed.

#include <atomic>
#include <cstdint>
#include <string>

namespace teleop::service {

class DeviceHealth {
 public:
  // The node's thread, every cycle.
  void note(bool ok) {
    if (!ok) faults_.fetch_add(1, std::memory_order_relaxed);
    ok_.store(ok, std::memory_order_relaxed);
  }
  std::uint64_t faults() const { return faults_.load(std::memory_order_relaxed); }
  // The host's thread: `fault_line` or `ok_line` when the health changed since the last
  // call, else "".
  std::string take_notice(const char* fault_line, const char* ok_line) {
    const bool ok = ok_.load(std::memory_order_relaxed);
    if (ok == reported_ok_) return "";
    reported_ok_ = ok;
    return ok ? ok_line : fault_line;
  }

 private:
  std::atomic<std::uint64_t> faults_{0};
  std::atomic<bool> ok_{true};
  bool reported_ok_ = true;  // host thread only
};

}  // namespace teleop::service

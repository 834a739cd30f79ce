#pragma once
// Bounded waits for the multi-process tests: every wait polls a condition every
// kPollInterval until it holds or its bound passes, and on timeout says what did not happen
// (which stream, which side), so a test fails within its bound instead of hanging, and never
// starts a phase on a one-sided view of the discovery.
//
// Both sides of every stream: a process sees only its own endpoints' matched counts. A test
// or test peer checks its own side with wait_matched(); the other process reports its own
// side in its ready file (services/common/ready_file.hpp: a service's `--ready FILE`, a test
// peer's wait_matched_and_signal()), which wait_ready() waits on.

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "ready_file.hpp"

namespace teleop::testing {

class ChildProcess;

// Poll interval inside every bounded wait [ms]: well under the 100 ms watchdog periods the
// tests measure, and cheap (200 wake-ups/s of a sleeping thread).
constexpr std::chrono::milliseconds kPollInterval{5};

// Discovery bound: the SPDP/SEDP exchange of two fresh participants on loopback or a veth
// takes 0.05-0.5 s idle; 20 s covers a 2-core machine loaded by parallel builds and tests,
// where a process may not be scheduled for seconds.
constexpr std::chrono::milliseconds kDiscoveryBound{20000};

// Polls `done` every `interval` until it returns true (true) or `bound` passes (false).
bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds bound,
                std::chrono::milliseconds interval = kPollInterval);

// One end of a stream seen from this process: its name, "writer" or "reader", its matched count.
struct LocalEnd {
  std::string stream;
  std::string side;
  std::function<int()> matched;
};

// Waits until every end has matched >= 1 peer. "" on success, else e.g. "within 20 s, not
// matched on this side: feedback (writer: 0 readers)".
std::string wait_matched(const std::vector<LocalEnd>& ends, std::chrono::milliseconds bound);

// The same, then writes `ready_path` (ready_file.hpp) with this side's view, for the peer
// that waits on it with wait_ready(). Returns wait_matched's message.
std::string wait_matched_and_signal(const std::vector<LocalEnd>& ends, std::chrono::milliseconds bound,
                                    const std::string& ready_path);

// Waits on another process's ready file `ready_path` (`who` names that process in the
// message). "" on success, else a message naming `who`, the bound and what it saw: no file,
// the streams its side lists as unmatched, or that `child` exited first.
//   wait_ready:  every stream has matched >= 1 peer on that side;
//   wait_up:     the file exists (its participant and endpoints exist: start the peer now);
//   wait_stream: `stream` has matched >= `at_least` peers on that side;
//   wait_stream_at_most: `stream` has matched <= `at_most` peers on that side (a peer that
//                left is gone from its view, e.g. before the next peer's match is awaited).
std::string wait_ready(const std::string& ready_path, const std::string& who, std::chrono::milliseconds bound,
                       ChildProcess* child = nullptr);
std::string wait_up(const std::string& ready_path, const std::string& who, std::chrono::milliseconds bound,
                    ChildProcess* child = nullptr);
std::string wait_stream(const std::string& ready_path, const std::string& who, const std::string& stream,
                        int at_least, std::chrono::milliseconds bound, ChildProcess* child = nullptr);
std::string wait_stream_at_most(const std::string& ready_path, const std::string& who, const std::string& stream,
                                int at_most, std::chrono::milliseconds bound, ChildProcess* child = nullptr);

}  // namespace teleop::testing

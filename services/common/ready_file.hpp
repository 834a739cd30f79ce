#pragma once
// The ready signal of a process on DDS: which of its streams have matched a peer, each seen
// from this process's own side (a writer's matched readers, a reader's matched writers).
// A service writes it with `--ready FILE`; the test peers write the same file, and tests and
// deploy/netns/two_hosts.sh wait on it instead of sleeping.
//
//   up_ns: 123456789        # CLOCK_MONOTONIC when the participant and every endpoint existed
//   all_matched: false      # every stream below has matched >= 1 peer
//   matched_ns: 0           # CLOCK_MONOTONIC when all_matched became true (0: not yet)
//   streams:
//     - {stream: reference, side: writer, matched: 0}
//
// The file is replaced atomically (write + rename) on every change, so a reader never sees
// half of it. The first version (all_matched false) is written as soon as the endpoints
// exist: the "up" signal a peer can be started on.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace teleop::service {

struct StreamEnd {
  std::string stream;  // the stream's short name: reference, feedback, vehicle_state, ...
  std::string side;    // "writer" or "reader"
  std::int32_t matched = 0;
};

struct ReadyStatus {
  std::int64_t up_ns = 0, matched_ns = 0;
  bool all_matched = false;
  std::vector<StreamEnd> streams;
  // "feedback (reader), ..." : the streams that have matched nothing.
  std::string unmatched() const;
};

// Throws std::runtime_error naming the path when it cannot be written.
void write_ready(const std::string& path, const ReadyStatus& status);
// Strict reading of what write_ready wrote; throws config::ConfigError.
ReadyStatus read_ready(const std::string& path);

// Keeps a ready file current: call update() from any one thread, as often as is convenient
// (it rewrites the file only when a matched count changed). `ends` returns the current view.
class ReadyFile {
 public:
  ReadyFile(std::string path, std::function<std::vector<StreamEnd>()> ends);
  void update();
  bool all_matched() const { return status_.all_matched; }

 private:
  std::string path_;
  std::function<std::vector<StreamEnd>()> ends_;
  ReadyStatus status_;
  bool written_ = false;
};

}  // namespace teleop::service

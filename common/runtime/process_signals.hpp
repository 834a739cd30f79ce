#pragma once
// Process-wide signal dispositions every executable of the project sets first thing in main().
//
// SIGPIPE is ignored: a write to a socket or pipe whose peer has gone (libspnav talking to a
// spacenavd that hung up, a device plugin's socket, a live-view client that left, a closed
// stdout) then fails with EPIPE on the path that made it, which reports it, instead of
// killing the process silently with status 141. Header-only, so tools that link no runtime
// library can use it.

#include <signal.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace teleop::runtime {

// Returns false (and says why on stderr) only if the kernel refused, which it does not for
// SIGPIPE; callers continue either way.
inline bool ignore_sigpipe() {
  struct sigaction sa {};
  sa.sa_handler = SIG_IGN;
  sigemptyset(&sa.sa_mask);
  if (sigaction(SIGPIPE, &sa, nullptr) == 0) return true;
  std::fprintf(stderr, "warning: cannot ignore SIGPIPE: %s\n", std::strerror(errno));
  return false;
}

}  // namespace teleop::runtime

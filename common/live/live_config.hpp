#pragma once
// The live view's settings, `telemetry.live` in a service config. Default off; when on, it
// listens on loopback unless `bind` names another address explicitly.

#include <cstddef>
#include <cstdint>
#include <string>

namespace teleop::live {

struct LiveConfig {
  bool enabled = false;
  std::string bind = "127.0.0.1";  // IPv4/IPv6 literal; non-loopback only when set here
  std::uint16_t port = 8765;       // Foxglove's default; 0 = any free port (tests)
  double rate_hz = 50.0;           // per channel, (0, 1000]
  // A client whose unsent bytes exceed this is disconnected (slow or stalled).
  std::size_t max_client_backlog_bytes = 1 << 20;
  std::size_t max_clients = 8;
  // More client messages than this per second, or this many protocol errors: disconnected.
  std::size_t max_client_messages_per_s = 200;
  std::size_t max_client_errors = 10;
};

}  // namespace teleop::live

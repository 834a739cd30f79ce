#pragma once
// The live view: a Foxglove WebSocket server (protocol in live/protocol.hpp) that offers the
// channels a service records, decimated to `rate_hz` per channel, to Foxglove or
// PlotJuggler. It is a log::MessageSink: the Recorder's writer thread hands it channels and
// samples, so the 1 kHz thread does no extra work.
//
// Threads: on_channel/on_message run on the Recorder's writer thread and never block (a
// subscriber check on an atomic, the decimator, one copy and a post; beyond kMaxQueued
// pending samples they are dropped and counted). One network thread of its own runs the
// sockets: it fans samples out to subscribers and parses client messages.
// Bounded everywhere: a client whose unsent bytes exceed max_client_backlog_bytes is
// disconnected (slow or stalled), as is one that floods or keeps sending bad messages;
// messages over 64 KiB close the connection. Other clients and the service are unaffected.
// Latched channels (SinkChannel::latched(), e.g. the structure a vehicle can touch, recorded
// once per session) are neither decimated nor dropped, and a client that subscribes later
// gets their last kMaxLatched samples first.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "live/live_config.hpp"
#include "log/message_sink.hpp"

namespace teleop::live {

struct LiveStats {
  std::uint64_t clients = 0;            // connected now
  std::uint64_t accepted = 0;           // connections opened so far
  std::uint64_t refused = 0;            // handshakes refused (no subprotocol, too many clients)
  std::uint64_t dropped_slow = 0;       // disconnected: backlog over the limit
  std::uint64_t dropped_misbehaving = 0;  // disconnected: flooding or too many errors
  std::uint64_t protocol_errors = 0;    // status errors sent
  std::uint64_t messages_sent = 0;      // Message Data frames sent
  std::uint64_t queue_drops = 0;        // samples dropped because the network thread lagged
};

class LiveServer final : public log::MessageSink {
 public:
  static constexpr std::size_t kMaxQueued = 4096;
  static constexpr std::size_t kMaxChannels = 1024;  // = the Recorder's channel limit
  // Samples kept per latched channel: one per shape of a structure (beyond it a late
  // subscriber gets the last kMaxLatched), each at most Recorder::kSlotPayload (640 B).
  static constexpr std::size_t kMaxLatched = 1024;

  // Listens on config.bind:config.port and starts the network thread. Throws
  // std::runtime_error naming the address and the reason ("... 127.0.0.1:8765: Address
  // already in use") and std::invalid_argument naming a bad setting.
  static std::unique_ptr<LiveServer> start(const LiveConfig& config, const std::string& name);
  ~LiveServer() override;
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  std::uint16_t port() const;  // the bound port (useful with config.port = 0)
  LiveStats stats() const;

  void on_channel(const log::SinkChannel& channel) override;
  void on_message(std::uint16_t channel_id, std::int64_t log_time_ns, const std::uint8_t* data,
                  std::size_t size) override;

  struct Impl;

 private:
  explicit LiveServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace teleop::live

#pragma once
// A second consumer of what the Recorder writes, e.g. the live view (common/live). The
// Recorder's writer thread calls it for every channel and every drained sample, so the
// producing (1 kHz) thread does no extra work at all. Implementations must return quickly and
// never block on I/O: the writer thread also has the file's flush deadline to keep.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "log/mcap_format.hpp"

namespace teleop::log {

// Channel metadata of a latched channel: its samples are recorded once (and again when they
// change), so a sink hands what it has seen to whoever subscribes later (a ROS 1 bag's
// "latching" connection header, the name Foxglove knows).
inline constexpr const char* kLatchingKey = "latching";
inline constexpr const char* kLatchingOn = "1";

struct SinkChannel {
  std::uint16_t id = 0;      // the recorder's channel id (= the MCAP channel id)
  std::string topic;
  std::string schema_name;   // e.g. "teleop_msgs::Feedback"
  std::string_view schema;   // omgidl text; static storage (the embedded IDL)
  std::string message_encoding = "cdr";
  mcap::Metadata metadata;
  bool latched() const {
    const auto it = metadata.find(kLatchingKey);
    return it != metadata.end() && it->second == kLatchingOn;
  }
};

class MessageSink {
 public:
  virtual ~MessageSink() = default;
  // Before any message of the channel.
  virtual void on_channel(const SinkChannel& channel) = 0;
  // One sample: CDR bytes including the 4-byte encapsulation header, valid during the call.
  virtual void on_message(std::uint16_t channel_id, std::int64_t log_time_ns,
                          const std::uint8_t* data, std::size_t size) = 0;
};

}  // namespace teleop::log

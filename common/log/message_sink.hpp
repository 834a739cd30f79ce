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

struct SinkChannel {
  std::uint16_t id = 0;      // the recorder's channel id (= the MCAP channel id)
  std::string topic;
  std::string schema_name;   // e.g. "teleop_msgs::Feedback"
  std::string_view schema;   // omgidl text; static storage (the embedded IDL)
  std::string message_encoding = "cdr";
  mcap::Metadata metadata;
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

#pragma once
// The Foxglove WebSocket protocol, server side (subprotocol "foxglove.websocket.v1",
// https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md): the JSON text messages
// the server sends (serverInfo, advertise, status), the binary Message Data frame, and the
// parsing of what a client may send (subscribe, unsubscribe). Pure: no sockets, no state,
// so every rule is unit-tested here and the server only moves bytes.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "log/message_sink.hpp"

namespace teleop::live::protocol {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

std::string server_info(std::string_view name, std::string_view session_id);
// One advertise message for these channels: encoding "cdr", schemaEncoding "omgidl".
std::string advertise(const std::vector<log::SinkChannel>& channels);
std::string status(StatusLevel level, std::string_view message);

// Binary Message Data: opcode 0x01, uint32 subscription id, uint64 timestamp [ns], payload
// (the CDR bytes as recorded, encapsulation header included). Little endian.
std::vector<std::uint8_t> message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                                       const std::uint8_t* payload, std::size_t size);

// A client text message, parsed. kError carries the reason in `error`, naming the op/field.
struct ClientMessage {
  enum class Kind { kSubscribe, kUnsubscribe, kError } kind = Kind::kError;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (subscription, channel)
  std::vector<std::uint32_t> unsubscribe_ids;
  std::string error;
};
ClientMessage parse_client_message(std::string_view text);

}  // namespace teleop::live::protocol

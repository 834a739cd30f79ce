#include "live/protocol.hpp"

#include <nlohmann/json.hpp>

namespace teleop::live::protocol {
namespace {

using nlohmann::json;

void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// A JSON number that is an integer in [0, 2^32): ids of the protocol.
bool as_u32(const json& j, std::uint32_t& out) {
  if (!j.is_number_integer() && !j.is_number_unsigned()) return false;
  if (j.is_number_integer() && j.get<std::int64_t>() < 0) return false;
  const auto v = j.get<std::uint64_t>();
  if (v > 0xFFFFFFFFull) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

ClientMessage error(std::string why) {
  ClientMessage m;
  m.error = std::move(why);
  return m;
}

ClientMessage parse_subscribe(const json& j) {
  const auto it = j.find("subscriptions");
  if (it == j.end() || !it->is_array()) return error("subscribe: 'subscriptions' must be an array");
  ClientMessage m;
  m.kind = ClientMessage::Kind::kSubscribe;
  for (const auto& s : *it) {
    std::uint32_t id = 0, channel = 0;
    if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !as_u32(s["id"], id) ||
        !as_u32(s["channelId"], channel)) {
      return error("subscribe: each subscription needs integer 'id' and 'channelId' in [0, 2^32)");
    }
    m.subscriptions.emplace_back(id, channel);
  }
  return m;
}

ClientMessage parse_unsubscribe(const json& j) {
  const auto it = j.find("subscriptionIds");
  if (it == j.end() || !it->is_array()) return error("unsubscribe: 'subscriptionIds' must be an array");
  ClientMessage m;
  m.kind = ClientMessage::Kind::kUnsubscribe;
  for (const auto& s : *it) {
    std::uint32_t id = 0;
    if (!as_u32(s, id)) return error("unsubscribe: 'subscriptionIds' must hold integers in [0, 2^32)");
    m.unsubscribe_ids.push_back(id);
  }
  return m;
}

}  // namespace

std::string server_info(std::string_view name, std::string_view session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise(const std::vector<log::SinkChannel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.message_encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "omgidl"}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status(StatusLevel level, std::string_view message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

std::vector<std::uint8_t> message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                                       const std::uint8_t* payload, std::size_t size) {
  std::vector<std::uint8_t> out;
  out.reserve(1 + 4 + 8 + size);
  out.push_back(0x01);
  put_le(out, subscription_id, 4);
  put_le(out, timestamp_ns, 8);
  out.insert(out.end(), payload, payload + size);
  return out;
}

ClientMessage parse_client_message(std::string_view text) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return error("malformed JSON");
  if (!j.is_object()) return error("a message must be a JSON object");
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) return error("missing string field 'op'");
  const auto name = op->get<std::string>();
  if (name == "subscribe") return parse_subscribe(j);
  if (name == "unsubscribe") return parse_unsubscribe(j);
  // A hostile client may send a huge op name: echo a bounded prefix only.
  constexpr std::size_t kEcho = 64;
  const std::string shown = name.size() > kEcho ? name.substr(0, kEcho) + "..." : name;
  return error("unsupported op '" + shown + "' (this server supports subscribe, unsubscribe)");
}

}  // namespace teleop::live::protocol

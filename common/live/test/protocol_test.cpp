// The Foxglove WebSocket protocol messages, checked field by field against the spec
// (https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md); the real npm client
// test (tests/live) checks that Foxglove's own client accepts them.
#include "live/protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace teleop::live::protocol {
namespace {

using nlohmann::json;
using Kind = ClientMessage::Kind;

TEST(Protocol, MessageDataIsOpcodeSubscriptionTimestampPayloadLittleEndian) {
  const std::uint8_t payload[] = {0x00, 0x01, 0x00, 0x00, 0xAB};
  const auto frame = message_data(0x01020304u, 0x1122334455667788ull, payload, sizeof payload);
  const std::vector<std::uint8_t> expected = {0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55,
                                              0x44, 0x33, 0x22, 0x11, 0x00, 0x01, 0x00, 0x00, 0xAB};
  EXPECT_EQ(frame, expected);
}

TEST(Protocol, AdvertiseCarriesTheOmgidlSchemaTextAndCdrEncoding) {
  log::SinkChannel c;
  c.id = 7;
  c.topic = "vehicle/pose_W";
  c.schema_name = "teleop_signals::Pose";
  c.schema = "module teleop_signals { struct Pose { int64 stamp_ns; }; };";
  const json j = json::parse(advertise({c}));
  EXPECT_EQ(j["op"], "advertise");
  ASSERT_EQ(j["channels"].size(), 1u);
  const json& ch = j["channels"][0];
  EXPECT_EQ(ch["id"], 7);
  EXPECT_EQ(ch["topic"], "vehicle/pose_W");
  EXPECT_EQ(ch["encoding"], "cdr");
  EXPECT_EQ(ch["schemaName"], "teleop_signals::Pose");
  EXPECT_EQ(ch["schemaEncoding"], "omgidl");
  EXPECT_EQ(ch["schema"], c.schema);
}

TEST(Protocol, ServerInfoAndStatus) {
  const json info = json::parse(server_info("vehicle", "42"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "vehicle");
  EXPECT_EQ(info["sessionId"], "42");
  EXPECT_TRUE(info["capabilities"].empty());  // no clientPublish, services, parameters
  const json s = json::parse(status(StatusLevel::kError, "bad"));
  EXPECT_EQ(s, json({{"op", "status"}, {"level", 2}, {"message", "bad"}}));
}

TEST(Protocol, ParsesSubscribeAndUnsubscribe) {
  const auto sub = parse_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":4294967295,"channelId":1}]})");
  ASSERT_EQ(sub.kind, Kind::kSubscribe) << sub.error;
  EXPECT_EQ(sub.subscriptions,
            (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{0, 3}, {4294967295u, 1}}));
  const auto unsub = parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[5,6]})");
  ASSERT_EQ(unsub.kind, Kind::kUnsubscribe) << unsub.error;
  EXPECT_EQ(unsub.unsubscribe_ids, (std::vector<std::uint32_t>{5, 6}));
}

// One row per bad message, the error the client gets beside it.
TEST(Protocol, RejectsBadClientMessagesNamingWhatIsWrong) {
  const struct {
    const char* text;
    const char* error;
  } cases[] = {
      {"{not json", "malformed JSON"},
      {"", "malformed JSON"},
      {"[1,2]", "a message must be a JSON object"},
      {R"({"subscriptions":[]})", "missing string field 'op'"},
      {R"({"op":7})", "missing string field 'op'"},
      {R"({"op":"advertise","channels":[]})", "unsupported op 'advertise' (this server supports subscribe, unsubscribe)"},
      {R"({"op":"subscribe"})", "subscribe: 'subscriptions' must be an array"},
      {R"({"op":"subscribe","subscriptions":[{"id":1}]})", "subscribe: each subscription needs integer 'id' and 'channelId' in [0, 2^32)"},
      {R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", "subscribe: each subscription needs integer 'id' and 'channelId' in [0, 2^32)"},
      {R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})", "subscribe: each subscription needs integer 'id' and 'channelId' in [0, 2^32)"},
      {R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})", "subscribe: each subscription needs integer 'id' and 'channelId' in [0, 2^32)"},
      {R"({"op":"unsubscribe","subscriptionIds":"all"})", "unsubscribe: 'subscriptionIds' must be an array"},
      {R"({"op":"unsubscribe","subscriptionIds":["a"]})", "unsubscribe: 'subscriptionIds' must hold integers in [0, 2^32)"},
  };
  for (const auto& c : cases) {
    const auto m = parse_client_message(c.text);
    EXPECT_EQ(m.kind, Kind::kError) << c.text;
    EXPECT_EQ(m.error, c.error) << c.text;
  }
}

TEST(Protocol, LongUnknownOpNamesAreCutInTheError) {
  const auto m = parse_client_message(R"({"op":")" + std::string(5000, 'x') + R"("})");
  EXPECT_EQ(m.kind, Kind::kError);
  EXPECT_LT(m.error.size(), 200u);
}

}  // namespace
}  // namespace teleop::live::protocol

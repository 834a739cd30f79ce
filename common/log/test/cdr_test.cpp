// CDR layout and round trip of every recordable type.
#include "log/cdr.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "test_samples.hpp"

namespace teleop::log {
namespace {

template <class T>
T round_trip(const T& in) {
  std::uint8_t buffer[512];
  const std::size_t size = cdr::encode(in, buffer, sizeof(buffer));
  EXPECT_EQ(size, cdr::encoded_size<T>());
  T out{};
  std::string error;
  EXPECT_TRUE(cdr::decode(buffer, size, out, error)) << error;
  return out;
}

template <class T>
std::uint64_t read_u64(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(v));
  return static_cast<std::uint64_t>(v);
}

TEST(Cdr, EveryTypeRoundTripsFieldByField) {
  test::SampleMaker make(7);
  for (std::uint64_t seq = 1; seq <= 20; ++seq) {
    const auto r = make.reference(seq);
    EXPECT_EQ(round_trip(r), r);
    const auto f = make.feedback(seq);
    EXPECT_EQ(round_trip(f), f);
    const auto v = make.vehicle_state(seq);
    EXPECT_EQ(round_trip(v), v);
    const auto p = make.ping(seq);
    EXPECT_EQ(round_trip(p), p);
    const auto pose = make.pose();
    EXPECT_EQ(round_trip(pose), pose);
    const auto twist = make.twist();
    EXPECT_EQ(round_trip(twist), twist);
    const auto wrench = make.wrench();
    EXPECT_EQ(round_trip(wrench), wrench);
    const auto mode = make.mode();
    EXPECT_EQ(round_trip(mode), mode);
    const auto counters = make.counters();
    EXPECT_EQ(round_trip(counters), counters);
    const auto link = make.link_counters();
    EXPECT_EQ(round_trip(link), link);
  }
}

// Offsets below are worked out by hand from the IDL with XCDR1 rules (primitive aligned
// to its size, counted after the 4-byte encapsulation header), i.e. what a CDR decoder of
// idl/teleop_msgs.idl reads.
TEST(Cdr, PingLayoutMatchesXcdr1) {
  msgs::Ping p;
  p.header = {0x01020304u, 0x1112131415161718ull, -5};
  p.echo_sequence = 77;
  p.echo_stamp_ns = 99;
  std::uint8_t b[64];
  ASSERT_EQ(cdr::encode(p, b, sizeof(b)), 4u + 40u);
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 0x01);  // CDR_LE
  EXPECT_EQ(b[2], 0x00);
  EXPECT_EQ(b[3], 0x00);
  EXPECT_EQ(b[4], 0x04);  // vehicle_id, little endian
  EXPECT_EQ(b[7], 0x01);
  for (int i = 8; i < 12; ++i) EXPECT_EQ(b[i], 0) << "padding before the uint64 at " << i;
  EXPECT_EQ(read_u64<std::uint64_t>(b + 12), 0x1112131415161718ull);
  EXPECT_EQ(static_cast<std::int64_t>(read_u64<std::int64_t>(b + 20)), -5);
  EXPECT_EQ(read_u64<std::uint64_t>(b + 28), 77u);
  EXPECT_EQ(read_u64<std::int64_t>(b + 36), 99u);
}

TEST(Cdr, BooleanIsOneByteAndNextUint64IsRealigned) {
  msgs::Feedback f;
  f.in_contact = true;
  f.echo_sequence = 0xABCDull;
  f.echo_held_ns = 3;
  std::uint8_t b[256];
  ASSERT_EQ(cdr::encode(f, b, sizeof(b)), 4u + 112u);
  EXPECT_EQ(b[4 + 72], 1);
  for (int i = 73; i < 80; ++i) EXPECT_EQ(b[4 + i], 0);
  EXPECT_EQ(read_u64<std::uint64_t>(b + 4 + 80), 0xABCDull);
  EXPECT_EQ(read_u64<std::int64_t>(b + 4 + 96), 3u);
}

TEST(Cdr, ReferenceModeIsUint8ThenAlignedUint32) {
  msgs::Reference r;
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = 0x0A0B0C0Du;
  std::uint8_t b[256];
  ASSERT_EQ(cdr::encode(r, b, sizeof(b)), 4u + 144u);
  EXPECT_EQ(b[4 + 128], 1);
  EXPECT_EQ(b[4 + 132], 0x0D);
  EXPECT_EQ(b[4 + 135], 0x0A);
  // 272 bytes up to q_WSref (the layout of the first logs), then the tool tip r_ST_S.
  EXPECT_EQ(cdr::encoded_size<msgs::VehicleState>(), 4u + 272u + 24u);
}

// Logs written before VehicleState carried the tool hold 272-byte records: they decode, the
// tool reads as unknown (zero), every other field as written.
TEST(Cdr, VehicleStateOfTheOlderLayoutDecodesWithoutTheTool) {
  msgs::VehicleState s;
  s.header = msgs::SampleHeader{3, 9, 1234};
  s.p_WS = {1.0, -2.0, 1.5};
  s.references_rejected = 5;
  s.q_WSref = {0.0, 1.0, 0.0, 0.0};
  s.r_ST_S = {0.6, 0.0, -0.12};
  std::uint8_t b[512];
  const std::size_t size = cdr::encode(s, b, sizeof(b));
  ASSERT_EQ(size, 4u + 296u);
  msgs::VehicleState out;
  std::string error;
  const auto accept = cdr::OlderLayouts::kAccept;
  ASSERT_TRUE(cdr::decode(b, size - 24, out, error, accept)) << error;
  msgs::VehicleState expected = s;
  expected.r_ST_S = {};
  EXPECT_EQ(out, expected);
  // A record cut inside the tool, or before it, is still truncated.
  EXPECT_FALSE(cdr::decode(b, size - 16, out, error, accept));
  EXPECT_FALSE(cdr::decode(b, size - 32, out, error, accept));
  // And a DDS peer's decoder would refuse the older layout: so does the default.
  EXPECT_FALSE(cdr::decode(b, size - 24, out, error));
}

TEST(Cdr, EncodeRefusesATooSmallBuffer) {
  std::uint8_t b[64];
  EXPECT_EQ(cdr::encode(msgs::VehicleState{}, b, sizeof(b)), 0u);
}

TEST(Cdr, DecodeReportsTruncationBadHeaderAndBadBoolean) {
  std::uint8_t b[256];
  const std::size_t size = cdr::encode(msgs::Feedback{}, b, sizeof(b));
  msgs::Feedback out;
  std::string error;
  EXPECT_FALSE(cdr::decode(b, size - 16, out, error));
  EXPECT_NE(error.find("payload ends inside a field (field 'echo_held_ns')"), std::string::npos)
      << error;

  b[4 + 72] = 2;
  error.clear();
  EXPECT_FALSE(cdr::decode(b, size, out, error));
  EXPECT_NE(error.find("boolean is neither 0 nor 1 (field 'in_contact') at payload byte 76"),
            std::string::npos)
      << error;

  b[4 + 72] = 0;
  b[1] = 0x00;  // CDR big endian
  error.clear();
  EXPECT_FALSE(cdr::decode(b, size, out, error));
  EXPECT_NE(error.find("unsupported encapsulation 0x0000"), std::string::npos) << error;

  b[1] = 0x01;
  error.clear();
  EXPECT_FALSE(cdr::decode(b, 2, out, error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace teleop::log

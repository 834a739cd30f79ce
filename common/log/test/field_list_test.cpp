// A field added to a copy of a message's field list (msgs/field_list.hpp) reaches equality,
// both vendors' converters (on stand-ins shaped like the generated types), the CDR coder and
// the CSV export, with no other edit: the list is the one place a field is written.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

#include "log/cdr.hpp"
#include "log/csv.hpp"
#include "transport/cyclonedds/cyclonedds_fields.hpp"
#include "transport/fastdds/fastdds_fields.hpp"

namespace teleop::msgs {
// Ping with one more field, appended as a new IDL field would be.
#define TEST_PING_PLUS_FIELDS(X) TELEOP_MSGS_PING_FIELDS(X) X(double, battery_V, 0.0) /* [V] */
TELEOP_FIELD_STRUCT(PingPlus, TEST_PING_PLUS_FIELDS);
}  // namespace teleop::msgs

namespace teleop::log {
template <>
struct AppendedFields<msgs::PingPlus> {
  static constexpr const char* kFirst = "battery_V";
};
}  // namespace teleop::log

namespace {

using teleop::msgs::Ping;
using teleop::msgs::PingPlus;
using teleop::msgs::SampleHeader;

// What idlc would generate for PingPlus (C structs, members by name).
struct CycloneHeader {
  std::uint32_t vehicle_id;
  std::uint64_t sequence_number;
  std::int64_t stamp_ns;
};
struct CyclonePingPlus {
  CycloneHeader header;
  std::uint64_t echo_sequence;
  std::int64_t echo_stamp_ns;
  double battery_V;
};

// What fastddsgen would generate (private members behind a const getter and a reference).
#define TEST_FASTDDS_MEMBER(type, name)           \
 public:                                          \
  const type& name() const { return name##_; }    \
  type& name() { return name##_; }                \
                                                  \
 private:                                         \
  type name##_{};
class FastHeader {
  TEST_FASTDDS_MEMBER(std::uint32_t, vehicle_id)
  TEST_FASTDDS_MEMBER(std::uint64_t, sequence_number)
  TEST_FASTDDS_MEMBER(std::int64_t, stamp_ns)
};
class FastPingPlus {
  TEST_FASTDDS_MEMBER(FastHeader, header)
  TEST_FASTDDS_MEMBER(std::uint64_t, echo_sequence)
  TEST_FASTDDS_MEMBER(std::int64_t, echo_stamp_ns)
  TEST_FASTDDS_MEMBER(double, battery_V)
};
#undef TEST_FASTDDS_MEMBER

}  // namespace

namespace teleop::transport::cyclonedds {
TELEOP_CYCLONEDDS_CONVERTER(msgs::SampleHeader, CycloneHeader, TELEOP_MSGS_SAMPLE_HEADER_FIELDS);
TELEOP_CYCLONEDDS_CONVERTER(msgs::PingPlus, CyclonePingPlus, TEST_PING_PLUS_FIELDS);
}  // namespace teleop::transport::cyclonedds
namespace teleop::transport::fastdds {
TELEOP_FASTDDS_CONVERTER(msgs::SampleHeader, FastHeader, TELEOP_MSGS_SAMPLE_HEADER_FIELDS);
TELEOP_FASTDDS_CONVERTER(msgs::PingPlus, FastPingPlus, TEST_PING_PLUS_FIELDS);
}  // namespace teleop::transport::fastdds

namespace {

PingPlus sample() {
  PingPlus p;
  p.header = SampleHeader{7, 42, -5};
  p.echo_sequence = 41;
  p.echo_stamp_ns = 123456789;
  p.battery_V = 22.2;
  return p;
}

Ping without_battery(const PingPlus& p) {
  Ping q;
  q.header = p.header;
  q.echo_sequence = p.echo_sequence;
  q.echo_stamp_ns = p.echo_stamp_ns;
  return q;
}

TEST(FieldList, EqualityComparesTheAddedField) {
  const PingPlus a = sample();
  PingPlus b = a;
  EXPECT_TRUE(a == b);
  b.battery_V = 22.3;
  EXPECT_FALSE(a == b);
  EXPECT_TRUE(a != b);
}

TEST(FieldList, CycloneConverterCarriesTheAddedField) {
  const PingPlus in = sample();
  CyclonePingPlus dds{};
  teleop::transport::cyclonedds::to_dds(in, dds);
  EXPECT_EQ(dds.battery_V, 22.2);
  EXPECT_EQ(dds.header.sequence_number, 42u);
  PingPlus back;
  teleop::transport::cyclonedds::from_dds(dds, back);
  EXPECT_EQ(back, in);
}

TEST(FieldList, FastDdsConverterCarriesTheAddedField) {
  const PingPlus in = sample();
  FastPingPlus dds;
  teleop::transport::fastdds::Converter<PingPlus>::to_dds(in, dds);
  EXPECT_EQ(dds.battery_V(), 22.2);
  EXPECT_EQ(dds.header().stamp_ns(), -5);
  PingPlus back;
  teleop::transport::fastdds::Converter<PingPlus>::from_dds(dds, back);
  EXPECT_EQ(back, in);
}

TEST(FieldList, CdrAppendsTheAddedFieldAndRoundTrips) {
  namespace cdr = teleop::log::cdr;
  const PingPlus in = sample();
  std::array<std::uint8_t, 256> plus{}, ping{};
  const std::size_t n_plus = cdr::encode(in, plus.data(), plus.size());
  const std::size_t n_ping = cdr::encode(without_battery(in), ping.data(), ping.size());
  // An appended double after Ping's last (8-byte) field: 8 more bytes, Ping's bytes first.
  ASSERT_EQ(n_plus, n_ping + 8);
  EXPECT_EQ(n_plus, cdr::encoded_size<PingPlus>());
  EXPECT_TRUE(std::equal(ping.begin(), ping.begin() + n_ping, plus.begin()));
  PingPlus back;
  std::string error;
  ASSERT_TRUE(cdr::decode(plus.data(), n_plus, back, error)) << error;
  EXPECT_EQ(back, in);
}

TEST(FieldList, RecordOfTheOlderLayoutDecodesWithTheDefault) {
  namespace cdr = teleop::log::cdr;
  std::array<std::uint8_t, 256> ping{};
  const Ping older = without_battery(sample());
  const std::size_t n = cdr::encode(older, ping.data(), ping.size());
  std::string error;
  PingPlus fresh;  // decoding leaves a field the record does not hold as it was
  ASSERT_TRUE(cdr::decode(ping.data(), n, fresh, error, cdr::OlderLayouts::kAccept)) << error;
  EXPECT_EQ(fresh.battery_V, 0.0);
  EXPECT_EQ(fresh.echo_stamp_ns, older.echo_stamp_ns);
  EXPECT_EQ(fresh.header, older.header);
  // Ending anywhere else is still an error, and so is the older layout by default.
  EXPECT_FALSE(cdr::decode(ping.data(), n - 4, fresh, error, cdr::OlderLayouts::kAccept));
  EXPECT_FALSE(cdr::decode(ping.data(), n, fresh, error));
}

TEST(FieldList, CsvHasTheAddedColumn) {
  using teleop::log::csv_columns;
  EXPECT_EQ(csv_columns<PingPlus>(), csv_columns<Ping>() + ",battery_V");
  EXPECT_EQ(csv_columns<PingPlus>(),
            "header.vehicle_id,header.sequence_number,header.stamp_ns,echo_sequence,echo_stamp_ns,battery_V");
  EXPECT_EQ(teleop::log::csv_values(sample()), "7,42,-5,41,123456789,22.199999999999999");
}

}  // namespace

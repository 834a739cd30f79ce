// The log format version (log/format.hpp): the Recorder writes it; the Reader presents a log of
// version 1 (no version record, the names before the renames) with today's channel names and
// types, and leaves a current file's names alone even where they equal an old name.
#include "log/format.hpp"

#include <gtest/gtest.h>

#include "log/reader.hpp"
#include "log/recorder.hpp"
#include "old_format.hpp"
#include "temp_dir.hpp"

namespace teleop::log {
namespace {

const ChannelInfo* find(const FileSummary& s, const std::string& topic) {
  for (const auto& c : s.channels)
    if (c.topic == topic) return &c;
  return nullptr;
}

signals::Wrench wrench(std::int64_t t, double fx) {
  signals::Wrench w;
  w.stamp_ns = t;
  w.wrench[0] = fx;
  return w;
}

signals::PoseError pose_error(std::int64_t t, double ex, double eyaw) {
  signals::PoseError e;
  e.stamp_ns = t;
  e.e_p[0] = ex;
  e.e_R[2] = eyaw;
  return e;
}

// Today's recording of the two renamed channels plus one that never changed.
void record_current(const std::string& path) {
  auto rec = Recorder::open(path);
  const auto contact = rec->add_channel<signals::Wrench>("vehicle/wrench_ext_S");
  const auto error = rec->add_channel<signals::PoseError>("vehicle/tracking_error_pose_S");
  const auto twist = rec->add_channel<signals::Twist>("vehicle/twist");
  for (std::int64_t k = 1; k <= 3; ++k) {
    ASSERT_TRUE(rec->record(contact, wrench(k, -2.0 * k), k, k));
    ASSERT_TRUE(rec->record(error, pose_error(k, 0.01 * k, -0.1 * k), k, k));
    ASSERT_TRUE(rec->record(twist, signals::Twist{k, {1, 2, 3, 4, 5, 6}}, k, k));
  }
  ASSERT_TRUE(rec->close());
}

TEST(FormatVersion, RecorderWritesTheCurrentVersion) {
  test::TempDir dir;
  const std::string path = dir.file("now.mcap");
  record_current(path);
  Reader reader(path);
  const FileSummary& s = reader.summary();
  EXPECT_EQ(s.format_version, format::kVersion);
  ASSERT_EQ(s.metadata.count(std::string(format::kMetadataName)), 1u);
  EXPECT_EQ(s.metadata.at(std::string(format::kMetadataName)).at(std::string(format::kVersionKey)),
            std::to_string(format::kVersion));
  const ChannelInfo* c = find(s, "vehicle/wrench_ext_S");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->recorded_topic, "vehicle/wrench_ext_S");
  EXPECT_TRUE(s.complete);
  EXPECT_TRUE(s.statistics_match);
}

TEST(FormatVersion, Version1LogReadsWithTodaysNames) {
  test::TempDir dir;
  const std::string now = dir.file("now.mcap"), old = dir.file("v1.mcap");
  record_current(now);
  test::write_as_version_1(now, old);

  Reader reader(old);
  const FileSummary& s = reader.summary();
  EXPECT_EQ(s.format_version, 1);
  EXPECT_TRUE(s.metadata.empty());
  // What the file holds: the names before the renames.
  const ChannelInfo* contact = find(s, "vehicle/wrench_ext_S");
  const ChannelInfo* error = find(s, "vehicle/tracking_error_pose_S");
  ASSERT_NE(contact, nullptr);
  ASSERT_NE(error, nullptr);
  EXPECT_EQ(contact->recorded_topic, "vehicle/contact_wrench_S");
  EXPECT_EQ(find(s, "vehicle/contact_wrench_S"), nullptr);
  EXPECT_EQ(error->schema_name, "teleop_signals::PoseError");
  for (const auto& schema : s.schemas)
    if (schema.id == error->schema_id) {
      EXPECT_EQ(schema.name, "teleop_signals::Twist");
    }
  EXPECT_EQ(find(s, "vehicle/twist")->schema_name, "teleop_signals::Twist");

  std::vector<double> fx, ex, eyaw;
  EXPECT_EQ(reader.for_each<signals::Wrench>(
                "vehicle/wrench_ext_S", [&](const signals::Wrench& w, const MessageView&) { fx.push_back(w.wrench[0]); }),
            3u);
  EXPECT_EQ(reader.for_each<signals::PoseError>("vehicle/tracking_error_pose_S",
                                                [&](const signals::PoseError& e, const MessageView&) {
                                                  ex.push_back(e.e_p[0]);
                                                  eyaw.push_back(e.e_R[2]);
                                                }),
            3u);
  EXPECT_EQ(fx, (std::vector<double>{-2.0, -4.0, -6.0}));
  // Bit-exact: the payloads are copied, not converted.
  EXPECT_EQ(ex, (std::vector<double>{0.01 * 1, 0.01 * 2, 0.01 * 3}));
  EXPECT_EQ(eyaw, (std::vector<double>{-0.1 * 1, -0.1 * 2, -0.1 * 3}));
}

// The renames are keyed on the version: a current file that happens to use an old topic name
// (a test's own channel, a tool's) keeps it.
TEST(FormatVersion, CurrentFileKeepsAnOldNameAsWritten) {
  test::TempDir dir;
  const std::string path = dir.file("now.mcap");
  {
    auto rec = Recorder::open(path);
    const auto ch = rec->add_channel<signals::Wrench>("vehicle/contact_wrench_S");
    ASSERT_TRUE(rec->record(ch, wrench(1, 1.0), 1, 1));
    ASSERT_TRUE(rec->close());
  }
  Reader reader(path);
  EXPECT_NE(find(reader.summary(), "vehicle/contact_wrench_S"), nullptr);
  EXPECT_EQ(find(reader.summary(), "vehicle/wrench_ext_S"), nullptr);
}

// recover() keeps the file as it was written: a version-1 file stays version 1 (its recorded
// names, no version record), a current one keeps its version record.
TEST(FormatVersion, RecoverKeepsTheVersionAndTheRecordedNames) {
  test::TempDir dir;
  const std::string now = dir.file("now.mcap"), old = dir.file("v1.mcap");
  record_current(now);
  test::write_as_version_1(now, old);
  for (const auto& [in, version] : {std::pair{now, format::kVersion}, std::pair{old, 1}}) {
    const std::string out = in + ".recovered.mcap";
    recover(in, out);
    Reader reader(out);
    const FileSummary& s = reader.summary();
    EXPECT_EQ(s.format_version, version) << in;
    const ChannelInfo* contact = find(s, "vehicle/wrench_ext_S");
    ASSERT_NE(contact, nullptr) << in;
    EXPECT_EQ(contact->recorded_topic, version == 1 ? "vehicle/contact_wrench_S" : "vehicle/wrench_ext_S");
    EXPECT_TRUE(s.statistics_match) << in;
  }
}

TEST(FormatVersion, BadVersionRecordIsAnError) {
  mcap::Writer w;
  w.start("", "test");
  w.add_metadata(format::kMetadataName, {{std::string(format::kVersionKey), "two"}});
  w.finish();
  const auto& bytes = w.pending();
  Reader reader(bytes.data(), bytes.size(), "bad.mcap");
  try {
    reader.summary();
    FAIL() << "accepted a non-numeric format version";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'format_version' = 'two' is not a format version"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teleop::log

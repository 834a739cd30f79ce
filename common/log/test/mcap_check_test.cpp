// Independent validity check: tests/tools/mcap_check.mjs reads our files with the reference
// TypeScript MCAP reader and must see the channels, schemas and counts we wrote; mcap_seek.mjs
// seeks to a time window through our indexes as a viewer does.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "log/recorder.hpp"
#include "node_check.hpp"
#include "temp_dir.hpp"
#include "test_samples.hpp"

namespace teleop::log {
namespace {

class McapCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::node_available()) GTEST_SKIP() << "node not installed";
    const auto modules = std::filesystem::path(TELEOP_MCAP_CHECK).parent_path() / "node_modules" /
                         "@mcap" / "core";
    ASSERT_TRUE(std::filesystem::exists(modules))
        << "run `npm ci` in tests/tools (deploy/setup.sh does it)";
  }
  test::TempDir dir_;
};

TEST_F(McapCheck, ReferenceReaderSeesWhatWeWrote) {
  const std::string path = dir_.file("check.mcap");
  test::SampleMaker make(5);
  {
    auto rec = Recorder::open(path);
    auto a = rec->add_channel<msgs::Reference>("station/reference");
    auto b = rec->add_channel<msgs::VehicleState>("vehicle/state");
    auto c = rec->add_channel<signals::Wrench>("station/feedback_wrench", {{"frame", "M"}});
    for (std::uint64_t i = 1; i <= 37; ++i) rec->record(a, make.reference(i), 10 * i, 10 * i);
    for (std::uint64_t i = 1; i <= 5; ++i) rec->record(b, make.vehicle_state(i), 10 * i, 10 * i);
    for (std::uint64_t i = 1; i <= 11; ++i) rec->record(c, make.wrench(), 10 * i, 10 * i);
    ASSERT_TRUE(rec->close());
  }
  const auto result = test::run_mcap_check(path);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string expected =
      "{\"indexed\":true,\"complete\":true,\"channels\":["
      "{\"id\":1,\"topic\":\"station/reference\",\"schemaName\":\"teleop_msgs::Reference\","
      "\"messageEncoding\":\"cdr\"},"
      "{\"id\":2,\"topic\":\"vehicle/state\",\"schemaName\":\"teleop_msgs::VehicleState\","
      "\"messageEncoding\":\"cdr\"},"
      "{\"id\":3,\"topic\":\"station/feedback_wrench\",\"schemaName\":\"teleop_signals::Wrench\","
      "\"messageEncoding\":\"cdr\"}],"
      "\"schemas\":[{\"id\":1,\"name\":\"teleop_msgs::Reference\",\"encoding\":\"omgidl\"},"
      "{\"id\":2,\"name\":\"teleop_msgs::VehicleState\",\"encoding\":\"omgidl\"},"
      "{\"id\":3,\"name\":\"teleop_signals::Wrench\",\"encoding\":\"omgidl\"}],"
      "\"messageCounts\":{\"station/reference\":37,\"vehicle/state\":5,"
      "\"station/feedback_wrench\":11},"
      "\"statisticsCounts\":{\"station/reference\":37,\"vehicle/state\":5,"
      "\"station/feedback_wrench\":11}}\n";
  EXPECT_EQ(result.output, expected);
}

TEST_F(McapCheck, FoxgloveDecoderReadsNamedPassivityAndCounterFields) {
  // Foxglove's omgidl parser + CDR reader on our schema text and payloads: each value must
  // come back under its own name (a viewer plots "energy_out_J", not "twist[5]"). Values are
  // binary-exact (multiples of 1/4), so JSON equality is exact.
  const std::string path = dir_.file("named.mcap");
  {
    auto rec = Recorder::open(path);
    auto st = rec->add_channel<signals::StationPassivity>("station/passivity");
    auto ve = rec->add_channel<signals::VehiclePassivity>("vehicle/passivity");
    auto co = rec->add_channel<signals::StationCounters>("station/counters");
    rec->record(st, signals::StationPassivity{7, {1.5, 2.25, 3.0, 4.75, 5.5, 6.25}}, 7, 7);
    rec->record(ve, signals::VehiclePassivity{8, {-1.5, 0.25, 0.5, 1.0, 2.0, 2.75}, 0.125}, 8, 8);
    rec->record(co, signals::StationCounters{9, 101, 2, 53, 4, 5, 3, 1, 2}, 9, 9);
    ASSERT_TRUE(rec->close());
  }
  const auto result = test::run_node_tool(TELEOP_OMGIDL_DECODE, {path});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find(
                "\"last\":{\"stamp_ns\":7,\"port\":{\"power_W\":1.5,\"observed_J\":2.25,\"damping\":3,"
                "\"dissipated_J\":4.75,\"energy_in_J\":5.5,\"energy_out_J\":6.25}}"),
            std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find(
                "\"last\":{\"stamp_ns\":8,\"port\":{\"power_W\":-1.5,\"observed_J\":0.25,\"damping\":0.5,"
                "\"dissipated_J\":1,\"energy_in_J\":2,\"energy_out_J\":2.75},\"drift_m\":0.125}"),
            std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find(
                "\"last\":{\"stamp_ns\":9,\"feedback_accepted\":101,\"feedback_rejected\":2,"
                "\"state_accepted\":53,\"state_rejected\":4,\"feedback_deadline_missed\":5,"
                "\"intended_axis\":3,\"armed\":1,\"status\":2}"),
            std::string::npos)
      << result.output;
}

TEST_F(McapCheck, IndexedReaderSeeksToAWindowWithoutScanningTheFile) {
  // 6 s of log time at 1 kHz on three channels, in 16 KiB chunks (zstd, the default): about
  // 150 chunks, so a seek that reads only the summary and the window's chunks reads a small
  // fraction of the file.
  const std::string path = dir_.file("seek.mcap");
  constexpr std::uint64_t kSteps = 6000, kStep = 1000000;  // ns
  RecorderOptions options;
  options.chunk_size = 16 * 1024;
  options.ring_capacity = 3 * kSteps;  // recorded faster than 1 kHz: the ring holds it all
  {
    auto rec = Recorder::open(path, options);
    auto a = rec->add_channel<msgs::Reference>("station/reference");
    auto b = rec->add_channel<msgs::VehicleState>("vehicle/state");
    auto c = rec->add_channel<signals::Wrench>("station/feedback_wrench");
    test::SampleMaker make(9);
    for (std::uint64_t i = 1; i <= kSteps; ++i) {
      const auto t = static_cast<std::int64_t>(i * kStep);
      ASSERT_TRUE(rec->record(a, make.reference(i), t, t));
      ASSERT_TRUE(rec->record(b, make.vehicle_state(i), t, t));
      ASSERT_TRUE(rec->record(c, make.wrench(), t, t));
    }
    ASSERT_TRUE(rec->close());
  }
  // The 101 steps 3.000 s .. 3.100 s (inclusive bounds) on each channel.
  const std::uint64_t start = 3000 * kStep, end = 3100 * kStep;
  const auto result = test::run_node_tool(TELEOP_MCAP_SEEK, {path, std::to_string(start),
                                                             std::to_string(end)});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto out = nlohmann::json::parse(result.output);
  EXPECT_EQ(out["count"], 3 * 101);
  EXPECT_EQ(out["firstTime"], start);
  EXPECT_EQ(out["lastTime"], end);
  const double file_size = out["fileSize"], bytes_read = out["bytesRead"];
  const double chunks = out["chunks"];
  std::printf("[figures] indexed seek: %.0f of %.0f bytes read (%.1f %%) in %d reads; %d of %.0f "
              "chunks overlap the window\n",
              bytes_read, file_size, 100 * bytes_read / file_size, out["reads"].get<int>(),
              out["chunksRead"].get<int>(), chunks);
  EXPECT_GT(chunks, 100);
  // The window's 303 samples (~60 KB of records uncompressed) span at most 5 chunks of 16 KiB; the
  // summary holds a chunk index (~100 B) per chunk and the schemas. Everything else -- the
  // other ~98 % of the chunks -- must stay unread: 10 % of the file is a loose bound on that.
  EXPECT_LE(out["chunksRead"].get<int>(), 5);
  EXPECT_LT(bytes_read, 0.10 * file_size);
}

TEST_F(McapCheck, ReferenceReaderRefusesADamagedSummary) {
  // Guards the check itself: a file whose summary CRC no longer matches must be refused.
  const std::string path = dir_.file("bad.mcap");
  {
    auto rec = Recorder::open(path);
    auto a = rec->add_channel<msgs::Ping>("link/ping");
    rec->record(a, msgs::Ping{}, 1, 1);
    ASSERT_TRUE(rec->close());
  }
  const auto size = std::filesystem::file_size(path);
  std::FILE* f = std::fopen(path.c_str(), "r+b");
  ASSERT_NE(f, nullptr);
  std::fseek(f, static_cast<long>(size) - 8 - 4, SEEK_SET);  // footer summary_crc
  std::fputc(0x5A, f);
  std::fclose(f);
  const auto result = test::run_mcap_check(path);
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("Incorrect summary CRC"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace teleop::log

// teleop-log as a user runs it: output, CSV columns, recovery and exit codes.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "log/reader.hpp"
#include "log/recorder.hpp"
#include "old_format.hpp"

namespace teleop::log {
namespace {

struct CliRun {
  int code = -1;
  std::string out;  // stdout and stderr
};

CliRun run(const std::string& args) {
  CliRun r;
  const std::string command = std::string(TELEOP_LOG_CLI) + " " + args + " 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (std::filesystem::temp_directory_path() / "teleop_cli_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    file_ = (dir_ / "session.mcap").string();
    auto rec = Recorder::open(file_);
    auto fb = rec->add_channel<msgs::Feedback>("vehicle/feedback");
    auto mode = rec->add_channel<signals::ModeSignal>("vehicle/mode");
    for (std::uint64_t i = 1; i <= 3; ++i) {
      msgs::Feedback f;
      f.header = {2, i, static_cast<std::int64_t>(100 * i)};
      f.wrench_ext_S = {0.5 * static_cast<double>(i), 0, 0, 0, 0, -1};
      f.in_contact = i == 2;
      rec->record(fb, f, static_cast<std::int64_t>(1000000000 * i), 7);
    }
    rec->record(mode, signals::ModeSignal{5, 1, 9}, 1500000000, 8);
    ASSERT_TRUE(rec->close());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
  std::string file_;
};

TEST_F(Cli, InfoListsChannelsCountsAndDuration) {
  const CliRun r = run("info " + file_);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("complete    yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("torn tail   no"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("messages    4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("duration    2.000000 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" (compression zstd)\n"), std::string::npos) << r.out;  // the default
  EXPECT_NE(r.out.find("vehicle/feedback"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("teleop_msgs::Feedback"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("teleop_signals::ModeSignal"), std::string::npos) << r.out;
}

TEST_F(Cli, ExportCsvHasOneColumnPerField) {
  const std::string csv = (dir_ / "fb.csv").string();
  const CliRun r = run("export " + file_ + " --channel vehicle/feedback --csv --out " + csv);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(csv);
  std::string header, row1, row2;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  EXPECT_EQ(header,
            "log_time_ns,publish_time_ns,header.vehicle_id,header.sequence_number,"
            "header.stamp_ns,wrench_ext_S[0],wrench_ext_S[1],wrench_ext_S[2],wrench_ext_S[3],"
            "wrench_ext_S[4],wrench_ext_S[5],in_contact,echo_sequence,echo_stamp_ns,echo_held_ns,"
            "passivity_energy_J");
  EXPECT_EQ(row1, "1000000000,7,2,1,100,0.5,0,0,0,0,-1,0,0,0,0,0");
  EXPECT_EQ(row2, "2000000000,7,2,2,200,1,0,0,0,0,-1,1,0,0,0,0");
  const CliRun m = run("export " + file_ + " --channel vehicle/mode --csv");
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(m.out, "log_time_ns,publish_time_ns,stamp_ns,mode,anchor_id\n1500000000,8,5,1,9\n");
}

// A log of format version 1 (before the channel renames, log/format.hpp) lists and exports
// under today's names, with today's columns.
TEST_F(Cli, OlderFormatReadsUnderTodaysNames) {
  const std::string now = (dir_ / "now.mcap").string(), old = (dir_ / "v1.mcap").string();
  {
    auto rec = Recorder::open(now);
    auto contact = rec->add_channel<signals::Wrench>("vehicle/wrench_ext_S");
    auto error = rec->add_channel<signals::PoseError>("vehicle/tracking_error_pose_S");
    rec->record(contact, signals::Wrench{3, {-4.5, 0, 0, 0, 0, 0}}, 1000, 1000);
    rec->record(error, signals::PoseError{3, {0.25, 0, 0}, {0, 0, -0.5}}, 1000, 1000);
    ASSERT_TRUE(rec->close());
  }
  test::write_as_version_1(now, old);
  CliRun r = run("info " + old);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("format      1 (older: channels listed under today's names)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vehicle/wrench_ext_S"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(recorded as vehicle/contact_wrench_S)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("teleop_signals::PoseError"), std::string::npos) << r.out;
  r = run("export " + old + " --channel vehicle/wrench_ext_S --csv");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "log_time_ns,publish_time_ns,stamp_ns,wrench[0],wrench[1],wrench[2],wrench[3],wrench[4],"
                   "wrench[5]\n1000,1000,3,-4.5,0,0,0,0,0\n");
  r = run("export " + old + " --channel vehicle/tracking_error_pose_S --csv");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "log_time_ns,publish_time_ns,stamp_ns,e_p[0],e_p[1],e_p[2],e_R[0],e_R[1],e_R[2]\n"
                   "1000,1000,3,0.25,0,0,0,0,-0.5\n");
  EXPECT_NE(run("info " + now).out.find("format      2\n"), std::string::npos);
}

TEST_F(Cli, RecoverRepairsATornFile) {
  const auto size = std::filesystem::file_size(file_);
  std::filesystem::resize_file(file_, size - 100);  // into the summary: all messages stay
  CliRun r = run("info " + file_);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("torn tail   yes at byte offset"), std::string::npos) << r.out;
  const std::string fixed = (dir_ / "fixed.mcap").string();
  r = run("recover " + file_ + " --out " + fixed);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("4 messages kept"), std::string::npos) << r.out;
  Reader reader(fixed);
  EXPECT_TRUE(reader.summary().complete);
  EXPECT_EQ(reader.summary().message_count, 4u);
  // Default output name.
  r = run("recover " + file_);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "session.recovered.mcap"));
}

TEST_F(Cli, ExitCodes) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate " + file_).code, 2);
  EXPECT_EQ(run("export " + file_ + " --channel vehicle/feedback").code, 2);  // no --csv
  EXPECT_EQ(run("info " + file_ + " --bogus").code, 2);
  const CliRun missing = run("info " + (dir_ / "missing.mcap").string());
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.out.find("missing.mcap: cannot open: No such file or directory"),
            std::string::npos)
      << missing.out;
  const CliRun no_channel = run("export " + file_ + " --channel nope --csv");
  EXPECT_EQ(no_channel.code, 1);
  EXPECT_NE(no_channel.out.find("no channel 'nope' (channels: vehicle/feedback, vehicle/mode)"),
            std::string::npos)
      << no_channel.out;
  const std::string junk = (dir_ / "junk.mcap").string();
  std::ofstream(junk) << "definitely not mcap";
  EXPECT_EQ(run("info " + junk).code, 1);
}

}  // namespace
}  // namespace teleop::log

// Every shipped executable's command line as a user types it: --help (exit 0, its own options
// only), an unknown option, the other side's option and a missing value (exit 2, naming the
// option), and --domain applied before the dds.max_pairs slot rule. No run reaches DDS.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

struct CliRun {
  int code = -1;
  std::string out;  // stdout and stderr
};

CliRun run(const std::string& program, const std::string& args) {
  CliRun r;
  const std::string command = program + " " + args + " 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool has(const CliRun& r, const std::string& text) { return r.out.find(text) != std::string::npos; }

const std::string kSrc = TELEOP_SOURCE_DIR;
const std::string kStation = TELEOP_STATION;
const std::string kVehicle = TELEOP_VEHICLE;

TEST(CommandLine, ServiceHelpListsOnlyItsOwnOptions) {
  const CliRun s = run(kStation, "--help");
  const CliRun v = run(kVehicle, "--help");
  ASSERT_EQ(s.code, 0) << s.out;
  ASSERT_EQ(v.code, 0) << v.out;
  for (const char* o : {"--config", "--vendor", "--domain", "--vehicle-id", "--duration", "--log", "--summary"}) {
    EXPECT_TRUE(has(s, o)) << o << "\n" << s.out;
    EXPECT_TRUE(has(v, o)) << o << "\n" << v.out;
  }
  EXPECT_TRUE(has(s, "--scenario")) << s.out;
  EXPECT_FALSE(has(s, "--world")) << s.out;
  EXPECT_TRUE(has(v, "--world")) << v.out;
  EXPECT_FALSE(has(v, "--scenario")) << v.out;
}

TEST(CommandLine, ServiceRefusesTheOtherSidesOption) {
  const std::string station_cfg = " --config " + kSrc + "/deploy/config/station.yaml";
  const std::string vehicle_cfg = " --config " + kSrc + "/deploy/config/vehicle.yaml";
  const CliRun v = run(kVehicle, vehicle_cfg + " --scenario /nonexistent/x.yaml");
  EXPECT_EQ(v.code, 2) << v.out;
  EXPECT_TRUE(has(v, "--scenario is an option of teleop-station")) << v.out;
  const CliRun s = run(kStation, station_cfg + " --world /nonexistent/w.yaml");
  EXPECT_EQ(s.code, 2) << s.out;
  EXPECT_TRUE(has(s, "--world is an option of teleop-vehicle")) << s.out;
}

TEST(CommandLine, ServiceErrorsNameTheOption) {
  for (const std::string& program : {kStation, kVehicle}) {
    const CliRun unknown = run(program, "--config x.yaml --bogus");
    EXPECT_EQ(unknown.code, 2) << unknown.out;
    EXPECT_TRUE(has(unknown, "--bogus")) << unknown.out;
    const CliRun missing = run(program, "--config x.yaml --domain");
    EXPECT_EQ(missing.code, 2) << missing.out;
    EXPECT_TRUE(has(missing, "--domain")) << missing.out;
    const CliRun range = run(program, "--config x.yaml --domain 233");
    EXPECT_EQ(range.code, 2) << range.out;
    EXPECT_TRUE(has(range, "--domain")) << range.out;
    const CliRun no_config = run(program, "--duration 1");
    EXPECT_EQ(no_config.code, 2) << no_config.out;
    EXPECT_TRUE(has(no_config, "--config")) << no_config.out;
  }
}

// dds: {domain_id: 232, max_pairs: 40}: 84 slots, more than domain 232 has (docs/cost.md), so
// the file alone is refused naming domain 232; with --domain 232 the refusal names --domain.
// (--domain 91 passing the slot rule is the unit test's: a run would start a participant.)
TEST(CommandLine, ServiceSlotRuleSeesTheFinalDomain) {
  const auto dir = std::filesystem::temp_directory_path() / ("teleop_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string overlay = (dir / "d232.yaml").string();
  std::ofstream(overlay) << "dds: {domain_id: 232, max_pairs: 40}\n";
  const std::string cfg = " --config " + kSrc + "/deploy/config/vehicle.yaml --config " + overlay;
  const CliRun file = run(kVehicle, cfg);
  EXPECT_EQ(file.code, 2) << file.out;
  EXPECT_TRUE(has(file, "domain 232 has")) << file.out;
  const CliRun flag = run(kVehicle, cfg + " --domain 232");
  EXPECT_EQ(flag.code, 2) << flag.out;
  EXPECT_TRUE(has(flag, "domain 232 (--domain) has")) << flag.out;
  std::filesystem::remove_all(dir);
}

TEST(CommandLine, ToolsHelpAndErrors) {
  struct Tool {
    std::string program, valid, own_option;
  };
  for (const Tool& t : {Tool{TELEOP_LINKCHECK, "--role pong", "--max-rtt"}, Tool{TELEOP_LOG, "info x.mcap", "info"},
                        Tool{TELEOP_IDENTIFY, "x.mcap", "--bootstrap"}}) {
    const CliRun help = run(t.program, "--help");
    EXPECT_EQ(help.code, 0) << t.program << "\n" << help.out;
    EXPECT_TRUE(has(help, t.own_option)) << t.program << "\n" << help.out;
    EXPECT_FALSE(has(help, "--world")) << help.out;  // a service's option
    const CliRun unknown = run(t.program, t.valid + " --bogus");
    EXPECT_EQ(unknown.code, 2) << t.program << "\n" << unknown.out;
    EXPECT_TRUE(has(unknown, "--bogus")) << unknown.out;
    const CliRun service_option = run(t.program, t.valid + " --world w.yaml");
    EXPECT_EQ(service_option.code, 2) << t.program << "\n" << service_option.out;
    EXPECT_TRUE(has(service_option, "--world")) << service_option.out;
  }
  const CliRun missing_lc = run(TELEOP_LINKCHECK, "--role pong --domain");
  EXPECT_EQ(missing_lc.code, 2) << missing_lc.out;
  EXPECT_TRUE(has(missing_lc, "--domain")) << missing_lc.out;
  const CliRun missing_log = run(TELEOP_LOG, "export x.mcap --csv --channel");
  EXPECT_EQ(missing_log.code, 2) << missing_log.out;
  EXPECT_TRUE(has(missing_log, "--channel")) << missing_log.out;
  const CliRun missing_id = run(TELEOP_IDENTIFY, "x.mcap --segment");
  EXPECT_EQ(missing_id.code, 2) << missing_id.out;
  EXPECT_TRUE(has(missing_id, "--segment")) << missing_id.out;
}

// teleop-linkcheck reads a service config too: its slot rule also sees --domain.
TEST(CommandLine, LinkcheckSlotRuleSeesTheFinalDomain) {
  const auto dir = std::filesystem::temp_directory_path() / ("teleop_cli_lc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfg = (dir / "d232.yaml").string();
  std::ofstream(cfg) << "dds: {vendor: inproc, domain_id: 232, max_pairs: 40}\nvehicle: {vehicle_id: 1}\n";
  const CliRun flag = run(TELEOP_LINKCHECK, "--config " + cfg + " --domain 232");
  EXPECT_EQ(flag.code, 2) << flag.out;
  EXPECT_TRUE(has(flag, "domain 232 (--domain) has")) << flag.out;
  std::filesystem::remove_all(dir);
}

}  // namespace

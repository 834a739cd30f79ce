// The station's and the vehicle's command lines (CLI11): each side's own options only, errors
// naming the option, and --domain applied before the rules that depend on the domain.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "config/yaml_map.hpp"
#include "service_options.hpp"

namespace teleop::service {
namespace {

CommandLine parse(Side side, std::vector<const char*> args) {
  args.insert(args.begin(), side == Side::kStation ? "teleop-station" : "teleop-vehicle");
  return parse_command_line(side, static_cast<int>(args.size()), args.data());
}

std::string error_of(Side side, const std::vector<const char*>& args) {
  try {
    parse(side, args);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CommandLine, EveryOptionReachesItsField) {
  const CommandLine s = parse(Side::kStation, {"--config", "a.yaml", "--config", "b.yaml", "--vendor", "cyclonedds",
                                               "--domain", "7", "--vehicle-id", "3", "--scenario", "s.yaml",
                                               "--duration", "2.5", "--log", "x.mcap", "--summary", "s.out"});
  EXPECT_EQ(s.config_paths, (std::vector<std::string>{"a.yaml", "b.yaml"}));
  EXPECT_EQ(s.vendor, "cyclonedds");
  EXPECT_EQ(s.domain, 7u);
  EXPECT_EQ(s.vehicle_id, 3u);
  EXPECT_EQ(s.scenario, "s.yaml");
  EXPECT_FALSE(s.world);
  EXPECT_EQ(s.duration_s, 2.5);
  EXPECT_EQ(s.log, "x.mcap");
  EXPECT_EQ(s.summary, "s.out");
  const CommandLine v = parse(Side::kVehicle, {"--config", "v.yaml", "--world", "w.yaml"});
  EXPECT_EQ(v.world, "w.yaml");
  EXPECT_FALSE(v.scenario);
  EXPECT_FALSE(v.domain);  // not given: the config's value stays
  EXPECT_FALSE(v.duration_s);
}

TEST(CommandLine, AnOptionGivenTwiceTakesTheLastValue) {  // as before CLI11; --config layers instead
  const CommandLine c = parse(Side::kVehicle, {"--config", "a.yaml", "--domain", "5", "--config", "b.yaml", "--domain", "9"});
  EXPECT_EQ(c.domain, 9u);
  EXPECT_EQ(c.config_paths, (std::vector<std::string>{"a.yaml", "b.yaml"}));
}

TEST(CommandLine, HelpListsOnlyTheSidesOwnOptions) {
  EXPECT_TRUE(parse(Side::kStation, {"--help"}).help);  // --config is not required then
  const std::string station = usage(Side::kStation, "the station");
  const std::string vehicle = usage(Side::kVehicle, "the vehicle");
  for (const char* o : {"--config", "--vendor", "--domain", "--vehicle-id", "--duration", "--log", "--summary"}) {
    EXPECT_NE(station.find(o), std::string::npos) << o;
    EXPECT_NE(vehicle.find(o), std::string::npos) << o;
  }
  EXPECT_NE(station.find("--scenario"), std::string::npos);
  EXPECT_EQ(station.find("--world"), std::string::npos);
  EXPECT_NE(vehicle.find("--world"), std::string::npos);
  EXPECT_EQ(vehicle.find("--scenario"), std::string::npos);
}

TEST(CommandLine, TheOtherSidesOptionIsAnError) {
  EXPECT_EQ(error_of(Side::kVehicle, {"--config", "v.yaml", "--scenario", "x.yaml"}),
            "--scenario is an option of teleop-station, not of teleop-vehicle (see --help)");
  EXPECT_EQ(error_of(Side::kStation, {"--config", "s.yaml", "--world", "w.yaml"}),
            "--world is an option of teleop-vehicle, not of teleop-station (see --help)");
}

TEST(CommandLine, ErrorsNameTheOption) {
  EXPECT_NE(error_of(Side::kStation, {"--config", "s.yaml", "--bogus"}).find("--bogus"), std::string::npos);
  EXPECT_NE(error_of(Side::kStation, {"--config", "s.yaml", "--domain"}).find("--domain"), std::string::npos);
  EXPECT_NE(error_of(Side::kStation, {"--config", "s.yaml", "--domain", "233"}).find("--domain"), std::string::npos);
  EXPECT_NE(error_of(Side::kStation, {"--config", "s.yaml", "--domain", "x"}).find("--domain"), std::string::npos);
  EXPECT_NE(error_of(Side::kVehicle, {"--config", "s.yaml", "--duration", "-1"}).find("--duration"),
            std::string::npos);
  EXPECT_NE(error_of(Side::kVehicle, {"--config", "s.yaml", "--vendor", "zeromq"}).find("--vendor"),
            std::string::npos);
  EXPECT_NE(error_of(Side::kVehicle, {"--world", "w.yaml"}).find("--config"), std::string::npos);
  EXPECT_NE(error_of(Side::kVehicle, {"--config"}).find("--config"), std::string::npos);
  EXPECT_NE(error_of(Side::kVehicle, {"--config", "v.yaml", "extra"}).find("extra"), std::string::npos);
}

// A config whose file domain (232) has too few participant slots for 40 pairs.
const char* kDomain232 =
    "dds: {vendor: inproc, domain_id: 232, max_pairs: 40}\n"
    "vehicle: {vehicle_id: 1}\n";

TEST(CommandLine, DomainIsAppliedBeforeTheSlotRule) {
  const auto root = config::Map::from_string(kDomain232, "d232.yaml");
  CommandLine cli;
  cli.domain = 91;
  EXPECT_EQ(load_common(root, "vehicle", cli).dds.domain_id, 91u);

  cli.domain = 232;  // the same refusal as the file's own domain, now naming --domain
  try {
    load_common(root, "vehicle", cli);
    FAIL() << "40 pairs accepted on domain 232";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_pairs"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("domain 232 (--domain)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_common(root, "vehicle", CommandLine{}), config::ConfigError);  // the file alone
}

}  // namespace
}  // namespace teleop::service

// teleop-identify on synthetic logs (synthetic_logs.hpp): recovery of known parameters
// through the whole tool (MCAP reading, re-timing, resampling, fit, YAML), and every input
// rule: missing, torn, garbage, wrong-side, too short, unexcited, bad arguments, joins,
// stalls and hold spans.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

#include "log_series.hpp"
#include "old_format.hpp"
#include "process.hpp"
#include "synthetic_logs.hpp"
#include "tool.hpp"

namespace teleop::identify_test {
namespace {

namespace fs = std::filesystem;
using identify_tool::run_tool;

struct ToolRun {
  int code = -1;
  std::string out, err;
};

ToolRun run(std::vector<std::string> args) {
  std::ostringstream out, err;
  ToolRun r;
  r.code = run_tool(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

double rel_error(double est, double truth) { return std::abs(est - truth) / truth; }

// Logs shared by the tests (written once: each takes ~1 s).
class IdentifyTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::make_temp_dir("identify_tool");
    StationLogSpec st;
    st.jitter_s = 0.0003;
    write_station_log(dir_ + "/station.mcap", st);
    VehicleLogSpec vs;
    vs.jitter_s = 0.0003;
    write_vehicle_log(dir_ + "/vehicle.mcap", vs);
  }
  static std::string dir_;
  static std::string station() { return dir_ + "/station.mcap"; }
  static std::string vehicle() { return dir_ + "/vehicle.mcap"; }
};
std::string IdentifyTool::dir_;

TEST_F(IdentifyTool, RecoversBothSidesAndWritesConfigKeys) {
  const std::string yaml = dir_ + "/both.yaml";
  const ToolRun r = run({station(), vehicle(), "--bootstrap", "0", "--quiet", "--out", yaml});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("haptic admittance"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vehicle impedance"), std::string::npos) << r.out;
  const YAML::Node root = YAML::LoadFile(yaml);
  const StationLogSpec st;
  const VehicleLogSpec vs;
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE("axis " + std::to_string(i));
    EXPECT_LT(rel_error(root["haptic"]["admittance"]["M"][i].as<double>(), st.M_adm(i)), 0.01);
    EXPECT_LT(rel_error(root["haptic"]["admittance"]["D"][i].as<double>(), st.D_adm(i)), 0.01);
    EXPECT_LT(rel_error(root["vehicle"]["impedance"]["M"][i].as<double>(), vs.M_v(i)), 0.01);
    EXPECT_LT(rel_error(root["vehicle"]["impedance"]["D"][i].as<double>(), vs.D_v(i)), 0.01);
    EXPECT_LT(rel_error(root["vehicle"]["impedance"]["K"][i].as<double>(), vs.K_v(i)), 0.01);
  }
}

// A vehicle log of format version 1 (before the channel renames, log/format.hpp: the contact
// wrench on vehicle/contact_wrench_S, the pose error as a Twist) gives the same fit, to the
// digit: the payloads are the same bytes.
TEST_F(IdentifyTool, OlderLogFormatGivesTheSameFit) {
  const std::string v1 = dir_ + "/vehicle_v1.mcap";
  log::test::write_as_version_1(vehicle(), v1);
  auto fit = [&](const std::string& log, const std::string& yaml) {
    const ToolRun r = run({log, "--bootstrap", "0", "--quiet", "--out", yaml});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    std::ifstream in(yaml);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string now = fit(vehicle(), dir_ + "/now.yaml"), old = fit(v1, dir_ + "/v1.yaml");
  EXPECT_NE(now.find("impedance"), std::string::npos) << now;
  EXPECT_EQ(old, now);
}

// Without the reference's acceleration in the model, the rate-control reference acts as an
// unmodelled input: the fit is biased (or refused). The offsets are what makes it right.
TEST_F(IdentifyTool, IgnoringTheReferenceAccelerationBiasesTheVehicleFit) {
  auto worst = [&](bool offsets) {
    const std::string yaml = dir_ + (offsets ? "/v_on.yaml" : "/v_off.yaml");
    std::vector<std::string> args{vehicle(), "--bootstrap", "0", "--quiet", "--out", yaml};
    if (!offsets) args.push_back("--no-kinematic-offsets");
    const ToolRun r = run(args);
    if (r.code != 0) return 1.0;  // refused: as bad as it gets
    const YAML::Node imp = YAML::LoadFile(yaml)["vehicle"]["impedance"];
    const VehicleLogSpec vs;
    double e = 0.0;
    for (int i = 0; i < 6; ++i) {
      e = std::max(e, rel_error(imp["M"][i].as<double>(), vs.M_v(i)));
      e = std::max(e, rel_error(imp["D"][i].as<double>(), vs.D_v(i)));
      e = std::max(e, rel_error(imp["K"][i].as<double>(), vs.K_v(i)));
    }
    return e;
  };
  const double with = worst(true), without = worst(false);
  EXPECT_LT(with, 0.01);
  EXPECT_GT(without, 0.05) << "with offsets " << with;
}

TEST_F(IdentifyTool, MissingLogIsNamed) {
  const std::string missing = dir_ + "/nope.mcap";
  const ToolRun r = run({missing, "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
}

TEST_F(IdentifyTool, GarbageIsNamed) {
  const std::string bad = dir_ + "/garbage.mcap";
  std::ofstream(bad) << "this is not an mcap file at all, just text\n";
  const ToolRun r = run({bad, "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
}

TEST_F(IdentifyTool, TornTailUsesTheValidPartAndSaysSo) {
  const std::string torn = dir_ + "/torn.mcap";
  fs::copy_file(station(), torn, fs::copy_options::overwrite_existing);
  const auto size = fs::file_size(torn);
  fs::resize_file(torn, size * 3 / 4 + 13);  // mid-record
  const ToolRun r = run({torn, "--bootstrap", "0", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("torn tail"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(torn), std::string::npos) << r.err;
  // About 3/4 of the 20 s were used.
  const auto h = identify_tool::load_haptic({torn}, {});
  const double used_s = h.data.V_H.size() * h.data.dt;
  EXPECT_GT(used_s, 12.0);
  EXPECT_LT(used_s, 17.0);
}

TEST_F(IdentifyTool, WrongSideNamesTheMissingChannels) {
  ToolRun r = run({station(), "--side", "vehicle", "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not a vehicle log"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vehicle/tracking_error_pose_S"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("it is a station log"), std::string::npos) << r.err;
  r = run({vehicle(), "--side", "haptic", "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("station/handle_twist_H"), std::string::npos) << r.err;
  r = run({station(), "--side", "both", "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no vehicle log"), std::string::npos) << r.err;
}

TEST_F(IdentifyTool, TooShortSaysHowLongItIsAndWhatIsNeeded) {
  const std::string shortlog = dir_ + "/short.mcap";
  StationLogSpec st;
  st.duration_s = 4.5;
  write_station_log(shortlog, st);
  const ToolRun r = run({shortlog, "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("haptic side"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("too short"), std::string::npos) << r.err;
}

// Without rotation a handle axis that nobody pushes stays exactly still (no coupling through
// the attitude): x and the three rotations get no input at all.
TEST_F(IdentifyTool, UnexcitedAxesAreReportedNotGuessed) {
  const std::string log = dir_ + "/unexcited.mcap";
  StationLogSpec st;
  st.amplitude << 0, 4, 4, 0, 0, 0;
  write_station_log(log, st);
  const std::string yaml = dir_ + "/unexcited.yaml";
  const ToolRun r = run({log, "--bootstrap", "0", "--quiet", "--out", yaml});
  EXPECT_EQ(r.code, 1);
  std::istringstream table(r.out);
  std::string line;
  int refused = 0, identified = 0;
  while (std::getline(table, line)) {
    if (line.find("not identifiable") != std::string::npos && line.find("not excited") != std::string::npos) {
      ++refused;
      EXPECT_TRUE(line.find("  x ") != std::string::npos || line.find("roll") != std::string::npos ||
                  line.find("pitch") != std::string::npos || line.find("yaw") != std::string::npos)
          << line;
    }
    if (line.find(" M ") != std::string::npos) ++identified;
  }
  EXPECT_EQ(refused, 4) << r.out;
  EXPECT_EQ(identified, 2) << r.out;
  EXPECT_NE(r.err.find("axes not identifiable: x, roll, pitch, yaw"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(yaml));
}

TEST_F(IdentifyTool, BadArgumentsExitTwo) {
  EXPECT_EQ(run({}).code, 2);
  EXPECT_EQ(run({station(), "--side", "left"}).code, 2);
  EXPECT_EQ(run({station(), "--frobnicate"}).code, 2);
  EXPECT_EQ(run({station(), "--bootstrap", "1"}).code, 2);
  EXPECT_EQ(run({station(), "--segment"}).code, 2);
  const ToolRun r = run({station(), "--threads", "zero"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--threads: Value zero"), std::string::npos) << r.err;  // names the option and value
  EXPECT_EQ(run({"--help"}).code, 0);
}

// --compare goes through the project's strict reader: a typo inside the sections it reads is
// reported as an unknown key (yaml-cpp alone accepted it silently), a wrong length names the
// key, and a good file puts the configured values beside the identified ones.
TEST_F(IdentifyTool, CompareFileIsReadStrictly) {
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  };
  const std::string typo = write("typo.yaml",
                                 "haptic:\n  admittance:\n    M: [10, 10, 10, 1, 1, 1]\n    Dd: [5, 5, 5, 1, 1, 1]\n");
  ToolRun r = run({station(), "--bootstrap", "0", "--quiet", "--compare", typo});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown key 'haptic.admittance.Dd'"), std::string::npos) << r.err;
  const std::string short_list = write("short.yaml", "vehicle:\n  impedance:\n    K: [1, 2, 3]\n");
  r = run({station(), "--bootstrap", "0", "--quiet", "--compare", short_list});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("vehicle.impedance.K"), std::string::npos) << r.err;
  const std::string good = write("good.yaml",
                                 "haptic:\n  admittance:\n    M: [10, 10, 10, 1, 1, 1]\n    D: [5, 5, 5, 1, 1, 1]\n");
  r = run({station(), "--bootstrap", "0", "--quiet", "--compare", good});
  EXPECT_EQ(r.code, 0) << r.err;
  // The x-axis mass row: value, std err, interval, then the configured 10 and the error in %.
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(  x +M +\S+ +\S+ +\S+ +\S+ +10 +[-+]?[0-9]+\.[0-9][0-9])")))
      << r.out;
}

TEST_F(IdentifyTool, JoinedLogsBreakAtTheJoin) {
  const auto one = identify_tool::load_haptic({station()}, {});
  const auto two = identify_tool::load_haptic({station(), station()}, {});
  EXPECT_TRUE(one.data.breaks.empty());
  ASSERT_EQ(two.data.breaks.size(), 1u);
  EXPECT_EQ(two.data.breaks[0], one.data.V_H.size());
  EXPECT_EQ(two.data.V_H.size(), 2 * one.data.V_H.size());
}

TEST_F(IdentifyTool, StallBreaksTheSeries) {
  const std::string log = dir_ + "/stall.mcap";
  StationLogSpec st;
  st.stall_at_s = 9.0;
  write_station_log(log, st);
  const auto h = identify_tool::load_haptic({log}, {});
  ASSERT_EQ(h.data.breaks.size(), 1u);
  EXPECT_NEAR(h.data.breaks[0] * h.data.dt, 9.0, 0.05);
  EXPECT_EQ(h.timing.stalls, 1u);
  const ToolRun r = run({log, "--bootstrap", "0", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(IdentifyTool, VehicleUsesTrackSpansOnly) {
  const std::string log = dir_ + "/hold.mcap";
  VehicleLogSpec vs;
  vs.hold_from_s = 8.0;
  vs.hold_to_s = 11.0;
  write_vehicle_log(log, vs);
  const auto v = identify_tool::load_vehicle({log}, {});
  ASSERT_EQ(v.data.breaks.size(), 1u);
  const double kept_s = v.data.e_pose.size() * v.data.dt;
  EXPECT_NEAR(kept_s, 17.0, 0.1);
  EXPECT_NEAR(v.data.breaks[0] * v.data.dt, 8.0, 0.05);
  // No track span at all: a clear message.
  const std::string all_hold = dir_ + "/all_hold.mcap";
  vs.hold_from_s = 0.0;
  vs.hold_to_s = 100.0;
  write_vehicle_log(all_hold, vs);
  const ToolRun r = run({all_hold, "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no track-mode run"), std::string::npos) << r.err;
}

// The vehicle against the wall of the identification scenario (friction with a stiff stick
// regime, bent rod, F/T sensor at the rod mount). Noise-free, the fit steps the plant's own
// law and is exact: < 0.01 % on every parameter (the continuous-time fit of before was off
// by 0.08-0.42 % on the same log: -0.42 % on D_roll). With the F/T noise the 95 % intervals
// must contain the truth: with 18 honest intervals the chance of 4 or more misses is 1.2 %
// (binomial, p = 0.05), so at most 3 may miss.
TEST_F(IdentifyTool, WallContactVehicleFitIsExactAndIntervalsContainTheTruth) {
  for (const bool noisy : {false, true}) {
    const std::string log = dir_ + (noisy ? "/wall_noisy.mcap" : "/wall.mcap");
    VehicleLogSpec vs;
    vs.duration_s = 30.0;
    vs.wall_contact = true;  // seed 2 touches the wall (|f| > 0.5 N on 5 % of the samples)
    if (!noisy) vs.ft_noise_force_N = vs.ft_noise_torque_Nm = 0.0;
    write_vehicle_log(log, vs);
    identify::Options opt;
    opt.num_threads = 2;
    const auto r = identify::identify_impedance(identify_tool::load_vehicle({log}, {}).data, opt);
    std::printf("%s", r.summary().c_str());
    int missed = 0;
    for (int i = 0; i < 6; ++i) {
      ASSERT_TRUE(r.axes[i].identifiable) << i << ": " << r.axes[i].reason;
      const identify::ParameterEstimate* est[3] = {&r.axes[i].M, &r.axes[i].D, &r.axes[i].K};
      const double truth[3] = {vs.M_v(i), vs.D_v(i), vs.K_v(i)};
      for (int p = 0; p < 3; ++p) {
        if (!noisy) {
          EXPECT_LT(rel_error(est[p]->value, truth[p]), 1e-4) << "axis " << i << " parameter " << p;
        }
        if (noisy && !(est[p]->ci95_low <= truth[p] && truth[p] <= est[p]->ci95_high)) ++missed;
      }
    }
    if (noisy) {
      EXPECT_LE(missed, 3);
    }
  }
}

TEST_F(IdentifyTool, FigureAndCsv) {
  const std::string png = dir_ + "/fit.png";
  const ToolRun r = run({station(), vehicle(), "--bootstrap", "0", "--quiet", "--figure", png});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(png + ".csv"));
  std::ifstream csv(png + ".csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("side,t_s,meas_x,sim_x", 0), 0u) << header;
  EXPECT_TRUE(fs::exists(png)) << r.err;
  EXPECT_GT(fs::file_size(png), 10000u);
}

}  // namespace
}  // namespace teleop::identify_test

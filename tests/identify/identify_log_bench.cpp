// Benchmark of teleop-identify's work on one recording: MCAP reading, re-timing and
// resampling, and the fit of both sides (6 axes each) with the default uncertainty (bootstrap).
//
//   identify_log_bench [--repeats N] [--threads N] [STATION.mcap VEHICLE.mcap]
//
// Without logs it writes synthetic 60 s logs at 1 kHz (synthetic_logs.hpp) to a temp dir.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "log_series.hpp"
#include "process.hpp"
#include "synthetic_logs.hpp"

namespace {

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace teleop;
  int repeats = 3, threads = 1;
  std::vector<std::string> logs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else logs.push_back(a);
  }
  if (logs.empty()) {
    const std::string dir = testing::make_temp_dir("identify_bench");
    identify_test::StationLogSpec st;
    st.duration_s = 60;
    st.jitter_s = 0.0003;
    identify_test::VehicleLogSpec vs;
    vs.duration_s = 60;
    vs.jitter_s = 0.0003;
    identify_test::write_station_log(dir + "/station.mcap", st);
    identify_test::write_vehicle_log(dir + "/vehicle.mcap", vs);
    logs = {dir + "/station.mcap", dir + "/vehicle.mcap"};
    std::printf("synthetic 60 s logs at 1 kHz in %s\n", dir.c_str());
  }
  std::vector<std::string> st_logs, ve_logs;
  for (const auto& l : logs) {
    const auto info = identify_tool::read_log(l);
    if (info.station) st_logs.push_back(l);
    if (info.vehicle) ve_logs.push_back(l);
  }
  identify::Options opt;
  opt.num_threads = threads;
  std::printf("%-8s %10s %10s %10s %10s %10s\n", "repeat", "read [s]", "fit h [s]", "fit v [s]", "wall [s]",
              "cpu [s]");
  for (int r = 0; r < repeats; ++r) {
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    auto sec = [&](std::chrono::steady_clock::time_point a) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    };
    const auto hs = identify_tool::load_haptic(st_logs, {});
    const auto vs = identify_tool::load_vehicle(ve_logs, {});
    const double t_read = sec(t0);
    const auto t1 = std::chrono::steady_clock::now();
    const auto hr = identify::identify_admittance(hs.data, opt);
    const double t_h = sec(t1);
    const auto t2 = std::chrono::steady_clock::now();
    const auto vr = identify::identify_impedance(vs.data, opt);
    const double t_v = sec(t2);
    const double wall = sec(t0);
    std::printf("%-8d %10.3f %10.3f %10.3f %10.3f %10.3f   (%zu + %zu samples, all identified: %s)\n", r, t_read,
                t_h, t_v, wall, cpu_seconds() - c0, hs.data.V_H.size(), vs.data.e_pose.size(),
                hr.all_identifiable() && vr.all_identifiable() ? "yes" : "no");
  }
  return 0;
}

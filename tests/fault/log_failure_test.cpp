// A log that cannot be written: a path where no file can be created (/proc, a "directory"
// that is a regular file -- the tests run as root here, so a chmod'ed read-only directory
// would not stop anything), and a full disk (/dev/full: open works, every write fails with
// ENOSPC). Decision, as the services implement it (services/common/session_log.hpp): the
// log is an observer, so a service never refuses to start or stops controlling because of
// it. It reports the failure (stderr at start or the FAILED status in its summary, naming
// the path and the errno text), keeps its 1 kHz loop, and exits 0.
#include <cstdio>
#include <thread>

#include "fault_support.hpp"
#include "summary.hpp"

namespace teleop::fault {
namespace {

using namespace std::chrono_literals;

struct LogCase {
  const char* name;
  std::string station_log, vehicle_log;  // "{dir}" is replaced by the test's temp dir
  const char* station_says;              // expected in the station's output
  const char* vehicle_says;
  std::uint32_t domain;
};

std::string expand(std::string s, const std::string& dir) {
  const auto at = s.find("{dir}");
  return at == std::string::npos ? s : s.replace(at, 5, dir);
}

void run_case(const LogCase& c) {
  const TestDir test_dir(std::string("fault-log-") + c.name);
  const std::string& dir = test_dir.path();
  integration::write_text(dir + "/a_file", "not a directory\n");
  ServiceRun vehicle_run = fault_run("fastdds", c.domain, 5, dir, "vehicle");
  vehicle_run.log = expand(c.vehicle_log, dir);
  ServiceRun station_run = fault_run("cyclonedds", c.domain, 4, dir, "station");
  station_run.log = expand(c.station_log, dir);
  auto vehicle = integration::start(Service::kVehicle, vehicle_run);
  auto station = integration::start(Service::kStation, station_run);
  ASSERT_EQ(station->wait(20s), 0) << station->output();
  ASSERT_EQ(vehicle->wait(10s), 0) << vehicle->output();

  const std::string sout = station->output(), vout = vehicle->output();
  EXPECT_NE(sout.find(c.station_says), std::string::npos) << "station did not report: " << c.station_says << "\n"
                                                           << sout;
  EXPECT_NE(vout.find(c.vehicle_says), std::string::npos) << "vehicle did not report: " << c.vehicle_says << "\n"
                                                           << vout;
  EXPECT_NE(sout.find(expand(c.station_log, dir)), std::string::npos) << "the report does not name the path";
  EXPECT_NE(vout.find(expand(c.vehicle_log, dir)), std::string::npos) << "the report does not name the path";
  const auto last_line = [](const std::string& out, const std::string& prefix) {
    const auto at = out.rfind(prefix);
    return at == std::string::npos ? std::string() : out.substr(at, out.find('\n', at) - at);
  };
  std::printf("[figures] %s: %s | %s\n", c.name, last_line(sout, "station: ").c_str(),
              last_line(vout, "vehicle: ").c_str());

  // Control went on: armed, references accepted at the loop rate, no rejects, loop alive.
  const auto ss = service::read_station_summary(station_run.summary);
  const auto vs = service::read_vehicle_summary(vehicle_run.summary);
  EXPECT_GE(ss.arms, 1u);
  EXPECT_GT(vs.reference.accepted(), 2500u);
  EXPECT_EQ(vs.reference.rejected_invalid(), 0u);
  EXPECT_GT(ss.feedback.accepted(), 2500u);
  EXPECT_EQ(ss.feedback.rejected_invalid(), 0u);
}

TEST(LogFailure, CannotOpen_StationProc_VehicleUnderAFile) {
  run_case({"cannot_open", "/proc/teleop-fault-station.mcap", "{dir}/a_file/vehicle.mcap", "not recording (",
            "not recording (", 30});
}

TEST(LogFailure, DiskFull_Station_VehicleCannotOpen) {
  run_case({"station_disk_full", "/dev/full", "/proc/teleop-fault-vehicle.mcap", "No space left on device",
            "not recording (", 31});
}

TEST(LogFailure, DiskFull_Vehicle) {
  run_case({"vehicle_disk_full", "{dir}/station.mcap", "/dev/full", "recording to", "No space left on device", 32});
}

}  // namespace
}  // namespace teleop::fault

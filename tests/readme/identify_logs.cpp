// Writes the station.mcap / vehicle.mcap pair the README's teleop-identify line reads, for
// readme_commands_test.py: synthetic 10 s logs (tests/identify/synthetic_logs.hpp: the
// services' channels, the simulated devices stepped as the services step them). A real pair
// needs a 34 s identification run; identify_e2e_test records one.
//
//   readme_identify_logs DIR [JITTER_S [SECONDS]]   (defaults 0 and 10)
#include <cstdio>
#include <cstdlib>
#include <string>

#include "synthetic_logs.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: readme_identify_logs DIR [JITTER_S [SECONDS]]\n");
    return 2;
  }
  const std::string dir = argv[1];
  teleop::identify_test::StationLogSpec station;
  station.jitter_s = argc > 2 ? std::atof(argv[2]) : 0.0;
  station.duration_s = argc > 3 ? std::atof(argv[3]) : 10.0;
  teleop::identify_test::VehicleLogSpec vehicle;
  vehicle.jitter_s = station.jitter_s;
  vehicle.duration_s = station.duration_s;
  teleop::identify_test::write_station_log(dir + "/station.mcap", station);
  teleop::identify_test::write_vehicle_log(dir + "/vehicle.mcap", vehicle);
  return 0;
}

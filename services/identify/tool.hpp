#pragma once
// teleop-identify as a function, so tests can run it in-process: parses the command line,
// loads the logs (log_series.hpp), identifies eq. (2) and/or eq. (3) with teleop::identify,
// prints the table, writes the YAML (config keys), the CSV of measured vs simulated
// response and the figure. Returns the exit code: 0 ok, 2 bad arguments, 1 bad or
// insufficient data (missing/wrong/short log, an axis not identifiable).

#include <iosfwd>
#include <string>
#include <vector>

namespace teleop::identify_tool {

constexpr int kExitOk = 0;
constexpr int kExitBadData = 1;
constexpr int kExitBadArguments = 2;

int run_tool(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

std::string usage();

}  // namespace teleop::identify_tool

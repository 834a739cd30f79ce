// teleop-identify: offline identification of the rendered haptic admittance (eq. 2) and the
// vehicle impedance (eq. 3) from recorded session logs. See tool.hpp and --help.
#include <iostream>

#include "runtime/process_signals.hpp"
#include "tool.hpp"

int main(int argc, char** argv) {
  teleop::runtime::ignore_sigpipe();
  std::vector<std::string> args(argv + 1, argv + argc);
  return teleop::identify_tool::run_tool(args, std::cout, std::cerr);
}

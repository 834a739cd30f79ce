#pragma once
// What both executables' main() share: ignore SIGPIPE (runtime/process_signals.hpp), parse
// the command line, load the layered config, report bad input with exit code 2, run, report a
// runtime failure with exit code 1.

#include <cstdio>
#include <functional>
#include <string>

#include "config/yaml_map.hpp"
#include "devices/registry.hpp"
#include "runtime/process_signals.hpp"
#include "service_options.hpp"

namespace teleop::service {

// `run(root, cli)` loads its setup from `root` and runs it; returns the exit code.
inline int service_main(int argc, char** argv, const char* program, const char* what,
                        const std::function<int(const config::Map&, const CommandLine&)>& run) {
  runtime::ignore_sigpipe();
  CommandLine cli;
  try {
    const Side side = side_of(program);
    cli = parse_command_line(side, argc, argv);
    if (cli.help) {
      std::fputs(usage(side, what).c_str(), stdout);
      return kExitOk;
    }
    install_stop_handler();
    return run(load_layers(cli), cli);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitBadConfig;
  } catch (const devices::DeviceError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitBadConfig;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitBadConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitRuntimeFailure;
  }
}

}  // namespace teleop::service

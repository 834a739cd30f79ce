#pragma once
// Runs a node tool of tests/tools on a file: mcap_check.mjs (the reference @mcap/core reader),
// omgidl_decode.mjs (Foxglove's omgidl decoder on every message) or mcap_seek.mjs (an indexed
// read of a time window).

#include <sys/wait.h>

#include <cstdio>
#include <string>
#include <vector>

namespace teleop::log::test {

struct NodeResult {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

inline bool node_available() { return std::string(TELEOP_NODE).find('/') != std::string::npos; }

// `args` are quoted with '...': test paths and numbers, never a quote inside.
inline NodeResult run_node_tool(const std::string& script, const std::vector<std::string>& args) {
  NodeResult r;
  std::string command = std::string("'") + TELEOP_NODE + "' '" + script + "'";
  for (const auto& a : args) command += " '" + a + "'";
  command += " 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline NodeResult run_mcap_check(const std::string& file) {
  return run_node_tool(TELEOP_MCAP_CHECK, {file});
}

}  // namespace teleop::log::test

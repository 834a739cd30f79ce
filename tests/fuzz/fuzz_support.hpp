#pragma once
// Shared helpers of the libFuzzer targets: a finding is an abort with a message (libFuzzer
// saves the input as crash-<sha1>), and the samples every target needs for its oracles.
//
// A target reports a finding when the code under test breaks the contract its header states
// (a documented error type or message prefix, a documented invariant, a round trip), not
// only when a sanitizer fires.

#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace teleop::fuzz {

[[noreturn]] inline void finding(const char* format, ...) __attribute__((format(printf, 1, 2)));
inline void finding(const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::fputs("FUZZ FINDING: ", stderr);
  std::vfprintf(stderr, format, args);
  std::fputc('\n', stderr);
  va_end(args);
  std::abort();
}

inline bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// The vehicle id the seed samples carry and the targets validate against.
inline constexpr std::uint32_t kVehicleId = 1;

}  // namespace teleop::fuzz

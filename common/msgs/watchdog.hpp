#pragma once
// The one home of the streams' watchdog timeout: the station's feedback.timeout_s, the
// vehicle's vehicle.reference_timeout_s and the age at which a received sample counts as
// late (safety::LateFilter) all default to it, and the deployed configs do not restate it
// (tests/guard/deployed_config_guard_test.cpp checks that the deployed services run on it).

#include <cstdint>

namespace teleop::msgs {

inline constexpr double kWatchdogTimeoutS = 0.1;  // [s]
inline constexpr std::int64_t kWatchdogTimeoutNs = static_cast<std::int64_t>(kWatchdogTimeoutS * 1e9 + 0.5);

}  // namespace teleop::msgs

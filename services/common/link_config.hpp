#pragma once
// `link.impair.<stream>` sections -> link::ImpairmentConfig, for the streams a service sends:
//
//   link:
//     impair:
//       reference:              # station; the vehicle has feedback and vehicle_state
//         enabled: true
//         delay_s: 0.05
//         jitter: {kind: normal, a: 0.005}            # none|uniform|normal|trace (+ trace_file)
//         loss: {kind: bernoulli, p: 0.1}             # none|bernoulli|gilbert_elliott
//         duplicate_p: 0.0
//         reorder_p: 0.0
//         reorder_extra_delay_s: 0.0
//         outages: [{start_s: 10, duration_s: 0.15}]
//         seed: 7
//     release_priority: 0        # SCHED_FIFO priority of the release threads, 0 = normal
//
// Absent sections mean a perfect link (pass-through, no thread, zero added latency).

#include <map>
#include <string>
#include <vector>

#include "config/yaml_map.hpp"
#include "link/impairment_config.hpp"
#include "msgs/messages.hpp"

namespace teleop::service {

// A stream's name: its key under link.impair and the last part of its topic.
template <class T>
std::string stream_name() {
  return std::string(msgs::MessageTraits<T>::kShortName);
}

struct LinkConfig {
  std::map<std::string, link::ImpairmentConfig> impair;  // by stream name
  int release_priority = 0;
  const link::ImpairmentConfig& for_stream(const std::string& stream) const;
  template <class T>
  const link::ImpairmentConfig& for_stream() const {
    return for_stream(stream_name<T>());
  }
};

// Reads root.link (optional); only `streams` may appear under link.impair.
LinkConfig load_link(const config::Map& root, const std::vector<std::string>& streams);

}  // namespace teleop::service

#pragma once
// Shared by the Fast DDS backend tests: the loopback test participant and polling helpers.

#include <chrono>
#include <string>
#include <thread>

#include "transport/transport.hpp"

namespace teleop::transport::fastdds_test {

inline ParticipantConfig loopback_config(const std::string& name) {
  ParticipantConfig c;
  c.vendor = Vendor::kFastDds;
  c.domain_id = TEST_DOMAIN_ID;
  c.name = name;
  c.loopback_only = true;
  c.shared_memory = false;
  return c;
}

// Polls `pred` every 5 ms until it holds or `timeout` passes; returns its last value.
template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return pred();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace teleop::transport::fastdds_test

#pragma once
// One line describing what the link layer did to a stream (offered, delivered, dropped ...).

#include <cstdio>
#include <string>

#include "link/impairment_model.hpp"

namespace teleop::service {

inline std::string link_summary(const link::ImpairmentCounters& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "offered=%llu delivered=%llu dropped_loss=%llu dropped_outage=%llu duplicated=%llu "
                "reordered=%llu mean_delay_ms=%.2f",
                static_cast<unsigned long long>(c.offered), static_cast<unsigned long long>(c.delivered),
                static_cast<unsigned long long>(c.dropped_loss),
                static_cast<unsigned long long>(c.dropped_outage),
                static_cast<unsigned long long>(c.duplicated), static_cast<unsigned long long>(c.reordered),
                c.mean_delay_s() * 1e3);
  return buf;
}

}  // namespace teleop::service

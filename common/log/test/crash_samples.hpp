#pragma once
// The samples log_crash_writer records, as pure functions of their index.

#include <cstdint>

#include "msgs/messages.hpp"

namespace teleop::log::test {

inline msgs::Reference crash_reference(std::uint64_t i) {
  msgs::Reference r;
  r.header = {7, i, static_cast<std::int64_t>(i) * 1000};
  const double x = static_cast<double>(i);
  r.p_WSref = {x, 0.5 * x, -x};
  r.v_ref_Sref = {1e-3 * x, 0, 0};
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = 3;
  return r;
}

inline msgs::Feedback crash_feedback(std::uint64_t i) {
  msgs::Feedback f;
  f.header = {7, i, static_cast<std::int64_t>(i) * 1000 + 1};
  f.wrench_ext_S = {0.1 * static_cast<double>(i), 0, 0, 0, 0, -1};
  f.in_contact = i % 2 == 0;
  f.echo_sequence = i;
  return f;
}

}  // namespace teleop::log::test

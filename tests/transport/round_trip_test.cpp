// Two-process round trip for every vendor pair: this process (vendor A) publishes one sample
// of each message type; a second process (vendor B) echoes it back; every field must match.
#include <gtest/gtest.h>

#include <thread>

#include "../support/process.hpp"
#include "transport/transport.hpp"

namespace teleop {
namespace {

using namespace std::chrono_literals;
using transport::Vendor;

struct Pair {
  Vendor here;
  Vendor peer;
  std::uint32_t domain;
};

std::string name_of(const ::testing::TestParamInfo<Pair>& info) {
  return transport::to_string(info.param.here) + "_to_" + transport::to_string(info.param.peer);
}

msgs::Reference make_reference() {
  msgs::Reference r;
  r.header = {7, 123456789012ull, -987654321};
  r.p_WSref = {1.25, -2.5, 1e-9};
  r.q_WSref = {0.5, -0.5, 0.5, -0.5};
  r.v_ref_Sref = {0.1, -0.2, 0.3};
  r.w_ref_Sref = {-1e3, 2e-3, 3.0};
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = 0xdeadbeef;
  r.passivity_energy_J = -0.125;
  return r;
}
msgs::Feedback make_feedback() {
  msgs::Feedback f;
  f.header = {7, 55, 66};
  f.wrench_ext_S = {-12.5, 0.25, 3.0, 0.0, -1.75, 0.125};
  f.in_contact = true;
  f.echo_sequence = 99;
  f.echo_stamp_ns = 1234567890123;
  f.echo_held_ns = 777;
  f.passivity_energy_J = 3.5e-3;
  return f;
}
msgs::VehicleState make_state() {
  msgs::VehicleState s;
  s.header = {7, 8, 9};
  s.p_WS = {10, 20, 30};
  s.q_WS = {0.0, 1.0, 0.0, 0.0};
  s.v_W = {-1, -2, -3};
  s.w_S = {0.5, 0.25, 0.125};
  s.wrench_ext_S = {1, 2, 3, 4, 5, 6};
  s.mode = msgs::Mode::kHold;
  s.anchor_id = 3;
  s.references_valid = 1000;
  s.references_rejected = 2;
  s.reference_timeouts = 1;
  s.deadline_missed = 4;
  s.r_ST_S = {0.6, 0.0, -0.12};
  return s;
}
msgs::Ping make_ping() {
  msgs::Ping p;
  p.header = {7, 1, 2};
  p.echo_sequence = 3;
  p.echo_stamp_ns = 4;
  return p;
}

// Publishes `sent` until its echo comes back (reliable, but discovery may still be settling).
template <class T>
T echo(transport::Participant& p, const T& sent) {
  transport::Qos q = transport::state_qos();
  q.depth = 16;
  const std::string topic = "rt/" + std::string(msgs::MessageTraits<T>::kShortName);
  auto sub = p.create_subscriber<T>(topic + "/echo", q);
  auto pub = p.create_publisher<T>(topic, q);
  T got;
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < until) {
    if (pub->matched_count() > 0 && sub->matched_count() > 0) pub->publish(sent);
    if (sub->wait(200ms) && sub->take(got)) return got;
  }
  ADD_FAILURE() << "no echo of " << msgs::MessageTraits<T>::kShortName << " within 20 s";
  return got;
}

class RoundTrip : public ::testing::TestWithParam<Pair> {};

TEST_P(RoundTrip, EveryMessageTypeFieldByField) {
  const Pair pair = GetParam();
  const std::string log = testing::make_temp_dir("roundtrip") + "/peer.log";
  testing::ChildProcess peer(testing::binary_path("tests/transport/transport_echo_peer"),
                             {"--vendor", transport::to_string(pair.peer), "--domain",
                              std::to_string(pair.domain), "--seconds", "60"},
                             log);
  transport::ParticipantConfig config;
  config.vendor = pair.here;
  config.domain_id = pair.domain;
  config.loopback_only = true;
  auto participant = transport::make_participant(config);

  const auto ref = make_reference();
  const auto got_ref = echo(*participant, ref);
  EXPECT_EQ(got_ref.header.vehicle_id, ref.header.vehicle_id);
  EXPECT_EQ(got_ref.header.sequence_number, ref.header.sequence_number);
  EXPECT_EQ(got_ref.header.stamp_ns, ref.header.stamp_ns);
  EXPECT_EQ(got_ref.p_WSref, ref.p_WSref);
  EXPECT_EQ(got_ref.q_WSref, ref.q_WSref);
  EXPECT_EQ(got_ref.v_ref_Sref, ref.v_ref_Sref);
  EXPECT_EQ(got_ref.w_ref_Sref, ref.w_ref_Sref);
  EXPECT_EQ(got_ref.mode, ref.mode);
  EXPECT_EQ(got_ref.anchor_id, ref.anchor_id);
  EXPECT_EQ(got_ref.passivity_energy_J, ref.passivity_energy_J);

  const auto fb = make_feedback();
  const auto got_fb = echo(*participant, fb);
  EXPECT_EQ(got_fb.header.sequence_number, fb.header.sequence_number);
  EXPECT_EQ(got_fb.wrench_ext_S, fb.wrench_ext_S);
  EXPECT_EQ(got_fb.in_contact, fb.in_contact);
  EXPECT_EQ(got_fb.echo_sequence, fb.echo_sequence);
  EXPECT_EQ(got_fb.echo_stamp_ns, fb.echo_stamp_ns);
  EXPECT_EQ(got_fb.echo_held_ns, fb.echo_held_ns);
  EXPECT_EQ(got_fb.passivity_energy_J, fb.passivity_energy_J);
  EXPECT_TRUE(got_fb == fb);

  const auto st = make_state();
  const auto got_st = echo(*participant, st);
  EXPECT_EQ(got_st.p_WS, st.p_WS);
  EXPECT_EQ(got_st.q_WS, st.q_WS);
  EXPECT_EQ(got_st.v_W, st.v_W);
  EXPECT_EQ(got_st.w_S, st.w_S);
  EXPECT_EQ(got_st.wrench_ext_S, st.wrench_ext_S);
  EXPECT_EQ(got_st.mode, st.mode);
  EXPECT_EQ(got_st.anchor_id, st.anchor_id);
  EXPECT_EQ(got_st.references_valid, st.references_valid);
  EXPECT_EQ(got_st.references_rejected, st.references_rejected);
  EXPECT_EQ(got_st.reference_timeouts, st.reference_timeouts);
  EXPECT_EQ(got_st.deadline_missed, st.deadline_missed);
  EXPECT_TRUE(got_st == st);

  const auto ping = make_ping();
  EXPECT_TRUE(echo(*participant, ping) == ping);

  EXPECT_EQ(peer.stop(), 0) << peer.output();
}

INSTANTIATE_TEST_SUITE_P(
    VendorPairs, RoundTrip,
    ::testing::Values(Pair{Vendor::kFastDds, Vendor::kFastDds, 201},
                      Pair{Vendor::kCycloneDds, Vendor::kCycloneDds, 202},
                      Pair{Vendor::kFastDds, Vendor::kCycloneDds, 203},
                      Pair{Vendor::kCycloneDds, Vendor::kFastDds, 204}),
    name_of);

}  // namespace
}  // namespace teleop

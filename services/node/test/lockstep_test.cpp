// Acceptance tests of the teleoperation loop, run by the lockstep host (one process, virtual
// clock) on the deployed configs plus the overrides each test names: cross-axis coupling
// shows up in the reference only with a coupled operator, recentering idles a released
// handle, rate control makes the push equal the felt contact force, push-and-slide feedback
// signs match the paper, and a config gives a bit-identical trace.

#include "lockstep_host.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace teleop::service {
namespace {

using math::Vec3;
using math::Vec6;

// Self-contained scripts, written inline in the overlays (the deploy/ files may be retuned;
// these assertions need fixed phases). 10 s of rest after the rotation lets the lightly damped
// device settle, so its residual motion does not count as coupling. Axes [x y z roll pitch
// yaw] of M = S. Times are scenario times: the operator starts at the first arming.
const char* kOmni = R"(
haptic:
  simulated:
    scenario:
      name: omni_test
      duration_s: 44
      intents:
        - {start_s: 1, end_s: 5, kind: hold_displacement, axis: 5, value: 0.3, ramp_s: 0.5}
        - {start_s: 15, end_s: 19, kind: hold_displacement, axis: 1, value: 0.1, ramp_s: 0.5}
        - {start_s: 21, end_s: 23, kind: hold_displacement, axis: 0, value: 0.1, ramp_s: 0.5}
        - {start_s: 23, end_s: 44, kind: release}
)";

// Wall 0.1 m ahead of the tool tip: push along x_S (feed-forward 10 N), then push along
// x_S while pushing up, then down.
const char* kPushSlide = R"(
haptic:
  simulated:
    scenario:
      name: push_slide_test
      duration_s: 30
      intents:
        - {start_s: 1, end_s: 20, kind: push, axis: 0, value: 10, ramp_s: 0.5}
        - {start_s: 20, end_s: 25, kind: push, direction: [1, 0, 1, 0, 0, 0], value: 10, ramp_s: 0.3}
        - {start_s: 25, end_s: 30, kind: push, direction: [1, 0, -1, 0, 0, 0], value: 10, ramp_s: 0.3}
)";
const char* kPushSlideWorld = R"(
platform:
  simulated:
    world:
      name: push_slide_test
      wall: {normal_W: [-1, 0, 0], point_W: [0.7, 0, 0], stiffness_N_per_m: 2000,
             damping_Ns_per_m: 30, mu_coulomb: 0.4, viscous_Ns_per_m: 5}
      tool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]}
      start: {p_W: [0, 0, 1.5], q_WS: [1, 0, 0, 0]}
)";
const char* kFreeFlightWorld = R"(
platform:
  simulated:
    world: {name: free, tool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]}, start: {p_W: [0, 0, 1.5]}}
)";

// Named layers of the deployed configs.
using Layer = std::pair<std::string, std::string>;
Layer delays(double station_to_vehicle_s, double vehicle_to_station_s, const char* side) {
  char buf[400];
  if (std::string(side) == "station")
    std::snprintf(buf, sizeof buf, "link: {impair: {reference: {enabled: true, delay_s: %g, seed: 1519}}}\n",
                  station_to_vehicle_s);
  else
    std::snprintf(buf, sizeof buf,
                  "link: {impair: {feedback: {enabled: true, delay_s: %g, seed: 65261},"
                  " vehicle_state: {enabled: true, delay_s: %g, seed: 357998}}}\n",
                  vehicle_to_station_s, vehicle_to_station_s);
  return {"delays.yaml", buf};
}
Layer operator_model(const char* model, int seed = 1) {
  return {"operator.yaml", "haptic: {simulated: {operator: {model: " + std::string(model) +
                               ", seed: " + std::to_string(seed) + "}}}\n"};
}
const Layer kNoFtNoise{"ft.yaml", "platform: {simulated: {ft_sensor: {noise_force_N: 0, noise_torque_Nm: 0}}}\n"};
// Translation-only rate control, as an operator holding the vehicle's attitude would do: a
// passive wrist under rotational rate control lets the friction torque feedback rotate the
// reference, which is the operator's job to counter, not this test's subject.
const Layer kTranslationOnly{"rate.yaml", "rate_control: {w_max: 0}\n"};

LockstepOverrides overrides(std::vector<Layer> station, std::vector<Layer> vehicle) {
  station.insert(station.begin(), delays(0.005, 0.005, "station"));
  vehicle.insert(vehicle.begin(), delays(0.005, 0.005, "vehicle"));
  return {station, vehicle};
}

std::unique_ptr<LockstepHost> run(const LockstepOverrides& o) {
  auto host = std::make_unique<LockstepHost>(o);
  host->run(120.0);
  return host;
}

// Virtual time of the first arming (the scenario's t = 0).
double arm_time(const std::vector<LockstepSample>& trace) {
  for (const auto& r : trace)
    if (r.station_mode == msgs::Mode::kTrack) return r.t;
  return -1.0;
}

Vec6 xi_ref(const LockstepSample& r) {
  Vec6 xi;
  xi << r.v_ref_Sref[0], r.v_ref_Sref[1], r.v_ref_Sref[2], r.w_ref_Sref[0], r.w_ref_Sref[1], r.w_ref_Sref[2];
  return xi;
}

// Calls f(row) for every row in [t0, t1) of scenario time (from the first arming).
template <class F>
void for_window(const std::vector<LockstepSample>& trace, double t0, double t1, F f) {
  const double ta = arm_time(trace);
  for (const LockstepSample& r : trace)
    if (r.t >= t0 + ta && r.t < t1 + ta) f(r);
}

// sum |off-axis part of the reference twist| / sum |intended component| over the window.
double off_axis_ratio(const std::vector<LockstepSample>& trace, int axis, double t0, double t1) {
  double off = 0.0;
  double on = 0.0;
  for_window(trace, t0, t1, [&](const LockstepSample& r) {
    Vec6 xi = xi_ref(r);
    on += std::abs(xi[axis]);
    xi[axis] = 0.0;
    off += xi.norm();
  });
  return on > 0.0 ? off / on : -1.0;
}

template <class F>
double mean_over(const std::vector<LockstepSample>& trace, double t0, double t1, F f) {
  double sum = 0.0;
  int n = 0;
  for_window(trace, t0, t1, [&](const LockstepSample& r) {
    sum += f(r);
    ++n;
  });
  return n > 0 ? sum / n : std::nan("");
}

TEST(Lockstep, CoupledOperatorLeaksIntoOtherAxesPerfectOneDoesNot) {
  // Free flight: the F/T noise would otherwise be rendered on the handle and show up as a
  // small off-axis reference too; these tests isolate the operator's coupling.
  const auto coupled = run(overrides({{"omni.yaml", kOmni}, operator_model("paper_like")},
                                     {{"free.yaml", kFreeFlightWorld}, kNoFtNoise}));
  const auto perfect = run(overrides({{"omni.yaml", kOmni}, operator_model("perfect")},
                                     {{"free.yaml", kFreeFlightWorld}, kNoFtNoise}));
  const double coupled_y = off_axis_ratio(coupled->trace(), 1, 16.0, 19.0);
  const double coupled_yaw = off_axis_ratio(coupled->trace(), 5, 2.0, 5.0);
  const double perfect_y = off_axis_ratio(perfect->trace(), 1, 16.0, 19.0);
  const double perfect_yaw = off_axis_ratio(perfect->trace(), 5, 2.0, 5.0);
  std::cout << "off-axis ratio y: coupled " << coupled_y << " perfect " << perfect_y
            << "; yaw: coupled " << coupled_yaw << " perfect " << perfect_yaw << "\n";
  EXPECT_GT(coupled_y, 0.05);    // paper Fig. 4: y <-> z during translation
  EXPECT_GT(coupled_yaw, 0.01);  // x/y translation during rotation
  EXPECT_GE(perfect_y, 0.0);
  // Not exactly 0: the device still rings a little from the rotation phase, and a rotated
  // handle maps its translation into M off-axis.
  EXPECT_LT(perfect_y, 0.01);
  EXPECT_GE(perfect_yaw, 0.0);
  EXPECT_LT(perfect_yaw, 1e-3);  // from rest: a pure rotation never translates the handle
  // The intended axis really moved: ~0.085 m/s and ~0.3 rad/s * sin -> well above zero.
  const double v_y = mean_over(perfect->trace(), 17.0, 19.0, [](auto& r) { return r.v_ref_Sref[1]; });
  EXPECT_GT(v_y, 0.05);
  // The vehicle followed: it moved along y_W by roughly the integral of v_y.
  const double y_20 = mean_over(perfect->trace(), 20.0, 20.01, [](auto& r) { return r.p_WS[1]; });
  EXPECT_GT(y_20, 0.2);
}

TEST(Lockstep, RecenteringIdlesAReleasedHandleAndStopsTheVehicle) {
  const auto r = run(overrides({{"omni.yaml", kOmni}, operator_model("paper_like")}, {{"free.yaml", kFreeFlightWorld}}));
  const double pushed_x = mean_over(r->trace(), 22.5, 22.51, [](auto& s) { return s.p_MH[0]; });
  EXPECT_GT(pushed_x, 0.05);  // the hand held it out before releasing
  const LockstepSample& last = r->trace().back();
  const Vec3 p(last.p_MH[0], last.p_MH[1], last.p_MH[2]);
  EXPECT_LT(p.norm(), 2e-3) << p.transpose();
  EXPECT_LT(xi_ref(last).norm(), 2e-3);
  EXPECT_LT(Vec3(last.v_W[0], last.v_W[1], last.v_W[2]).norm(), 5e-3);
  EXPECT_EQ(last.vehicle_mode, msgs::Mode::kTrack);  // still armed: stopped by the spring only
}

TEST(Lockstep, PushAndSlide) {
  const auto r = run(overrides({{"push.yaml", kPushSlide}, operator_model("perfect"), kTranslationOnly},
                               {{"wall.yaml", kPushSlideWorld}}));
  const auto& tr = r->trace();
  // Steady contact at the end of the push phase (before its 0.5 s ramp-down): the handle is
  // back at idle and the human's push equals the contact force (rate control: only p_H = 0
  // stops the reference).
  const double f_c = mean_over(tr, 17.0, 19.5, [](auto& s) { return s.wrench_ext_S[0]; });
  const double f_h = mean_over(tr, 17.0, 19.5, [](auto& s) { return s.tau_H[0]; });
  const double p_x = mean_over(tr, 17.0, 19.5, [](auto& s) { return s.p_MH[0]; });
  const double contact_fraction = mean_over(tr, 17.0, 19.5, [](auto& s) { return s.in_contact ? 1.0 : 0.0; });
  std::cout << "steady contact: f_c " << f_c << " N, human push " << f_h << " N, p_H,x " << p_x << " m\n";
  EXPECT_EQ(contact_fraction, 1.0);
  EXPECT_LT(f_c, -5.0);  // the wall pushes the vehicle back along -x_S
  EXPECT_NEAR(-f_c, f_h, 0.1 * std::abs(f_c));
  EXPECT_LT(std::abs(p_x), 2e-3);
  // The operator feels a force spike along -x_S when contact starts.
  double min_fb_x = 0.0;
  for (const auto& s : tr)
    if (s.t < 20.0) min_fb_x = std::min(min_fb_x, s.tau_fb_ext_M[0]);
  EXPECT_LT(min_fb_x, -5.0);
  // Friction at the tip pitches the vehicle: feedback torque about y_S > 0 sliding up, < 0 down.
  const double tau_y_up = mean_over(tr, 21.0, 25.0, [](auto& s) { return s.tau_fb_ext_M[4]; });
  const double tau_y_down = mean_over(tr, 26.0, 30.0, [](auto& s) { return s.tau_fb_ext_M[4]; });
  const double vz_up = mean_over(tr, 21.0, 25.0, [](auto& s) { return s.v_W[2]; });
  const double vz_down = mean_over(tr, 26.0, 30.0, [](auto& s) { return s.v_W[2]; });
  std::cout << "slide up: v_z " << vz_up << " tau_y " << tau_y_up << "; down: v_z " << vz_down << " tau_y "
            << tau_y_down << "\n";
  EXPECT_GT(vz_up, 0.005);
  EXPECT_LT(vz_down, -0.005);
  EXPECT_GT(tau_y_up, 0.3);
  EXPECT_LT(tau_y_down, -0.3);
  EXPECT_EQ(mean_over(tr, 3.0, 30.0, [](auto& s) { return s.in_contact ? 1.0 : 0.0; }), 1.0);
  // Translation-only rate control: the reference keeps its attitude, so the pitch is the
  // vehicle's compliance alone: ~3 N m of friction torque (mu 0.4, 10 N, 0.6 m) over the
  // deployed K_rot 40 N m/rad is 4.3 deg; within a few degrees, as in the paper's Fig. 6.
  const VehicleSummary v = r->vehicle_summary();
  std::cout << "max pitch in contact: " << v.max_pitch_in_contact_deg << " deg, attitude error "
            << v.max_attitude_error_in_contact_deg << " deg\n";
  EXPECT_LT(v.max_pitch_in_contact_deg, 5.0);
  EXPECT_NEAR(v.max_pitch_in_contact_deg, v.max_attitude_error_in_contact_deg, 0.2);
}

// The deployed delay-scaled rate control (rate_control.delay_scaling) leaves a short link
// alone: at a 10 ms round trip (< reference_rtt_s) push-and-slide is the paper's, its contact
// force within the 0.5 % the large-delay issue allows (measured: equal to ~1e-6 relative,
// the only difference is the first cycles after arming, before a round trip is measured).
TEST(Lockstep, DelayScalingLeavesAShortLinkUnchanged) {
  const std::vector<Layer> scene{{"push.yaml", kPushSlide}, operator_model("paper_like")};
  std::vector<Layer> paper = scene;
  paper.push_back({"paper.yaml", "rate_control: {delay_scaling: {enabled: false}}\n"});
  const auto scaled = run(overrides(scene, {{"wall.yaml", kPushSlideWorld}}));
  const auto plain = run(overrides(paper, {{"wall.yaml", kPushSlideWorld}}));
  ASSERT_TRUE(scaled->station().last_output().delay.has_estimate);
  EXPECT_EQ(scaled->station().last_output().delay.scale, 1.0);
  for (const auto& [t0, t1] : {std::pair{17.0, 19.5}, std::pair{21.0, 25.0}, std::pair{26.0, 30.0}}) {
    const double f_scaled = mean_over(scaled->trace(), t0, t1, [](auto& s) { return s.wrench_ext_S[0]; });
    const double f_plain = mean_over(plain->trace(), t0, t1, [](auto& s) { return s.wrench_ext_S[0]; });
    std::cout << "contact force " << t0 << "-" << t1 << " s: scaled " << f_scaled << " N, paper " << f_plain << " N\n";
    EXPECT_LT(f_plain, -5.0);
    EXPECT_NEAR(f_scaled, f_plain, 0.005 * std::abs(f_plain));
  }
}

TEST(Lockstep, SameConfigGivesABitIdenticalTrace) {
  const Layer six_seconds{"run.yaml", "station: {duration_s: 6}\n"};
  auto csv = [&](int seed) {
    LockstepOverrides o{{delays(0.02, 0.03, "station"), {"push.yaml", kPushSlide}, operator_model("paper_like", seed), six_seconds},
                        {delays(0.02, 0.03, "vehicle"), {"wall.yaml", kPushSlideWorld}}};
    LockstepHost r(o);
    r.run();
    std::ostringstream out;
    r.write_csv(out);
    return out.str();
  };
  const std::string a = csv(7);
  const std::string b = csv(7);
  const std::string other = csv(8);
  EXPECT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == other);  // the seed does drive the operator's noise
  // 6 s at 1 kHz plus the header line.
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 6001);
}

TEST(Lockstep, ImpairmentLayerDropsJittersAndTheValidatorKeepsTheNewest) {
  const Layer three_seconds{"run.yaml", "station: {duration_s: 3}\n"};
  const Layer reference{"ref.yaml",
                        "link: {impair: {reference: {enabled: true, delay_s: 0.02, seed: 1519,"
                        " jitter: {kind: uniform, a: 0.005}, loss: {kind: bernoulli, p: 0.1}}}}\n"};
  const Layer feedback{"fb.yaml",
                       "link: {impair: {feedback: {enabled: true, delay_s: 0.03, seed: 65261,"
                       " loss: {kind: gilbert_elliott, p_good_to_bad: 0.02, p_bad_to_good: 0.2}},"
                       " vehicle_state: {enabled: true, delay_s: 0.03}}}\n"};
  LockstepHost r({{{"omni.yaml", kOmni}, reference, three_seconds}, {{"free.yaml", kFreeFlightWorld}, feedback}});
  r.run();
  const StationSummary s = r.station_summary();
  const VehicleSummary v = r.vehicle_summary();
  const link::ImpairmentCounters& ref = s.link_reference;
  EXPECT_EQ(ref.offered, 3000u);
  EXPECT_NEAR(static_cast<double>(ref.dropped_loss) / ref.offered, 0.1, 0.03);
  EXPECT_NEAR(ref.mean_delay_s(), 0.020, 0.001);
  EXPECT_GT(ref.out_of_order, 0u);
  // Every released reference went through the vehicle's validator: accepted, or rejected as
  // stale (reordered); nothing else happens to it, and reordering does produce stale ones.
  EXPECT_EQ(v.reference.accepted() + v.reference.rejected(safety::Verdict::kStaleSequence), ref.delivered);
  EXPECT_EQ(v.reference.rejected(), v.reference.rejected(safety::Verdict::kStaleSequence));
  EXPECT_GT(v.reference.rejected(safety::Verdict::kStaleSequence), 0u);
  EXPECT_EQ(v.reference.writer_sessions, 1u);
  const link::ImpairmentCounters& fb = v.link_feedback;
  EXPECT_NEAR(static_cast<double>(fb.dropped_loss) / fb.offered, 0.09, 0.05);
  EXPECT_EQ(s.feedback.rejected(), 0u);  // constant delay: never out of order
  EXPECT_EQ(v.state_sent, 150u);         // every 20th step
  EXPECT_TRUE(v.tracking);               // tracking survives the loss
}

TEST(Lockstep, BadImpairmentIsNamedWithTheOverlayAndKey) {
  const Layer bad{"bad.yaml", "link: {impair: {feedback: {enabled: true, loss: {kind: bernoulli, p: 1.5}}}}\n"};
  try {
    LockstepHost h({{{"omni.yaml", kOmni}}, {bad}});
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("link.impair.feedback.loss.p"), std::string::npos) << e.what();
  }
}

// A delay-scaling parameter that would make the scheme meaningless (or speed up a delayed
// loop) is refused at load, naming the key, the value and the rule.
TEST(Lockstep, BadDelayScalingIsRefusedWithTheKey) {
  const struct {
    const char* yaml;
    const char* message;
  } cases[] = {
      {"{min_scale: 0}", "'rate_control.delay_scaling.min_scale' = 0 must be > 0"},
      {"{min_scale: 1.5}", "'rate_control.delay_scaling.min_scale' = 1.5 must be <= 1"},
      {"{reference_rtt_s: -0.1}", "'rate_control.delay_scaling.reference_rtt_s' = -0.1 must be > 0"},
      {"{decay_s: 0}", "'rate_control.delay_scaling.decay_s' = 0 must be > 0"},
      {"{max_rtt_s: 0.2}", "'rate_control.delay_scaling.max_rtt_s' = 0.2 must be > rate_control.delay_scaling.reference_rtt_s"},
  };
  for (const auto& c : cases) {
    try {
      LockstepHost h({{{"bad.yaml", std::string("rate_control: {delay_scaling: ") + c.yaml + "}\n"}}, {{"free.yaml", kFreeFlightWorld}}});
      ADD_FAILURE() << c.yaml << " was accepted";
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
}

TEST(Lockstep, LinkDelayShowsInTheEchoedRoundTrip) {
  LockstepHost r({{delays(0.02, 0.03, "station"), {"omni.yaml", kOmni}, {"run.yaml", "station: {duration_s: 0.5}\n"}},
                  {delays(0.02, 0.03, "vehicle"), {"free.yaml", kFreeFlightWorld}}});
  r.run();
  // The vehicle tracks only after the state went round and the arm reference arrived.
  EXPECT_TRUE(r.vehicle_summary().tracking);
  EXPECT_EQ(r.trace()[19].vehicle_mode, msgs::Mode::kHold);
  // 20 + 30 ms on the virtual clock, within the summary histogram's resolution.
  EXPECT_NEAR(r.station_summary().rtt_us.p50, 50000.0, stats::LogHistogram::kRelativeError * 50000.0);
}

// The tool is the vehicle's: the station has no value of its own and takes the one the
// vehicle's world defines from VehicleState (a bent rod here, so no default could pass).
TEST(Lockstep, StationLearnsTheToolFromTheVehicle) {
  const Layer bent{"bent.yaml", R"(
platform:
  simulated:
    world: {name: bent, tool: {r_ST_S: [0.55, 0.02, -0.12], r_SF_S: [0.15, 0, 0]}, start: {p_W: [0, 0, 1.5]}}
)"};
  LockstepHost r({{delays(0.02, 0.03, "station"), {"omni.yaml", kOmni}, {"run.yaml", "station: {duration_s: 0.2}\n"}},
                  {delays(0.02, 0.03, "vehicle"), bent}});
  r.step();
  EXPECT_FALSE(r.station().tool_r_ST_S().has_value());  // no VehicleState yet (30 ms delay)
  EXPECT_FALSE(r.station_summary().tool_known);
  r.run();
  ASSERT_TRUE(r.station().tool_r_ST_S().has_value());
  EXPECT_EQ(*r.station().tool_r_ST_S(), Vec3(0.55, 0.02, -0.12));  // copied, not computed
  const StationSummary s = r.station_summary();
  EXPECT_TRUE(s.tool_known);
  EXPECT_EQ(s.tool_r_ST_S, (std::array<double, 3>{0.55, 0.02, -0.12}));
}

TEST(Lockstep, WritesCsvAndNamesAnUnwritablePath) {
  LockstepHost r({{{"omni.yaml", kOmni}, {"run.yaml", "station: {duration_s: 0.01}\n"}}, {{"free.yaml", kFreeFlightWorld}}});
  r.run();
  const char* dir = std::getenv("TELEOP_BINARY_DIR");
  const std::string path = std::string(dir ? dir : ".") + "/lockstep_test_trace.csv";
  r.write_csv(path);
  std::ifstream f(path);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header.rfind("t,p_MH_0,", 0), 0u);
  try {
    r.write_csv("/nonexistent/dir/trace.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/dir/trace.csv: cannot open for writing");
  }
}

}  // namespace
}  // namespace teleop::service

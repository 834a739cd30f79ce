// Stability points over real DDS: teleop-station and teleop-vehicle as two processes on the
// deployed configs with the suite's overrides for the point (the same layers the lockstep
// suite uses, passed as --config overlays), the delay and the 10 % loss made by the services'
// own impairment layer, judged by the suite's criteria (stability_suite.hpp) on what the two
// services recorded. The 25 kN/m wall at 0, 1 and 2 s round trip, with the deployed
// delay-scaled rate control.
//
// Differences from lockstep, by construction: the force judged is the vehicle's F/T reading
// (recorded), not the simulator's truth (not recorded); the energy out of the link at the
// vehicle is integrated from its recorded port power. Both loops run at 1 kHz in real time.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "harness.hpp"
#include "stability_suite.hpp"

namespace teleop::stability {
namespace {

using namespace std::chrono_literals;
using integration::Recording;
using integration::Service;
using integration::ServiceRun;
using integration::Stamped;

struct DdsCase {
  const char* name;
  double rtt_s;
  std::uint32_t domain;
  const char* station_vendor;
  const char* vehicle_vendor;
};

ServiceRun run_of(const char* vendor, std::uint32_t domain, const std::string& dir, const std::string& name,
                  const std::string& overlay_yaml) {
  ServiceRun run;
  run.vendor = vendor;
  run.domain = domain;
  run.log = dir + "/" + name + ".mcap";
  run.output = dir + "/" + name + ".out";
  run.summary = dir + "/" + name + "_summary.yaml";
  const std::string overlay = dir + "/" + name + "_point.yaml";
  integration::write_text(overlay, overlay_yaml);
  run.overlays = {overlay};
  return run;
}

// The value of `series` at time t: the last sample recorded at or before t (index kept by the caller).
template <class T>
const T* at_or_before(const std::vector<Stamped<T>>& series, std::size_t& i, std::int64_t t) {
  while (i + 1 < series.size() && series[i + 1].log_ns <= t) ++i;
  return !series.empty() && series[i].log_ns <= t ? &series[i].value : nullptr;
}

// The suite's trace from the two recordings, in scenario time (0 = the station's first arming).
Trace trace_of(const std::string& station_log, const std::string& vehicle_log, double duration_s) {
  Recording st(station_log), ve(vehicle_log);
  const auto& mode = st.channel<log::signals::ModeSignal>("station/mode");
  const auto& rendered = st.channel<log::signals::Wrench>("station/feedback_interaction_M");
  const auto& st_pass = st.channel<log::signals::StationPassivity>("station/passivity");
  const auto& contact = ve.channel<log::signals::Wrench>("vehicle/contact_wrench_S");
  const auto& sent = ve.channel<msgs::Feedback>("teleop/v1/feedback/sent");
  const auto& ve_pass = ve.channel<log::signals::VehiclePassivity>("vehicle/passivity");
  st.read();
  ve.read();
  const std::int64_t t_arm = integration::first_track_ns(mode);
  Trace tr;
  if (t_arm < 0) return tr;
  std::size_t ir = 0, is = 0, iv = 0, ic = 0;
  double vehicle_out_J = 0.0;
  std::int64_t last_power_ns = -1;
  for (const auto& c : contact) {
    const double t = 1e-9 * static_cast<double>(c.log_ns - t_arm);
    if (t < 0.0) continue;
    if (t >= duration_s) break;
    const auto* r = at_or_before(rendered, ir, c.log_ns);
    const auto* sp = at_or_before(st_pass, is, c.log_ns);
    const auto* vp = at_or_before(ve_pass, iv, c.log_ns);
    const auto* fb = at_or_before(sent, ic, c.log_ns);
    if (vp != nullptr) {
      if (last_power_ns >= 0 && vp->port.power_W < 0.0)
        vehicle_out_J -= vp->port.power_W * 1e-9 * static_cast<double>(c.log_ns - last_power_ns);
      last_power_ns = c.log_ns;
    }
    const double energy = (sp ? sp->port.energy_in_J + sp->energy_out_J : 0.0) +
                          (vp ? vp->port.energy_in_J : 0.0) + vehicle_out_J;
    tr.add(t, -c.value.wrench[0], r ? -r->wrench[0] : 0.0, fb != nullptr && fb->in_contact, energy);
    tr.observed_min_J = std::min({tr.observed_min_J, sp ? sp->port.observed_J : 0.0, vp ? vp->port.observed_J : 0.0});
  }
  return tr;
}

class OverDds : public ::testing::TestWithParam<DdsCase> {};

TEST_P(OverDds, TwentyFiveKilonewtonWallWithLossIsStable) {
  const DdsCase& c = GetParam();
  const Point p{c.rtt_s, lossy(), method("scaled"), 25000.0};
  const service::LockstepOverrides layers = point_overrides(p);
  const integration::TestDir dir(std::string("stability-dds-") + c.name);
  const ServiceRun vehicle_run = run_of(c.vehicle_vendor, c.domain, dir, "vehicle", layers.vehicle[0].second);
  const ServiceRun station_run = run_of(c.station_vendor, c.domain, dir, "station", layers.station[0].second);

  const sim::Scenario scenario = sim::load_scenario(scenario_path());
  const double duration_s = sim::total_duration_s(scenario);
  auto vehicle = integration::start(Service::kVehicle, vehicle_run);
  auto station = integration::start(Service::kStation, station_run);
  // The station arms one one-way delay after discovery and ends with its scenario.
  const auto budget = std::chrono::milliseconds(static_cast<int>((duration_s + c.rtt_s + 30.0) * 1000));
  ASSERT_EQ(station->wait(budget), 0) << station->output();
  ASSERT_EQ(vehicle->stop(), 0) << vehicle->output();

  const Trace tr = trace_of(station_run.log, vehicle_run.log, duration_s);
  ASSERT_GT(tr.t.size(), 0u) << "the station never armed:\n" << station->output();
  // The recording covers the scenario at 1 kHz; a loop stall skips cycles, so not exactly.
  EXPECT_GT(tr.t.back(), duration_s - 0.5);
  const PointResult r = evaluate(p, tr);
  const PointResult lockstep = run_point(scenario, p);
  std::printf("[figures] over DDS %s (%s station, %s vehicle): %s overshoot %.3f settle %.2f s crossings %d/%d "
              "late energy %.3f J f_late %.2f N rendered %.2f N | lockstep: %s overshoot %.3f settle %.2f s "
              "f_late %.2f N\n",
              c.name, c.station_vendor, c.vehicle_vendor, r.stable ? "stable" : r.why.c_str(), r.overshoot,
              r.settling_time_s, r.crossings_push, r.crossings_slide, r.late_energy_J, r.f_late_mean_N,
              r.f_rendered_late_mean_N, lockstep.stable ? "stable" : lockstep.why.c_str(), lockstep.overshoot,
              lockstep.settling_time_s, lockstep.f_late_mean_N);
  EXPECT_TRUE(r.stable) << r.why;
  EXPECT_LT(r.overshoot, 0.5);
  // Settled at the push (the suite's 10 % band) and the operator feels it (transparency).
  EXPECT_NEAR(r.f_late_mean_N, 10.0, 1.0);
  EXPECT_LT(r.transparency_error, 0.10);
}

INSTANTIATE_TEST_SUITE_P(Points, OverDds,
                         ::testing::Values(DdsCase{"rtt0", 0.0, 200, "fastdds", "fastdds"},
                                           DdsCase{"rtt1000", 1.0, 201, "cyclonedds", "cyclonedds"},
                                           DdsCase{"rtt2000", 2.0, 202, "cyclonedds", "fastdds"}),
                         [](const ::testing::TestParamInfo<DdsCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace teleop::stability

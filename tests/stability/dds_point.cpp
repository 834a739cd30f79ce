#include "dds_point.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "harness.hpp"

namespace teleop::stability {
namespace {

using integration::Recording;
using integration::Service;
using integration::ServiceRun;
using integration::Stamped;

// One service's run in `dir`: its layers written as --config overlays (name_<layer name>).
ServiceRun run_of(const char* vendor, std::uint32_t domain, const std::string& dir, const std::string& name,
                  const std::vector<std::pair<std::string, std::string>>& layers) {
  ServiceRun run;
  run.vendor = vendor;
  run.domain = domain;
  run.log = dir + "/" + name + ".mcap";
  run.output = dir + "/" + name + ".out";
  run.summary = dir + "/" + name + "_summary.yaml";
  for (const auto& [file, yaml] : layers) {
    run.overlays.push_back(dir + "/" + name + "_" + file);
    integration::write_text(run.overlays.back(), yaml);
  }
  return run;
}

// The value of `series` at time t: the last sample recorded at or before t (index kept by the caller).
template <class T>
const T* at_or_before(const std::vector<Stamped<T>>& series, std::size_t& i, std::int64_t t) {
  while (i + 1 < series.size() && series[i + 1].log_ns <= t) ++i;
  return !series.empty() && series[i].log_ns <= t ? &series[i].value : nullptr;
}

}  // namespace

Trace trace_of(const std::string& station_log, const std::string& vehicle_log, double duration_s) {
  Recording st(station_log), ve(vehicle_log);
  const auto& mode = st.channel<log::signals::ModeSignal>("station/mode");
  const auto& rendered = st.channel<log::signals::Wrench>("station/feedback_interaction_M");
  const auto& st_pass = st.channel<log::signals::StationPassivity>("station/passivity");
  const auto& contact = ve.channel<log::signals::Wrench>("vehicle/wrench_ext_S");
  const auto& sent = ve.channel<msgs::Feedback>("teleop/v1/feedback/sent");
  const auto& ve_pass = ve.channel<log::signals::VehiclePassivity>("vehicle/passivity");
  st.read();
  ve.read();
  const std::int64_t t_arm = integration::first_track_ns(mode);
  Trace tr;
  if (t_arm < 0) return tr;
  std::size_t ir = 0, is = 0, iv = 0, ic = 0;
  for (const auto& c : contact) {
    const double t = 1e-9 * static_cast<double>(c.log_ns - t_arm);
    if (t < 0.0) continue;
    if (t >= duration_s) break;
    const auto* r = at_or_before(rendered, ir, c.log_ns);
    const auto* sp = at_or_before(st_pass, is, c.log_ns);
    const auto* vp = at_or_before(ve_pass, iv, c.log_ns);
    const auto* fb = at_or_before(sent, ic, c.log_ns);
    const double energy = (sp ? sp->port.energy_in_J + sp->port.energy_out_J : 0.0) +
                          (vp ? vp->port.energy_in_J + vp->port.energy_out_J : 0.0);
    tr.add(t, -c.value.wrench[0], r ? -r->wrench[0] : 0.0, fb != nullptr && fb->in_contact, energy);
    tr.observed_min_J = std::min({tr.observed_min_J, sp ? sp->port.observed_J : 0.0, vp ? vp->port.observed_J : 0.0});
  }
  return tr;
}

namespace {

DdsPointRun run_once(const Point& p, const DdsPair& pair, const std::string& dir) {
  const service::LockstepOverrides layers = point_overrides(p);
  const ServiceRun vehicle_run = run_of(pair.vehicle_vendor.c_str(), pair.domain, dir, "vehicle", layers.vehicle);
  const ServiceRun station_run = run_of(pair.station_vendor.c_str(), pair.domain, dir, "station", layers.station);
  const double duration_s = sim::total_duration_s(sim::load_scenario(scenario_path()));
  auto vehicle = integration::start(Service::kVehicle, vehicle_run);
  auto station = integration::start(Service::kStation, station_run);
  // The station arms one one-way delay after discovery and ends with its scenario.
  DdsPointRun run;
  run.station_rc = station->wait(std::chrono::milliseconds(static_cast<int>((duration_s + p.rtt_s + 30.0) * 1000)));
  run.vehicle_rc = vehicle->stop();
  run.station_output = station->output();
  run.vehicle_output = vehicle->output();
  if (run.station_rc == 0) {
    run.arms = service::read_station_summary(station_run.summary).arms;
    run.trace = trace_of(station_run.log, vehicle_run.log, duration_s);
  }
  run.result = evaluate(p, run.trace);
  return run;
}

}  // namespace

DdsPointRun run_point_over_dds(const Point& p, const DdsPair& pair, const std::string& dir) {
  DdsPointRun run = run_once(p, pair, dir);
  if (!run.disturbed()) return run;
  std::printf("[figures] %.0f N/m %.0f ms: disturbed (the station armed %llu times): running once more\n",
              p.wall_N_per_m, p.rtt_s * 1e3, static_cast<unsigned long long>(run.arms));
  const std::string again = dir + "/again";
  std::filesystem::create_directories(again);
  return run_once(p, pair, again);
}

}  // namespace teleop::stability

#include "lockstep_host.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "log/csv.hpp"

namespace teleop::service {
namespace {

constexpr std::uint64_t kStationWriter = 1;  // writer ids on the virtual link
constexpr std::uint64_t kVehicleWriter = 2;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError(path + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <std::size_t N, class V>
void copy_to(const V& v, std::array<double, N>& out) {
  for (std::size_t i = 0; i < N; ++i) out[i] = v[static_cast<Eigen::Index>(i)];
}

}  // namespace

namespace {
std::string source_dir() {
  const char* src = std::getenv("TELEOP_SOURCE_DIR");
  return src ? src : TELEOP_NODE_SOURCE_DIR;
}
}  // namespace

std::string deployed_config_path(const std::string& side) { return source_dir() + "/deploy/config/" + side + ".yaml"; }

std::pair<std::string, std::string> deployed_layer(const std::string& file) {
  std::string text = read_file(source_dir() + "/deploy/config/" + file);
  const std::string relative = ": deploy/", absolute = ": " + source_dir() + "/deploy/";
  for (auto at = text.find(relative); at != std::string::npos; at = text.find(relative, at + absolute.size()))
    text.replace(at, relative.size(), absolute);
  return {file, text};
}

config::Map deployed_config(const std::string& side, const std::vector<std::pair<std::string, std::string>>& layers) {
  std::vector<std::pair<std::string, std::string>> all = {{side + ".yaml", read_file(deployed_config_path(side))}};
  all.insert(all.end(), layers.begin(), layers.end());
  return config::Map::from_layers(all);
}

std::vector<std::string> overridden_keys(const std::string& side,
                                         const std::vector<std::pair<std::string, std::string>>& layers) {
  std::map<std::string, std::string> deployed;
  for (const auto& [k, v] : deployed_config(side, {}).flatten()) deployed[k] = v;
  std::vector<std::string> out;
  for (const auto& [k, v] : deployed_config(side, layers).flatten()) {
    const auto it = deployed.find(k);
    if (it == deployed.end() || it->second != v) out.push_back(k + "=" + v);
  }
  return out;
}

void print_overrides(std::FILE* out, const LockstepOverrides& o) {
  for (const auto& [side, layers] : {std::pair{"station", o.station}, std::pair{"vehicle", o.vehicle}}) {
    std::fprintf(out, "deployed %s.yaml, overridden:", side);
    for (const auto& kv : overridden_keys(side, layers)) std::fprintf(out, " %s", kv.c_str());
    std::fprintf(out, "\n");
  }
}

LockstepHost::LockstepHost(const LockstepOverrides& o, bool keep_trace)
    : LockstepHost(load_station(deployed_config("station", o.station), {}), load_vehicle(deployed_config("vehicle", o.vehicle), {}),
                   keep_trace) {}

LockstepHost::LockstepHost(StationSetup station, VehicleSetup vehicle, bool keep_trace) : keep_trace_(keep_trace) {
  const StationConfig& sc = station.config;
  const VehicleConfig& vc = vehicle.config;
  dt_ = 1.0 / sc.common.realtime.rate_hz;
  dt_ns_ = std::llround(dt_ * 1e9);
  reference_link_ = std::make_unique<LockstepLink<msgs::Reference>>(sc.link.for_stream<msgs::Reference>(), now_ns_);
  feedback_link_ = std::make_unique<LockstepLink<msgs::Feedback>>(vc.link.for_stream<msgs::Feedback>(), now_ns_);
  state_link_ = std::make_unique<LockstepLink<msgs::VehicleState>>(vc.link.for_stream<msgs::VehicleState>(), now_ns_);
  reference_in_ = std::make_unique<runtime::ReceivePath<msgs::Reference, safety::ReferenceLimits>>(
      vc.common.run.vehicle_id, vc.reference_limits, vc.receive_timing);
  feedback_in_ = std::make_unique<runtime::ReceivePath<msgs::Feedback, safety::FeedbackLimits>>(
      sc.common.run.vehicle_id, sc.feedback_limits, sc.receive_timing);
  state_in_ = std::make_unique<runtime::ReceivePath<msgs::VehicleState, safety::StateLimits>>(
      sc.common.run.vehicle_id, sc.state_limits, sc.receive_timing);
  station_ = std::make_unique<StationNode>(sc, std::move(station.device),
                                           StationPorts{feedback_in_.get(), state_in_.get(), reference_link_.get()});
  vehicle_ = std::make_unique<VehicleNode>(vc, std::move(vehicle.platform),
                                           VehiclePorts{reference_in_.get(), feedback_link_.get(), state_link_.get()});
}

void LockstepHost::step() {
  now_ns_ = k_ * dt_ns_;
  reference_link_->deliver(*reference_in_, kStationWriter);
  feedback_link_->deliver(*feedback_in_, kVehicleWriter);
  state_link_->deliver(*state_in_, kVehicleWriter);
  station_->cycle(now_ns_);
  vehicle_->cycle(now_ns_);
  last_ = sample();
  if (keep_trace_) trace_.push_back(last_);
  ++k_;
}

void LockstepHost::run(double max_s) {
  const auto max_steps = static_cast<std::int64_t>(std::llround(max_s / dt_));
  while (k_ < max_steps && !station_->finished(k_ * dt_ns_)) step();
}

LockstepSample LockstepHost::sample() const {
  LockstepSample r;
  r.t = now_ns_ * 1e-9;
  const devices::HandleReading& h = station_->last_handle();
  copy_to(h.X_MH.p, r.p_MH);
  math::quat_to_wxyz(math::Quat(h.X_MH.R).normalized(), r.q_MH);
  copy_to(h.V_H, r.V_H);
  copy_to(h.tau_H, r.tau_H);
  const station::StationOutput& so = station_->last_output();
  copy_to(so.reference.v_ref_Sref, r.v_ref_Sref);
  copy_to(so.reference.w_ref_Sref, r.w_ref_Sref);
  copy_to(so.tau_fb_M, r.tau_fb_M);
  copy_to(so.fb.interaction_M, r.tau_fb_ext_M);
  const devices::PlatformReading& m = vehicle_->last_reading();
  copy_to(m.X_WS.p, r.p_WS);
  math::quat_to_wxyz(math::Quat(m.X_WS.R).normalized(), r.q_WS);
  copy_to(m.v_W, r.v_W);
  copy_to(m.w_S, r.w_S);
  const auto truth = vehicle_->platform().truth();
  copy_to(truth ? truth->wrench_ext_S : m.wrench_ext_S, r.wrench_ext_S);
  r.in_contact = truth ? truth->in_contact : m.in_contact;
  const vehicle::VehicleOutput& vo = vehicle_->last_output();
  copy_to(vo.u_S, r.u_S);
  r.station_mode = so.mode;
  r.vehicle_mode = vo.mode;
  r.station_status = static_cast<std::uint8_t>(so.status);
  r.vehicle_status = static_cast<std::uint8_t>(vo.status);
  r.pass_station_in_J = so.passivity_port.energy_in_J;
  r.pass_station_out_J = so.passivity_port.energy_out_J;
  r.pass_station_observed_J = so.passivity.observed_J;
  r.pass_station_damping = so.passivity.damping;
  r.pass_station_dissipated_J = so.passivity_port.dissipated_J;
  r.pass_vehicle_in_J = vo.passivity_port.energy_in_J;
  r.pass_vehicle_out_J = vo.passivity_port.energy_out_J;
  r.pass_vehicle_observed_J = vo.passivity.observed_J;
  r.pass_vehicle_damping = vo.passivity.damping;
  r.pass_vehicle_dissipated_J = vo.passivity_port.dissipated_J;
  r.pass_drift_m = vo.passivity_drift.drift_S.head<3>().norm();
  return r;
}

StationSummary LockstepHost::station_summary() const {
  LoopSummary loop;
  loop.cycles = static_cast<std::uint64_t>(k_);
  return station_->summary(loop, time());
}

VehicleSummary LockstepHost::vehicle_summary() const {
  LoopSummary loop;
  loop.cycles = static_cast<std::uint64_t>(k_);
  return vehicle_->summary(loop, time());
}

void LockstepHost::write_csv(std::ostream& o) const {
  o << log::csv_columns<LockstepSample>(log::ArrayColumns::kUnderscore) << '\n';
  for (const LockstepSample& r : trace_) o << log::csv_values(r) << '\n';
}

void LockstepHost::write_csv(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  write_csv(f);
  f.flush();
  if (!f) throw std::runtime_error(path + ": write failed");
}

}  // namespace teleop::service

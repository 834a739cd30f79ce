#pragma once
// The lockstep host: the station node and the vehicle node in ONE process on a virtual
// clock, no threads. The same nodes the services run (services/node/*_node.hpp), built from
// the same configuration files (the deployed ones plus named overlays), with the same
// receive path (runtime::ReceivePath: validator + writer session); between them each stream
// goes through the impairment layer's pure model (link::ImpairmentModel) configured by the
// sending side's own `link.impair.<stream>` section. Deterministic for a config and much
// faster than real time, so stability sweeps and acceptance tests run in seconds.
//
// Order inside one step k (t = k dt, dt = 1 / realtime.rate_hz of the station):
//   1. deliver the link samples due by t into the receivers' paths
//   2. station cycle (drain, read device, step, write device, offer Reference)
//   3. vehicle cycle (drain, read platform, step, write platform, offer Feedback/State)
//   4. one LockstepSample appended to the trace (if kept)
// A sample offered in step k is delivered in step k + 1 at the earliest.

#include <array>
#include <cstdint>
#include <cstdio>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "link/impairment_model.hpp"
#include "station_node.hpp"
#include "vehicle_node.hpp"

namespace teleop::service {

// Named overrides of the deployed configs: (name, YAML text) layers on top of
// deploy/config/station.yaml and deploy/config/vehicle.yaml, in order.
struct LockstepOverrides {
  std::vector<std::pair<std::string, std::string>> station;
  std::vector<std::pair<std::string, std::string>> vehicle;
};

// The deployed config file of a side ("station" | "vehicle"), from TELEOP_SOURCE_DIR or the
// source tree this was built from.
std::string deployed_config_path(const std::string& side);
// A deployed overlay, deploy/config/<file> (e.g. "vehicle_mujoco.yaml"), as a layer whose
// `deploy/...` values are absolute paths into the same source tree, so it loads from any
// working directory.
std::pair<std::string, std::string> deployed_layer(const std::string& file);
// The deployed config of a side with `layers` on top.
config::Map deployed_config(const std::string& side, const std::vector<std::pair<std::string, std::string>>& layers);
// Every key whose value differs from the deployed file (or that it does not have), as
// "key=value", for the suites to print what they override.
std::vector<std::string> overridden_keys(const std::string& side,
                                         const std::vector<std::pair<std::string, std::string>>& layers);

// Prints what `o` changes of the deployed configs, one line per side ("deployed station.yaml,
// overridden: key=value ...").
void print_overrides(std::FILE* out, const LockstepOverrides& o);

// One row of the trace, listed once (msgs/field_list.hpp): the struct, write_csv()'s header
// and rows come from this list; sample() fills it. Plain arrays, so a recorder can log it
// field by field. Passivity telemetry is zero with the mode off: station = feedback port,
// vehicle = reference port; in/out cumulative [J], observed = remote in - local out [J],
// damping: station alpha [N s/m], vehicle beta [m/(N s)], drift: |linear| reference drift [m].
#define TELEOP_LOCKSTEP_SAMPLE_FIELDS(X)                                                     \
  X(double, t, 0.0)                        /* virtual time [s] */                            \
  X(msgs::Double3, p_MH, {})               /* handle position in M [m] */                    \
  X(msgs::Double4, q_MH, {})               /* handle attitude H -> M [w,x,y,z] */            \
  X(msgs::Double6, V_H, {})                /* handle twist in H [m/s; rad/s] */              \
  X(msgs::Double6, tau_H, {})              /* human wrench on the handle, in H [N; N m] */   \
  X(msgs::Double3, v_ref_Sref, {})         /* reference linear velocity sent, in Sref [m/s] */ \
  X(msgs::Double3, w_ref_Sref, {})         /* reference angular rate sent, in Sref [rad/s] */ \
  X(msgs::Double6, tau_fb_M, {})           /* feedback wrench rendered, in M [N; N m] */     \
  X(msgs::Double6, tau_fb_ext_M, {})       /* its interaction part, in M [N; N m] */         \
  X(msgs::Double3, p_WS, {})               /* vehicle CoM position in W [m] */               \
  X(msgs::Double4, q_WS, {})               /* vehicle attitude S -> W [w,x,y,z] */           \
  X(msgs::Double3, v_W, {})                /* vehicle CoM velocity in W [m/s] */             \
  X(msgs::Double3, w_S, {})                /* vehicle angular rate in S [rad/s] */           \
  X(msgs::Double6, wrench_ext_S, {})       /* true contact wrench at the CoM, in S [N; N m] */ \
  X(msgs::Double6, u_S, {})                /* control wrench, in S [N; N m] */               \
  X(bool, in_contact, false)               /* true contact (the simulator's) */              \
  X(msgs::Mode, station_mode, msgs::Mode::kHold) /* mode of the Reference sent */            \
  X(msgs::Mode, vehicle_mode, msgs::Mode::kHold)                                             \
  X(std::uint8_t, station_status, 0)       /* station::StationStatus */                      \
  X(std::uint8_t, vehicle_status, 0)       /* vehicle::VehicleStatus */                      \
  X(double, pass_station_in_J, 0.0)                                                          \
  X(double, pass_station_out_J, 0.0)                                                         \
  X(double, pass_station_observed_J, 0.0)                                                    \
  X(double, pass_station_damping, 0.0)                                                       \
  X(double, pass_station_dissipated_J, 0.0)                                                  \
  X(double, pass_vehicle_in_J, 0.0)                                                          \
  X(double, pass_vehicle_out_J, 0.0)                                                         \
  X(double, pass_vehicle_observed_J, 0.0)                                                    \
  X(double, pass_vehicle_damping, 0.0)                                                       \
  X(double, pass_vehicle_dissipated_J, 0.0)                                                  \
  X(double, pass_drift_m, 0.0)
TELEOP_FIELD_STRUCT(LockstepSample, TELEOP_LOCKSTEP_SAMPLE_FIELDS);

// An OutPort into an impairment model on the host's virtual clock.
template <class T>
class LockstepLink final : public runtime::OutPort<T> {
 public:
  LockstepLink(const link::ImpairmentConfig& c, const std::int64_t& now_ns) : model_(c, 0), now_ns_(now_ns) {}
  void offer(const T& sample) override {
    model_.offer(sample, now_ns_);
    ++offered_;
  }
  std::uint64_t published() const override { return offered_; }
  link::ImpairmentCounters link_counters() const override { return model_.counters(); }
  // Hands every sample due by now to `to` as writer `writer_id`.
  template <class Limits>
  void deliver(runtime::ReceivePath<T, Limits>& to, std::uint64_t writer_id) {
    while (model_.pop_due(now_ns_, scratch_)) to.receive(scratch_, writer_id, now_ns_);
  }

 private:
  link::ImpairmentModel<T> model_;
  const std::int64_t& now_ns_;
  std::uint64_t offered_ = 0;
  T scratch_;
};

class LockstepHost {
 public:
  // The deployed configs with `o` layered on top (printed by the suites, see overridden_keys).
  explicit LockstepHost(const LockstepOverrides& o, bool keep_trace = true);
  LockstepHost(StationSetup station, VehicleSetup vehicle, bool keep_trace = true);

  void step();
  // Steps until the station is finished (its device or its duration) or `max_s` have passed.
  void run(double max_s = 3600.0);

  double time() const { return static_cast<double>(k_) * dt_; }
  double dt() const { return dt_; }
  StationNode& station() { return *station_; }
  VehicleNode& vehicle() { return *vehicle_; }
  const StationNode& station() const { return *station_; }
  const VehicleNode& vehicle() const { return *vehicle_; }
  const std::vector<LockstepSample>& trace() const { return trace_; }
  const LockstepSample& last_sample() const { return last_; }

  StationSummary station_summary() const;
  VehicleSummary vehicle_summary() const;

  // CSV with one header line; doubles printed with 17 significant digits (round-trip exact).
  void write_csv(std::ostream& out) const;
  // Throws std::runtime_error "<path>: cannot open for writing" on failure.
  void write_csv(const std::string& path) const;

 private:
  LockstepSample sample() const;

  std::int64_t now_ns_ = 0;
  std::int64_t dt_ns_ = 1'000'000;
  double dt_ = 0.001;
  std::int64_t k_ = 0;
  // Links (sender side) and receive paths (receiver side).
  std::unique_ptr<LockstepLink<msgs::Reference>> reference_link_;
  std::unique_ptr<LockstepLink<msgs::Feedback>> feedback_link_;
  std::unique_ptr<LockstepLink<msgs::VehicleState>> state_link_;
  std::unique_ptr<runtime::ReceivePath<msgs::Reference, safety::ReferenceLimits>> reference_in_;
  std::unique_ptr<runtime::ReceivePath<msgs::Feedback, safety::FeedbackLimits>> feedback_in_;
  std::unique_ptr<runtime::ReceivePath<msgs::VehicleState, safety::StateLimits>> state_in_;
  std::unique_ptr<StationNode> station_;
  std::unique_ptr<VehicleNode> vehicle_;
  bool keep_trace_ = true;
  std::vector<LockstepSample> trace_;
  LockstepSample last_;
};

}  // namespace teleop::service

#pragma once
// The vehicle side as one node: the VehicleCore, the platform, its ports and its telemetry.
// A host calls cycle() at the loop rate:
//
//   drain References -> read platform -> core step -> write platform -> offer Feedback (and
//   VehicleState at state_rate_hz) -> record

#include <cstdint>
#include <memory>

#include "device_health.hpp"
#include "runtime/ports.hpp"
#include "session_log.hpp"
#include "summary.hpp"
#include "vehicle/vehicle_core.hpp"
#include "vehicle_config.hpp"

namespace teleop::service {

struct VehiclePorts {
  runtime::InPort<msgs::Reference>* reference = nullptr;
  runtime::OutPort<msgs::Feedback>* feedback = nullptr;
  runtime::OutPort<msgs::VehicleState>* state = nullptr;
};

class VehicleNode {
 public:
  VehicleNode(const VehicleConfig& config, std::unique_ptr<devices::VehiclePlatform> platform, VehiclePorts ports);
  ~VehicleNode();
  VehicleNode(const VehicleNode&) = delete;
  VehicleNode& operator=(const VehicleNode&) = delete;

  // One cycle at `now_ns` (the host's steady clock). Real-time safe: no allocation, no I/O.
  void cycle(std::int64_t now_ns);
  // The configured duration has passed (a vehicle with duration 0 runs until stopped).
  bool finished(std::int64_t now_ns) const;
  void stop(std::int64_t now_ns);
  std::string take_notice();
  std::string recording_status() const { return recording_.empty() ? log_.status() : recording_; }
  VehicleSummary summary(const LoopSummary& loop, double wall_s) const;

  const VehicleConfig& config() const { return config_; }
  const vehicle::VehicleCore& core() const { return core_; }
  const devices::VehiclePlatform& platform() const { return *platform_; }
  const devices::PlatformReading& last_reading() const { return reading_; }
  const vehicle::VehicleOutput& last_output() const { return *out_; }

 private:
  void drain();
  vehicle::VehicleInput input(double t) const;
  void record(std::int64_t now_ns, const vehicle::VehicleOutput& out, bool sent_state);
  void record_scene(std::int64_t now_ns, const vehicle::VehicleOutput& out);
  void track_extremes(const vehicle::VehicleOutput& out);

  VehicleConfig config_;
  std::unique_ptr<devices::VehiclePlatform> platform_;
  VehiclePorts ports_;
  vehicle::VehicleCore core_;
  SessionLog log_;
  std::string recording_;
  struct Channels;
  std::unique_ptr<Channels> ch_;
  std::optional<devices::PlatformScene> scene_;  // what the 3D view draws
  bool structure_changed_ = true;  // scene_'s structure is not recorded yet (it is latched)

  msgs::Reference latest_ref_;
  bool have_ref_ = false;
  double ref_received_t_ = 0.0;
  std::uint64_t counted_rejects_ = 0, counted_deadlines_ = 0;
  devices::PlatformReading reading_;
  const vehicle::VehicleOutput* out_ = nullptr;
  std::int64_t start_ns_ = -1;
  std::uint64_t cycles_ = 0, state_every_ = 20, holds_ = 0;
  msgs::Mode last_mode_ = msgs::Mode::kHold;
  double max_contact_force_ = 0.0, max_pitch_rad_ = 0.0, max_attitude_error_rad_ = 0.0;
  passivity::PortState passivity_port_;
  passivity::DriftState passivity_drift_;
  DeviceHealth health_;
};

}  // namespace teleop::service

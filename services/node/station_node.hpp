#pragma once
// The station side as one node: the StationCore, the haptic device, its ports and its
// telemetry. A host calls cycle() at the loop rate:
//
//   drain Feedback/VehicleState -> read device -> core step -> write device -> offer the
//   Reference -> record
//
// The real-time host (services/node/realtime_host.hpp) and the lockstep host
// (lockstep_host.hpp) drive the same node; only the ports behind it differ.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>

#include "device_health.hpp"
#include "runtime/ports.hpp"
#include "runtime/realtime_loop.hpp"
#include "session_log.hpp"
#include "station/station_core.hpp"
#include "station_config.hpp"
#include "summary.hpp"

namespace teleop::service {

struct StationPorts {
  runtime::InPort<msgs::Feedback>* feedback = nullptr;
  runtime::InPort<msgs::VehicleState>* state = nullptr;
  runtime::OutPort<msgs::Reference>* reference = nullptr;
};

class StationNode {
 public:
  StationNode(const StationConfig& config, std::unique_ptr<devices::HapticDevice> device, StationPorts ports);
  ~StationNode();
  StationNode(const StationNode&) = delete;
  StationNode& operator=(const StationNode&) = delete;

  // One cycle at `now_ns` (the host's steady clock). Real-time safe: no allocation, no I/O.
  void cycle(std::int64_t now_ns);
  // The run is over: the configured duration has passed, or the device is finished.
  bool finished(std::int64_t now_ns) const;
  // After the last cycle (the host's loop has stopped): one last hold reference.
  void stop(std::int64_t now_ns);

  // The host's thread, any time: a line to print when the device's health changed (else "").
  std::string take_notice();
  StationSummary summary(const LoopSummary& loop, double wall_s) const;
  std::string recording_status() const { return recording_.empty() ? log_.status() : recording_; }

  const StationConfig& config() const { return config_; }
  const station::StationCore& core() const { return core_; }
  const devices::HapticDevice& device() const { return *device_; }
  // What the last cycle read and produced (lockstep traces, tests).
  const devices::HandleReading& last_handle() const { return handle_; }
  const station::StationOutput& last_output() const { return *out_; }
  // The tool tip from the CoM, in S [m], as the vehicle defines it (VehicleState::r_ST_S,
  // zero if the vehicle knows none); nullopt before the first VehicleState, when the station
  // cannot arm either. The station keeps no tool of its own.
  std::optional<math::Vec3> tool_r_ST_S() const;

 private:
  void drain();
  station::StationInput input(double t, const devices::HandleReading& h);
  void record(std::int64_t now_ns, const station::StationOutput& out);
  void record_counters(std::int64_t now_ns, const station::StationOutput& out);
  void note_arming(std::int64_t now_ns, const station::StationOutput& out);

  StationConfig config_;
  std::unique_ptr<devices::HapticDevice> device_;
  StationPorts ports_;
  station::StationCore core_;
  SessionLog log_;
  std::string recording_;
  struct Channels;
  std::unique_ptr<Channels> ch_;

  msgs::Feedback latest_fb_;
  msgs::VehicleState latest_state_;
  bool have_fb_ = false, have_state_ = false, fresh_fb_ = false;
  double fb_received_t_ = 0.0;
  devices::HandleReading handle_;
  const station::StationOutput* out_ = nullptr;
  std::int64_t start_ns_ = -1;
  std::uint64_t cycles_ = 0, arms_ = 0;
  bool was_armed_ = false;
  double max_contact_force_ = 0.0;
  double min_scale_armed_ = 1.0;  // smallest delay scale applied while armed
  stats::LogHistogram rtt_us_;  // round trips of fresh Feedback echoes [us]
  DeviceHealth health_;
  ArmingSummary arming_;  // the node's thread; read in summary() after the loop stopped
  // The last cycle's StationStatus, for the host thread's notice when it starts waiting.
  std::atomic<std::uint8_t> status_{0};
  std::uint8_t reported_status_ = 0;  // host thread only
};

}  // namespace teleop::service

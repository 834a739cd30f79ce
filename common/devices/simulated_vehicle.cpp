#include "devices/simulated_vehicle.hpp"

#include <algorithm>

namespace teleop::devices {

SimulatedVehicle::SimulatedVehicle(SimulatedVehicleConfig config)
    : config_(config), omav_(config.omav, config.initial), ft_(config.ft, config.tool) {}

PlatformReading SimulatedVehicle::read(double) {
  contact_ = config_.wall ? sim::contact(*config_.wall, config_.tool, omav_.state())
                          : sim::ContactResult{};
  PlatformReading r;
  r.X_WS = omav_.state().X_WS;
  r.v_W = omav_.state().v_W;
  r.w_S = omav_.state().w_S;
  r.wrench_ext_S = ft_.measure_at_com_S(contact_);
  r.in_contact = r.wrench_ext_S.head<3>().norm() > config_.contact_threshold_N;
  return r;
}

void SimulatedVehicle::write(double t, const PlatformCommand& command) {
  const double dt = has_last_write_ ? t - last_write_t_ : 0.0;
  last_write_t_ = t;
  has_last_write_ = true;
  double left = std::min(dt, 0.1);
  bool first = true;
  while (left > 1e-9) {
    const double h = std::min(left, 0.001);
    // Later sub-steps of a late cycle recompute contact and error from the advanced state.
    if (!first && config_.wall) contact_ = sim::contact(*config_.wall, config_.tool, omav_.state());
    const control::TrackingError e =
        first ? command.error
              : sim::tracking_error(omav_.state(), command.X_WSref, command.v_ref_W, command.w_ref_S);
    omav_.step(h, command.u_S, contact_.tau_ext_S, e);
    left -= h;
    first = false;
  }
}

}  // namespace teleop::devices

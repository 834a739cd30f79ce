#include "devices/simulated_haptic_device.hpp"

#include <algorithm>

#include "devices/simulated_fields.hpp"
#include "sim/scenario_fields.hpp"

namespace teleop::devices {

SimulatedHapticDevice::SimulatedHapticDevice(SimulatedHapticConfig config, sim::Scenario scenario)
    : config_(config),
      operator_(config.human, std::move(scenario)),
      arm_(config.admittance, config.human) {}

double SimulatedHapticDevice::scenario_time(double t) const {
  return scenario_start_t_ ? t - *scenario_start_t_ : -1.0;
}

bool SimulatedHapticDevice::scenario_done(double t) const {
  return scenario_start_t_ && scenario_time(t) >= sim::total_duration_s(operator_.scenario());
}

HandleReading SimulatedHapticDevice::read(double t) {
  const double ts = scenario_time(t);
  // Before the scenario starts the operator rests a hand on the handle without intent.
  if (ts >= 0) {
    arm_.set_grasped(operator_.grasping(ts));
    tau_act_ = operator_.active_wrench_H(ts, arm_.state());
  } else {
    tau_act_.setZero();
  }
  HandleReading r;
  r.X_MH = arm_.state().X_MH;
  r.V_H = arm_.state().V_H;
  r.tau_H = tau_H_interval_;
  r.tau_H_act = tau_act_;
  return r;
}

void SimulatedHapticDevice::write(double t, const Wrench& tau_fb_M) {
  const double dt = has_last_write_ ? t - last_write_t_ : 0.0;
  last_write_t_ = t;
  has_last_write_ = true;
  // A late cycle integrates over the real elapsed time, in 1 ms sub-steps for stability.
  // The human wrench reported is its mean over the interval (each sub-step's weighted by its
  // length): the input that acted over the tick, whatever the split.
  double left = std::min(dt, 0.1);
  Wrench impulse = Wrench::Zero();
  double stepped = 0.0;
  while (left > 1e-9) {
    const double h = std::min(left, 0.001);
    impulse += h * arm_.step(h, tau_act_, tau_fb_M).tau_H;
    stepped += h;
    left -= h;
  }
  tau_H_interval_ = stepped > 0 ? Wrench(impulse / stepped) : arm_.state().tau_H;
}

DeviceButton SimulatedHapticDevice::button(double t) {
  if (!config_.auto_arm || armed_ || scenario_done(t)) return DeviceButton::kNone;
  if (t - last_arm_press_t_ < config_.arm_retry_s) return DeviceButton::kNone;
  last_arm_press_t_ = t;
  return DeviceButton::kArm;
}

int SimulatedHapticDevice::intended_axis(double t) const {
  const double ts = scenario_time(t);
  return ts >= 0 ? sim::intended_axis(operator_.scenario(), ts) : -1;
}

bool SimulatedHapticDevice::finished(double t) const {
  return scenario_start_t_ && scenario_time(t) >= sim::total_duration_s(operator_.scenario()) + config_.linger_s;
}

void SimulatedHapticDevice::on_armed(double t, bool armed) {
  armed_ = armed;
  if (armed && !scenario_start_t_) scenario_start_t_ = t;
}

namespace {

// The operator's script: --scenario, else `scenario` (a file name or an inline mapping).
sim::Scenario read_scenario(const config::Map& device, const std::optional<config::Map>& own,
                            const BackendContext& ctx) {
  const FileOrInline scenario = file_or_inline(device, own, "simulated", kScenarioKey, ctx.scenario);
  try {
    if (scenario.is_inline) return sim::read_scenario(own->child(scenario.name));
    if (scenario.file.empty())
      throw config::ConfigError(device.display_name() + ": the simulated haptic device needs a scenario ('" +
                                scenario.key + "' or --scenario)");
    return sim::load_scenario(scenario.file);
  } catch (const config::ConfigError&) {
    throw;
  } catch (const std::runtime_error& e) {  // a scenario file that cannot be opened
    throw config::ConfigError(e.what());
  }
}

}  // namespace

std::unique_ptr<HapticDevice> make_simulated_haptic(const config::Map& device, const std::optional<config::Map>& own,
                                                    const BackendContext& ctx) {
  SimulatedHapticConfig c;
  config::read(device, c.admittance, [](auto& v, sim::AdmittanceParams& a) { admittance_section(v, a); });
  sim::Scenario scenario = read_scenario(device, own, ctx);
  if (own) {
    OperatorModel model = OperatorModel::kPaperLike;
    int trials = scenario.trials;
    config::read(*own, c, [&](auto& v, SimulatedHapticConfig& s) { simulated_haptic_fields(v, s, model, trials); });
    scenario.trials = trials;
  }
  return std::make_unique<SimulatedHapticDevice>(c, std::move(scenario));
}

std::vector<config::FieldDoc> simulated_haptic_keys(const std::string& prefix) {
  SimulatedHapticConfig c;
  OperatorModel model = OperatorModel::kPaperLike;
  int trials = 1;
  auto rows = config::document(prefix, [&](auto& v) { simulated_haptic_fields(v, c, model, trials); });
  rows.insert(rows.begin(), {prefix + kScenarioKey, "file or section", "", "", "required (or --scenario)",
                             "the operator's script: deploy/scenarios/*.yaml (keys below under scenario.), or the mapping inline"});
  sim::Scenario scenario;
  for (auto& r : config::document(prefix + kScenarioKey + ".", [&](auto& v) { sim::fields(v, scenario); }))
    rows.push_back(r);
  return rows;
}

}  // namespace teleop::devices

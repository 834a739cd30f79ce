#include "devices/mujoco/mujoco_vehicle.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <vector>

#include "devices/mujoco/mujoco_fields.hpp"
#include "sim/contact.hpp"

namespace teleop::devices {
namespace {

namespace fs = std::filesystem;
using vehicle::kTiltArms;

constexpr int kPendingPoses = 16;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

ModelPtr load(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw DeviceError("platform.mujoco: " + what + " '" + path + "': no such file");
  char err[1024] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, err, sizeof err));
  if (!m) throw DeviceError("platform.mujoco: " + what + " '" + path + "': MuJoCo: " + err);
  return m;
}

// The vehicle and the structure in one model: a generated top-level file of two <include>s
// in a private temporary directory (MuJoCo 2.2.2 loads models from files only).
ModelPtr compose(const std::string& vehicle, const std::string& structure) {
  MujocoVehicleConfig named;  // the keys of the two files, from the parameter list
  math::Vec4 q(1, 0, 0, 0);
  const config::FieldPaths key = config::paths_of("", [&](auto& v) { fields(v, named, q); });
  load(vehicle, key.at(&named.vehicle_model));  // each alone first: an error names its own file
  load(structure, key.at(&named.structure));
  std::string dir = (fs::temp_directory_path() / "teleop-mujoco-XXXXXX").string();
  if (!mkdtemp(dir.data())) throw DeviceError("platform.mujoco: cannot create a temporary directory in " + dir);
  const std::string top = dir + "/model.xml";
  {
    std::ofstream out(top);
    // MuJoCo 2.2.2 resolves an include against the including file's directory, absolute or not.
    const auto rel = [&](const std::string& f) { return fs::relative(fs::absolute(f), dir).string(); };
    out << "<mujoco model=\"teleop\">\n  <include file=\"" << rel(vehicle) << "\"/>\n  <include file=\"" << rel(structure)
        << "\"/>\n</mujoco>\n";
  }
  char err[1024] = "";
  ModelPtr m(mj_loadXML(top.c_str(), nullptr, err, sizeof err));
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (!m)
    throw DeviceError("platform.mujoco: '" + vehicle + "' with '" + structure + "' (composed): MuJoCo: " + err);
  return m;
}

int need(const mjModel* m, mjtObj type, const std::string& name, const char* kind, const std::string& file) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw DeviceError("platform.mujoco: vehicle_model '" + file + "' has no " + kind + " '" + name + "'");
  return id;
}

math::Vec3 vec3(const mjtNum* v) { return math::Vec3(v[0], v[1], v[2]); }

}  // namespace

struct MujocoVehicle::Sim {
  ModelPtr m;
  DataPtr d;
  int root_qpos = 0, root_qvel = 0;
  int body = 0, rod = 0, tip_geom = 0, tip_site = 0, tip_body = 0;
  double tip_mass_kg = 0.0;  // the ball with its joints' armature: what the friction drags
  math::Vec3 friction_W = math::Vec3::Zero();  // the structure's friction on the tip, applied in the next step [N]
  math::Vec3 friction_at_W = math::Vec3::Zero();  // where it acts (the contact point), in W [m]
  math::Vec3 anchor_W = math::Vec3::Zero();  // the stick point of the tip on the surface, in W [m]
  bool anchored = false;
  std::array<int, kTiltArms> tilt_actuator{}, tilt_qpos{}, arm_body{};
  std::array<std::array<int, 2>, kTiltArms> thrust_actuator{};  // [upper, lower]
  int gyro = 0, accel = 0, ft_force = 0, ft_torque = 0;  // sensordata addresses
  std::array<int, 3> tip_joints{};  // slide joints along x, y, z of the rod
  math::Vec3 r_SF_S = math::Vec3::Zero();  // F/T site from the CoM, in S [m]
  math::Vec3 r_FC_S = math::Vec3::Zero();  // tool CoM from the F/T site, in S [m]
  double tool_mass_kg = 0.0;
  int warnings = 0;
  struct Pending {
    math::SE3 X_WS;
    std::uint64_t due = 0;
  };
  std::array<Pending, kPendingPoses> pending{};
  int pending_head = 0, pending_count = 0;

  int sensor(const std::string& name, const std::string& file) const {
    return m->sensor_adr[need(m.get(), mjOBJ_SENSOR, name, "sensor", file)];
  }
  int warning_count() const {
    int n = 0;
    for (int i = 0; i < mjNWARNING; ++i) n += d->warning[i].number;
    return n;
  }
};


namespace {

// Looks up every name the backend needs; DeviceError naming the first one missing.
void bind(MujocoVehicle::Sim& s, const std::string& file) {
  const mjModel* m = s.m.get();
  const int root = need(m, mjOBJ_JOINT, "root", "joint", file);
  if (m->jnt_type[root] != mjJNT_FREE) throw DeviceError("platform.mujoco: vehicle_model '" + file + "': joint 'root' is not a free joint");
  s.root_qpos = m->jnt_qposadr[root];
  s.root_qvel = m->jnt_dofadr[root];
  s.body = m->jnt_bodyid[root];
  s.rod = m->site_bodyid[need(m, mjOBJ_SITE, "ft", "site", file)];
  s.tip_site = need(m, mjOBJ_SITE, "tip", "site", file);
  s.tip_geom = need(m, mjOBJ_GEOM, "tip", "geom", file);
  s.tip_body = m->geom_bodyid[s.tip_geom];
  need(m, mjOBJ_SITE, "imu", "site", file);
  s.tip_joints = {need(m, mjOBJ_JOINT, "tip_slide", "joint", file), need(m, mjOBJ_JOINT, "tip_slide_y", "joint", file),
                  need(m, mjOBJ_JOINT, "tip_slide_z", "joint", file)};
  s.tip_mass_kg = m->body_mass[s.tip_body];
  double armature = m->dof_armature[m->jnt_dofadr[s.tip_joints[0]]];
  for (int j : s.tip_joints) armature = std::min(armature, m->dof_armature[m->jnt_dofadr[j]]);
  s.tip_mass_kg += armature;
  for (int k = 0; k < kTiltArms; ++k) {
    const std::string n = std::to_string(k);
    const int tilt = need(m, mjOBJ_JOINT, "tilt" + n, "joint", file);
    s.tilt_qpos[k] = m->jnt_qposadr[tilt];
    s.arm_body[k] = m->jnt_bodyid[tilt];
    s.tilt_actuator[k] = need(m, mjOBJ_ACTUATOR, "tilt" + n, "actuator", file);
    s.thrust_actuator[k] = {need(m, mjOBJ_ACTUATOR, "thrust" + n + "u", "actuator", file),
                            need(m, mjOBJ_ACTUATOR, "thrust" + n + "l", "actuator", file)};
    for (int a : s.thrust_actuator[k])
      if (m->actuator_dyntype[a] != mjDYN_FILTER)
        throw DeviceError("platform.mujoco: vehicle_model '" + file + "': actuator '" + mj_id2name(m, mjOBJ_ACTUATOR, a) +
                          "' needs dyntype=\"filter\" (the motor lag)");
  }
  s.gyro = s.sensor("gyro", file);
  s.accel = s.sensor("accel", file);
  s.ft_force = s.sensor("ft_force", file);
  s.ft_torque = s.sensor("ft_torque", file);
}

// The config's values over the model's: tip compliance, rotor lag and limits, servo torque.
void apply_config(mjModel* m, const MujocoVehicle::Sim& s, const MujocoVehicleConfig& c) {
  for (int j : s.tip_joints) {
    m->jnt_stiffness[j] = c.tip_stiffness_N_per_m;
    m->dof_damping[m->jnt_dofadr[j]] = c.tip_damping_Ns_per_m;
  }
  for (int k = 0; k < kTiltArms; ++k) {
    for (int a : s.thrust_actuator[k]) {
      m->actuator_dynprm[a * mjNDYN] = c.motor_time_constant_s;
      m->actuator_ctrllimited[a] = 1;
      m->actuator_ctrlrange[2 * a] = 0.0;
      m->actuator_ctrlrange[2 * a + 1] = c.thrust_max_N;
    }
    const int t = s.tilt_actuator[k];
    m->actuator_forcelimited[t] = 1;
    m->actuator_forcerange[2 * t] = -c.servo_torque_max_Nm;
    m->actuator_forcerange[2 * t + 1] = c.servo_torque_max_Nm;
  }
}

vehicle::TiltrotorGeometry geometry_of(const mjModel* m, const MujocoVehicleConfig& c, double mass) {
  vehicle::TiltrotorGeometry g = vehicle::omav_geometry();
  (void)m;
  g.thrust_max_N = 2.0 * c.thrust_max_N;
  g.mass_kg = mass;
  g.gravity_mps2 = -m->opt.gravity[2];
  return g;
}

}  // namespace

MujocoVehicle::MujocoVehicle(const MujocoVehicleConfig& config)
    : config_(config),
      sim_(std::make_unique<Sim>()),
      allocation_(vehicle::omav_geometry()),
      rng_(config.seed) {
  // Warnings are counted per mjData (a diverged state is a platform fault), not written to
  // MUJOCO_LOG.TXT in the working directory as MuJoCo's default handler does.
  mju_user_warning = [](const char*) {};
  sim_->m = compose(config.vehicle_model, config.structure);
  bind(*sim_, config.vehicle_model);
  mjModel* m = sim_->m.get();
  if (std::abs(m->opt.timestep - 0.001) > 1e-12)
    throw DeviceError("platform.mujoco: vehicle_model '" + config.vehicle_model + "': option timestep must be 0.001 (one step per 1 kHz tick)");
  apply_config(m, *sim_, config);
  mass_kg_ = m->body_subtreemass[sim_->body];
  allocation_ = vehicle::TiltrotorAllocation(geometry_of(m, config, mass_kg_));
  sim_->d = DataPtr(mj_makeData(m));
  const double ts = m->opt.timestep;
  pose_every_ = static_cast<std::uint64_t>(std::max(1.0, std::round(1.0 / (config.pose_rate_hz * ts))));
  latency_steps_ = static_cast<std::uint64_t>(std::round(config.pose_latency_s / ts));
  reset_to_start();
}

MujocoVehicle::~MujocoVehicle() = default;

// The start pose at rest, rotors already at hover thrust (filter states preset), arms level.
void MujocoVehicle::reset_to_start() {
  const mjModel* m = sim_->m.get();
  mjData* d = sim_->d.get();
  mj_resetData(m, d);
  sim_->friction_W.setZero();
  sim_->anchored = false;
  const math::Quat q(config_.start.R);
  mjtNum* qpos = d->qpos + sim_->root_qpos;
  for (int i = 0; i < 3; ++i) qpos[i] = config_.start.p[i];
  qpos[3] = q.w(), qpos[4] = q.x(), qpos[5] = q.y(), qpos[6] = q.z();
  tilt_ref_.fill(0.0);
  command_ = allocation_.allocate(math::Wrench::Zero(), config_.start.R, tilt_ref_);
  for (int k = 0; k < kTiltArms; ++k) d->qpos[sim_->tilt_qpos[k]] = command_.tilt_rad[k];
  tilt_ref_ = command_.tilt_rad;
  apply_servo_and_rotors();
  for (int k = 0; k < kTiltArms; ++k)
    for (int a : sim_->thrust_actuator[k]) d->act[a - (m->nu - m->na)] = d->ctrl[a];
  mj_forward(m, d);
  // The F/T tare: the tool's mass and CoM from the sensor, and the sensor from the CoM, in S.
  const math::Mat3 R = config_.start.R;
  const math::Vec3 p = config_.start.p;
  const int ft_site = mj_name2id(m, mjOBJ_SITE, "ft");
  sim_->r_SF_S = R.transpose() * (vec3(d->site_xpos + 3 * ft_site) - p);
  sim_->tool_mass_kg = m->body_subtreemass[sim_->rod];
  sim_->r_FC_S = R.transpose() * (vec3(d->subtree_com + 3 * sim_->rod) - vec3(d->site_xpos + 3 * ft_site));
  sim_->warnings = sim_->warning_count();
  sim_->pending_count = 0;
  vehicle::EstimatedState e;
  e.X_WS = config_.start;
  estimator_.reset(e);
}

void MujocoVehicle::apply_servo_and_rotors() {
  mjData* d = sim_->d.get();
  for (int k = 0; k < kTiltArms; ++k) {
    d->ctrl[sim_->tilt_actuator[k]] = tilt_ref_[k];
    for (int a : sim_->thrust_actuator[k]) d->ctrl[a] = 0.5 * command_.thrust_N[k];
  }
  if (!config_.motor_lag) {  // no lag: the rotor states are the commands
    const mjModel* m = sim_->m.get();
    for (int k = 0; k < kTiltArms; ++k)
      for (int a : sim_->thrust_actuator[k]) d->act[a - (m->nu - m->na)] = d->ctrl[a];
  }
}

bool MujocoVehicle::state_finite() const {
  const mjModel* m = sim_->m.get();
  const mjData* d = sim_->d.get();
  for (int i = 0; i < m->nq; ++i)
    if (!std::isfinite(d->qpos[i])) return false;
  for (int i = 0; i < m->nv; ++i)
    if (!std::isfinite(d->qvel[i])) return false;
  return sim_->warning_count() == sim_->warnings;  // MuJoCo resets a diverged state and warns
}

void MujocoVehicle::step_once() {
  const mjModel* m = sim_->m.get();
  mjData* d = sim_->d.get();
  apply_servo_and_rotors();
  apply_tip_friction();
  mj_step(m, d);
  update_tip_friction();
  ++counters_.steps;
  if (!state_finite()) {
    ++counters_.sim_faults;
    fault_ = true;
    reset_to_start();
    return;
  }
  if (!config_.estimator) return;
  const double ts = m->opt.timestep;
  math::Vec3 gyro = vec3(d->sensordata + sim_->gyro), accel = vec3(d->sensordata + sim_->accel);
  for (int i = 0; i < 3; ++i) {
    gyro[i] += config_.gyro_noise_radps * normal_(rng_);
    accel[i] += config_.accel_noise_mps2 * normal_(rng_);
  }
  estimator_.propagate(ts, gyro, accel);
  measure_pose();
}

// The structure's Coulomb friction on the tip, applied by the backend (the tip's MuJoCo
// contact is frictionless): MuJoCo's own friction rows, solved with the stiff normal in one
// soft cone, make the sliding tip's normal force drop to zero one step in four
// (docs/mujoco.md). The force of the last step's contacts, at their point, through
// xfrc_applied; zero out of contact.
void MujocoVehicle::apply_tip_friction() {
  Sim& s = *sim_;
  mjData* d = s.d.get();
  mjtNum* xfrc = d->xfrc_applied + 6 * s.tip_body;
  const math::Vec3 torque = (s.friction_at_W - vec3(d->xipos + 3 * s.tip_body)).cross(s.friction_W);
  for (int i = 0; i < 3; ++i) xfrc[i] = s.friction_W[i], xfrc[3 + i] = torque[i];
}

// Coulomb friction with true stick: the tip is held to an anchor on the surface by a
// tangential spring and damper, their force capped at mu f_n (mu the structure geom's MJCF
// friction[0], f_n the step's normal force); over the cap the anchor slides along. Spring
// and damper are as stiff as an explicit force on the tip's mass allows at one step
// (omega dt = 0.5, damping 0.5 m / dt).
void MujocoVehicle::update_tip_friction() {
  Sim& s = *sim_;
  const mjModel* m = s.m.get();
  const mjData* d = s.d.get();
  s.friction_W.setZero();
  double f_n = 0.0, mu = 0.0;
  math::Vec3 n_W = math::Vec3::Zero();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != s.tip_geom && c.geom2 != s.tip_geom) continue;
    mjtNum f6[6];
    mj_contactForce(m, d, i, f6);
    if (f6[0] <= f_n) continue;  // the strongest contact of the tip
    f_n = f6[0];
    mu = m->geom_friction[3 * (c.geom1 == s.tip_geom ? c.geom2 : c.geom1)];
    n_W = vec3(c.frame);
    s.friction_at_W = vec3(c.pos);
  }
  const math::Vec3 p_W = vec3(d->xpos + 3 * s.tip_body);
  if (f_n <= 0.0 || mu <= 0.0) {
    s.anchored = false;
    return;
  }
  if (!s.anchored) s.anchor_W = p_W, s.anchored = true;
  mjtNum v6[6];
  mj_objectVelocity(m, d, mjOBJ_BODY, s.tip_body, v6, 0);
  const math::Vec3 v_W(v6[3], v6[4], v6[5]);
  const double dt = m->opt.timestep;
  const double k = 0.25 * s.tip_mass_kg / (dt * dt), c = 0.5 * s.tip_mass_kg / dt;
  const auto tangential = [&](const math::Vec3& x) { return math::Vec3(x - x.dot(n_W) * n_W); };
  const math::Vec3 damper = -c * tangential(v_W);
  math::Vec3 f = -k * tangential(p_W - s.anchor_W) + damper;
  const double f_max = mu * f_n;
  if (f.norm() > f_max) {
    f *= f_max / f.norm();
    s.anchor_W = p_W + (f - damper) / k;  // slides: the spring holds what the cap leaves
  }
  s.friction_W = f;
}

// Motion capture: a noisy pose every pose_every_ steps, fused latency_steps_ later.
void MujocoVehicle::measure_pose() {
  Sim& s = *sim_;
  if (counters_.steps % pose_every_ == 0 && s.pending_count < kPendingPoses) {
    Sim::Pending& p = s.pending[(s.pending_head + s.pending_count) % kPendingPoses];
    p.X_WS = true_pose();
    math::Vec3 dp, dth;
    for (int i = 0; i < 3; ++i) dp[i] = config_.pose_noise_m * normal_(rng_), dth[i] = config_.pose_noise_rad * normal_(rng_);
    p.X_WS.p += dp;
    p.X_WS.R = p.X_WS.R * math::exp_so3<double>(dth);
    p.due = counters_.steps + latency_steps_;
    ++s.pending_count;
  }
  while (s.pending_count > 0 && s.pending[s.pending_head].due <= counters_.steps) {
    estimator_.correct(s.pending[s.pending_head].X_WS, static_cast<int>(latency_steps_));
    s.pending_head = (s.pending_head + 1) % kPendingPoses;
    --s.pending_count;
    ++counters_.pose_updates;
  }
}

math::SE3 MujocoVehicle::true_pose() const {
  const mjtNum* q = sim_->d->qpos + sim_->root_qpos;
  math::SE3 X;
  X.p = vec3(q);
  X.R = math::Quat(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  return X;
}
math::Vec3 MujocoVehicle::true_v_W() const { return vec3(sim_->d->qvel + sim_->root_qvel); }
math::Vec3 MujocoVehicle::true_w_S() const { return vec3(sim_->d->qvel + sim_->root_qvel + 3); }

std::array<double, kTiltArms> MujocoVehicle::tilt_angles_rad() const {
  std::array<double, kTiltArms> a{};
  for (int k = 0; k < kTiltArms; ++k) a[k] = sim_->d->qpos[sim_->tilt_qpos[k]];
  return a;
}

std::array<double, kTiltArms> MujocoVehicle::arm_thrusts_N() const {
  std::array<double, kTiltArms> f{};
  for (int k = 0; k < kTiltArms; ++k)
    for (int a : sim_->thrust_actuator[k]) f[k] += sim_->d->actuator_force[a];
  return f;
}

math::Vec3 MujocoVehicle::inertia_diag_kgm2() const {
  const mjModel* m = sim_->m.get();
  std::vector<mjtNum> M(static_cast<std::size_t>(m->nv) * m->nv);
  mj_fullM(m, M.data(), sim_->d->qM);
  const int r = sim_->root_qvel + 3;
  return math::Vec3(M[(r) * m->nv + r], M[(r + 1) * m->nv + r + 1], M[(r + 2) * m->nv + r + 2]);
}

// The Rokubi-like reading: the wall's wrench on the tool at the sensor, in its frame (axes
// of S), the tool's weight removed with the attitude R the vehicle believes (the tool's mass
// and CoM from the start, as a tare would give them), noise added.
math::Wrench MujocoVehicle::ft_reading_S(const math::Mat3& R) {
  const mjData* d = sim_->d.get();
  const math::Vec3 weight_S = sim_->tool_mass_kg * (R.transpose() * vec3(sim_->m->opt.gravity));
  math::Vec3 f = -vec3(d->sensordata + sim_->ft_force) - weight_S;
  math::Vec3 tau = -vec3(d->sensordata + sim_->ft_torque) - sim_->r_FC_S.cross(weight_S);
  for (int i = 0; i < 3; ++i) {
    f[i] += config_.ft_noise_force_N * normal_(rng_);
    tau[i] += config_.ft_noise_torque_Nm * normal_(rng_);
  }
  math::Wrench w;
  w << f, tau + sim_->r_SF_S.cross(f);  // eq. (12): moved to the CoM
  return w;
}

PlatformReading MujocoVehicle::read(double) {
  PlatformReading r;
  if (config_.estimator) {
    const vehicle::EstimatedState& e = estimator_.state();
    r.X_WS = e.X_WS;
    r.v_W = e.v_W;
    r.w_S = e.w_S;
  } else {
    r.X_WS = true_pose();
    r.v_W = true_v_W();
    r.w_S = true_w_S();
  }
  r.wrench_ext_S = ft_reading_S(r.X_WS.R);
  r.in_contact = r.wrench_ext_S.head<3>().norm() > config_.contact_threshold_N;
  r.ok = !fault_;
  fault_ = false;
  return r;
}

void MujocoVehicle::write(double t, const PlatformCommand& command) {
  const double ts = sim_->m->opt.timestep;
  int steps = 0;
  if (has_last_write_) {
    // Whole MuJoCo steps for the time since the last write; a late cycle catches up to 0.1 s.
    const double n = std::max(0.0, std::floor((t - last_write_t_) / ts + 0.5));
    steps = static_cast<int>(std::min(n, 100.0));
    last_write_t_ = steps < n ? t : last_write_t_ + steps * ts;
  } else {
    last_write_t_ = t;
    has_last_write_ = true;
  }
  // The flight controller allocates with its own attitude estimate.
  const math::Mat3 R = config_.estimator ? estimator_.state().X_WS.R : true_pose().R;
  command_ = allocation_.allocate(command.u_S, R, tilt_ref_);
  if (command_.saturated) ++counters_.allocation_saturated;
  bool limited = false;
  for (int i = 0; i < steps; ++i) {
    for (int k = 0; k < kTiltArms; ++k) {
      const double want = command_.tilt_rad[k];
      if (!config_.servo_slew_limit) {
        tilt_ref_[k] = want;
        continue;
      }
      const double step = config_.servo_slew_radps * ts;
      const double next = std::clamp(want, tilt_ref_[k] - step, tilt_ref_[k] + step);
      limited = limited || next != want;
      tilt_ref_[k] = next;
    }
    step_once();
  }
  if (limited) ++counters_.servo_slew_limited;
}

std::optional<PlatformTruth> MujocoVehicle::truth() const {
  const mjModel* m = sim_->m.get();
  const mjData* d = sim_->d.get();
  const math::SE3 X = true_pose();
  PlatformTruth t;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != sim_->tip_geom && c.geom2 != sim_->tip_geom) continue;
    mjtNum f6[6];
    mj_contactForce(m, d, i, f6);
    // Contact frame rows: normal (geom1 -> geom2), tangents; the force acts on geom2.
    math::Vec3 f_W = math::Vec3::Zero();
    for (int r = 0; r < 3; ++r) f_W += f6[r] * vec3(c.frame + 3 * r);
    if (c.geom1 == sim_->tip_geom) f_W = -f_W;
    if (!t.in_contact) f_W += vec3(d->xfrc_applied + 6 * sim_->tip_body);  // the backend's friction, this step
    const math::Vec3 f_S = X.R.transpose() * f_W;
    t.tip_force_W += f_W;
    t.wrench_ext_S += sim::wrench_at_com(f_S, X.R.transpose() * (vec3(c.pos) - X.p));
    t.in_contact = true;
  }
  return t;
}

std::optional<PlatformScene> MujocoVehicle::scene() const {
  PlatformScene s;
  const math::SE3 X = true_pose();
  s.r_ST_S = X.R.transpose() * (vec3(sim_->d->site_xpos + 3 * sim_->tip_site) - X.p);
  s.structure = structure_shapes();
  return s;
}

// The structure's geoms (every geom outside the vehicle's tree) as shapes, at their poses
// now; kinds a viewer cannot draw as a primitive (mesh, height field) are left out.
std::vector<WorldShape> MujocoVehicle::structure_shapes() const {
  const mjModel* m = sim_->m.get();
  const mjData* d = sim_->d.get();
  std::vector<WorldShape> out;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_rootid[m->geom_bodyid[g]] == sim_->body) continue;  // the vehicle's own
    const mjtNum* size = m->geom_size + 3 * g;
    WorldShape w;
    switch (m->geom_type[g]) {
      case mjGEOM_PLANE: w.kind = WorldShape::Kind::kPlane, w.size_m = math::Vec3(2 * size[0], 2 * size[1], 0); break;
      case mjGEOM_BOX: w.kind = WorldShape::Kind::kBox, w.size_m = 2 * vec3(size); break;
      case mjGEOM_CYLINDER: w.kind = WorldShape::Kind::kCylinder, w.size_m = 2 * math::Vec3(size[0], size[0], size[1]); break;
      case mjGEOM_CAPSULE: w.kind = WorldShape::Kind::kCapsule, w.size_m = 2 * math::Vec3(size[0], size[0], size[1]); break;
      case mjGEOM_SPHERE: w.kind = WorldShape::Kind::kSphere, w.size_m = math::Vec3::Constant(2 * size[0]); break;
      case mjGEOM_ELLIPSOID: w.kind = WorldShape::Kind::kSphere, w.size_m = 2 * vec3(size); break;
      default: continue;
    }
    w.X_WG.p = vec3(d->geom_xpos + 3 * g);
    w.X_WG.R = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
    for (int i = 0; i < 4; ++i) w.rgba[i] = m->geom_rgba[4 * g + i];
    out.push_back(w);
  }
  return out;
}

std::optional<PlatformActuators> MujocoVehicle::actuators() const {
  const mjData* d = sim_->d.get();
  const math::SE3 X = true_pose();
  PlatformActuators a;
  a.arms = kTiltArms;
  for (int k = 0; k < kTiltArms; ++k) {
    const int body = sim_->arm_body[k];
    const mjtNum* R = d->xmat + 9 * body;  // row-major; column 2 is the arm's rotor axis in W
    const math::Vec3 axis_W(R[2], R[5], R[8]);
    double thrust = 0.0;
    for (int act : sim_->thrust_actuator[k]) thrust += d->actuator_force[act];
    a.p_S[k] = X.R.transpose() * (vec3(d->xpos + 3 * body) - X.p);
    a.thrust_S[k] = X.R.transpose() * (thrust * axis_W);
  }
  return a;
}

DeviceReport MujocoVehicle::report() const {
  return {"mujoco",
          true,
          {{"steps", static_cast<double>(counters_.steps)},
           {"allocation_saturated", static_cast<double>(counters_.allocation_saturated)},
           {"servo_slew_limited", static_cast<double>(counters_.servo_slew_limited)},
           {"sim_faults", static_cast<double>(counters_.sim_faults)},
           {"pose_updates", static_cast<double>(counters_.pose_updates)}},
          counters_.sim_faults};
}

MujocoVehicleConfig read_mujoco_config(const config::Map& device, const std::optional<config::Map>& own) {
  if (!own) throw config::ConfigError(device.display_name() + ": the mujoco platform needs 'platform.mujoco' "
                                      "(vehicle_model, structure, start)");
  MujocoVehicleConfig c;
  math::Vec4 q(1, 0, 0, 0);
  config::read(*own, c, [&](auto& v, MujocoVehicleConfig& m) { fields(v, m, q); });
  return c;
}

// The controller's plant model (vehicle.model) must be the simulated vehicle's: its mass
// within 1 %, its inertia within 5 % per axis.
void check_plant_model(const MujocoVehicle& v, const MujocoVehicleConfig& c, const control::ImpedanceParams& imp) {
  const auto off = [](double a, double b) { return std::abs(a - b) / b; };
  char buf[400];
  if (off(imp.mass, v.mass_kg()) > 0.01) {
    std::snprintf(buf, sizeof buf, "vehicle.model.mass_kg %.4g is not the mass of '%s' (%.4g kg, rule: within 1 %%)",
                  imp.mass, c.vehicle_model.c_str(), v.mass_kg());
    throw config::ConfigError(buf);
  }
  const math::Vec3 J = v.inertia_diag_kgm2();
  for (int i = 0; i < 3; ++i)
    if (off(imp.J(i, i), J[i]) > 0.05) {
      std::snprintf(buf, sizeof buf,
                    "vehicle.model.inertia [%.4g, %.4g, %.4g] is not the inertia of '%s' at its CoM "
                    "([%.4g, %.4g, %.4g] kg m^2, rule: within 5 %% per axis)",
                    imp.J(0, 0), imp.J(1, 1), imp.J(2, 2), c.vehicle_model.c_str(), J[0], J[1], J[2]);
      throw config::ConfigError(buf);
    }
}

std::unique_ptr<VehiclePlatform> make_mujoco_platform(const config::Map& device, const std::optional<config::Map>& own,
                                                      const BackendContext& ctx) {
  const MujocoVehicleConfig c = read_mujoco_config(device, own);
  auto v = std::make_unique<MujocoVehicle>(c);
  check_plant_model(*v, c, ctx.vehicle_impedance);
  return v;
}

std::vector<config::FieldDoc> mujoco_keys(const std::string& prefix) {
  MujocoVehicleConfig c;
  math::Vec4 q(1, 0, 0, 0);
  return config::document(prefix, [&](auto& v) { fields(v, c, q); });
}

}  // namespace teleop::devices

#include "log_series.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "log/reader.hpp"
#include "log/signals.hpp"
#include "stats/percentiles.hpp"

namespace teleop::identify_tool {
namespace {

using math::Mat3;
namespace sig = log::signals;

constexpr const char* kHandleTwist = "station/handle_twist_H";
constexpr const char* kHumanWrench = "station/human_wrench_H";
constexpr const char* kFeedbackTotal = "station/feedback_total_M";
constexpr const char* kHandlePose = "station/handle_pose_M";
constexpr const char* kErrorPose = "vehicle/tracking_error_pose_S";
constexpr const char* kErrorTwist = "vehicle/tracking_error_twist_S";
constexpr const char* kContact = "vehicle/wrench_ext_S";
constexpr const char* kVehicleTwist = "vehicle/twist";
constexpr const char* kVehiclePose = "vehicle/pose_W";
constexpr const char* kVehicleMode = "vehicle/mode";

std::string fmt(double v, int precision = 3) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(precision) << v;
  return os.str();
}

Vec6 vec6(const std::array<double, 6>& a) { return Eigen::Map<const Vec6>(a.data()); }
Vec6 pose_error(const sig::PoseError& e) {
  return (Vec6() << Eigen::Map<const math::Vec3>(e.e_p.data()), Eigen::Map<const math::Vec3>(e.e_R.data())).finished();
}

Mat3 rotation(const sig::Pose& p) {
  const Eigen::Quaterniond q(p.q[0], p.q[1], p.q[2], p.q[3]);
  return q.normalized().toRotationMatrix();
}

// Samples of one channel, in file order. The services record every channel of a tick with
// the tick's stamp, so the k-th sample of each channel is normally the k-th tick: find()
// tries that position first and falls back to a stamp index (built once) when a channel
// missed a sample or the clock jumped.
template <class T>
struct Stream {
  std::vector<std::int64_t> stamp;
  std::vector<T> value;
  void add(std::int64_t s, const T& v) {
    stamp.push_back(s);
    value.push_back(v);
  }
  void reserve(std::size_t n) {
    stamp.reserve(n);
    value.reserve(n);
  }
  const T* find(std::size_t hint, std::int64_t s) const {
    if (hint < stamp.size() && stamp[hint] == s) return &value[hint];
    if (index_.empty())
      for (std::size_t k = 0; k < stamp.size(); ++k) index_.emplace(stamp[k], k);
    const auto it = index_.find(s);
    return it == index_.end() ? nullptr : &value[it->second];
  }

 private:
  mutable std::unordered_map<std::int64_t, std::size_t> index_;
};

void require_channels(const LogContents& raw, const std::vector<std::string>& need,
                      const std::vector<std::string>& other, const char* side, const char* other_side) {
  auto has = [&](const std::string& c) {
    const auto it = raw.counts.find(c);
    return it != raw.counts.end() && it->second > 0;
  };
  std::vector<std::string> missing;
  for (const auto& c : need)
    if (!has(c)) missing.push_back(c);
  if (missing.empty()) return;
  bool is_other = true;
  for (const auto& c : other) is_other = is_other && has(c);
  std::ostringstream os;
  os << raw.path << ": not a " << side << " log: missing channel";
  if (missing.size() > 1) os << "s";
  for (std::size_t i = 0; i < missing.size(); ++i) os << (i ? ", '" : " '") << missing[i] << "'";
  if (is_other) os << " (it is a " << other_side << " log)";
  throw std::runtime_error(os.str());
}

std::string torn_note(const LogContents& raw) {
  return raw.path + ": torn tail (recording cut off): using the valid first " +
         std::to_string(raw.valid_end) + " of " + std::to_string(raw.file_size) +
         " bytes; 'teleop-log recover' rewrites it as a complete file";
}

// Ticks a log's series skipped, said in a note: incomplete ticks (a channel missing at that
// stamp, e.g. the record cut by a torn tail) and stamps not after the previous one (the clock
// stepped back: those ticks cannot be placed in time).
struct SkippedTicks {
  std::size_t incomplete = 0, backwards = 0;
  void add_note(std::vector<std::string>& notes, const std::string& path, std::size_t kept) const {
    if (incomplete == 0 && backwards == 0) return;
    std::ostringstream os;
    os << path << ": used " << kept << " ticks; dropped " << incomplete << " incomplete (a channel missing)";
    if (backwards > 0) os << " and " << backwards << " whose stamp was not after the previous one (clock stepped back)";
    notes.push_back(os.str());
  }
};

double median_of(std::vector<double> v) { return stats::quantile_in_place(v, 0.5); }

// One run onto the uniform grid tau_0 + j dt. States (sampled at the ticks) are linearly
// interpolated. Inputs are what acts over each tick interval (piecewise constant, as the
// devices integrate them): their running integral is resampled and differenced, so every
// grid interval gets the exact mean input over it whatever the loop's jitter (interpolating
// the values themselves would weight a long tick like a short one). Sample j carries the
// input over the grid interval [j, j+1], the convention of the library. Samples j = 0 .. m-2
// are returned.
struct Resampled {
  std::vector<double> tau;
  std::vector<double> h;  // on_ticks() only: the real length of each interval [s]
  std::vector<std::vector<Vec6>> states, inputs;
};
Resampled resample(const std::vector<double>& tau, const std::vector<const std::vector<Vec6>*>& states,
                   const std::vector<const std::vector<Vec6>*>& inputs, double dt) {
  Resampled out;
  out.states.resize(states.size());
  out.inputs.resize(inputs.size());
  const std::size_t n = tau.size();
  if (n < 4) return out;
  const auto m = static_cast<std::size_t>(std::floor((tau.back() - tau.front()) / dt + 1e-9)) + 1;
  if (m < 4) return out;
  // Running integrals at the ticks.
  std::vector<std::vector<Vec6>> C(inputs.size(), std::vector<Vec6>(n, Vec6::Zero()));
  for (std::size_t c = 0; c < inputs.size(); ++c)
    for (std::size_t k = 0; k + 1 < n; ++k) C[c][k + 1] = C[c][k] + (tau[k + 1] - tau[k]) * (*inputs[c])[k];
  std::vector<std::vector<Vec6>> grid_state(states.size()), grid_C(inputs.size());
  std::size_t i = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const double t = tau.front() + j * dt;
    while (i + 2 < n && tau[i + 1] < t) ++i;
    const double span = tau[i + 1] - tau[i];
    const double w = span > 0 ? std::clamp((t - tau[i]) / span, 0.0, 1.0) : 0.0;
    for (std::size_t c = 0; c < states.size(); ++c)
      grid_state[c].push_back((1.0 - w) * (*states[c])[i] + w * (*states[c])[i + 1]);
    for (std::size_t c = 0; c < inputs.size(); ++c)
      grid_C[c].push_back(C[c][i] + (t - tau[i]) * (*inputs[c])[std::min(i, n - 2)]);
  }
  for (std::size_t j = 0; j + 1 < m; ++j) {
    out.tau.push_back(tau.front() + j * dt);
    for (std::size_t c = 0; c < states.size(); ++c) out.states[c].push_back(grid_state[c][j]);
    for (std::size_t c = 0; c < inputs.size(); ++c) out.inputs[c].push_back((grid_C[c][j + 1] - grid_C[c][j]) / dt);
  }
  return out;
}

// One run as it was ticked: samples j = 0 .. n-2 with the real interval h_j = tau_{j+1} - tau_j
// each (the layout resample() returns, plus the steps).
Resampled on_ticks(const std::vector<double>& tau, const std::vector<Vec6>& V, const std::vector<Vec6>& tH,
                   const std::vector<Vec6>& tF) {
  Resampled out;
  out.states.resize(1);
  out.inputs.resize(2);
  if (tau.size() < 4) return out;
  for (std::size_t j = 0; j + 1 < tau.size(); ++j) {
    out.tau.push_back(tau[j]);
    out.h.push_back(tau[j + 1] - tau[j]);
    out.states[0].push_back(V[j]);
    out.inputs[0].push_back(tH[j]);
    out.inputs[1].push_back(tF[j]);
  }
  return out;
}

void add_timing(TimingInfo& ti, const std::vector<std::int64_t>& stamps, double stall_s) {
  std::vector<double> d;
  for (std::size_t k = 1; k < stamps.size(); ++k) d.push_back((stamps[k] - stamps[k - 1]) * 1e-9);
  const double med = median_of(d);
  ti.ticks += stamps.size();
  if (ti.median_dt == 0.0) ti.median_dt = med;
  for (double x : d) {
    ti.max_dt = std::max(ti.max_dt, x);
    if (x > 1.5 * med) ++ti.late_ticks;
    if (x > stall_s) ++ti.stalls;
  }
}

std::string timing_note(const std::string& side, const TimingInfo& ti, double dt) {
  std::ostringstream os;
  os << side << ": " << ti.ticks << " ticks, median interval " << fmt(ti.median_dt * 1e3) << " ms ("
     << (dt > 0 ? "fit dt " + fmt(dt * 1e3) + " ms" : std::string("fitted on the tick intervals")) << "), max " << fmt(ti.max_dt * 1e3) << " ms, " << ti.late_ticks
     << " late (> 1.5 median), " << ti.stalls << " stall(s) cut";
  return os.str();
}

// Tick intervals (stamps) of all logs of one side, for the common resampling period.
double choose_dt(const std::vector<std::vector<std::int64_t>>& all, double requested) {
  if (requested > 0) return requested;
  std::vector<double> d;
  for (const auto& s : all)
    for (std::size_t k = 1; k < s.size(); ++k) d.push_back((s[k] - s[k - 1]) * 1e-9);
  const double med = median_of(d);
  // The loop rate is configured in Hz; the median of a jittery loop is a few us off it.
  return med > 0 ? std::round(med * 1e5) / 1e5 : 0.0;
}

// Per-axis RMS of a series (what excites each axis), for the notes.
std::string rms_note(const std::string& what, const std::vector<Vec6>& a, const std::vector<Vec6>* b = nullptr) {
  Vec6 sum = Vec6::Zero();
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Vec6 v = b ? Vec6(a[k] + (*b)[k]) : a[k];
    sum += v.cwiseProduct(v);
  }
  const Vec6 rms = (sum / std::max<std::size_t>(1, a.size())).cwiseSqrt();
  std::ostringstream os;
  os << what << " RMS per axis [x y z roll pitch yaw]:";
  for (int i = 0; i < 6; ++i) os << " " << std::setprecision(3) << rms(i);
  return os.str();
}

}  // namespace

const std::vector<std::string>& haptic_channels() {
  static const std::vector<std::string> c{kHandleTwist, kHumanWrench, kFeedbackTotal, kHandlePose};
  return c;
}
const std::vector<std::string>& vehicle_channels() {
  static const std::vector<std::string> c{kErrorPose, kErrorTwist, kContact, kVehicleTwist, kVehiclePose,
                                          kVehicleMode};
  return c;
}

template <class T>
void take(const log::MessageView& m, Stream<T>& s) {
  const auto v = m.decode<T>();
  s.add(v.stamp_ns, v);
}

struct LogContents::Streams {
  Stream<sig::Twist> handle_twist, error_twist, vehicle_twist;
  Stream<sig::PoseError> error_pose;
  Stream<sig::Wrench> human, feedback, contact;
  Stream<sig::Pose> handle_pose, vehicle_pose;
  Stream<sig::ModeSignal> mode;
};

bool LogContents::has(const std::vector<std::string>& channels) const {
  for (const auto& c : channels) {
    const auto it = counts.find(c);
    if (it == counts.end() || it->second == 0) return false;
  }
  return true;
}

LogContents read_log(const std::string& path) {
  std::size_t bytes = 0;
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw std::runtime_error(path + ": cannot open the log (missing or unreadable)");
    if (std::fseek(f, 0, SEEK_END) == 0) bytes = static_cast<std::size_t>(std::max(0L, std::ftell(f)));
    std::fclose(f);
  }
  LogContents c;
  c.path = path;
  auto streams = std::make_shared<LogContents::Streams>();
  LogContents::Streams& st = *streams;
  {
    // Growing 60 000-sample vectors by doubling costs page faults; a tick of the services'
    // logs takes a few hundred bytes, so this bounds the count from above.
    const std::size_t n = bytes / 300;
    for (auto* s : {&st.handle_twist, &st.error_twist, &st.vehicle_twist}) s->reserve(n);
    st.error_pose.reserve(n);
    for (auto* s : {&st.human, &st.feedback, &st.contact}) s->reserve(n);
    for (auto* s : {&st.handle_pose, &st.vehicle_pose}) s->reserve(n);
    st.mode.reserve(n);
  }
  log::Reader reader(path);
  reader.for_each_message([&](const log::MessageView& m) {
    const std::string& topic = m.channel.topic;
    ++c.counts[topic];
    if (topic == kHandleTwist) take(m, st.handle_twist);
    else if (topic == kHumanWrench) take(m, st.human);
    else if (topic == kFeedbackTotal) take(m, st.feedback);
    else if (topic == kHandlePose) take(m, st.handle_pose);
    else if (topic == kErrorPose) take(m, st.error_pose);
    else if (topic == kErrorTwist) take(m, st.error_twist);
    else if (topic == kVehicleTwist) take(m, st.vehicle_twist);
    else if (topic == kContact) take(m, st.contact);
    else if (topic == kVehiclePose) take(m, st.vehicle_pose);
    else if (topic == kVehicleMode) take(m, st.mode);
  });
  c.streams = std::move(streams);
  const auto& sm = reader.summary();
  c.torn = sm.torn_tail;
  c.valid_end = sm.valid_end;
  c.file_size = sm.file_size;
  c.station = c.has(haptic_channels());
  c.vehicle = c.has(vehicle_channels());
  return c;
}

std::vector<LogContents> read_logs(const std::vector<std::string>& paths) {
  std::vector<LogContents> out;
  for (const auto& p : paths) out.push_back(read_log(p));
  return out;
}

HapticSeries load_haptic(const std::vector<std::string>& paths, const LoadOptions& opt) {
  const auto logs = read_logs(paths);
  std::vector<const LogContents*> ptrs;
  for (const auto& l : logs) ptrs.push_back(&l);
  return load_haptic(ptrs, opt);
}

VehicleSeries load_vehicle(const std::vector<std::string>& paths, const LoadOptions& opt) {
  const auto logs = read_logs(paths);
  std::vector<const LogContents*> ptrs;
  for (const auto& l : logs) ptrs.push_back(&l);
  return load_vehicle(ptrs, opt);
}

namespace {

// The stamp-join of one log, shared by both sides: the samples of the log's first channel
// (`first`: its stamps) at which every other channel has a sample with the same stamp, in
// strictly increasing stamp order. join(k, s) builds the tick at sample k, stamp s, or
// returns nullopt when a channel misses that stamp. Skipped ticks go into a note, the kept
// stamps into the side's timing and onto `stamps`; `what` names the ticks when there are too
// few.
template <class Tick, class Join>
std::vector<Tick> join_ticks(const LogContents& raw, const std::vector<std::int64_t>& first,
                             const Join& join, const std::string& what, const LoadOptions& opt,
                             std::vector<std::string>& notes, TimingInfo& timing,
                             std::vector<std::vector<std::int64_t>>& stamps) {
  SkippedTicks skipped;
  std::vector<Tick> ticks;
  std::vector<std::int64_t> st;
  for (std::size_t k = 0; k < first.size(); ++k) {
    const std::int64_t s = first[k];
    std::optional<Tick> tick = join(k, s);
    if (!tick) {
      ++skipped.incomplete;
      continue;
    }
    if (!st.empty() && s <= st.back()) {
      ++skipped.backwards;
      continue;
    }
    ticks.push_back(*tick);
    st.push_back(s);
  }
  skipped.add_note(notes, raw.path, ticks.size());
  if (ticks.size() < 4)
    throw std::runtime_error(raw.path + ": only " + std::to_string(ticks.size()) + " complete " + what +
                             "; nothing to identify");
  add_timing(timing, st, opt.stall_s);
  stamps.push_back(std::move(st));
  return ticks;
}

struct HapticTick {
  double t;
  Vec6 V, tau_H, fb_M;
  Mat3 R;
};

std::vector<HapticTick> haptic_ticks(const LogContents& raw, const LoadOptions& opt, HapticSeries& out,
                                     std::vector<std::vector<std::int64_t>>& stamps) {
  const auto& twist = raw.streams->handle_twist;
  const auto& human = raw.streams->human;
  const auto& fb = raw.streams->feedback;
  const auto& pose = raw.streams->handle_pose;
  require_channels(raw, haptic_channels(), vehicle_channels(), "station (haptic side)", "vehicle");
  if (raw.torn) out.notes.push_back(torn_note(raw));
  // Ticks with every channel present (a torn tail may cut the last tick half-way).
  auto join = [&](std::size_t k, std::int64_t s) -> std::optional<HapticTick> {
    const auto *h = human.find(k, s);
    const auto *f = fb.find(k, s);
    const auto *p = pose.find(k, s);
    if (!h || !f || !p) return std::nullopt;
    return HapticTick{s * 1e-9, vec6(twist.value[k].twist), vec6(h->wrench), vec6(f->wrench), rotation(*p)};
  };
  return join_ticks<HapticTick>(raw, twist.stamp, join,
                                "station ticks (handle twist + human wrench + feedback + handle pose)", opt,
                                out.notes, out.timing, stamps);
}

// Runs of one log not cut by the spans it dropped, appended to the series.
struct RunTally {
  double t_offset = 0.0;  // where the next log starts on the series' time axis [s]
  std::size_t dropped = 0;
  double dropped_s = 0.0;
};

void add_haptic_runs(const std::vector<HapticTick>& ticks, double dt, const LoadOptions& opt, HapticSeries& out,
                     RunTally& tally) {
  const double t_log0 = ticks.front().t;
  // Runs between stalls: a stalled loop integrated an interval with stale inputs.
  std::size_t a = 0;
  for (std::size_t e = 1; e <= ticks.size(); ++e) {
    if (e < ticks.size() && ticks[e].t - ticks[e - 1].t <= opt.stall_s) continue;
    // Run [a, e). State samples k in [a+1, e-1] live at t_{k-1}; over the interval into
    // sample k+1 the device integrated the feedback of tick k and the human wrench the
    // step produced, logged at tick k+1 (backward Euler: the wrench at the step's end).
    std::vector<double> tau;
    std::vector<Vec6> V, tH, tF;
    for (std::size_t k = a + 1; k < e; ++k) {
      tau.push_back(ticks[k - 1].t);
      V.push_back(ticks[k].V);
      if (k + 1 < e) {
        const Mat3 Rt = ticks[k].R.transpose();
        Vec6 fb_H;
        fb_H << Rt * ticks[k].fb_M.head<3>(), Rt * ticks[k].fb_M.tail<3>();
        tH.push_back(ticks[k + 1].tau_H);
        tF.push_back(fb_H);
      }
    }
    const Resampled r = opt.tick_steps ? on_ticks(tau, V, tH, tF) : resample(tau, {&V}, {&tH, &tF}, dt);
    const double len = r.tau.empty() ? 0.0 : r.tau.back() - r.tau.front();
    if (len >= opt.min_run_s) {
      if (!out.data.V_H.empty()) out.data.breaks.push_back(out.data.V_H.size());
      for (std::size_t j = 0; j < r.tau.size(); ++j) {
        out.t.push_back(tally.t_offset + r.tau[j] - t_log0);
        out.data.V_H.push_back(r.states[0][j]);
        out.data.tau_H.push_back(r.inputs[0][j]);
        out.data.tau_fb.push_back(r.inputs[1][j]);
        if (opt.tick_steps) out.data.h.push_back(r.h[j]);
      }
    } else if (!tau.empty()) {
      ++tally.dropped;
      tally.dropped_s += len;
    }
    a = e;
  }
  tally.t_offset += ticks.back().t - t_log0 + 1.0;
}

struct VehicleTick {
  double t;
  Vec6 e_pose, e_twist, tau_ext, twist;  // twist: [v in W; w in S]
  Mat3 R;
  bool track;
};

std::vector<VehicleTick> vehicle_ticks(const LogContents& raw, const LoadOptions& opt, VehicleSeries& out,
                                       std::vector<std::vector<std::int64_t>>& stamps) {
  const auto& ep = raw.streams->error_pose;
  const auto& et = raw.streams->error_twist;
  const auto& tw = raw.streams->vehicle_twist;
  const auto& contact = raw.streams->contact;
  const auto& pose = raw.streams->vehicle_pose;
  const auto& mode = raw.streams->mode;
  require_channels(raw, vehicle_channels(), haptic_channels(), "vehicle", "station");
  if (raw.torn) out.notes.push_back(torn_note(raw));
  auto join = [&](std::size_t k, std::int64_t s) -> std::optional<VehicleTick> {
    const auto *a = et.find(k, s);
    const auto *b = tw.find(k, s);
    const auto *c = contact.find(k, s);
    const auto *p = pose.find(k, s);
    const auto *md = mode.find(k, s);
    if (!a || !b || !c || !p || !md) return std::nullopt;
    return VehicleTick{s * 1e-9, pose_error(ep.value[k]), vec6(a->twist), vec6(c->wrench), vec6(b->twist),
                       rotation(*p), md->mode == 1};
  };
  return join_ticks<VehicleTick>(raw, ep.stamp, join, "vehicle ticks", opt, out.notes, out.timing, stamps);
}

// The steps of one track run [a, e), as samples of the impedance law. State samples k in
// [a+1, e-1] live at t_{k-1} (the first interval of a run may follow a stall or a hold: it is
// skipped). The step k -> k+1 lasts the tick interval before it and is explicit: the error
// and the external wrench of tick k act over it. The kinematic offsets are defined per step
// so that, with the logged states, the plant's semi-implicit Euler law holds exactly
// (identify::ImpedanceData):
//   e_v(k+1) - e_v(k) = h ((tau_ext - D e_v - K e_p)(k) / M - c),
//   e_p(k+1) - e_p(k) = h (e_v(k+1) - b).
Resampled vehicle_run(const std::vector<VehicleTick>& ticks, std::size_t a, std::size_t e, double dt) {
  std::vector<double> tau;
  std::vector<Vec6> ep, et, tx, bb, cc;
  for (std::size_t k = a + 1; k < e; ++k) {
    tau.push_back(ticks[k - 1].t);
    ep.push_back(ticks[k].e_pose);
    et.push_back(ticks[k].e_twist);
    if (k + 1 == e) break;
    const double h = ticks[k].t - ticks[k - 1].t;
    const VehicleTick& x = ticks[k];
    const VehicleTick& y = ticks[k + 1];
    Vec6 acc_S;  // the vehicle's own acceleration [a; alpha] in S
    acc_S << x.R.transpose() * (y.twist.head<3>() - x.twist.head<3>()) / h,
        (y.twist.tail<3>() - x.twist.tail<3>()) / h;
    tx.push_back(x.tau_ext);
    cc.push_back(acc_S - (y.e_twist - x.e_twist) / h);
    bb.push_back(y.e_twist - (y.e_pose - x.e_pose) / h);
  }
  return resample(tau, {&ep, &et}, {&tx, &bb, &cc}, dt);
}

void add_vehicle_runs(const std::vector<VehicleTick>& ticks, double dt, const LoadOptions& opt,
                      VehicleSeries& out, RunTally& tally, double& track_s, double& hold_s) {
  const double t_log0 = ticks.front().t;
  for (std::size_t k = 1; k < ticks.size(); ++k)
    (ticks[k].track ? track_s : hold_s) += ticks[k].t - ticks[k - 1].t;
  // Runs: consecutive track-mode ticks without a stall. The mode of tick k decides the
  // error that drives the step k -> k+1, so a sample needs track at k and k+1.
  std::size_t a = 0;
  while (a < ticks.size()) {
    if (!ticks[a].track) {
      ++a;
      continue;
    }
    std::size_t e = a + 1;
    while (e < ticks.size() && ticks[e].track && ticks[e].t - ticks[e - 1].t <= opt.stall_s) ++e;
    const Resampled r = vehicle_run(ticks, a, e, dt);
    const double len = r.tau.empty() ? 0.0 : r.tau.back() - r.tau.front();
    if (len >= opt.min_run_s) {
      if (!out.data.e_pose.empty()) out.data.breaks.push_back(out.data.e_pose.size());
      for (std::size_t j = 0; j < r.tau.size(); ++j) {
        out.t.push_back(tally.t_offset + r.tau[j] - t_log0);
        out.data.e_pose.push_back(r.states[0][j]);
        out.data.e_twist.push_back(r.states[1][j]);
        out.data.tau_ext.push_back(r.inputs[0][j]);
        if (opt.kinematic_offsets) {
          out.data.pose_rate_offset.push_back(r.inputs[1][j]);
          out.data.twist_rate_offset.push_back(r.inputs[2][j]);
        }
      }
      out.track_samples += r.tau.size();
    } else if (e > a + 1) {
      ++tally.dropped;
      tally.dropped_s += len;
    }
    a = e;
  }
  tally.t_offset += ticks.back().t - t_log0 + 1.0;
}

}  // namespace

HapticSeries load_haptic(const std::vector<const LogContents*>& contents, const LoadOptions& opt) {
  std::vector<std::vector<HapticTick>> logs;
  std::vector<std::vector<std::int64_t>> stamps;
  HapticSeries out;
  for (const LogContents* log : contents) logs.push_back(haptic_ticks(*log, opt, out, stamps));
  const double dt = choose_dt(stamps, opt.dt);
  out.data.dt = dt;
  RunTally tally;
  for (const auto& ticks : logs) add_haptic_runs(ticks, dt, opt, out, tally);
  if (tally.dropped)
    out.notes.push_back("haptic: dropped " + std::to_string(tally.dropped) + " run(s) between stalls shorter than " +
                        fmt(opt.min_run_s, 1) + " s (" + fmt(tally.dropped_s, 2) + " s in all)");
  out.notes.push_back(timing_note("haptic", out.timing, opt.tick_steps ? 0.0 : dt));
  out.notes.push_back(rms_note("haptic: input tau_H + tau_fb [N; N m]", out.data.tau_H, &out.data.tau_fb));
  if (out.data.V_H.empty())
    throw std::runtime_error("haptic: no run of at least " + fmt(opt.min_run_s, 1) + " s without a stall in the logs");
  return out;
}

VehicleSeries load_vehicle(const std::vector<const LogContents*>& contents, const LoadOptions& opt) {
  std::vector<std::vector<VehicleTick>> logs;
  std::vector<std::vector<std::int64_t>> stamps;
  VehicleSeries out;
  for (const LogContents* log : contents) logs.push_back(vehicle_ticks(*log, opt, out, stamps));
  const double dt = choose_dt(stamps, opt.dt);
  out.data.dt = dt;
  RunTally tally;
  double track_s = 0.0, hold_s = 0.0;
  for (const auto& ticks : logs) add_vehicle_runs(ticks, dt, opt, out, tally, track_s, hold_s);
  out.hold_samples = static_cast<std::size_t>(std::llround(hold_s / dt));
  out.notes.push_back("vehicle: track mode " + fmt(track_s, 1) + " s, hold " + fmt(hold_s, 1) +
                      " s (hold spans are not used)");
  if (tally.dropped)
    out.notes.push_back("vehicle: dropped " + std::to_string(tally.dropped) + " track run(s) shorter than " +
                        fmt(opt.min_run_s, 1) + " s (" + fmt(tally.dropped_s, 2) + " s in all)");
  out.notes.push_back(timing_note("vehicle", out.timing, dt));
  {
    std::size_t contact = 0;
    for (const auto& w : out.data.tau_ext) contact += w.head<3>().norm() > 0.5 ? 1 : 0;
    out.notes.push_back(rms_note("vehicle: input tau_ext [N; N m]", out.data.tau_ext) + "; |f| > 0.5 N on " +
                        fmt(100.0 * contact / std::max<std::size_t>(1, out.data.tau_ext.size()), 1) +
                        " % of the samples");
    if (!out.data.twist_rate_offset.empty())
      out.notes.push_back(rms_note("vehicle: reference acceleration offset c [m/s^2; rad/s^2]",
                                   out.data.twist_rate_offset));
  }
  if (out.data.e_pose.empty())
    throw std::runtime_error("vehicle: no track-mode run of at least " + fmt(opt.min_run_s, 1) +
                             " s in the logs (track " + fmt(track_s, 1) + " s, hold " + fmt(hold_s, 1) +
                             " s): was the vehicle armed?");
  return out;
}

}  // namespace teleop::identify_tool

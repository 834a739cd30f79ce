#include "summary.hpp"

#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "config/yaml_map.hpp"
#include "link_summary.hpp"

namespace teleop::service {
namespace {

// --- the field lists (one per struct, walked by the writer and the reader) ----------------

template <class V>
void visit(V& v, Quantiles& q) {
  v.field("n", q.n);
  v.field("p50", q.p50);
  v.field("p99", q.p99);
  v.field("p99_9", q.p999);
  v.field("max", q.max);
}

template <class V>
void visit(V& v, LoopSummary& l) {
  v.field("cycles", l.cycles);
  v.field("overruns", l.overruns);
  v.field("missed", l.missed);
  v.section("period_jitter_us", l.period_jitter_us);
  v.section("wake_late_us", l.wake_late_us);
  v.section("step_us", l.step_us);
}

template <class V>
void visit(V& v, runtime::InboxCounts& c) {
  for (std::size_t i = 0; i < c.by_verdict.size(); ++i)
    v.field(safety::to_string(static_cast<safety::Verdict>(i)), c.by_verdict[i]);
  v.field("queue_overflow", c.queue_overflow);
  v.field("writer_sessions", c.writer_sessions);
  v.field("deadline_missed", c.deadline_missed);
  v.field("vendor_rejected", c.vendor_rejected);
}

template <class V>
void visit(V& v, link::ImpairmentCounters& c) {
  v.field("offered", c.offered);
  v.field("delivered", c.delivered);
  v.field("dropped_loss", c.dropped_loss);
  v.field("dropped_outage", c.dropped_outage);
  v.field("dropped_overflow", c.dropped_overflow);
  v.field("duplicated", c.duplicated);
  v.field("reordered", c.reordered);
  v.field("out_of_order", c.out_of_order);
  v.field("schedule_start_ns", c.schedule_start_ns);
  v.field("scheduled", c.scheduled);
  v.field("delay_sum_s", c.delay_sum_s);
  v.field("delay_max_s", c.delay_max_s);
}

template <class V>
void visit(V& v, devices::DeviceReport& d) {
  v.field("backend", d.backend);
  v.field("renders_force", d.renders_force);
  v.field("faults", d.faults);
  v.figures("figures", d.figures);
}

template <class V>
void visit(V& v, SecurityPeers& p) {
  v.field("discovered", p.discovered);
  v.field("authenticated", p.authenticated);
  v.field("failed", p.failed);
}

template <class V>
void visit(V& v, DelayScalingSummary& d) {
  v.field("enabled", d.enabled);
  v.field("rtt_estimate_s", d.rtt_estimate_s);
  v.field("scale", d.scale);
  v.field("min_scale_armed", d.min_scale_armed);
  v.field("rejected", d.rejected);
}

template <class V>
void visit(V& v, ArmingSummary& a) {
  v.field("status", a.status);
  v.field("first_request_s", a.first_request_s);
  v.field("first_arm_s", a.first_arm_s);
  v.field("first_track_s", a.first_track_s);
  v.field("cycles_waiting_for_echo", a.cycles_waiting_for_echo);
}

template <class V>
void visit(V& v, Resources& r) {
  v.field("cpu_s", r.cpu_s);
  v.field("wall_s", r.wall_s);
  v.field("peak_rss_mb", r.peak_rss_mb);
}

template <class V>
void visit(V& v, StationSummary& s) {
  v.field("vehicle_id", s.vehicle_id);
  v.section("loop", s.loop);
  v.section("rtt_us", s.rtt_us);
  v.section("feedback", s.feedback);
  v.section("state", s.state);
  v.field("references_sent", s.references_sent);
  v.field("arms", s.arms);
  v.section("arming", s.arming);
  v.field("device_faults", s.device_faults);
  v.field("max_contact_force_N", s.max_contact_force_N);
  v.field("tool_known", s.tool_known);
  v.array("tool_r_ST_S", s.tool_r_ST_S);
  v.array("coupling_ratio", s.coupling_ratio);
  v.field("coupling_mean", s.coupling_mean);
  v.section("delay_scaling", s.delay_scaling);
  v.section("link_reference", s.link_reference);
  v.section("device", s.device);
  v.section("security", s.security);
  v.section("resources", s.resources);
  v.field("recording", s.recording);
}

template <class V>
void visit(V& v, VehicleSummary& s) {
  v.field("vehicle_id", s.vehicle_id);
  v.section("loop", s.loop);
  v.section("reference", s.reference);
  v.field("tracking", s.tracking);
  v.field("anchor", s.anchor);
  v.field("holds", s.holds);
  v.field("reference_timeouts", s.reference_timeouts);
  v.field("platform_faults", s.platform_faults);
  v.field("max_contact_force_N", s.max_contact_force_N);
  v.field("max_pitch_in_contact_deg", s.max_pitch_in_contact_deg);
  v.field("max_attitude_error_in_contact_deg", s.max_attitude_error_in_contact_deg);
  v.field("passivity_on", s.passivity_on);
  v.field("passivity_dissipated_J", s.passivity_dissipated_J);
  v.field("passivity_max_drift_m", s.passivity_max_drift_m);
  v.field("passivity_max_drift_rad", s.passivity_max_drift_rad);
  v.field("feedback_sent", s.feedback_sent);
  v.field("state_sent", s.state_sent);
  v.section("link_feedback", s.link_feedback);
  v.section("platform", s.platform);
  v.section("security", s.security);
  v.section("resources", s.resources);
  v.field("recording", s.recording);
}

// --- YAML writer and strict reader --------------------------------------------------------

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

class Writer {
 public:
  std::ostringstream out;
  template <class T>
  void field(const std::string& k, const T& value) {
    line(k) << text(value) << '\n';
  }
  template <class T>
  void section(const std::string& k, T& value) {
    line(k) << '\n';
    ++depth_;
    visit(*this, value);
    --depth_;
  }
  template <std::size_t N>
  void array(const std::string& k, const std::array<double, N>& a) {
    line(k) << '[';
    for (std::size_t i = 0; i < N; ++i) out << (i ? ", " : "") << config::format_number(a[i]);
    out << "]\n";
  }
  void figures(const std::string& k, const std::vector<std::pair<std::string, double>>& f) {
    line(k) << (f.empty() ? "{}" : "") << '\n';
    ++depth_;
    for (const auto& [name, value] : f) field(name, value);
    --depth_;
  }

 private:
  std::ostream& line(const std::string& k) { return out << std::string(2 * depth_, ' ') << quote(k) << ": "; }
  static std::string text(double v) { return config::format_number(v); }
  static std::string text(bool v) { return v ? "true" : "false"; }
  static std::string text(const std::string& v) { return quote(v); }
  template <class I>
  static std::string text(I v) { return std::to_string(v); }
  int depth_ = 0;
};

class Reader {
 public:
  explicit Reader(const config::Map& m) : m_(m) {}
  template <class T>
  void field(const std::string& k, T& value) {
    if constexpr (std::is_same_v<T, std::uint64_t> || std::is_same_v<T, std::uint32_t> || std::is_same_v<T, bool> ||
                  std::is_same_v<T, double> || std::is_same_v<T, std::string> || std::is_same_v<T, std::int64_t>)
      value = m_.required<T>(k);
    else
      value = static_cast<T>(m_.required<std::uint64_t>(k));
  }
  template <class T>
  void section(const std::string& k, T& value) {
    Reader child(m_.child(k));
    visit(child, value);
  }
  template <std::size_t N>
  void array(const std::string& k, std::array<double, N>& a) {
    const auto v = m_.required_vector(k, N);
    for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
  }
  void figures(const std::string& k, std::vector<std::pair<std::string, double>>& f) {
    const auto m = m_.optional_child(k);
    if (!m) return;
    for (const auto& name : m->keys()) f.emplace_back(name, m->required<double>(name));
  }

 private:
  config::Map m_;
};

template <class S>
void write_file(const std::string& path, const S& s) {
  Writer w;
  visit(w, const_cast<S&>(s));  // the writer only reads
  std::ofstream f(path);
  f << w.out.str();
  if (!f) throw std::runtime_error(path + ": cannot write the summary");
}

template <class S>
S read_file(const std::string& path) {
  const config::Map m = config::Map::load_file(path);
  S s;
  Reader r(m);
  visit(r, s);
  m.finish();
  return s;
}

// --- the printed lines --------------------------------------------------------------------

std::string loop_line(const LoopSummary& l) {
  char buf[320];
  const double pct = l.cycles ? 100.0 * static_cast<double>(l.overruns) / static_cast<double>(l.cycles) : 0.0;
  std::snprintf(buf, sizeof buf,
                "cycles=%llu period_jitter_us p50=%.0f p99=%.0f p99.9=%.0f max=%.0f | wake_late_us p99.9=%.0f | "
                "step_us p99.9=%.0f | overruns=%llu (%.4f%%) missed=%llu",
                static_cast<unsigned long long>(l.cycles), l.period_jitter_us.p50, l.period_jitter_us.p99,
                l.period_jitter_us.p999, l.period_jitter_us.max, l.wake_late_us.p999, l.step_us.p999,
                static_cast<unsigned long long>(l.overruns), pct, static_cast<unsigned long long>(l.missed));
  return buf;
}

std::string security_line(const SecurityPeers& p) {
  return "peers discovered=" + std::to_string(p.discovered) + " authenticated=" + std::to_string(p.authenticated) +
         " failed=" + std::to_string(p.failed);
}

std::string resources_line(const Resources& r) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "cpu=%.1f s (%.1f %% of one core over %.1f s) peak_rss=%.1f MB", r.cpu_s,
                r.cpu_percent(), r.wall_s, r.peak_rss_mb);
  return buf;
}

std::string device_line(const devices::DeviceReport& d) {
  std::string s = d.backend + (d.renders_force ? "" : " (renders no force: unilateral)") +
                  " faults=" + std::to_string(d.faults);
  for (const auto& [name, value] : d.figures) s += " " + name + "=" + config::format_number(value);
  return s;
}

unsigned long long u(std::uint64_t v) { return static_cast<unsigned long long>(v); }

}  // namespace

Quantiles quantiles_of(const stats::LogHistogram& h) {
  return {h.count(), h.percentile(0.5), h.percentile(0.99), h.percentile(0.999), h.max()};
}

Resources process_resources(double wall_s) {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  Resources r;
  r.cpu_s = static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  r.wall_s = wall_s;
  r.peak_rss_mb = static_cast<double>(u.ru_maxrss) / 1024.0;
  return r;
}

void print(std::FILE* out, const StationSummary& s) {
  static const char* kAxes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  std::fprintf(out, "station: loop %s\n", loop_line(s.loop).c_str());
  std::fprintf(out, "station: rtt_us n=%llu p50=%.0f p99=%.0f max=%.0f\n", u(s.rtt_us.n), s.rtt_us.p50,
               s.rtt_us.p99, s.rtt_us.max);
  std::fprintf(out, "station: feedback %s\n", s.feedback.summary().c_str());
  std::fprintf(out, "station: state %s\n", s.state.summary().c_str());
  std::fprintf(out, "station: writer sessions feedback=%llu state=%llu\n", u(s.feedback.writer_sessions),
               u(s.state.writer_sessions));
  std::fprintf(out,
               "station: references sent=%llu, arms=%llu, feedback deadline_missed=%llu, device_faults=%llu, "
               "max |f_contact|=%.2f N\n",
               u(s.references_sent), u(s.arms), u(s.feedback.deadline_missed), u(s.device_faults),
               s.max_contact_force_N);
  const ArmingSummary& a = s.arming;
  std::fprintf(out,
               "station: arming status=%s, first request at %.3f s, armed at %.3f s, vehicle tracking at %.3f s, "
               "%llu cycles waiting for the vehicle's echo\n",
               a.status.c_str(), a.first_request_s, a.first_arm_s, a.first_track_s, u(a.cycles_waiting_for_echo));
  std::fprintf(out, "station: off-axis coupling ratio per intended axis (mean over segments):");
  for (int i = 0; i < 6; ++i)
    if (s.coupling_ratio[i] >= 0) std::fprintf(out, " %s=%.3f", kAxes[i], s.coupling_ratio[i]);
  std::fprintf(out, " | mean=%.3f\n", s.coupling_mean);
  const DelayScalingSummary& d = s.delay_scaling;
  std::fprintf(out, "station: delay scaling %s rtt_estimate=%.3f s scale=%.3f min_scale_armed=%.3f rejected=%llu\n",
               d.enabled ? "on" : "off", d.rtt_estimate_s, d.scale, d.min_scale_armed, u(d.rejected));
  std::fprintf(out, "station: link reference %s\n", link_summary(s.link_reference).c_str());
  std::fprintf(out, "station: device %s\n", device_line(s.device).c_str());
  std::fprintf(out, "station: security %s\n", security_line(s.security).c_str());
  std::fprintf(out, "station: resources %s\n", resources_line(s.resources).c_str());
  std::fprintf(out, "station: %s\n", s.recording.c_str());
}

void print(std::FILE* out, const VehicleSummary& s) {
  std::fprintf(out, "vehicle: loop %s\n", loop_line(s.loop).c_str());
  std::fprintf(out, "vehicle: reference %s\n", s.reference.summary().c_str());
  std::fprintf(out, "vehicle: writer sessions reference=%llu\n", u(s.reference.writer_sessions));
  std::fprintf(out,
               "vehicle: mode=%s anchor=%u holds=%llu reference_timeouts=%llu deadline_missed=%llu "
               "platform_faults=%llu max |f_contact|=%.2f N max pitch in contact=%.2f deg (attitude error %.2f deg)\n",
               s.tracking ? "track" : "hold", s.anchor, u(s.holds), u(s.reference_timeouts),
               u(s.reference.deadline_missed), u(s.platform_faults), s.max_contact_force_N,
               s.max_pitch_in_contact_deg, s.max_attitude_error_in_contact_deg);
  if (s.passivity_on)
    std::fprintf(out, "vehicle: passivity dissipated=%.3f J max drift=%.3f m %.3f rad\n", s.passivity_dissipated_J,
                 s.passivity_max_drift_m, s.passivity_max_drift_rad);
  std::fprintf(out, "vehicle: feedback sent=%llu state sent=%llu\n", u(s.feedback_sent), u(s.state_sent));
  std::fprintf(out, "vehicle: link feedback %s\n", link_summary(s.link_feedback).c_str());
  std::fprintf(out, "vehicle: platform %s\n", device_line(s.platform).c_str());
  std::fprintf(out, "vehicle: security %s\n", security_line(s.security).c_str());
  std::fprintf(out, "vehicle: resources %s\n", resources_line(s.resources).c_str());
  std::fprintf(out, "vehicle: %s\n", s.recording.c_str());
}

void write_yaml(const std::string& path, const StationSummary& s) { write_file(path, s); }
void write_yaml(const std::string& path, const VehicleSummary& s) { write_file(path, s); }
StationSummary read_station_summary(const std::string& path) { return read_file<StationSummary>(path); }
VehicleSummary read_vehicle_summary(const std::string& path) { return read_file<VehicleSummary>(path); }

}  // namespace teleop::service

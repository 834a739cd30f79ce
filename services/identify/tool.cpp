#include "tool.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "config/fields.hpp"
#include "config/yaml_map.hpp"
#include "control/impedance_fields.hpp"
#include "identify/identify.hpp"
#include "sim/haptic_arm_fields.hpp"
#include "log_series.hpp"

namespace teleop::identify_tool {
namespace {

using identify::AxisResult;
using identify::IdentificationResult;
using identify::ParameterEstimate;
using identify::Side;

constexpr const char* kAxes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

struct BadArguments : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Cli {
  std::vector<std::string> logs;
  SideChoice side = SideChoice::kAuto;
  std::string out, figure, csv, python;
  std::vector<std::string> compare;
  double segment_s = 3.0;
  int bootstrap = 400;
  int threads = 2;
  double dt = 0.0;
  double device_substep_s = 0.001;
  bool quiet = false;
  bool kinematic_offsets = true;
};

// A number in [lo, hi] ((lo, hi] when `lo_open`); NaN and text are refused, naming the value.
CLI::Validator within(double lo, double hi, bool lo_open = false) {
  std::ostringstream os;
  os << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
  const std::string range = os.str();
  return CLI::Validator(
      [=](std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0') return "'" + v + "' is not a number";
        return (lo_open ? x > lo : x >= lo) && x <= hi ? "" : "'" + v + "' must be in " + range;
      },
      "in " + range);
}

// "haptic.admittance.{M,D}": where a side's values sit, from its parameter list.
std::string config_keys_text(Side side);

void add_options(CLI::App& app, Cli& c, std::string& side, bool& no_offsets) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // given twice: the last wins
  app.add_option("LOG.mcap", c.logs, "station and/or vehicle session logs")
      ->required()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--side", side, "auto (from the channels of each log) | haptic | vehicle | both")
      ->check(CLI::IsMember({"auto", "haptic", "vehicle", "both"}))
      ->capture_default_str();
  app.add_option("--out", c.out,
                 "identified values under the config keys " + config_keys_text(Side::kAdmittance) + " and " +
                     config_keys_text(Side::kImpedance) +
                     " (only sides whose six axes are identified); each side also alone in FILE.station.yaml / "
                     "FILE.vehicle.yaml (overlays)")
      ->type_name("FILE.yaml");
  app.add_option("--figure", c.figure, "measured vs simulated response per axis (python3 + matplotlib)")
      ->type_name("FILE.png");
  app.add_option("--csv", c.csv, "the same data as CSV (written next to the figure if not given)")
      ->type_name("FILE.csv");
  app.add_option("--compare", c.compare, "a station/vehicle config whose values to show beside the identified ones")
      ->type_name("FILE")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  app.add_option("--segment", c.segment_s, "simulated segment length [s]")
      ->type_name("S")
      ->check(within(0.5, 60))
      ->capture_default_str();
  app.add_option("--bootstrap", c.bootstrap, "segment bootstrap replicates for the 95 % interval (0 = covariance)")
      ->type_name("N")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return v == "1" || (!v.empty() && v[0] == '-') ? "'" + v + "' must be 0 (off) or >= 2" : "";
          },
          "0 or >= 2"))
      ->capture_default_str();
  app.add_option("--threads", c.threads, "worker threads, axes in parallel")
      ->type_name("N")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--dt", c.dt, "resampling period [s] (default: the median loop period)")
      ->type_name("S")
      ->check(within(0, 0.1, true));
  app.add_option("--device-substep", c.device_substep_s,
                 "longest single step the haptic device takes within a tick [s] (the simulated device's; 0 = one "
                 "step per tick)")
      ->type_name("S")
      ->check(within(0, 0.1))
      ->capture_default_str();
  app.add_flag("--no-kinematic-offsets", no_offsets,
               "vehicle: fit eq. (3) on the error rates alone (shows the bias of ignoring the reference's "
               "acceleration)");
  app.add_option("--python", c.python, "interpreter for the figure (default: /usr/bin/python3, then python3)")
      ->type_name("EXE");
  app.add_flag("--quiet", c.quiet, "no progress on stderr");
}

CLI::App make_app() {
  return CLI::App(
      "teleop-identify: identify the rendered haptic admittance (eq. 2: M_adm, D_adm) and the\n"
      "vehicle impedance (eq. 3: M_v, D_v, K_v) from recorded station and/or vehicle logs.",
      "teleop-identify");
}

constexpr const char* kFooter =
    "Several logs are joined without a segment across a join; the vehicle side uses track-mode\n"
    "spans only. A torn log (recording cut off) is used up to its last complete record.\n"
    "Exit codes: 0 ok, 2 bad arguments, 1 bad or insufficient data (missing, wrong side, too\n"
    "short, an axis not excited / not identifiable).";

// Throws BadArguments naming the bad option; `help` is set (and nothing checked) on --help.
Cli parse(const std::vector<std::string>& args, bool& help) {
  Cli c;
  std::string side = "auto";
  bool no_offsets = false;
  CLI::App app = make_app();
  add_options(app, c, side, no_offsets);
  help = false;
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    help = true;
    return c;
  } catch (const CLI::ParseError& e) {
    throw BadArguments(e.what());
  }
  c.side = side == "haptic" ? SideChoice::kHaptic
           : side == "vehicle" ? SideChoice::kVehicle
           : side == "both"    ? SideChoice::kBoth
                               : SideChoice::kAuto;
  c.kinematic_offsets = !no_offsets;
  return c;
}

// Configured values to compare with, from station / vehicle configs (any file with the keys).
// The configured values of one side under the keys of its parameter list (M, D, K).
using Configured = std::map<std::string, identify::Vec6>;
struct Reference {
  Configured haptic, vehicle;
};

// The keys of a side's parameter list in list order (M, D[, K]), from its Collector.
std::vector<std::string> parameter_keys(Side side) {
  std::vector<std::pair<std::string, std::vector<double>>> rows;
  config::Collector collect(rows);
  if (side == Side::kImpedance) {
    control::ImpedanceParams p;
    control::impedance_fields(collect, p);
  } else {
    sim::AdmittanceParams p;
    sim::fields(collect, p);
  }
  std::vector<std::string> keys;
  for (const auto& r : rows) keys.push_back(r.first);
  return keys;
}

const char* const* section_of(Side side) {
  return side == Side::kImpedance ? control::kImpedanceSection : sim::kAdmittanceSection;
}

std::string config_keys_text(Side side) {
  std::string keys;
  for (const std::string& k : parameter_keys(side)) keys += (keys.empty() ? "" : ",") + k;
  return std::string(section_of(side)[0]) + "." + section_of(side)[1] + ".{" + keys + "}";
}

// The side's section of `root`, if there: its keys must be those of the side's list.
bool read_configured(const config::Map& root, Side side, Configured& out) {
  const char* const* section = section_of(side);
  const auto outer = root.optional_child(section[0]);
  const auto inner = outer ? outer->optional_child(section[1]) : std::nullopt;
  if (!inner) return false;
  for (const std::string& key : parameter_keys(side)) {
    if (!inner->has(key)) continue;
    const std::vector<double> v = inner->required_vector(key, 6);
    out[key] = identify::Vec6(Eigen::Map<const identify::Vec6>(v.data()));
  }
  inner->finish();
  return true;
}

// Strict: within the sections read, every key must be one of the side's list; an unknown
// key is reported as unknown (a config's other sections are the services' business).
void load_reference(const std::string& file, Reference& ref) {
  const config::Map root = config::Map::load_file(file);
  const bool haptic = read_configured(root, Side::kAdmittance, ref.haptic);
  const bool vehicle = read_configured(root, Side::kImpedance, ref.vehicle);
  if (!haptic && !vehicle) {
    const char* const* a = section_of(Side::kAdmittance);
    const char* const* i = section_of(Side::kImpedance);
    throw std::runtime_error(file + ": has neither '" + a[0] + "." + a[1] + "' nor '" + i[0] + "." + i[1] +
                             "' to compare with");
  }
}

// Progress on stderr: one updating line on a terminal, a line per axis otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter(std::ostream& err, bool quiet) : err_(err), quiet_(quiet), tty_(isatty(2) != 0) {}
  void operator()(const identify::Progress& p) {
    if (quiet_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    const bool new_axis = p.axis != last_axis_ || p.side != last_side_;
    if (!new_axis && now - last_ < std::chrono::milliseconds(tty_ ? 100 : 1000)) return;
    last_ = now;
    last_axis_ = p.axis;
    last_side_ = p.side;
    std::ostringstream os;
    os << "identify: " << (p.side == Side::kImpedance ? "vehicle" : "haptic ") << " axis " << std::setw(5)
       << kAxes[p.axis] << "  fit  iteration " << p.iteration << "  cost " << std::scientific << std::setprecision(3) << p.cost;
    if (tty_) {
      err_ << "\r" << std::left << std::setw(90) << os.str() << std::right << std::flush;
    } else if (new_axis) {
      err_ << os.str() << "\n";
    }
  }
  void done() {
    if (!quiet_ && tty_) err_ << "\r" << std::string(90, ' ') << "\r" << std::flush;
  }

 private:
  std::ostream& err_;
  bool quiet_, tty_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
  int last_axis_ = -1;
  Side last_side_ = Side::kAdmittance;
};

std::string cell(double v, int digits = 5) {
  std::ostringstream os;
  os << std::setw(std::max(10, digits + 7)) << std::setprecision(digits) << v;
  return os.str();
}

// Significant digits that resolve a row's interval: its half-width shows in the last two
// digits, so whether a configured value lies inside can be read off the table.
int row_digits(const ParameterEstimate& e) {
  const double half = 0.5 * (e.ci95_high - e.ci95_low);
  if (!(half > 0) || !std::isfinite(half) || !std::isfinite(e.value)) return 5;
  const double mag = std::max(std::abs(e.value), half);
  return std::clamp(static_cast<int>(std::ceil(std::log10(mag / half))) + 2, 5, 15);
}

void print_table(std::ostream& out, const IdentificationResult& r, const Reference& ref) {
  const bool imp = r.side == Side::kImpedance;
  const std::vector<std::string> keys = parameter_keys(r.side);  // the parameters' names: M, D[, K]
  const Configured& configured = imp ? ref.vehicle : ref.haptic;
  out << (imp ? "vehicle impedance, eq. (3)  [M: kg | kg m^2, D: N s/m | N m s/rad, K: N/m | N m/rad]"
              : "haptic admittance, eq. (2)  [M: kg | kg m^2, D: N s/m | N m s/rad]")
      << "\n  95 % interval: " << (r.bootstrap_used ? "segment bootstrap" : "covariance")
      << "; each row printed with the digits that resolve its interval\n";
  out << "  axis   par  value  std err  ci95 low  ci95 high  configured  error %  inside  nrmse\n";
  for (int i = 0; i < 6; ++i) {
    const AxisResult& a = r.axes[i];
    if (!a.identifiable) {
      out << "  " << std::left << std::setw(6) << kAxes[i] << std::right << " " << a.reason << "\n";
      continue;
    }
    const ParameterEstimate* est[3] = {&a.M, &a.D, &a.K};
    for (std::size_t p = 0; p < keys.size(); ++p) {
      const ParameterEstimate& e = *est[p];
      const int d = row_digits(e);
      out << "  " << std::left << std::setw(6) << (p == 0 ? kAxes[i] : "") << std::right << " " << keys[p] << " "
          << cell(e.value, d) << " " << cell(e.std_error, 3) << "  " << cell(e.ci95_low, d) << " "
          << cell(e.ci95_high, d);
      if (const auto it = configured.find(keys[p]); it != configured.end()) {
        const double c = it->second(i);
        const bool inside = c >= e.ci95_low && c <= e.ci95_high;
        out << "  " << cell(c, d) << "  " << std::setw(9) << std::fixed << std::setprecision(4)
            << 100.0 * (e.value - c) / c << std::defaultfloat << "  " << std::setw(6) << (inside ? "yes" : "NO");
      } else {
        out << "  " << std::setw(10) << "-" << "  " << std::setw(9) << "-" << "  " << std::setw(6) << "-";
      }
      if (p == 0) out << "  " << std::setprecision(4) << a.nrmse;
      out << "\n";
    }
  }
  out << "  fit time " << std::fixed << std::setprecision(2) << r.fit_seconds << " s (axes summed, bootstrap excluded)\n"
      << std::defaultfloat;
}

// Simulates the identified model per segment from the measured initial state (the fit's own
// output-error view), for the figure: the discrete laws of identify.hpp, inputs held over
// each interval.
std::vector<identify::Vec6> simulate_haptic(const HapticSeries& s, const IdentificationResult& r, double seg_s) {
  const auto& d = s.data;
  const std::size_t n = d.V_H.size(), seg = static_cast<std::size_t>(std::llround(seg_s / d.dt));
  std::vector<identify::Vec6> y(n, identify::Vec6::Constant(std::nan("")));
  std::vector<std::size_t> starts = d.breaks;
  for (int i = 0; i < 6; ++i) {
    if (!r.axes[i].identifiable) continue;
    const double m = r.axes[i].M.value, dd = r.axes[i].D.value;
    double v = 0.0;
    std::size_t next_break = 0, since = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const bool brk = k == 0 || (next_break < starts.size() && starts[next_break] == k) || since >= seg;
      if (next_break < starts.size() && starts[next_break] == k) ++next_break;
      if (brk) {
        v = d.V_H[k](i);
        since = 0;
      }
      y[k](i) = v;
      ++since;
      v = (m * v + d.dt * (d.tau_H[k](i) + d.tau_fb[k](i))) / (m + d.dt * dd);
    }
  }
  return y;
}

// "<dir>/x.yaml" -> "<dir>/x.<side>.yaml".
std::string side_path(const std::string& out, const std::string& side) {
  const auto dot = out.rfind('.');
  const auto slash = out.rfind('/');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_ext ? out.substr(0, dot) : out) + "." + side + ".yaml";
}

bool write_text(const std::string& path, const std::string& text, std::ostream& out, std::ostream& err) {
  std::ofstream f(path);
  f << text;
  if (!f) {
    err << "teleop-identify: cannot write '" << path << "'\n";
    return false;
  }
  out << "wrote " << path << "\n";
  return true;
}

// --out FILE: both sides' values under their config keys, and each side alone beside it
// (FILE.station.yaml, FILE.vehicle.yaml), ready as a --config overlay of that service.
bool write_outputs(const std::string& path, const IdentificationResult* haptic, const IdentificationResult* vehicle,
                   std::ostream& out, std::ostream& err) {
  std::string all;
  bool ok = true;
  for (const auto& [r, side] : {std::pair{haptic, "station"}, std::pair{vehicle, "vehicle"}}) {
    if (!r) continue;
    try {
      const std::string text = identify::to_yaml(*r);
      all += text;
      ok = write_text(side_path(path, side), text, out, err) && ok;
    } catch (const std::exception& e) {
      err << "teleop-identify: " << path << ": " << e.what() << "\n";
    }
  }
  return all.empty() || (write_text(path, all, out, err) && ok);
}

std::vector<identify::Vec6> simulate_vehicle(const VehicleSeries& s, const IdentificationResult& r, double seg_s) {
  const auto& d = s.data;
  const std::size_t n = d.e_pose.size(), seg = static_cast<std::size_t>(std::llround(seg_s / d.dt));
  const bool off = !d.twist_rate_offset.empty();
  std::vector<identify::Vec6> y(n, identify::Vec6::Constant(std::nan("")));
  for (int i = 0; i < 6; ++i) {
    if (!r.axes[i].identifiable) continue;
    const double m = r.axes[i].M.value, dd = r.axes[i].D.value, kk = r.axes[i].K.value;
    auto in = [&](std::size_t k, int which) {
      if (which == 0) return d.tau_ext[k](i);
      if (!off) return 0.0;
      return which == 1 ? d.pose_rate_offset[k](i) : d.twist_rate_offset[k](i);
    };
    double p = 0.0, v = 0.0;
    std::size_t next_break = 0, since = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const bool at_break = next_break < d.breaks.size() && d.breaks[next_break] == k;
      if (at_break) ++next_break;
      if (k == 0 || at_break || since >= seg) {
        p = d.e_pose[k](i);
        v = d.e_twist[k](i);
        since = 0;
      }
      y[k](i) = p;
      ++since;
      v += d.dt * ((in(k, 0) - dd * v - kk * p) / m - in(k, 2));
      p += d.dt * (v - in(k, 1));
    }
  }
  return y;
}

// CSV: side, t, axis values measured and simulated (one row per sample, decimated to <= 2 kHz / 4).
void write_csv(const std::string& path, const HapticSeries* hs, const std::vector<identify::Vec6>* hy,
               const VehicleSeries* vs, const std::vector<identify::Vec6>* vy) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << "side,t_s";
  for (const char* a : kAxes) f << ",meas_" << a << ",sim_" << a;
  f << "\n" << std::setprecision(7);
  auto rows = [&](const char* side, const std::vector<double>& t, const std::vector<identify::Vec6>& meas,
                  const std::vector<identify::Vec6>& sim, double dt) {
    const std::size_t step = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(0.004 / dt)));
    for (std::size_t k = 0; k < t.size(); k += step) {
      f << side << "," << t[k];
      for (int i = 0; i < 6; ++i) f << "," << meas[k](i) << "," << sim[k](i);
      f << "\n";
    }
  };
  if (hs) rows("haptic", hs->t, hs->data.V_H, *hy, hs->data.dt);
  if (vs) rows("vehicle", vs->t, vs->data.e_pose, *vy, vs->data.dt);
  if (!f) throw std::runtime_error(path + ": write failed");
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string plot_script() {
  // Installed beside the binary, or in the source tree (build tree runs).
  const char* env = std::getenv("TELEOP_IDENTIFY_PLOT");
  if (env && *env) return env;
#ifdef TELEOP_IDENTIFY_PLOT_SCRIPT
  return TELEOP_IDENTIFY_PLOT_SCRIPT;
#else
  return "plot_fit.py";
#endif
}

// One side's pipeline: load its logs, then fit. Errors become a message (bad data).
template <class Series>
struct SideRun {
  std::optional<Series> series;
  std::optional<IdentificationResult> result;
  std::vector<std::string> notes;
  std::string error;
};

template <class Series, class Load, class Fit>
SideRun<Series> run_side(const std::vector<const LogContents*>& logs, const char* side, const char* samples, Load&& load,
                         Fit&& fit) {
  SideRun<Series> r;
  if (logs.empty()) return r;
  try {
    r.series = load();
    r.notes = r.series->notes;
  } catch (const std::exception& e) {
    r.error = e.what();
    return r;
  }
  try {
    r.result = fit(*r.series);
  } catch (const std::invalid_argument& e) {
    std::ostringstream os;
    os << side << " side (" << r.series->t.size() << " " << samples << ", " << std::fixed << std::setprecision(1)
       << r.series->t.size() * r.series->data.dt << " s): " << e.what();
    r.error = os.str();
  }
  return r;
}

// Every log is read once, all in parallel.
std::vector<LogContents> read_all(const std::vector<std::string>& paths) {
  std::vector<LogContents> logs(paths.size());
  std::vector<std::future<LogContents>> reads;
  for (const auto& path : paths) reads.push_back(std::async(std::launch::async, [&path] { return read_log(path); }));
  for (std::size_t i = 0; i < reads.size(); ++i) logs[i] = reads[i].get();
  return logs;
}

// Which side each log feeds: from its channels, or as --side says. Throws naming a log that
// fits no side, or the side --side both finds no log for.
void assign_sides(const Cli& cli, const std::vector<LogContents>& logs, std::vector<const LogContents*>& haptic_logs,
                  std::vector<const LogContents*>& vehicle_logs) {
  for (const LogContents& info : logs) {
    const bool want_h = cli.side == SideChoice::kHaptic || cli.side == SideChoice::kBoth;
    const bool want_v = cli.side == SideChoice::kVehicle || cli.side == SideChoice::kBoth;
    if (cli.side == SideChoice::kAuto) {
      if (!info.station && !info.vehicle) {
        std::string list;
        for (const auto& c : haptic_channels()) list += " " + c;
        std::string vlist;
        for (const auto& c : vehicle_channels()) vlist += " " + c;
        throw std::runtime_error(info.path + ": neither a station log (needs" + list +
                                 ") nor a vehicle log (needs" + vlist + ")");
      }
      if (info.station) haptic_logs.push_back(&info);
      if (info.vehicle) vehicle_logs.push_back(&info);
    } else if (cli.side == SideChoice::kBoth) {
      // Each log feeds the side it holds; a log with neither is named by the loaders.
      if (info.station) haptic_logs.push_back(&info);
      if (info.vehicle) vehicle_logs.push_back(&info);
      if (!info.station && !info.vehicle) haptic_logs.push_back(&info);
    } else {
      if (want_h) haptic_logs.push_back(&info);
      if (want_v) vehicle_logs.push_back(&info);
    }
  }
  if (cli.side == SideChoice::kBoth && (haptic_logs.empty() || vehicle_logs.empty()))
    throw std::runtime_error(std::string("--side both: no ") + (haptic_logs.empty() ? "station" : "vehicle") +
                             " log among the inputs");
}

// Both sides' pipelines, re-timing then fitting, side by side (the sides are independent; the
// threads are split between them).
struct Fits {
  SideRun<HapticSeries> haptic;
  SideRun<VehicleSeries> vehicle;
  double wall = 0.0;  // [s]
};

Fits run_fits(const Cli& cli, const std::vector<const LogContents*>& haptic_logs,
              const std::vector<const LogContents*>& vehicle_logs, std::ostream& err) {
  LoadOptions lo;
  lo.dt = cli.dt;
  lo.min_run_s = cli.segment_s;
  lo.kinematic_offsets = cli.kinematic_offsets;
  ProgressPrinter progress(err, cli.quiet);
  const bool both = !haptic_logs.empty() && !vehicle_logs.empty();
  identify::Options opt;
  opt.segment_seconds = cli.segment_s;
  opt.bootstrap_samples = cli.bootstrap;
  opt.device_substep_s = cli.device_substep_s;
  opt.num_threads = both ? std::max(1, cli.threads / 2) : cli.threads;
  opt.progress = [&](const identify::Progress& p) { progress(p); };
  const auto t0 = std::chrono::steady_clock::now();
  auto haptic = std::async(std::launch::async, [&] {
    return run_side<HapticSeries>(haptic_logs, "haptic", "samples", [&] { return load_haptic(haptic_logs, lo); },
                                  [&](const HapticSeries& s) { return identify::identify_admittance(s.data, opt); });
  });
  auto vehicle = std::async(std::launch::async, [&] {
    return run_side<VehicleSeries>(vehicle_logs, "vehicle", "track-mode samples",
                                   [&] { return load_vehicle(vehicle_logs, lo); },
                                   [&](const VehicleSeries& s) { return identify::identify_impedance(s.data, opt); });
  });
  Fits f;
  f.haptic = haptic.get();
  f.vehicle = vehicle.get();
  progress.done();
  f.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

// The notes of both sides, then their errors; false when a side failed.
bool report_notes(const Fits& fits, std::ostream& err) {
  for (const auto* notes : {&fits.haptic.notes, &fits.vehicle.notes})
    for (const auto& n : *notes) err << "teleop-identify: note: " << n << "\n";
  for (const auto* e : {&fits.haptic.error, &fits.vehicle.error})
    if (!e->empty()) {
      err << "teleop-identify: " << *e << "\n";
      return false;
    }
  return true;
}

// --csv / --figure: the series with the fitted models' simulated outputs, and the plot made
// of them. Returns `code`, or kExitBadData when the plot fails.
int write_figure(const Cli& cli, const Fits& fits, int code, std::ostream& out, std::ostream& err) {
  const std::optional<HapticSeries>& hs = fits.haptic.series;
  const std::optional<VehicleSeries>& vs = fits.vehicle.series;
  const std::optional<IdentificationResult>& hr = fits.haptic.result;
  const std::optional<IdentificationResult>& vr = fits.vehicle.result;
  std::vector<identify::Vec6> hy, vy;
  if (hr) hy = simulate_haptic(*hs, *hr, cli.segment_s);
  if (vr) vy = simulate_vehicle(*vs, *vr, cli.segment_s);
  std::string csv = cli.csv;
  if (csv.empty()) csv = cli.figure + ".csv";
  write_csv(csv, hr ? &*hs : nullptr, hr ? &hy : nullptr, vr ? &*vs : nullptr, vr ? &vy : nullptr);
  out << "wrote " << csv << "\n";
  if (cli.figure.empty()) return code;
  std::string py = cli.python;
  if (py.empty()) py = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  const std::string cmd = shell_quote(py) + " " + shell_quote(plot_script()) + " " + shell_quote(csv) + " " +
                          shell_quote(cli.figure);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    err << "teleop-identify: figure: '" << cmd << "' failed (exit " << rc
        << "); the data is in " << csv << "\n";
    if (code == kExitOk) code = kExitBadData;
  } else {
    out << "wrote " << cli.figure << "\n";
  }
  return code;
}

}  // namespace

std::string usage() {
  Cli c;
  std::string side = "auto";
  bool no_offsets = false;
  CLI::App app = make_app();
  add_options(app, c, side, no_offsets);
  app.footer(kFooter);
  return app.help();
}

int run_tool(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  Cli cli;
  try {
    bool help = false;
    cli = parse(args, help);
    if (help) {
      out << usage();
      return kExitOk;
    }
  } catch (const BadArguments& e) {
    err << "teleop-identify: " << e.what() << "\n(see teleop-identify --help)\n";
    return kExitBadArguments;
  }

  Reference ref;
  try {
    for (const auto& c : cli.compare) load_reference(c, ref);
  } catch (const std::exception& e) {
    err << "teleop-identify: --compare: " << e.what() << "\n";
    return kExitBadArguments;
  }

  std::vector<LogContents> logs;
  std::vector<const LogContents*> haptic_logs, vehicle_logs;
  try {
    logs = read_all(cli.logs);
    assign_sides(cli, logs, haptic_logs, vehicle_logs);
  } catch (const std::exception& e) {
    err << "teleop-identify: " << e.what() << "\n";
    return kExitBadData;
  }

  const Fits fits = run_fits(cli, haptic_logs, vehicle_logs, err);
  if (!report_notes(fits, err)) return kExitBadData;
  const std::optional<IdentificationResult>& hr = fits.haptic.result;
  const std::optional<IdentificationResult>& vr = fits.vehicle.result;
  bool complete = true;
  for (const auto* r : {&hr, &vr}) {
    if (!*r) continue;
    print_table(out, **r, ref);
    if (!(*r)->all_identifiable()) complete = false;
  }
  out << "identification wall time " << std::fixed << std::setprecision(2) << fits.wall << " s"
      << (cli.bootstrap > 0 ? " (with bootstrap)" : "") << "\n" << std::defaultfloat;

  int code = complete ? kExitOk : kExitBadData;
  if (!cli.out.empty() && !write_outputs(cli.out, hr ? &*hr : nullptr, vr ? &*vr : nullptr, out, err))
    return kExitBadData;
  if (!cli.figure.empty() || !cli.csv.empty()) {
    try {
      code = write_figure(cli, fits, code, out, err);
    } catch (const std::exception& e) {
      err << "teleop-identify: " << e.what() << "\n";
      return kExitBadData;
    }
  }
  if (!complete) err << "teleop-identify: some axes are not identifiable (see the table): exit 1\n";
  return code;
}

}  // namespace teleop::identify_tool

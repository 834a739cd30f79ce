#include "identify/identify.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "identify/detail/fit.hpp"

namespace teleop::identify {
namespace {

using detail::AxisSeries;
using detail::Segment;

// ---------------------------------------------------------------------------------------
// Data checks and segmentation.

void check_series(const char* fn, const char* field, const std::vector<Vec6>& s, std::size_t n) {
  if (s.size() != n) {
    std::ostringstream os;
    os << fn << ": '" << field << "' has " << s.size() << " samples, expected " << n
       << " (all series must have the same length)";
    throw std::invalid_argument(os.str());
  }
  for (std::size_t k = 0; k < n; ++k)
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(s[k](i))) {
        std::ostringstream os;
        os << fn << ": '" << field << "'[" << k << "](" << i << ") = " << s[k](i)
           << " is not finite";
        throw std::invalid_argument(os.str());
      }
}

// Splits [0, n) at the breaks into segments of about segment_len samples; a remainder shorter
// than half a segment joins the previous segment so no segment is too short to carry
// information about the dynamics.
std::vector<Segment> make_segments(const char* fn, std::size_t n, double dt,
                                   std::vector<std::size_t> breaks, const Options& opt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream os;
    os << fn << ": 'dt' = " << dt << " must be > 0";
    throw std::invalid_argument(os.str());
  }
  auto bad_option = [&](const char* name, double value, const char* rule) {
    std::ostringstream os;
    os << fn << ": Options::" << name << " = " << value << " " << rule;
    throw std::invalid_argument(os.str());
  };
  if (opt.min_segments < 1) bad_option("min_segments", opt.min_segments, "must be >= 1");
  if (!(opt.huber_k > 0.0)) bad_option("huber_k", opt.huber_k, "must be > 0 (inf: no Huber)");
  if (opt.max_iterations < 1) bad_option("max_iterations", opt.max_iterations, "must be >= 1");
  if (opt.bootstrap_samples < 0 || opt.bootstrap_samples == 1)
    bad_option("bootstrap_samples", opt.bootstrap_samples, "must be 0 (off) or >= 2");
  if (!(opt.max_relative_std_error > 0.0))
    bad_option("max_relative_std_error", opt.max_relative_std_error, "must be > 0");
  if (!(opt.segment_seconds > 0.0)) {
    std::ostringstream os;
    os << fn << ": Options::segment_seconds = " << opt.segment_seconds << " must be > 0";
    throw std::invalid_argument(os.str());
  }
  const auto seg_len = static_cast<std::size_t>(std::llround(opt.segment_seconds / dt));
  if (seg_len < 8) {
    std::ostringstream os;
    os << fn << ": Options::segment_seconds = " << opt.segment_seconds << " s is only "
       << seg_len << " samples at dt = " << dt << " s; need >= 8";
    throw std::invalid_argument(os.str());
  }
  breaks.push_back(0);
  breaks.push_back(n);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  if (breaks.back() != n) {
    std::ostringstream os;
    os << fn << ": 'breaks' holds index " << breaks.back() << " beyond the " << n << " samples";
    throw std::invalid_argument(os.str());
  }
  std::vector<Segment> segs;
  for (std::size_t b = 0; b + 1 < breaks.size(); ++b) {
    const std::size_t run_begin = breaks[b], run_len = breaks[b + 1] - breaks[b];
    const std::size_t full = run_len / seg_len, rest = run_len % seg_len;
    for (std::size_t s = 0; s < full; ++s) segs.push_back({run_begin + s * seg_len, seg_len});
    if (rest >= seg_len / 2)
      segs.push_back({run_begin + full * seg_len, rest});
    else if (full > 0)
      segs.back().len += rest;
  }
  if (static_cast<int>(segs.size()) < opt.min_segments) {
    std::ostringstream os;
    os << fn << ": series too short: " << n << " samples (" << n * dt << " s at dt = " << dt
       << " s) give " << segs.size() << " segment(s) of " << opt.segment_seconds
       << " s; need at least Options::min_segments = " << opt.min_segments << " ("
       << opt.min_segments * opt.segment_seconds << " s)";
    throw std::invalid_argument(os.str());
  }
  return segs;
}

}  // namespace

bool IdentificationResult::all_identifiable() const {
  for (const auto& a : axes)
    if (!a.identifiable) return false;
  return true;
}

IdentificationResult identify_admittance(const AdmittanceData& data, const Options& options) {
  const char* fn = "identify_admittance";
  const std::size_t n = data.V_H.size();
  check_series(fn, "V_H", data.V_H, n);
  check_series(fn, "tau_H", data.tau_H, n);
  check_series(fn, "tau_fb", data.tau_fb, n);
  if (!data.h.empty() && data.h.size() != n)
    throw std::invalid_argument(std::string(fn) + ": h has " + std::to_string(data.h.size()) + " entries, V_H " +
                                std::to_string(n));
  for (double hk : data.h)
    if (!(hk > 0) || !std::isfinite(hk))
      throw std::invalid_argument(std::string(fn) + ": h holds a step " + std::to_string(hk) + " that is not > 0");
  const auto segs = make_segments(fn, n, data.dt, data.breaks, options);
  std::vector<AxisSeries> axes(6);
  for (int i = 0; i < 6; ++i) {
    axes[i].y.resize(n);
    axes[i].u.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      axes[i].y[k] = data.V_H[k](i);
      axes[i].u[k] = data.tau_H[k](i) + data.tau_fb[k](i);
    }
    axes[i].h = data.h;
    axes[i].max_substep = options.device_substep_s;
  }
  IdentificationResult r = detail::fit_axes<1>(Side::kAdmittance, axes, segs, data.dt, options);
  if (data.h.empty() || !(options.device_substep_s > 0)) return r;
  // A tick longer than a device sub-step was integrated in several sub-steps, each with the
  // human wrench of its own instant; the log holds only the last one. How the input was
  // spread inside a tick is therefore not in the data: the fit is repeated with the other
  // extreme placement (one step per tick) and each interval widened by the difference.
  for (auto& a : axes) a.max_substep = 0.0;
  Options quiet = options;
  quiet.progress = nullptr;
  const IdentificationResult one_step = detail::fit_axes<1>(Side::kAdmittance, axes, segs, data.dt, quiet);
  for (int i = 0; i < 6; ++i) {
    AxisResult& a = r.axes[i];
    if (!a.identifiable || !one_step.axes[i].identifiable) continue;
    for (auto [e, o] : {std::pair{&a.M, &one_step.axes[i].M}, std::pair{&a.D, &one_step.axes[i].D}}) {
      const double model_error = std::abs(e->value - o->value);
      e->ci95_low -= model_error;
      e->ci95_high += model_error;
    }
  }
  r.fit_seconds += one_step.fit_seconds;
  return r;
}

IdentificationResult identify_impedance(const ImpedanceData& data, const Options& options) {
  const char* fn = "identify_impedance";
  const std::size_t n = data.e_pose.size();
  check_series(fn, "e_pose", data.e_pose, n);
  check_series(fn, "e_twist", data.e_twist, n);
  check_series(fn, "tau_ext", data.tau_ext, n);
  if (!data.pose_rate_offset.empty()) check_series(fn, "pose_rate_offset", data.pose_rate_offset, n);
  if (!data.twist_rate_offset.empty()) check_series(fn, "twist_rate_offset", data.twist_rate_offset, n);
  const auto segs = make_segments(fn, n, data.dt, data.breaks, options);
  std::vector<AxisSeries> axes(6);
  for (int i = 0; i < 6; ++i) {
    axes[i].y.resize(n);
    axes[i].y_dot.resize(n);
    axes[i].u.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      axes[i].y[k] = data.e_pose[k](i);
      axes[i].y_dot[k] = data.e_twist[k](i);
      axes[i].u[k] = data.tau_ext[k](i);
    }
    if (!data.pose_rate_offset.empty()) {
      axes[i].b.resize(n);
      for (std::size_t k = 0; k < n; ++k) axes[i].b[k] = data.pose_rate_offset[k](i);
    }
    if (!data.twist_rate_offset.empty()) {
      axes[i].c.resize(n);
      for (std::size_t k = 0; k < n; ++k) axes[i].c[k] = data.twist_rate_offset[k](i);
    }
  }
  return detail::fit_axes<2>(Side::kImpedance, axes, segs, data.dt, options);
}

}  // namespace teleop::identify

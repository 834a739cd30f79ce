#include "station/coupling_metrics.hpp"

#include <cmath>

namespace teleop::station {
namespace {

double block_norm(const Vec6& u, int first, int skip) {
  double s = 0.0;
  for (int i = first; i < first + 3; ++i) {
    if (i != skip) s += u[i] * u[i];
  }
  return std::sqrt(s);
}

double activity(const Vec6& u, const Vec6& scale) {
  double m = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double x = scale[i] > 0.0 ? std::abs(u[i]) / scale[i] : 0.0;
    if (x > m) m = x;
  }
  return m;
}

}  // namespace

void SegmentAccumulator::begin(double t, double target_speed) {
  open_ = true;
  t_start_ = t;
  t_last_ = t;
  target_speed_ = target_speed;
  n_ = 0;
  on_.fill(0.0);
  same_.fill(0.0);
  cross_.fill(0.0);
  all_.fill(0.0);
  reached_t_.fill(-1.0);
}

void SegmentAccumulator::add(double t, const Vec6& u) {
  if (!open_) return;
  t_last_ = t;
  ++n_;
  const double lin = block_norm(u, 0, -1);
  const double ang = block_norm(u, 3, -1);
  for (int i = 0; i < 6; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const bool linear = i < 3;
    const double same = block_norm(u, linear ? 0 : 3, i);
    const double cross = linear ? ang : lin;
    on_[k] += std::abs(u[i]);
    same_[k] += same;
    cross_[k] += cross;
    all_[k] += std::sqrt(same * same + cross * cross);
    if (target_speed_ > 0.0 && reached_t_[k] < 0.0 && std::abs(u[i]) >= target_speed_) {
      reached_t_[k] = t;
    }
  }
}

SegmentCoupling SegmentAccumulator::finish(int axis, const Vec6& scale) const {
  SegmentCoupling s;
  s.t_start = t_start_;
  s.t_end = t_last_;
  if (axis < 0 || axis > 5) {
    double best = -1.0;
    for (int i = 0; i < 6; ++i) {
      const double w = scale[i] > 0.0 ? on_[static_cast<std::size_t>(i)] / scale[i] : 0.0;
      if (w > best) {
        best = w;
        axis = i;
      }
    }
  }
  const std::size_t k = static_cast<std::size_t>(axis);
  s.axis = axis;
  const double on = on_[k];
  // An axis that never moved (e.g. locked) has no defined ratio: -1, skipped by the summary.
  const bool moved = on > 1e-9 * static_cast<double>(n_ > 0 ? n_ : 1);
  s.ratio_all = moved ? all_[k] / on : -1.0;
  s.ratio_same = moved ? same_[k] / on : -1.0;
  s.ratio_cross = moved ? cross_[k] / on : -1.0;
  s.on_mean = n_ > 0 ? on / static_cast<double>(n_) : 0.0;
  s.time_to_speed = reached_t_[k] >= 0.0 ? reached_t_[k] - t_start_ : -1.0;
  return s;
}

void CouplingSummary::Welford::add(double x) {
  ++n;
  const double d = x - mean;
  mean += d / static_cast<double>(n);
  m2 += d * (x - mean);
}

double CouplingSummary::Welford::std() const {
  return n > 1 ? std::sqrt(m2 / static_cast<double>(n - 1)) : 0.0;
}

void CouplingSummary::add(const SegmentCoupling& s) {
  if (s.axis < 0 || s.axis > 5 || s.ratio_all < 0.0) return;
  const std::size_t k = static_cast<std::size_t>(s.axis);
  auto& acc = acc_[k];
  AxisCouplingStats& a = axes_[k];
  acc[0].add(s.ratio_all);
  acc[1].add(s.ratio_same);
  acc[2].add(s.ratio_cross);
  if (s.time_to_speed >= 0.0) {
    acc[3].add(s.time_to_speed);
    a.timed_segments = acc[3].n;
    a.time_to_speed_mean = acc[3].mean;
    a.time_to_speed_std = acc[3].std();
  }
  a.segments = acc[0].n;
  a.ratio_all_mean = acc[0].mean;
  a.ratio_all_std = acc[0].std();
  a.ratio_same_mean = acc[1].mean;
  a.ratio_same_std = acc[1].std();
  a.ratio_cross_mean = acc[2].mean;
  a.ratio_cross_std = acc[2].std();
}

double CouplingSummary::mean_ratio_all() const {
  double sum = 0.0;
  int n = 0;
  for (const AxisCouplingStats& a : axes_) {
    if (a.segments == 0) continue;
    sum += a.ratio_all_mean;
    ++n;
  }
  return n > 0 ? sum / n : -1.0;
}

std::uint32_t CouplingSummary::segments() const {
  std::uint32_t n = 0;
  for (const AxisCouplingStats& a : axes_) n += a.segments;
  return n;
}

CouplingMeter::CouplingMeter(const CouplingMeterParams& params) : params_(params) {}

void CouplingMeter::close(double t_end) {
  if (!acc_.open()) return;
  if (acc_.samples() > 0 && t_end - acc_.t_start() >= params_.min_segment_s) {
    last_ = acc_.finish(segment_axis_, params_.scale);
    summary_.add(last_);
  }
  acc_ = SegmentAccumulator{};
}

void CouplingMeter::flush() { close(t_last_); }

void CouplingMeter::update(double t, const Vec6& u_S, int intended_axis) {
  t_last_ = t;
  if (!u_S.allFinite()) return;
  if (intended_axis == kUnknownIntent) {
    if (acc_.open() && segment_axis_ != kUnknownIntent) close(t);  // the source changed
    const double a = activity(u_S, params_.scale);
    if (!acc_.open() && a > params_.active_on) {
      acc_.begin(t);
      segment_axis_ = kUnknownIntent;
    } else if (acc_.open() && a < params_.active_off) {
      close(t);
    }
  } else {
    if (acc_.open() && segment_axis_ != intended_axis) close(t);
    if (!acc_.open() && intended_axis >= 0 && intended_axis <= 5) {
      acc_.begin(t);
      segment_axis_ = intended_axis;
    }
  }
  acc_.add(t, u_S);
}

double CouplingMeter::live_ratio() const {
  if (!acc_.open() || acc_.samples() == 0) return -1.0;
  return acc_.finish(segment_axis_, params_.scale).ratio_all;
}

std::vector<SegmentCoupling> segment_coupling(const std::vector<CouplingSample>& samples,
                                              const CouplingMeterParams& params) {
  std::vector<SegmentCoupling> out;
  SegmentAccumulator acc;
  int axis = kUnknownIntent;
  double t_last = 0.0;
  auto close = [&](double t_end) {
    if (acc.open() && acc.samples() > 0 && t_end - acc.t_start() >= params.min_segment_s) {
      out.push_back(acc.finish(axis, params.scale));
    }
    acc = SegmentAccumulator{};
  };
  for (const CouplingSample& s : samples) {
    t_last = s.t;
    if (s.intended_axis == kUnknownIntent) {
      if (acc.open() && axis != kUnknownIntent) close(s.t);
      const double a = activity(s.u_S, params.scale);
      if (!acc.open() && a > params.active_on) {
        acc.begin(s.t, s.target_speed);
        axis = kUnknownIntent;
      } else if (acc.open() && a < params.active_off) {
        close(s.t);
      }
    } else {
      if (acc.open() && axis != s.intended_axis) close(s.t);
      if (!acc.open() && s.intended_axis >= 0 && s.intended_axis <= 5) {
        acc.begin(s.t, s.target_speed);
        axis = s.intended_axis;
      }
    }
    acc.add(s.t, s.u_S);
  }
  close(t_last);
  return out;
}

}  // namespace teleop::station

#pragma once
// Axis-coupling metrics of the rate-control reference (the paper's Fig. 4 finding: an operator
// cannot command a pure single-axis motion on a 6-DoF handle). Used online by the station
// (CouplingMeter, fixed-size, allocation-free, updated every step) and offline on logs and
// lockstep traces (segment_coupling()), with the same per-segment arithmetic.
//
// u = [v_ref; w_ref] in Sref [m/s; rad/s]. For a segment with intended axis a:
//   ratio_all   = sum ||u_off|| / sum |u_a|, u_off = u with entry a zeroed
//   ratio_same  = same, off-axis part restricted to a's block (translation or rotation)
//   ratio_cross = same, off-axis part restricted to the other block
// Ratios of sums, not means of per-sample ratios, so the ramps (|u_a| small) do not dominate.
// Translation and rotation are mixed in m/s and rad/s: both come from 1/s gains (eq. 8-9),
// which is also how the paper plots them.
//
// Segments: with a known intent (a simulator or a scenario says which axis is meant) a
// segment is a maximal run of the same intended axis. Without (a real operator), a segment
// is a run of activity -- max_i |u_i| / scale_i above active_on, until below active_off --
// and its axis is the dominant one: argmax_i sum |u_i| / scale_i over the segment.

#include <array>
#include <cstdint>
#include <vector>

#include "math/lie.hpp"

namespace teleop::station {

using math::Vec6;

// intended_axis values besides 0..5.
inline constexpr int kNoIntent = -1;       // known: nothing is intended (rest, gap)
inline constexpr int kUnknownIntent = -2;  // not known: detect from the dominant command

struct CouplingMeterParams {
  // Per-axis command that counts as "full" when comparing axes [m/s x3; rad/s x3]; about the
  // paper's holds (5 cm, 0.35 rad handle offsets at gains 1/s).
  Vec6 scale = (Vec6() << 0.05, 0.05, 0.05, 0.25, 0.25, 0.25).finished();
  double active_on = 0.3;   // activity threshold that starts a detected segment [-]
  double active_off = 0.15;  // ... and ends it [-]
  double min_segment_s = 0.3;  // shorter segments are dropped [s]
};

// One finished segment.
struct SegmentCoupling {
  int axis = kNoIntent;  // intended (or detected dominant) axis 0..5
  double t_start = 0.0;  // [s]
  double t_end = 0.0;    // [s]
  double ratio_all = 0.0;    // [-]; the three ratios are -1 if the axis never moved
  double ratio_same = 0.0;   // [-]
  double ratio_cross = 0.0;  // [-]
  double on_mean = 0.0;  // mean |u_axis| [m/s or rad/s]
  // Time from t_start until |u_axis| first reached target_speed [s]; -1 if no target was given
  // or it was never reached.
  double time_to_speed = -1.0;
};

// Running sums of one segment for all six candidate axes (so the axis may be chosen at the end).
class SegmentAccumulator {
 public:
  // target_speed: on-axis speed whose first crossing is timed [m/s or rad/s]; <= 0: none.
  void begin(double t, double target_speed = -1.0);
  void add(double t, const Vec6& u_S);  // u_S: [v_ref; w_ref] in Sref [m/s; rad/s]
  // axis 0..5, or kUnknownIntent for the dominant one. Valid only after at least one add().
  SegmentCoupling finish(int axis, const Vec6& scale) const;
  bool open() const { return open_; }
  std::int64_t samples() const { return n_; }
  double t_start() const { return t_start_; }

 private:
  bool open_ = false;
  double t_start_ = 0.0;
  double t_last_ = 0.0;
  double target_speed_ = -1.0;
  std::int64_t n_ = 0;
  std::array<double, 6> on_{};     // sum |u_i|
  std::array<double, 6> same_{};   // sum ||u_off,same block(i)||
  std::array<double, 6> cross_{};  // sum ||u_off,other block(i)||
  std::array<double, 6> all_{};    // sum ||u_off(i)||
  std::array<double, 6> reached_t_{};  // first time |u_i| >= target, or -1
};

// Mean and standard deviation (sample, n-1) of the segments per axis, updated one segment at
// a time (Welford), fixed size.
struct AxisCouplingStats {
  std::uint32_t segments = 0;
  double ratio_all_mean = 0.0, ratio_all_std = 0.0;
  double ratio_same_mean = 0.0, ratio_same_std = 0.0;
  double ratio_cross_mean = 0.0, ratio_cross_std = 0.0;
  std::uint32_t timed_segments = 0;  // segments that reached their target speed
  double time_to_speed_mean = 0.0, time_to_speed_std = 0.0;  // [s]
};

class CouplingSummary {
 public:
  // Ignores segments without an axis or with an undefined ratio (axis never moved).
  void add(const SegmentCoupling& s);
  const AxisCouplingStats& axis(int a) const { return axes_[static_cast<std::size_t>(a)]; }
  // Mean over the axes that have segments of their mean ratio_all; -1 if none.
  double mean_ratio_all() const;
  std::uint32_t segments() const;

 private:
  struct Welford {
    double mean = 0.0, m2 = 0.0;
    std::uint32_t n = 0;
    void add(double x);
    double std() const;
  };
  std::array<AxisCouplingStats, 6> axes_{};
  std::array<std::array<Welford, 4>, 6> acc_{};
};

// Online meter: feed every step's reference twist; finished segments go into summary().
class CouplingMeter {
 public:
  explicit CouplingMeter(const CouplingMeterParams& params = CouplingMeterParams{});
  // intended_axis: 0..5, kNoIntent, or kUnknownIntent (detect). Never allocates.
  void update(double t, const Vec6& u_S, int intended_axis = kUnknownIntent);
  // Closes an open segment (e.g. on disarm or at the end of a run).
  void flush();

  const CouplingSummary& summary() const { return summary_; }
  // The last finished segment (axis kNoIntent before the first).
  const SegmentCoupling& last_segment() const { return last_; }
  bool in_segment() const { return acc_.open(); }
  // Running ratio_all of the open segment for its current axis (dominant if not known), -1
  // when no segment is open.
  double live_ratio() const;
  const CouplingMeterParams& params() const { return params_; }

 private:
  void close(double t_end);

  CouplingMeterParams params_;
  SegmentAccumulator acc_;
  int segment_axis_ = kUnknownIntent;  // axis of the open segment when known
  double t_last_ = 0.0;
  CouplingSummary summary_;
  SegmentCoupling last_;
};

// Offline: one sample of a log or trace.
struct CouplingSample {
  double t = 0.0;            // [s]
  Vec6 u_S = Vec6::Zero();   // [v_ref; w_ref] in Sref [m/s; rad/s]
  int intended_axis = kUnknownIntent;  // 0..5, kNoIntent, kUnknownIntent
  double target_speed = -1.0;  // on-axis speed to time, per the intent [m/s or rad/s]; <= 0 none
};

// Splits the series into segments (known-intent runs, or detected activity when a sample's
// intent is kUnknownIntent) and measures each. Samples must be in time order.
std::vector<SegmentCoupling> segment_coupling(const std::vector<CouplingSample>& samples,
                                              const CouplingMeterParams& params = {});

}  // namespace teleop::station

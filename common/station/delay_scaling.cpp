#include "station/delay_scaling.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::station {

double delay_scale_step(const DelayScalingParams& p, DelayScalingState& s, bool measured,
                        double rtt_s, double feedback_age_s, double dt) {
  if (!p.enabled) return s.scale = 1.0;
  if (measured && !(std::isfinite(rtt_s) && rtt_s >= 0.0 && rtt_s <= p.max_rtt_s)) {
    ++s.rejected;
  } else if (measured) {
    if (!s.has_estimate || rtt_s >= s.rtt_est_s) {
      s.rtt_est_s = rtt_s;
    } else if (dt > 0.0) {
      s.rtt_est_s += (rtt_s - s.rtt_est_s) * std::min(1.0, dt / p.decay_s);
    }
    s.has_estimate = true;
  }
  if (!s.has_estimate) return s.scale = p.min_scale;
  const double delay = std::max(s.rtt_est_s, feedback_age_s);
  s.scale = delay > p.reference_rtt_s ? std::max(p.min_scale, p.reference_rtt_s / delay) : 1.0;
  return s.scale;
}

}  // namespace teleop::station

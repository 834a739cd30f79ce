#include "devices/plugin/call_timer.hpp"

namespace teleop::devices {

void CallTimer::record(double us) {
  ++calls_;
  if (us > budget_us_) {
    ++overruns_;
    ++consecutive_overruns_;
  } else if (!faulted()) {
    consecutive_overruns_ = 0;
  }
  durations_us_.add(us);
}

}  // namespace teleop::devices

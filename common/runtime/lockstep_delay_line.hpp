#pragma once
// Constant-delay in-process link for the lockstep runner: samples come out, in order, a
// fixed number of virtual steps after they went in. A ring buffer sized at construction, so
// push/pop never allocate.

#include <cstdint>
#include <vector>

namespace teleop::runtime {

template <class T>
class DelayLine {
 public:
  // delay_steps >= 0; capacity holds every sample in flight at one sample per step.
  explicit DelayLine(std::int64_t delay_steps)
      : delay_steps_(delay_steps < 0 ? 0 : delay_steps),
        slots_(static_cast<std::size_t>(delay_steps_ + 2)) {}

  // Sent at step k; deliverable from step k + delay_steps.
  void push(std::int64_t k, const T& sample) {
    if (count_ == slots_.size()) pop_front();  // cannot happen at <= 1 sample per step
    Slot& s = slots_[(head_ + count_) % slots_.size()];
    s.due = k + delay_steps_;
    s.sample = sample;
    ++count_;
  }

  // Writes the newest sample due by step k into *out and returns true if any arrived.
  // Older due samples are delivered and superseded (a KEEP_LAST 1 reader).
  bool pop_latest(std::int64_t k, T* out) {
    bool any = false;
    while (count_ > 0 && slots_[head_].due <= k) {
      *out = slots_[head_].sample;
      pop_front();
      any = true;
    }
    return any;
  }

  std::int64_t delay_steps() const { return delay_steps_; }
  std::size_t in_flight() const { return count_; }

 private:
  struct Slot {
    std::int64_t due = 0;
    T sample{};
  };
  void pop_front() {
    head_ = (head_ + 1) % slots_.size();
    --count_;
  }
  std::int64_t delay_steps_;
  std::vector<Slot> slots_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace teleop::runtime

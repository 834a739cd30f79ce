#pragma once
// Lock-free, wait-free hand-over of the latest value between exactly one writer thread and
// one reader thread, with no tearing and no data race: three slots, the writer fills its own,
// then atomically swaps it with the shared middle slot and marks it fresh; the reader swaps
// the middle slot with its own only when fresh. Neither side ever blocks or allocates.
//
// Used both ways across the real-time boundary: DDS thread -> 1 kHz thread (latest valid
// Feedback/Reference) and 1 kHz thread -> publisher thread (the single-slot mailbox).

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace teleop::runtime {

template <class T>
class TripleBuffer {
  static_assert(std::is_copy_assignable_v<T>, "T must be copy-assignable");

 public:
  // Writer side.
  void write(const T& value) {
    slots_[back_] = value;
    const std::uint8_t prev = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh),
                                               std::memory_order_acq_rel);
    back_ = prev & kIndex;
    writes_.fetch_add(1, std::memory_order_relaxed);
  }

  // Reader side: true and `out` set if a value newer than the last read is available.
  bool read(T& out) {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const std::uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndex;
    out = slots_[front_];
    return true;
  }

  // Reader side: the most recent value read (valid after the first successful read()).
  const T& last() const { return slots_[front_]; }

  std::uint64_t writes() const { return writes_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_{};
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t back_ = 0;   // writer-owned
  std::uint8_t front_ = 2;  // reader-owned
  std::atomic<std::uint64_t> writes_{0};
};

}  // namespace teleop::runtime

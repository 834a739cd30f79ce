#pragma once
// Test-only heap guard (STYLE #6): linking alloc_guard.cpp replaces the global operator
// new/delete of the test binary; while an AllocationGuard is alive on a thread, every
// allocation made by that thread is counted.

#include <cstddef>

namespace teleop::testing {

class AllocationGuard {
 public:
  AllocationGuard();
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;
  // Allocations on this thread since construction.
  std::size_t count() const;

 private:
  std::size_t start_;
  bool was_active_;
};

// Total allocations ever made by guarded sections on this thread.
std::size_t guarded_allocation_total();

}  // namespace teleop::testing

#pragma once
// The project's one heap guard for tests (STYLE #6: nothing on the 1 kHz path allocates).
// Linking teleop::alloc_guard replaces the global operator new/delete of the test binary
// (alloc_guard.cpp, an object library so the replacement is always linked in); while an
// AllocationGuard is alive on a thread, every operator new that thread makes is counted.
// Counting is per thread: a library's own threads (a vendor's, a recorder's writer) are
// not the caller's, and a guard measures only the thread it was made on.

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

}  // namespace teleop::testing

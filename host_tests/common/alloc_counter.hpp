// Allocation guard for host tests (Drake LimitMalloc-style).
//
// A test binary built with ALLOC_COUNTER (keel_add_gtest) replaces malloc, calloc, realloc,
// free-adjacent entry points and every operator new/new[]; each call while a guard is armed is
// counted. Eigen allocates through malloc directly, so both paths are covered.
// Not compatible with ASan (the sanitizer build skips these tests).
#pragma once

#include <cstddef>

namespace keel::test {

/// True when the counting replacement is linked into this binary.
bool allocCounterLinked();
/// Allocations counted since process start while armed (all threads).
std::size_t allocationCount();

/// RAII: counts allocations between construction and destruction.
class AllocationGuard {
 public:
  AllocationGuard();
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;
  /// Allocations made since this guard was armed.
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace keel::test

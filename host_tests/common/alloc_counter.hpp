// Allocation guard for host tests (Drake LimitMalloc-style).
//
// A test binary built with ALLOC_COUNTER (keel_add_gtest) replaces malloc, calloc, realloc,
// free-adjacent entry points and every operator new/new[]; each call while a guard is armed is
// counted. Eigen allocates through malloc directly, so both paths are covered.
// Not compatible with ASan (the sanitizer build skips these tests).
#pragma once

#include <gtest/gtest.h>

#include <cstddef>

/// First statement of every allocation-counting test. Normal builds: the counter must be linked.
/// Sanitizer builds (KEEL_SANITIZE=ON): the counting malloc replacement is not linked (it
/// conflicts with ASan's own allocator), and the test is reported SKIPPED with this reason.
#ifdef KEEL_SANITIZE
#define KEEL_REQUIRE_ALLOC_COUNTER() \
  GTEST_SKIP() << "KEEL_SANITIZE build: the counting malloc replacement conflicts with ASan"
#else
#define KEEL_REQUIRE_ALLOC_COUNTER() ASSERT_TRUE(::keel::test::allocCounterLinked())
#endif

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

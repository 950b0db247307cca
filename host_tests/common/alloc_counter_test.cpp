// The allocation guard itself must be able to fail: it sees malloc, new and Eigen's heap.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <memory>

#include "alloc_counter.hpp"

namespace {

TEST(AllocCounter, IsLinked) {
  KEEL_REQUIRE_ALLOC_COUNTER();
}

TEST(AllocCounter, CountsMallocNewAndEigen) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  keel::test::AllocationGuard guard;
  void* volatile p = std::malloc(16);  // volatile: GCC may elide a malloc/free pair
  std::free(p);
  auto q = std::make_unique<int>(3);
  Eigen::MatrixXd m(4, 4);
  m.setZero();
  EXPECT_EQ(guard.count(), 3u);
  EXPECT_EQ(*q + int(m.sum()), 3);
}

TEST(AllocCounter, FixedSizeEigenDoesNotAllocate) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  keel::test::AllocationGuard guard;
  Eigen::Matrix<double, 35, 35> a = Eigen::Matrix<double, 35, 35>::Identity();
  Eigen::Matrix<double, 35, 1> b = a * Eigen::Matrix<double, 35, 1>::Ones();
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_DOUBLE_EQ(b.sum(), 35.0);
}

}  // namespace

#include "alloc_counter.hpp"

#include <atomic>

namespace keel::test {
namespace detail {
std::atomic<std::size_t> g_alloc_count{0};
std::atomic<int> g_armed{0};
bool g_linked = false;  // set to true by alloc_replace.cpp's static initialiser
}  // namespace detail

bool allocCounterLinked() { return detail::g_linked; }
std::size_t allocationCount() { return detail::g_alloc_count.load(); }

AllocationGuard::AllocationGuard() : start_(detail::g_alloc_count.load()) { ++detail::g_armed; }
AllocationGuard::~AllocationGuard() { --detail::g_armed; }
std::size_t AllocationGuard::count() const { return detail::g_alloc_count.load() - start_; }

}  // namespace keel::test

// NEGATIVE TEST — must fail to link: a firmware image that reaches malloc.
// keel_forbid_heap() wraps malloc with no __wrap_malloc definition, so the link reports
// "undefined reference to `__wrap_malloc'". If this ever links, the no-heap proof is broken.
#include <cstdlib>

// The pointer escapes through a volatile global, so the allocation cannot be optimised away
// (GCC removes unused allocations: -fallocation-dce).
void* volatile keel_negative_sink;

extern "C" int keel_negative_use(int n) {
  keel_negative_sink = std::malloc(static_cast<std::size_t>(n));
  return keel_negative_sink != nullptr;
}

int main() { return keel_negative_use(16); }

// NEGATIVE TEST — must fail to link: an image that reaches ::operator new(size_t).
// keel_forbid_heap() wraps every operator new/delete mangling (_Znwj on 32-bit, _Znwm on 64-bit).
#include <cstddef>

// The pointer escapes through a volatile global, so the allocation cannot be optimised away
// (GCC removes unused allocations: -fallocation-dce).
void* volatile keel_negative_sink;

extern "C" int keel_negative_use(int n) {
  keel_negative_sink = ::operator new(static_cast<std::size_t>(n));
  return keel_negative_sink != nullptr;
}

int main() { return keel_negative_use(16); }

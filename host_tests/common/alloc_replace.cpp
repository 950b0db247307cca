// Counting replacement of malloc/calloc/realloc/aligned_alloc/posix_memalign and of every
// operator new/new[] (all C++17 overloads). Linked only into ALLOC_COUNTER test binaries.
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);

namespace keel::test::detail {
extern std::atomic<std::size_t> g_alloc_count;
extern std::atomic<int> g_armed;
extern bool g_linked;
namespace {
struct Mark {
  Mark() { g_linked = true; }
} g_mark;
inline void note() {
  if (g_armed.load(std::memory_order_relaxed) > 0) g_alloc_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace
}  // namespace keel::test::detail

using keel::test::detail::note;

extern "C" {
void* malloc(std::size_t n) { note(); return __libc_malloc(n); }
void* calloc(std::size_t a, std::size_t b) { note(); return __libc_calloc(a, b); }
void* realloc(void* p, std::size_t n) { note(); return __libc_realloc(p, n); }
void* aligned_alloc(std::size_t al, std::size_t n) { note(); return __libc_memalign(al, n); }
void* memalign(std::size_t al, std::size_t n) { note(); return __libc_memalign(al, n); }
int posix_memalign(void** out, std::size_t al, std::size_t n) {
  note();
  void* p = __libc_memalign(al, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}

namespace {
void* newImpl(std::size_t n) {
  void* p = malloc(n == 0 ? 1 : n);  // counted once, by malloc
  if (!p) throw std::bad_alloc();
  return p;
}
void* newAligned(std::size_t n, std::align_val_t al) {
  note();
  void* p = __libc_memalign(static_cast<std::size_t>(al), n == 0 ? 1 : n);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return newImpl(n); }
void* operator new[](std::size_t n) { return newImpl(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return malloc(n == 0 ? 1 : n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return malloc(n == 0 ? 1 : n); }
void* operator new(std::size_t n, std::align_val_t al) { return newAligned(n, al); }
void* operator new[](std::size_t n, std::align_val_t al) { return newAligned(n, al); }
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  note();
  return __libc_memalign(static_cast<std::size_t>(al), n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  note();
  return __libc_memalign(static_cast<std::size_t>(al), n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { free(p); }
void operator delete[](void* p) noexcept { free(p); }
void operator delete(void* p, std::size_t) noexcept { free(p); }
void operator delete[](void* p, std::size_t) noexcept { free(p); }
void operator delete(void* p, std::align_val_t) noexcept { free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { free(p); }

#pragma once
// Test helper: replaces the global operator new and delete of the test program that includes it
// with counting ones, so a test can show that a piece of code allocates nothing (what runs in the
// step loop). Include it in exactly one source file of a test program: the replacements are
// definitions, and a program has one operator new.
#include <atomic>
#include <cstdlib>
#include <new>

namespace bipedsim::testing {
/// Heap allocations made through operator new (any form) since the program started.
inline std::atomic<long> allocations{0};
/// How many allocations `f()` makes.
template <class F>
long allocations_of(F&& f) {
  const long before = allocations.load();
  f();
  return allocations.load() - before;
}
}  // namespace bipedsim::testing

// The replacements pair malloc with free; GCC 12 wrongly flags that once it inlines them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  bipedsim::testing::allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

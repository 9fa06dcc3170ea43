#pragma once
// The heap probe of the no-allocation tests: include it FIRST, in exactly one translation unit of a
// test binary of its own (it replaces the global operator new of the whole program).
//
// Two detectors:
//   - every replaceable global operator new / new[] (plain, nothrow, aligned) is replaced by a
//     counting one;
//   - EIGEN_RUNTIME_NO_MALLOC with Eigen::internal::set_is_malloc_allowed(false): Eigen checks every
//     heap allocation it makes (aligned_malloc, conditional_aligned_malloc) with eigen_assert. The
//     build is RelWithDebInfo (NDEBUG), where eigen_assert is compiled out, so eigen_assert is
//     defined here to record the failure instead.
// Both macros must be seen by every Eigen include of the translation unit, hence "first".
#if defined(EIGEN_CORE_H) || defined(EIGEN_CORE_MODULE_H)
#error "allocation_probe.hpp must be included before any Eigen header"
#endif
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <cstdio>
namespace minorctl_alloc_probe {
inline std::atomic<long> eigen_assert_failures{0};
inline void eigen_assert_failed(const char* expr, const char* file, int line) {
  if (eigen_assert_failures.fetch_add(1) < 5)
    std::fprintf(stderr, "eigen_assert failed: %s (%s:%d)\n", expr, file, line);
}
}  // namespace minorctl_alloc_probe
#define eigen_assert(x)                                                    \
  do {                                                                     \
    if (!static_cast<bool>(x))                                             \
      ::minorctl_alloc_probe::eigen_assert_failed(#x, __FILE__, __LINE__); \
  } while (false)

#include <Eigen/Core>
#include <cstdlib>
#include <new>

#if !defined(EIGEN_RUNTIME_NO_MALLOC)
#error "EIGEN_RUNTIME_NO_MALLOC must be defined before the first Eigen include"
#endif

// The replacements below pair malloc with free by design; GCC's check that operator delete frees
// what operator new allocated does not see through that when it inlines them.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace minorctl_alloc_probe {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_new_calls{0};

inline void* counted_alloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed))
    g_new_calls.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
inline void* counted_aligned_alloc(std::size_t n, std::size_t align) {
  if (g_counting.load(std::memory_order_relaxed))
    g_new_calls.fetch_add(1, std::memory_order_relaxed);
  void* p = nullptr;
  if (posix_memalign(&p, align < sizeof(void*) ? sizeof(void*) : align, n == 0 ? 1 : n) != 0)
    return nullptr;
  return p;
}
}  // namespace minorctl_alloc_probe

void* operator new(std::size_t n) {
  if (void* p = minorctl_alloc_probe::counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = minorctl_alloc_probe::counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return minorctl_alloc_probe::counted_alloc(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return minorctl_alloc_probe::counted_alloc(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = minorctl_alloc_probe::counted_aligned_alloc(n, static_cast<std::size_t>(a)))
    return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = minorctl_alloc_probe::counted_aligned_alloc(n, static_cast<std::size_t>(a)))
    return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return minorctl_alloc_probe::counted_aligned_alloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return minorctl_alloc_probe::counted_aligned_alloc(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace minorctl::test {

// Counts over a scope: operator new calls and Eigen heap attempts.
class AllocationProbe {
 public:
  AllocationProbe() {
    new_before_ = minorctl_alloc_probe::g_new_calls.load();
    eigen_before_ = minorctl_alloc_probe::eigen_assert_failures.load();
    Eigen::internal::set_is_malloc_allowed(false);
    minorctl_alloc_probe::g_counting = true;
  }
  ~AllocationProbe() { stop(); }
  void stop() {
    if (!running_) return;
    minorctl_alloc_probe::g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
    running_ = false;
  }
  long new_calls() const { return minorctl_alloc_probe::g_new_calls.load() - new_before_; }
  long eigen_heap() const {
    return minorctl_alloc_probe::eigen_assert_failures.load() - eigen_before_;
  }

 private:
  long new_before_ = 0;
  long eigen_before_ = 0;
  bool running_ = true;
};

}  // namespace minorctl::test

#pragma once
//! \file count_allocations.hpp
//! Counts heap allocations through the global operator new, for the tests that check that a
//! per-cycle call allocates nothing in steady state (the RGB-D render, the servo laws, the
//! tag detector). Include it in exactly one translation unit of a test binary: it replaces
//! every unaligned form of operator new and delete, together, so that each new has its
//! matching delete. C code's malloc is not counted (tests/perception/test_frame_allocations
//! replaces malloc itself).

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace vistask::test {
namespace detail {
inline std::atomic<long> heap_allocations{0};
}  // namespace detail
//! The operator new calls so far.
inline long heap_allocations() {
  return detail::heap_allocations.load();
}
}  // namespace vistask::test

// GCC flags free() in a replaced operator delete as mismatched with new (a false positive).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  ++vistask::test::detail::heap_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  ++vistask::test::detail::heap_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++vistask::test::detail::heap_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  ++vistask::test::detail::heap_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

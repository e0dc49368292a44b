#pragma once
/// Uninitialised memory for the stores' big arrays, on transparent huge pages where the
/// system offers them.

#include <algorithm>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "checker/state_store.hpp"

namespace sortcheck::checker {

/// Memory for `count` values of T, not initialised; freed by PageFree.
template <class T>
[[nodiscard]] PageBuffer<T> allocate_pages(std::size_t count) {
  constexpr std::size_t huge_page = std::size_t{1} << 21;
  const std::size_t bytes = count * sizeof(T);
  const std::size_t align = bytes >= huge_page ? huge_page : 64;
  void* p = std::aligned_alloc(align, (bytes + align - 1) / align * align);
  if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (align == huge_page) madvise(p, bytes, MADV_HUGEPAGE);  // Only a hint.
#endif
  return PageBuffer<T>(static_cast<T*>(p));
}

/// `count` values of T, each `value`: a hash table's empty slots.
template <class T>
[[nodiscard]] PageBuffer<T> filled_pages(std::size_t count, T value) {
  auto buffer = allocate_pages<T>(count);
  std::fill(buffer.get(), buffer.get() + count, value);
  return buffer;
}

}  // namespace sortcheck::checker

// Asks the kernel to map the pages of a buffer that is about to be written, in one call: a
// reservation of hundreds of kilobytes (a carried object's dense poses) otherwise takes one
// page fault per 4 KB page as it fills, which on this project's machines costs more than the
// writing itself. Linux's MADV_POPULATE_WRITE (5.14); a no-op elsewhere, or where the kernel
// refuses it. The contents are not touched.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace asymov {

inline void populate_for_writing(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  constexpr std::uintptr_t kPage = 4096;
  const std::uintptr_t from = (reinterpret_cast<std::uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t to = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kPage - 1);
  if (to > from) (void)madvise(reinterpret_cast<void*>(from), to - from, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)bytes;
#endif
}

/// The unused capacity of `v` (after reserve()), populated for writing.
template <class Vector>
void populate_reserve(Vector& v) {
  populate_for_writing(v.data() + v.size(), (v.capacity() - v.size()) * sizeof(*v.data()));
}

}  // namespace asymov

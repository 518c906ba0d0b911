#pragma once
// Large per-cell buffers backed by transparent huge pages where the kernel offers them.
//
// Why: on the paravirtualised machines qaview is benchmarked on, a 4 KiB page fault costs tens
// of microseconds, and a real floor's ~1 M cells × ~60 bytes of fields would spend most of the
// topological map's time faulting fresh memory in. Asking for huge pages (MADV_HUGEPAGE) before
// the buffer is first touched makes that 512 times rarer. Purely a performance hint: the
// contents and the behaviour do not change, and elsewhere it does nothing.

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace qaview::topology::detail {

/// Hints the kernel to back [p, p + bytes) with huge pages (only whole 2 MiB pages inside it).
inline void advise_huge_pages([[maybe_unused]] const void* p, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes < 2 * kHuge) return;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

/// A vector of `n` copies of `value` whose storage was advised for huge pages before being filled.
template <class T>
std::vector<T> make_buffer(std::size_t n, const T& value = T{}) {
  std::vector<T> v;
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(T));
  v.assign(n, value);
  return v;
}

/// Replaces the contents of `v` with `n` copies of `value` (huge-page advised, see make_buffer).
template <class T>
void assign_buffer(std::vector<T>& v, std::size_t n, const T& value = T{}) {
  if (v.capacity() < n)
    v = make_buffer(n, value);
  else
    v.assign(n, value);
}

}  // namespace qaview::topology::detail

// Storage for the big arrays of a render (image pixels, z-buffers, warped vertices): an
// allocator, named in the array's type, that gives every block of 1 MiB or more a mapping of
// its own with transparent huge pages asked for (madvise(MADV_HUGEPAGE); Linux's default THP
// mode, "madvise", gives none otherwise), and takes smaller ones from operator new.
// Why: a command touches hundreds of MB once, and touching fresh memory costs a page fault per
// page (a 1024² RGB float image is 12 MB: 3072 faults of 4 KiB pages, 6 of 2 MiB ones); on
// virtual machines, where a fault is dear, the faults were a fifth of a point render's whole
// process (docs/performance.md, "Allocation"). The allocator has no state: arrays of one
// element type compare, move and swap as std::vector's do, and nothing is kept between
// blocks, so a freed big block goes back to the system at once.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace ibr {

namespace big_buffer {
constexpr std::size_t kMinBytes = std::size_t(1) << 20;  // blocks mapped on their own
constexpr std::size_t kHugePage = std::size_t(2) << 20;  // x86-64's transparent huge page

// The mapping length of a big block of `bytes`: whole huge pages.
constexpr std::size_t mapped_length(std::size_t bytes) {
  return (bytes + kHugePage - 1) / kHugePage * kHugePage;
}

// A huge-page-aligned mapping of mapped_length(bytes) (an over-long one, trimmed); null when
// the system has none.
inline void* map(std::size_t bytes) noexcept {
  const std::size_t length = mapped_length(bytes);
  void* raw = ::mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const auto start = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t base = (start + kHugePage - 1) / kHugePage * kHugePage;
  if (base > start) ::munmap(raw, base - start);
  ::munmap(reinterpret_cast<void*>(base + length), start + kHugePage - base);
  ::madvise(reinterpret_cast<void*>(base), length, MADV_HUGEPAGE);
  return reinterpret_cast<void*>(base);
}
}  // namespace big_buffer

template <class T>
struct BigAllocator {
  using value_type = T;
  BigAllocator() = default;
  template <class U>
  BigAllocator(const BigAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > SIZE_MAX / 2 / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < big_buffer::kMinBytes) return static_cast<T*>(::operator new(bytes));
    if (void* p = big_buffer::map(bytes)) return static_cast<T*>(p);
    throw std::bad_alloc();
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < big_buffer::kMinBytes) {
      ::operator delete(p);
    } else {
      ::munmap(p, big_buffer::mapped_length(bytes));
    }
  }
  template <class U>
  bool operator==(const BigAllocator<U>&) const noexcept {
    return true;
  }
};

// An array of T whose big blocks are on huge pages (above); a std::vector otherwise.
template <class T>
using BigVector = std::vector<T, BigAllocator<T>>;

}  // namespace ibr

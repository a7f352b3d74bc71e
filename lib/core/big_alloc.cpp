// The program's operator new and delete (replaceable allocation functions, [new.delete]):
// blocks of 1 MiB and more, the pixels of images, z-buffers and meshes, get a mapping of their
// own with transparent huge pages asked for (madvise(MADV_HUGEPAGE); Linux's default THP mode,
// "madvise", gives none otherwise). Touching fresh memory costs a page fault per page, and a
// command touches hundreds of MB once (a 1024² RGB float image is 12 MB: 3072 faults of 4 KiB
// pages, 6 of 2 MiB ones); on virtual machines, where a fault is dear, the faults were a third
// of a point render's whole process (docs/performance.md, whole processes). Smaller blocks
// come from malloc as usual. Every block carries a 16-byte tag in front of it, so delete tells
// the two apart; the alignment stays __STDCPP_DEFAULT_NEW_ALIGNMENT__ (16).
// A freed big mapping is kept (up to kKeepBlocks of them, kKeepBytes in all, the oldest given
// back first) and handed out again for a block of the same mapping length: a sequence of
// frames allocates the same buffers every frame, and without this paid the faults of every
// one of them again each frame. A big block of a length none of the kept ones has gives them
// all back before it is mapped. Kept memory is not zeroed again (operator new owes nothing).
// Linked into every executable that links ibr_core (lib/CMakeLists.txt); not in sanitized
// builds, whose runtime supplies its own operator new.
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>

namespace {

constexpr std::size_t kBig = std::size_t(1) << 20;   // blocks from their own mapping
constexpr std::size_t kHuge = std::size_t(2) << 20;  // x86-64's transparent huge page
constexpr std::size_t kHead = 64;                    // a big block's offset in its mapping
constexpr std::uint64_t kSmallTag = 0x69627273'6d616c6cULL, kBigTag = 0x69627262'69676267ULL;

struct Tag {
  std::uint64_t kind;
  std::uint64_t length;  // big blocks: the mapping's length (it starts kHead before the block)
};
static_assert(sizeof(Tag) == 16);

constexpr int kKeepBlocks = 8;
constexpr std::size_t kKeepBytes = std::size_t(256) << 20;

// Freed big mappings, oldest first: slots [0, count) hold them.
struct Kept {
  std::mutex mutex;
  void* base[kKeepBlocks] = {};
  std::size_t length[kKeepBlocks] = {};
  int count = 0;
  std::size_t bytes = 0;

  void remove(int k) {  // slot k, keeping the order of the others
    bytes -= length[k];
    for (--count; k < count; ++k) base[k] = base[k + 1], length[k] = length[k + 1];
  }
  void* take(std::size_t n) {
    std::lock_guard<std::mutex> lock(mutex);
    for (int k = count - 1; k >= 0; --k) {  // the newest first: warm in the caches
      if (length[k] != n) continue;
      void* b = base[k];
      remove(k);
      return b;
    }
    // A length none of them has: this is not a frame like the last one, so give them all
    // back first, and the process never holds more than it would without them.
    for (int k = 0; k < count; ++k) ::munmap(base[k], length[k]);
    count = 0, bytes = 0;
    return nullptr;
  }
  // Keeps the mapping, giving back the oldest ones to stay within the limits.
  void put(void* b, std::size_t n) {
    if (n > kKeepBytes) {
      ::munmap(b, n);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex);
    while (count > 0 && (count == kKeepBlocks || bytes + n > kKeepBytes)) {
      ::munmap(base[0], length[0]);
      remove(0);
    }
    base[count] = b, length[count] = n, ++count;
    bytes += n;
  }
};

Kept& kept() {
  static Kept* k = new (std::malloc(sizeof(Kept))) Kept;  // never destroyed: delete may run late
  return *k;
}

void* allocate(std::size_t n) noexcept {
  if (n >= kBig && n < SIZE_MAX / 2) {
    // A huge-page-aligned mapping (an over-long one, trimmed), the tag in its first 64 bytes.
    const std::size_t length = (n + kHead + kHuge - 1) / kHuge * kHuge;
    if (void* base = kept().take(length)) {
      auto* user = static_cast<unsigned char*>(base) + kHead;
      *reinterpret_cast<Tag*>(user - sizeof(Tag)) = {kBigTag, length};
      return user;
    }
    void* raw =
        ::mmap(nullptr, length + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) return nullptr;
    const auto start = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t base = (start + kHuge - 1) / kHuge * kHuge;
    if (base > start) ::munmap(raw, base - start);
    ::munmap(reinterpret_cast<void*>(base + length), start + kHuge - base);
    ::madvise(reinterpret_cast<void*>(base), length, MADV_HUGEPAGE);
    auto* user = reinterpret_cast<unsigned char*>(base) + kHead;
    *reinterpret_cast<Tag*>(user - sizeof(Tag)) = {kBigTag, length};
    return user;
  }
  auto* raw = static_cast<unsigned char*>(std::malloc(n + sizeof(Tag)));
  if (!raw) return nullptr;
  *reinterpret_cast<Tag*>(raw) = {kSmallTag, 0};
  return raw + sizeof(Tag);
}

void release(void* p) noexcept {
  if (!p) return;
  auto* user = static_cast<unsigned char*>(p);
  const Tag& tag = *reinterpret_cast<const Tag*>(user - sizeof(Tag));
  if (tag.kind == kBigTag) {
    kept().put(user - kHead, tag.length);
  } else {
    std::free(user - sizeof(Tag));
  }
}

}  // namespace

void* operator new(std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n);
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  release(p);
}

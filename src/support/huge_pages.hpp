// Memory for the geodesic engine's large arrays in transparent huge pages
// (internal; engine.hpp).
//
// A solve fills its memory once, as it grows, and then reads its window pool
// and history at random. In 4 KB pages that costs a page fault per 4 KB,
// which makes the first solve in a process markedly slower than a second
// one, whose memory malloc hands back already mapped. Linux backs a 2 MB-aligned anonymous mapping
// with 2 MB pages when asked to (madvise MADV_HUGEPAGE; Debian's kernels are
// in that "madvise" mode by default): 512 times fewer faults, and fewer TLB
// misses too. glibc's malloc asks only when the user sets
// GLIBC_TUNABLES=glibc.malloc.hugetlb=1 before the process starts, which a
// library cannot do for its callers; so the engine's tables take their
// memory from an arena of such mappings here, and the window history's
// blocks one mapping each. (The hint may be refused — THP disabled, or no
// huge page free — and the mapping is then an ordinary one.)
//
// Under AddressSanitizer everything goes through operator new, so the
// sanitizer keeps checking these arrays' bounds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <vector>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SYSTOLE_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define SYSTOLE_UNDER_ASAN 1
#endif
#if defined(__linux__) && !defined(SYSTOLE_UNDER_ASAN)
#include <sys/mman.h>
#define SYSTOLE_HUGE_PAGES 1
#endif

namespace systole::support {

inline constexpr std::size_t kHugePage = std::size_t(1) << 21;

inline std::size_t huge_rounded(std::size_t bytes) {
  return (bytes + kHugePage - 1) & ~(kHugePage - 1);
}

// At least `bytes` of zeroed memory, 2 MB-aligned, advised for huge pages.
// Only for bytes >= kHugePage.
inline void* huge_allocate(std::size_t bytes) {
#ifdef SYSTOLE_HUGE_PAGES
  const std::size_t size = huge_rounded(bytes);
  // map one huge page more and trim, for the alignment
  void* raw = mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto a = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t start = (a + kHugePage - 1) & ~(kHugePage - 1), end = a + size + kHugePage;
  if (start > a) munmap(raw, start - a);
  if (end > start + size) munmap(reinterpret_cast<void*>(start + size), end - (start + size));
  madvise(reinterpret_cast<void*>(start), size, MADV_HUGEPAGE);  // a hint: refusal leaves 4 KB pages
  return reinterpret_cast<void*>(start);
#else
  return ::operator new(bytes);
#endif
}

inline void huge_deallocate(void* p, std::size_t bytes) {
#ifdef SYSTOLE_HUGE_PAGES
  munmap(p, huge_rounded(bytes));
#else
  (void)bytes;
  ::operator delete(p);
#endif
}

// std::allocator, except that blocks of 2 MB and more come from huge_allocate
// (the window history's blocks, chunked_vector.hpp).
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    return static_cast<T*>(bytes >= kHugePage ? huge_allocate(bytes) : ::operator new(bytes));
  }
  void deallocate(T* p, std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= kHugePage)
      huge_deallocate(p, bytes);
    else
      ::operator delete(p);
  }
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) { return true; }
};

// A bump allocator over huge-page blocks for the engine's tables, which are
// made once (by vertex, edge, halfedge) and kept for the engine's life:
// dozens of arrays of 0.1-1 MB on a mesh of 20K faces, each of which would
// otherwise be a separate mmap (glibc's threshold is 128 KB) faulted in 4 KB
// at a time. Nothing is freed before the arena goes.
class HugeArena {
 public:
  HugeArena() = default;
  HugeArena(const HugeArena&) = delete;
  HugeArena& operator=(const HugeArena&) = delete;
  ~HugeArena() {
    for (const Block& b : blocks_) huge_deallocate(b.p, b.size);
  }
  void* take(std::size_t bytes, std::size_t align) {
    std::size_t at = (used_ + align - 1) & ~(align - 1);
    if (blocks_.empty() || at + bytes > blocks_.back().size) {
      const std::size_t size = huge_rounded(bytes > kBlock ? bytes : kBlock);
      blocks_.reserve(blocks_.size() + 1);
      blocks_.push_back({huge_allocate(size), size});
      at = 0;
    }
    used_ = at + bytes;
    return static_cast<char*>(blocks_.back().p) + at;
  }

 private:
  // Only the huge pages a table touches are backed, so a block costs its
  // touched pages, not its size: blocks large enough that a solve's tables
  // lie end to end in one or two of them leave one partly used page per
  // block, not one per 4 MB.
  static constexpr std::size_t kBlock = std::size_t(64) << 20;
  struct Block {
    void* p;
    std::size_t size;
  };
  std::vector<Block> blocks_;
  std::size_t used_ = 0;
};

// The allocator of the tables: from the arena it was made with (its memory
// returns with the arena), or from operator new when made without one — and
// always under AddressSanitizer, which then sees each table's own bounds.
// Tables are made with their arena and moved into place: the allocator
// moves with them.
template <class T>
struct ArenaAllocator {
  using value_type = T;
  using propagate_on_container_move_assignment = std::true_type;
  using propagate_on_container_copy_assignment = std::true_type;
  using propagate_on_container_swap = std::true_type;
  HugeArena* arena = nullptr;
  ArenaAllocator() = default;
  explicit ArenaAllocator(HugeArena* a) : arena(a) {}
  template <class U>
  ArenaAllocator(const ArenaAllocator<U>& o) : arena(o.arena) {}
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
#ifdef SYSTOLE_HUGE_PAGES
    if (arena) return static_cast<T*>(arena->take(n * sizeof(T), alignof(T)));
#endif
    return static_cast<T*>(::operator new(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t) {
#ifdef SYSTOLE_HUGE_PAGES
    if (arena) return;
#endif
    ::operator delete(p);
  }
  template <class U>
  friend bool operator==(const ArenaAllocator& a, const ArenaAllocator<U>& b) {
    return a.arena == b.arena;
  }
};

template <class T>
using Table = std::vector<T, ArenaAllocator<T>>;

}  // namespace systole::support

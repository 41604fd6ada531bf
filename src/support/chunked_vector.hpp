// An append-only array in fixed-size blocks, for the engine's window history.
//
// A std::vector that outgrows its capacity copies into one twice as large,
// so for a moment it holds both (a solve's history is the largest array of
// exact mode, tens of records per face). Blocks never move, and a block's untouched
// tail costs address space only (the records are trivially constructible:
// the memory stays as the kernel gave it until written). Blocks of 2 MB and
// more are in huge pages (huge_pages.hpp).
#pragma once

#include <cstddef>
#include <type_traits>
#include <vector>

#include "huge_pages.hpp"

namespace systole::support {

template <class T, std::size_t kLogBlock = 16>
class ChunkedVector {
  static_assert(std::is_trivially_default_constructible_v<T> && std::is_trivially_destructible_v<T>);
  static constexpr std::size_t kBlock = std::size_t(1) << kLogBlock;

 public:
  ChunkedVector() = default;
  ChunkedVector(const ChunkedVector&) = delete;
  ChunkedVector& operator=(const ChunkedVector&) = delete;
  ~ChunkedVector() {
    HugePageAllocator<T> a;
    for (T* b : blocks_) a.deallocate(b, kBlock);
  }
  void push_back(const T& x) {
    if ((size_ & (kBlock - 1)) == 0) {
      blocks_.reserve(blocks_.size() + 1);  // (so the push below cannot throw and leak the block)
      blocks_.push_back(HugePageAllocator<T>().allocate(kBlock));
    }
    blocks_.back()[size_ & (kBlock - 1)] = x;
    ++size_;
  }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return blocks_[i >> kLogBlock][i & (kBlock - 1)]; }
  const T& operator[](std::size_t i) const { return blocks_[i >> kLogBlock][i & (kBlock - 1)]; }

 private:
  std::vector<T*> blocks_;
  std::size_t size_ = 0;
};

}  // namespace systole::support

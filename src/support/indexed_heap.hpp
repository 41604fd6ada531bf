// The engine's event queue: a 4-ary min-heap of (key, id) with at most one
// entry per id, whose key can be changed in place. Entries are ordered by
// key, then id — a total order, so the sequence of pops does not depend on
// the heap's shape or history.
//
// It replaces a binary heap of version-stamped events, where a list whose
// nearest window got nearer, or a vertex whose distance improved, pushed a
// new event and left the old one to be skipped when popped: more than half
// the pops were such stale events, and every push and pop sifts through
// unpredictable comparisons. A 4-ary heap
// is half as deep as a binary one.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "huge_pages.hpp"

namespace systole::support {

class IndexedHeap {
 public:
  struct Entry {
    double key;
    std::uint32_t id;
  };

  /// Ids in [0, ids), none queued; its arrays in the arena when given one
  /// (huge_pages.hpp). The heap is reserved for 4096 + ids/64 entries: the
  /// engine's queue holds few at once (a few thousand at most, on meshes of
  /// hundreds of thousands of ids), and a reserve for every id would put
  /// mostly untouched room in the arena, whose touched ends each cost a
  /// whole huge page. Past it the heap grows, which leaves its old storage
  /// in the arena.
  void reset(std::size_t ids, HugeArena* arena = nullptr) {
    pos_ = Table<std::uint32_t>(ids, kAbsent, ArenaAllocator<std::uint32_t>(arena));
    heap_ = Table<Entry>(ArenaAllocator<Entry>(arena));
    if (arena) heap_.reserve(std::min<std::size_t>(ids, 4096 + ids / 64));
  }
  bool empty() const { return heap_.empty(); }
  const Entry& top() const { return heap_.front(); }
  /// Queues id with this key, or gives the queued id this key.
  void set(double key, std::uint32_t id) {
    std::uint32_t& p = pos_[id];
    if (p == kAbsent) {
      p = static_cast<std::uint32_t>(heap_.size());
      heap_.push_back({key, id});
      sift_up(p);
      return;
    }
    const Entry old = heap_[p];
    heap_[p].key = key;
    if (before(heap_[p], old))
      sift_up(p);
    else
      sift_down(p);
  }
  Entry pop() {
    const Entry e = heap_.front();
    pos_[e.id] = kAbsent;
    const Entry last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      // Floyd's bottom-up pop: the hole at the root goes down the path of
      // least children to a leaf, with no comparison against the last
      // entry, which then rises from there — it belongs near the bottom, so
      // it rises a step or two, where sifting it down from the root compared
      // it at every level, each comparison a coin flip for the branch
      // predictor.
      std::uint32_t i = 0;
      const std::uint32_t n = static_cast<std::uint32_t>(heap_.size());
      for (;;) {
        const std::uint32_t first = 4 * i + 1;
        if (first >= n) break;
        const std::uint32_t best = least_child(first, n);
        place(i, heap_[best]);
        i = best;
      }
      heap_[i] = last;
      sift_up(i);
    }
    return e;
  }

 private:
  static constexpr std::uint32_t kAbsent = 0xffffffffu;
  // (bitwise, not short-circuit: the comparison itself takes no branch)
  static bool before(const Entry& a, const Entry& b) { return (a.key < b.key) | ((a.key == b.key) & (a.id < b.id)); }
  // a when !b_first, else b — by arithmetic, which the compiler cannot turn
  // back into a branch.
  static std::uint32_t pick(std::uint32_t a, std::uint32_t b, bool b_first) { return a + (b - a) * static_cast<std::uint32_t>(b_first); }
  // The least of the children of a node, from its first child (< n): a
  // tournament of pairs when it has all four, without branches.
  std::uint32_t least_child(std::uint32_t first, std::uint32_t n) const {
    if (first + 4 <= n) [[likely]] {
      const std::uint32_t a = pick(first, first + 1, before(heap_[first + 1], heap_[first]));
      const std::uint32_t b = pick(first + 2, first + 3, before(heap_[first + 3], heap_[first + 2]));
      return pick(a, b, before(heap_[b], heap_[a]));
    }
    std::uint32_t best = first;
    for (std::uint32_t c = first + 1; c < n; ++c) best = pick(best, c, before(heap_[c], heap_[best]));
    return best;
  }
  void place(std::uint32_t i, const Entry& e) {
    heap_[i] = e;
    pos_[e.id] = i;
  }
  void sift_up(std::uint32_t i) {
    const Entry e = heap_[i];
    while (i > 0) {
      const std::uint32_t parent = (i - 1) / 4;
      if (!before(e, heap_[parent])) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, e);
  }
  void sift_down(std::uint32_t i) {
    const Entry e = heap_[i];
    const std::uint32_t n = static_cast<std::uint32_t>(heap_.size());
    for (;;) {
      const std::uint32_t first = 4 * i + 1;
      if (first >= n) break;
      const std::uint32_t best = least_child(first, n);
      if (!before(heap_[best], e)) break;
      place(i, heap_[best]);
      i = best;
    }
    place(i, e);
  }

  Table<Entry> heap_;
  Table<std::uint32_t> pos_;  // where each id is in heap_, or kAbsent
};

}  // namespace systole::support

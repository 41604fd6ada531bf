// The engine's event queue (src/support/indexed_heap.hpp): whatever the
// sequence of inserts, key changes (up and down) and pops, every pop must
// return the least (key, id) queued — the order the engine's results depend
// on — checked against an ordered set. Keys are drawn from a few values so
// that ties, broken by id, are common; heaps grow past several levels.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "../src/support/indexed_heap.hpp"

namespace {
using systole::support::IndexedHeap;
}

TEST(IndexedHeap, PopsInKeyThenIdOrderThroughChangesAndTies) {
  std::mt19937_64 rng(5);
  std::size_t pops = 0, changes = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::uint32_t ids = 1 + static_cast<std::uint32_t>(rng() % 3000);
    IndexedHeap heap;
    heap.reset(ids);
    std::set<std::pair<double, std::uint32_t>> ref;
    std::vector<double> key_of(ids, -1);  // -1: not queued
    std::uniform_int_distribution<int> small(0, 40);
    for (int step = 0; step < 20000; ++step) {
      const int what = static_cast<int>(rng() % 10);
      if (what < 6 || ref.empty()) {  // insert or change a key
        const std::uint32_t id = static_cast<std::uint32_t>(rng() % ids);
        const double key = 0.25 * small(rng);
        if (key_of[id] >= 0) ref.erase({key_of[id], id}), ++changes;
        key_of[id] = key;
        ref.insert({key, id});
        heap.set(key, id);
      } else {
        ASSERT_FALSE(heap.empty());
        ASSERT_EQ(heap.top().key, ref.begin()->first);
        ASSERT_EQ(heap.top().id, ref.begin()->second);
        const IndexedHeap::Entry e = heap.pop();
        ASSERT_EQ(e.key, ref.begin()->first) << trial << " " << step;
        ASSERT_EQ(e.id, ref.begin()->second) << trial << " " << step;
        key_of[e.id] = -1;
        ref.erase(ref.begin());
        ++pops;
      }
    }
    while (!ref.empty()) {  // drain
      const IndexedHeap::Entry e = heap.pop();
      ASSERT_EQ(e.key, ref.begin()->first);
      ASSERT_EQ(e.id, ref.begin()->second);
      ref.erase(ref.begin());
      ++pops;
    }
    EXPECT_TRUE(heap.empty());
  }
  EXPECT_GT(pops, 200000u);
  EXPECT_GT(changes, 100000u);
}

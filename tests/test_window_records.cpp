// The engine's packed window records (src/geodesic/window_records.hpp):
// every field comes back as it went in, across block boundaries, for the
// whole range of each field — parents from -1 to the largest int32,
// halfedges up to the narrow layout's 2^24 - 1, and past it on a mesh wide
// enough to need the byte beside each record.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "../src/geodesic/window_records.hpp"

namespace {
using systole::geodesic::detail::End;
using systole::geodesic::detail::Side;
using systole::geodesic::detail::WindowRecord;
using systole::geodesic::detail::WindowRecords;

void expect_round_trip(std::int32_t halfedges, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  WindowRecords records(halfedges);
  std::vector<WindowRecord> given;
  for (std::size_t i = 0; i < n; ++i) {
    WindowRecord r;
    switch (i % 4) {  // the extremes, then anything in range
      case 0: r.parent = -1; break;
      case 1: r.parent = std::numeric_limits<std::int32_t>::max(); break;
      default: r.parent = static_cast<std::int32_t>(rng() % (i + 1)) - 1;
    }
    r.h = i % 7 == 0 ? halfedges - 1 : static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(halfedges));
    r.k = static_cast<std::int8_t>(static_cast<int>(rng() % 4) - 1);
    r.side = static_cast<Side>(rng() % 3);
    r.e0 = static_cast<End>(rng() % 4);
    r.e1 = static_cast<End>(rng() % 4);
    records.push_back(r);
    given.push_back(r);
  }
  ASSERT_EQ(records.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const WindowRecord r = records[i];
    ASSERT_EQ(r.parent, given[i].parent) << i;
    ASSERT_EQ(r.h, given[i].h) << i;
    ASSERT_EQ(r.k, given[i].k) << i;
    ASSERT_EQ(r.side, given[i].side) << i;
    ASSERT_EQ(r.e0, given[i].e0) << i;
    ASSERT_EQ(r.e1, given[i].e1) << i;
  }
}
}  // namespace

TEST(WindowRecords, NarrowMeshesRoundTripEveryFieldAcrossBlocks) {
  // 600K records: past two of the 2^18-record blocks
  expect_round_trip(1 << 24, 600000, 1);  // the largest narrow mesh: h up to 2^24 - 1
  expect_round_trip(6, 1000, 2);
}

TEST(WindowRecords, WideMeshesKeepTheHalfedgesTopByte) {
  expect_round_trip((1 << 24) + 1, 300000, 3);
  expect_round_trip(std::numeric_limits<std::int32_t>::max(), 300000, 4);
}

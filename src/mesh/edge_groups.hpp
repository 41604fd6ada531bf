// The sides of a list of triangles grouped by undirected edge (internal).
//
// Side 3f + i of triangle f runs from t[i] to t[(i + 1) % 3]. Grouping is by
// buckets of the smaller endpoint (a counting sort) and a short sort within
// each bucket: linear time and no allocation per edge (a hash map of
// per-edge lists allocates for every edge).
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "systole/mesh/halfedge_mesh.hpp"

namespace systole::mesh::detail {

struct EdgeGroups {
  /// Side positions, grouped: group g is side[start[g] .. start[g + 1]), its
  /// sides in increasing position; groups ordered by (smaller, larger) endpoint.
  std::vector<std::uint32_t> side;
  std::vector<std::uint32_t> start;
  std::size_t size() const { return start.empty() ? 0 : start.size() - 1; }
};

/// Groups the sides for which keep(position) holds; every vertex index must
/// be in [0, num_vertices) and the two ends of a kept side distinct.
template <class Keep>
EdgeGroups group_sides(Index num_vertices, const std::vector<std::array<Index, 3>>& tris, Keep&& keep) {
  auto ends = [&](std::uint32_t p) {
    const auto& t = tris[p / 3];
    const Index a = t[p % 3], b = t[(p % 3 + 1) % 3];
    return a < b ? std::pair<Index, Index>{a, b} : std::pair<Index, Index>{b, a};
  };
  const std::uint32_t P = static_cast<std::uint32_t>(3 * tris.size());
  std::vector<std::uint32_t> bucket(static_cast<size_t>(num_vertices) + 1, 0);
  for (std::uint32_t p = 0; p < P; ++p)
    if (keep(p)) ++bucket[static_cast<size_t>(ends(p).first) + 1];
  for (size_t v = 0; v < static_cast<size_t>(num_vertices); ++v) bucket[v + 1] += bucket[v];
  EdgeGroups g;
  g.side.resize(bucket.back());
  {
    std::vector<std::uint32_t> fill(bucket.begin(), bucket.end() - 1);
    for (std::uint32_t p = 0; p < P; ++p)
      if (keep(p)) g.side[fill[static_cast<size_t>(ends(p).first)]++] = p;  // increasing p in each bucket
  }
  g.start.reserve(g.side.size() / 2 + 2);
  for (size_t v = 0; v < static_cast<size_t>(num_vertices); ++v) {
    auto first = g.side.begin() + bucket[v], last = g.side.begin() + bucket[v + 1];
    std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) {
      const Index ex = ends(x).second, ey = ends(y).second;
      return ex < ey || (ex == ey && x < y);
    });
    for (auto it = first; it != last; ++it)
      if (it == first || ends(*it).second != ends(*(it - 1)).second) g.start.push_back(static_cast<std::uint32_t>(it - g.side.begin()));
  }
  g.start.push_back(static_cast<std::uint32_t>(g.side.size()));
  return g;
}

}  // namespace systole::mesh::detail

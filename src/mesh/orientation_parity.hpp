// Shared by soup and gluing analysis (internal): orient faces by
// two-colouring them across their shared edges.
#pragma once
#include <utility>
#include <vector>

#include "systole/mesh/halfedge_mesh.hpp"

namespace systole::mesh::detail {

/// adj[f] lists (g, same): g shares an edge with f, traversed in the same
/// direction by both when same = 1 (then one of them must be flipped).
/// Fills parity (1 = flip) and returns the faces where a conflict was found
/// (empty iff every component is orientable).
inline std::vector<Index> orientation_parity(const std::vector<std::vector<std::pair<Index, int>>>& adj, std::vector<int>& parity) {
  std::vector<Index> conflicts;
  parity.assign(adj.size(), -1);
  for (size_t s = 0; s < adj.size(); ++s) {
    if (parity[s] != -1) continue;
    parity[s] = 0;
    std::vector<Index> stack{static_cast<Index>(s)};
    while (!stack.empty()) {
      Index f = stack.back();
      stack.pop_back();
      for (auto [g, same] : adj[static_cast<size_t>(f)]) {
        int want = parity[static_cast<size_t>(f)] ^ same;
        if (parity[static_cast<size_t>(g)] == -1) {
          parity[static_cast<size_t>(g)] = want;
          stack.push_back(g);
        } else if (parity[static_cast<size_t>(g)] != want) {
          conflicts.push_back(f);
        }
      }
    }
  }
  return conflicts;
}

}  // namespace systole::mesh::detail

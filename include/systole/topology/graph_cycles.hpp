// Shortest nontrivial cycles of a surface's edge graph (Erickson &
// Har-Peled 2004): at every basepoint x, the shortest-path tree T; by the
// 3-path condition a shortest nontrivial cycle through x is loop(T, e) for
// an edge e not in T, and that loop is noncontractible exactly when e's dual
// lies in the reduced dual cut graph R* (the 2-core of the dual graph of the
// edges not in T, the holes of the surface kept), nonseparating exactly when
// it is moreover no bridge of R*. The least over every basepoint is the
// answer (lecture notes, "Shortest nontrivial loops").
//
// Weighted by the exact edge lengths (square roots of the squared lengths):
// distances are certified double intervals, and where two of them overlap
// they are compared exactly, so no digit depends on the order of the work.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "systole/exact/expr.hpp"
#include "systole/geometry/surface.hpp"

namespace systole::topology {

using exact::Expr;
using mesh::Index;

enum class Nontrivial { kNoncontractible, kNonseparating };
const char* to_string(Nontrivial k);

struct GraphCycleOptions {
  /// Every edge of length 1 (breadth-first trees) instead of its length.
  bool unweighted = false;
  /// Worker threads for the basepoints (the answer is the same for any).
  int threads = 1;
  /// Prune: stop each basepoint's tree at half the best length so far (off:
  /// every tree whole; the same answer, a cross-check).
  bool prune = true;
  /// Only these basepoints (empty: every vertex).
  std::vector<Index> basepoints;
  /// Called now and then with (basepoints done, basepoints in all, best length so far).
  std::function<void(std::size_t, std::size_t, double)> progress;
};

struct GraphCycle {
  bool found = false;  // false on surfaces with no nontrivial cycle (genus 0, no holes)
  /// The cycle as a closed walk of halfedges, starting at the basepoint.
  std::vector<Index> halfedges;
  Expr length;                                // exact: a sum of square roots (or the edge count)
  double length_value = 0;                    // its nearest double
  double length_lower = 0, length_upper = 0;  // certified bounds
  Index basepoint = mesh::kNone;
  Index closing_edge = mesh::kNone;  // the edge e of loop(T, e)
  bool separating = false;           // (a noncontractible cycle may separate)
  struct Stats {
    std::size_t basepoints = 0;        // trees grown
    std::size_t vertices_reached = 0;  // summed over the trees (pruning's effect)
    std::size_t exact_comparisons = 0;
    double seconds = 0;
  } stats;
};

/// The shortest cycle of the kind on the surface's edge graph. Ties between
/// equal lengths (decided exactly) go to the lowest basepoint, then the
/// lowest closing edge. Isolated vertices lie on no cycle. Throws
/// UnsupportedSurface on a surface with no edges or an edge of length 0.
GraphCycle shortest_graph_cycle(const geometry::Surface& s, Nontrivial kind, const GraphCycleOptions& opt = {});

}  // namespace systole::topology

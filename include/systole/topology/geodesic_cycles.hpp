// Shortest nontrivial closed geodesics of a PL surface, exactly: the
// continuous problem, not restricted to edges (lecture notes, "Continuous
// surfaces").
//
// A shortest noncontractible (nonseparating) closed curve is a closed
// geodesic; slid across its flat cylinder, if it has one, it meets a vertex
// of cone angle ≥ 2π or a reflex boundary vertex, so those are the
// basepoints. At a basepoint x the curve is two shortest paths from x to the
// point y opposite x (3-path condition), straight at y: in the face of y the
// two windows (or corners) they come through have images S_A, S_B with
// distances σ_A, σ_B, y lies on the segment S_A S_B, and the curve's length
// is σ_A + σ_B + |S_A S_B|. Every such pair of a face is a real closed curve
// of exactly that length, so the least over pairs whose curve is of the kind
// (classified by the topology toolkit on an edge walk homotopic to it) is
// the answer.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "systole/exact/expr.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/geometry/surface.hpp"
#include "systole/topology/graph_cycles.hpp"

namespace systole::topology {

struct GeodesicCycleOptions {
  /// Only these basepoints (empty: every vertex of cone angle ≥ 2π and every
  /// reflex boundary vertex).
  std::vector<Index> basepoints;
  /// Called after each basepoint with (done, in all, best length so far).
  std::function<void(std::size_t, std::size_t, double)> progress;
};

struct GeodesicCycle {
  bool found = false;
  Expr length;  // exact
  double length_value = 0, length_lower = 0, length_upper = 0;
  Index basepoint = mesh::kNone;
  /// The point opposite the basepoint: a face and exact barycentric
  /// coordinates (w.r.t. face_vertices(face)).
  Index antipode_face = mesh::kNone;
  std::array<Expr, 3> antipode_barycentric;
  /// The two shortest paths from the basepoint towards the antipode: up to
  /// the last edge they cross (or the corner they leave from) before it.
  geodesic::Path half_a, half_b;
  /// A closed edge walk homotopic to the curve (what it was classified by).
  std::vector<Index> walk;
  bool separating = false;
  /// The edge graph's cycle of the kind: the bound the search starts from.
  GraphCycle graph;
  struct Stats {
    std::size_t basepoints = 0, windows = 0, pairs = 0, curves_classified = 0;
    std::size_t undecided = 0;  // pairs no exact test settled (skipped: the answer is then not certified)
    double seconds = 0;
  } stats;
};

/// The shortest closed geodesic of the kind on the surface, exactly.
/// Sources are vertices; the surface must be one GeodesicSolver accepts
/// (UnsupportedSurface otherwise).
GeodesicCycle shortest_geodesic_cycle(const geometry::Surface& s, Nontrivial kind, const GeodesicCycleOptions& opt = {});

}  // namespace systole::topology

// Intrinsic Delaunay triangulation by edge flips (Bobenko & Springborn 2007,
// "A discrete Laplace-Beltrami operator for simplicial surfaces"; Indermitte
// et al. 2001): flip any edge whose opposite angles sum to more than π until
// none is left. A non-Delaunay edge is always flippable (its quadrilateral is
// strictly convex), and every flip strictly decreases a bounded energy, so
// the loop terminates on every input.
//
// Tie rule: the predicate is decided exactly; an edge whose opposite angles
// sum to exactly π (co-circular quadrilateral) is Delaunay and is never
// flipped. The result is then one of the Delaunay triangulations of the
// surface (unique up to flips of such co-circular edges).
#pragma once
#include <cstdint>
#include <functional>

#include "systole/geometry/angles.hpp"
#include "systole/intrinsic/intrinsic_triangulation.hpp"

namespace systole::intrinsic {

struct DelaunayStats {
  std::uint64_t flips = 0;
  std::uint64_t edges_tested = 0;
  /// Smallest corner angle before and after, certified (radians; see
  /// geometry::degrees_text).
  exact::Enclosure min_angle_before, min_angle_after;
  double seconds = 0;
};

/// Flips t to an intrinsic Delaunay triangulation. `progress`, if set, is
/// called now and then with the number of flips so far.
DelaunayStats flip_to_delaunay(IntrinsicTriangulation& t, const std::function<void(std::uint64_t)>& progress = {});

/// True when every edge is locally Delaunay (decided exactly); otherwise
/// false and, if `offending` is given, one edge that is not.
bool is_delaunay(IntrinsicTriangulation& t, Index* offending = nullptr);

/// Smallest corner angle, certified (computes every exact length).
exact::Enclosure min_angle(IntrinsicTriangulation& t);

}  // namespace systole::intrinsic

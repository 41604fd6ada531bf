// Straightest geodesics: from a point inside a face, go straight in a given
// direction for a given length, unfolding face after face (Polthier &
// Schmies' straightest geodesics coincide with straight lines in the
// unfolding until a vertex is met). Exact: crossings are decided and
// computed in the field of the unfolding.
#pragma once
#include <vector>

#include "systole/geodesic/distance.hpp"

namespace systole::geodesic {

/// The default bound on the edges a trace may cross.
inline constexpr std::size_t kDefaultMaxCrossings = 100000;

struct TraceResult {
  /// Start, one point per edge crossed (exact parameter), end.
  std::vector<PathPoint> points;
  std::vector<Index> edges_crossed;
  /// Why the trace ended.
  enum class End { kLength, kBoundary, kVertex } end = End::kLength;
  Index end_face = mesh::kNone;    // face holding the end point (kLength)
  Index end_vertex = mesh::kNone;  // kVertex: the vertex hit exactly
  /// End point's barycentric coordinates in end_face w.r.t. face_vertices(end_face).
  std::array<Expr, 3> end_bary;
  Expr length;  // length travelled (exact)
};

/// Traces from `start` (a face point) in direction (dx, dy), given in the
/// frame of face_halfedge(start face): dx along its first edge
/// (origin → tip), dy to the left of it; the direction need not be
/// normalised. Stops after `length`, at the boundary, or exactly at a vertex.
/// Every crossing is kept (an exact point each), so the work is bounded:
/// more than `max_crossings` edges crossed throws NumericLimit.
TraceResult trace_straightest(const Surface& s, const SurfacePoint& start, const Expr& dx, const Expr& dy, const Expr& length,
                              std::size_t max_crossings = kDefaultMaxCrossings);

}  // namespace systole::geodesic

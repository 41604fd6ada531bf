// Tracing intrinsic edges and curves back onto the input surface.
//
// An intrinsic edge's crossing sequence (from the normal coordinates and
// roundabouts) names the input faces it runs through; unfolding those faces
// exactly (geometry::StripBuilder) places the edge as a straight segment, and
// each crossing with an input edge gets its exact parameter. A segment inside
// an intrinsic face (a piece of a geodesic path) is placed in the frame of
// one of the face's corners — the strips of the two sides at that corner
// joined by the fan of input faces between them — and then walked face by
// face with exact orientation tests.
#pragma once
#include <array>
#include <vector>

#include "systole/intrinsic/intrinsic_triangulation.hpp"

namespace systole::intrinsic {

/// A point of the input surface with exact (possibly irrational)
/// parameters: a vertex, a point on an input edge at t along halfedge 2e,
/// or a point in an input face with barycentrics w.r.t. face_vertices(f).
struct InputPoint {
  enum class Kind { kVertex, kEdge, kFace };
  Kind kind = Kind::kVertex;
  Index element = 0;
  Expr t;
  std::array<Expr, 3> bary;
  /// Double approximation of the 3D position (embedded inputs) — for writers.
  std::array<double, 3> position(const Surface& s) const;
};

/// A curve on the input: its points in order (vertices, one point per input
/// edge crossed, and the ends), and the input edges crossed.
struct InputCurve {
  std::vector<InputPoint> points;
  std::vector<Index> edges_crossed;
};

/// A point of the intrinsic triangulation: a vertex, or a point at exact
/// parameter t along intrinsic halfedge 2e of edge e.
struct IntrinsicPoint {
  bool is_vertex = true;
  Index element = 0;
  Expr t;
};

/// One crossing of an intrinsic edge with an input edge: the input halfedge
/// crossed (the halfedge of the face the intrinsic edge is in before), and
/// the exact parameters of the crossing along the intrinsic halfedge and
/// along the input edge (its halfedge 2a).
struct EdgeCrossing {
  Index crossed;
  Expr along_intrinsic, along_input;
};
/// The crossings of the straight segment that starts at origin(start) in
/// face(start) and crosses `crossed` in order (an intrinsic halfedge's
/// crossing sequence), by exact unfolding.
std::vector<EdgeCrossing> edge_crossings(const Surface& input, Index start, const std::vector<Index>& crossed);

/// √(16·area²) = 4·area of intrinsic face f as a value of the input's field
/// Q(√h_f) (the face laid out through the input strips of two of its
/// sides), so the geodesic engine on the intrinsic surface never nests
/// radicals below its final square roots.
Expr intrinsic_sqrt_heron16(const IntrinsicTriangulation& t, Index f);

/// Intrinsic halfedge h traced on the input, origin to tip.
InputCurve trace_edge(const IntrinsicTriangulation& t, Index h);

/// A closed or open edge path of the intrinsic triangulation (consecutive
/// halfedges, tip of one = origin of the next) traced on the input.
InputCurve trace_edge_path(const IntrinsicTriangulation& t, const std::vector<Index>& halfedges);

/// Where an intrinsic point lies on the input.
InputPoint locate(const IntrinsicTriangulation& t, const IntrinsicPoint& p);

/// A polyline of the intrinsic triangulation whose consecutive points lie on
/// a common intrinsic face (or are the ends of an intrinsic edge), such as a
/// geodesic path computed on it, traced on the input: every input edge it
/// crosses, with exact parameters. Throws InvalidInput if two consecutive
/// points share no intrinsic face.
InputCurve trace_polyline(const IntrinsicTriangulation& t, const std::vector<IntrinsicPoint>& points);

}  // namespace systole::intrinsic

// The common subdivision of the input and an intrinsic triangulation: the
// input faces cut along the intrinsic edges (Gillespie, Sharp & Crane 2021,
// §5). Its vertices are the input vertices and every crossing of an
// intrinsic edge with an input edge, each tagged by where it lies on both
// triangulations; its faces are convex polygons, each inside one input face
// and one intrinsic face, also given triangulated without degenerate
// triangles (collinearity is decided combinatorially: three points are
// collinear exactly when they lie on one input side).
//
// Everything combinatorial comes from walking each input edge across the
// intrinsic triangulation with the normal coordinates (the order of the
// crossings along both edges, the input face of every piece), so no
// geometric decision is made; the crossing parameters are computed after,
// in double precision always and exactly (by unfolding) on request.
#pragma once
#include <array>
#include <vector>

#include "systole/intrinsic/tracing.hpp"

namespace systole::intrinsic {

struct CommonSubdivision {
  struct Vertex {
    /// Input vertex, or input edge with its parameter t along 2e (exact
    /// when asked for, see common_subdivision; else t is left 0).
    InputPoint on_input;
    /// Intrinsic vertex, or intrinsic edge with its parameter along 2e.
    IntrinsicPoint on_intrinsic;
    /// The two parameters in double precision (crossing vertices).
    double input_t = 0, intrinsic_t = 0;
  };
  std::vector<Vertex> vertices;
  bool exact_parameters = false;
  /// Polygon p has vertices polygon_vertices[polygon_offsets[p] ..
  /// polygon_offsets[p+1]) counterclockwise, and lies in polygon_input_face[p].
  std::vector<Index> polygon_vertices;
  std::vector<std::size_t> polygon_offsets;
  std::vector<Index> polygon_input_face;
  std::size_t num_polygons() const { return polygon_input_face.size(); }
  std::vector<std::array<Index, 3>> triangles;
  std::vector<Index> triangle_polygon;
  /// Approximate 3D position of vertex i (embedded inputs; zeros otherwise).
  std::array<double, 3> position(const Surface& s, size_t i) const;
};

/// Throws NumericLimit when the subdivision would have more than `limit`
/// crossing vertices (normal coordinates too large to enumerate).
CommonSubdivision common_subdivision(const IntrinsicTriangulation& t, bool exact_parameters = true,
                                     std::uint64_t limit = std::uint64_t(1) << 28);

}  // namespace systole::intrinsic

// The common subdivision of the input and an intrinsic triangulation: the
// input faces cut along the intrinsic edges (Gillespie, Sharp & Crane 2021,
// §5). Its vertices are the input vertices and every crossing of an
// intrinsic edge with an input edge, each tagged by where it lies on both
// triangulations with exact parameters; its faces are convex polygons, each
// inside one input face and one intrinsic face, also given triangulated
// (without degenerate triangles: collinearity is decided combinatorially —
// three points are collinear exactly when they lie on one input side).
#pragma once
#include <array>
#include <vector>

#include "systole/intrinsic/tracing.hpp"

namespace systole::intrinsic {

struct CommonSubdivision {
  struct Vertex {
    InputPoint on_input;
    IntrinsicPoint on_intrinsic;
  };
  std::vector<Vertex> vertices;
  std::vector<std::vector<Index>> polygons;
  std::vector<Index> polygon_input_face;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<Index> triangle_polygon;
};

CommonSubdivision common_subdivision(const IntrinsicTriangulation& t);

}  // namespace systole::intrinsic

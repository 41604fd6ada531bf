// Orientation analysis of intrinsic gluings (triangles given by signed edge
// labels): a label used twice with the same sign means the two triangles
// disagree on orientation. If flipping some triangles fixes every such pair
// the gluing is orientable and is reoriented; otherwise it is not.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "systole/mesh/halfedge_mesh.hpp"

namespace systole::mesh {

struct GluingReport {
  bool orientable = true;
  std::vector<Index> reoriented_faces;  // flipped: (x,y,z) -> (~z,~y,~x)
  std::vector<Index> same_sign_labels;  // labels used twice with one sign
};

/// Reverses a face given by signed labels: (x,y,z) -> (~z,~y,~x).
std::array<Index, 3> reverse_face(const std::array<Index, 3>& f);

GluingReport analyze_gluing(Index num_edges, std::vector<std::array<Index, 3>>& faces, bool reorient);

}  // namespace systole::mesh

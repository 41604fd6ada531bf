// Topological validation of a triangle soup (vertex-indexed triangles, as read
// from OFF/OBJ/PLY/STL) without building a halfedge mesh: `systole info`
// reports, it never refuses. Algorithms that need a manifold call
// require_manifold(), which throws with the same findings.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "systole/mesh/halfedge_mesh.hpp"

namespace systole::mesh {

struct TriangleSoup {
  Index num_vertices = 0;
  std::vector<std::array<Index, 3>> triangles;
  /// Per triangle: the input polygon it came from and its line in the file
  /// (0 when unknown), so reports can name what the user wrote.
  std::vector<Index> source_face;
  std::vector<long> source_line;
};

struct ComponentTopology {
  Index vertices = 0, edges = 0, faces = 0, boundary_loops = 0;
  long euler = 0;
  bool orientable = true;
  bool manifold = true;
  /// Orientable genus (2 - χ - b)/2, or nonorientable genus 2 - χ - b.
  long genus = 0;
};

struct SoupReport {
  std::vector<ComponentTopology> components;
  std::vector<Index> isolated_vertices;
  std::vector<Index> repeated_vertex_faces;             // a triangle uses a vertex twice
  std::vector<std::array<Index, 2>> nonmanifold_edges;  // more than two faces
  std::vector<Index> nonmanifold_vertices;              // faces around it form >1 fan
  std::vector<Index> reoriented_faces;                  // flipped to agree with neighbours
  bool orientable = true;                               // every component
  Index edges = 0, boundary_edges = 0;
  bool manifold() const { return repeated_vertex_faces.empty() && nonmanifold_edges.empty() && nonmanifold_vertices.empty(); }
  /// One line per problem, naming element ids (at most `limit` ids each).
  std::vector<std::string> problems(size_t limit = 20) const;
};

/// Analyses the soup. If orientable, `oriented` (when given) receives the
/// triangles with reoriented_faces flipped so that they agree.
SoupReport analyze_soup(const TriangleSoup& soup, std::vector<std::array<Index, 3>>* oriented = nullptr);

/// Topology of every connected component of a halfedge mesh (oriented and
/// manifold by construction; isolated vertices are not counted).
std::vector<ComponentTopology> components(const HalfedgeMesh& m);

/// Builds the halfedge mesh, reorienting faces when needed; throws
/// UnsupportedSurface listing the problems if the soup is not an orientable
/// manifold with boundary. `what` names the input in the message.
HalfedgeMesh require_manifold(const TriangleSoup& soup, const std::string& what, SoupReport* report = nullptr);

}  // namespace systole::mesh

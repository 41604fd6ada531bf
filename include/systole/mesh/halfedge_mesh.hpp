// Index-based halfedge connectivity for triangulated surfaces, including
// Δ-complexes: self-loops, multi-edges, a single vertex, faces glued to
// themselves (they appear after intrinsic flips and in intrinsic inputs).
//
// Halfedges come in pairs: edge e owns halfedges 2e and 2e+1 = twin.
// A boundary halfedge has face() == kNone; boundary halfedges form loops
// through next()/prev(). Faces are triangles, oriented counterclockwise.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace systole::mesh {

using Index = std::int32_t;
inline constexpr Index kNone = -1;

class HalfedgeMesh {
 public:
  HalfedgeMesh() = default;

  /// From consistently oriented triangles over vertices 0..num_vertices-1.
  /// Throws UnsupportedSurface naming the edge/vertex if the triangles do not
  /// form an oriented 2-manifold with boundary (use analyze_soup to report).
  static HalfedgeMesh from_triangles(Index num_vertices, const std::vector<std::array<Index, 3>>& triangles);

  /// From faces given as three signed edge labels in counterclockwise order
  /// (label e ≥ 0, its reverse ~e = -e-1). Each label appears at most once
  /// with each sign; a label used once is a boundary edge. Vertices are the
  /// classes of corners identified by the gluing.
  static HalfedgeMesh from_gluing(Index num_edges, const std::vector<std::array<Index, 3>>& faces);

  Index num_vertices() const { return static_cast<Index>(vertex_he_.size()); }
  Index num_edges() const { return static_cast<Index>(origin_.size() / 2); }
  Index num_halfedges() const { return static_cast<Index>(origin_.size()); }
  Index num_faces() const { return static_cast<Index>(face_he_.size()); }

  static Index twin(Index h) { return h ^ 1; }
  static Index edge(Index h) { return h >> 1; }
  static Index halfedge(Index e, int side = 0) { return 2 * e + side; }
  Index next(Index h) const { return next_[static_cast<size_t>(h)]; }
  Index prev(Index h) const { return prev_[static_cast<size_t>(h)]; }
  Index origin(Index h) const { return origin_[static_cast<size_t>(h)]; }
  Index tip(Index h) const { return origin(twin(h)); }
  Index face(Index h) const { return face_[static_cast<size_t>(h)]; }
  bool is_boundary(Index h) const { return face(h) == kNone; }
  bool is_boundary_edge(Index e) const { return is_boundary(2 * e) || is_boundary(2 * e + 1); }
  /// One halfedge of face f (the one its first corner starts).
  Index face_halfedge(Index f) const { return face_he_[static_cast<size_t>(f)]; }
  /// One outgoing halfedge of v; a boundary one if v is on the boundary.
  Index vertex_halfedge(Index v) const { return vertex_he_[static_cast<size_t>(v)]; }
  bool is_boundary_vertex(Index v) const { return is_boundary(vertex_halfedge(v)); }
  /// Next outgoing halfedge counterclockwise around origin(h).
  Index rotate_ccw(Index h) const { return twin(prev(h)); }
  /// Vertices of face f in order.
  std::array<Index, 3> face_vertices(Index f) const;
  /// Outgoing halfedges of v, counterclockwise, starting at vertex_halfedge(v).
  std::vector<Index> outgoing(Index v) const;
  /// The same into `out` (cleared first), which keeps its storage: for
  /// loops over many vertices.
  void outgoing(Index v, std::vector<Index>& out) const;
  Index degree(Index v) const { return static_cast<Index>(outgoing(v).size()); }
  /// Number of boundary loops.
  Index num_boundary_loops() const;

  /// Flips edge e inside the quadrilateral of its two faces. Returns false
  /// (and changes nothing) for boundary edges and edges with the same face
  /// on both sides. Halfedge 2e keeps its index and runs between the two
  /// opposite corners afterwards.
  bool flip(Index e);
  /// Inserts a vertex inside face f, splitting it into three. Returns it.
  Index split_face(Index f);
  /// Inserts a vertex on edge e, splitting it and its (one or two) faces.
  /// Halfedge 2e keeps its origin and ends at the new vertex. Returns it.
  Index split_edge(Index e);

  /// Checks every connectivity invariant; returns "" or the first violation.
  std::string check_invariants() const;

 private:
  void link(Index a, Index b) {
    next_[static_cast<size_t>(a)] = b;
    prev_[static_cast<size_t>(b)] = a;
  }
  void set_face(Index f, Index h0, Index h1, Index h2);
  Index new_edge();
  Index new_vertex(Index out);
  Index new_face();
  void finish_boundary_and_vertices(Index num_vertices_hint, bool from_labels);

  std::vector<Index> next_, prev_, origin_, face_;
  std::vector<Index> face_he_, vertex_he_;
};

}  // namespace systole::mesh

// A PL surface: halfedge connectivity plus exact geometry. The metric is
// given by the squared length of every edge (an exact Expr; rational for
// meshes with rational coordinates). Embedded meshes also keep their exact
// 3D vertex coordinates.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "systole/exact/expr.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/mesh/halfedge_mesh.hpp"

namespace systole::geometry {

using exact::Expr;
using exact::Rational;
using mesh::Index;
using Point3 = std::array<Rational, 3>;

class Surface {
 public:
  Surface() = default;
  /// Embedded surface: squared lengths are computed from the coordinates.
  Surface(mesh::HalfedgeMesh m, std::vector<Point3> positions);
  /// Intrinsic surface: one squared length per edge. Throws InvalidInput
  /// naming the face if a triangle violates the triangle inequality
  /// strictly (equality gives a degenerate, zero-area face, which is kept
  /// and reported).
  Surface(mesh::HalfedgeMesh m, std::vector<Expr> squared_lengths);

  const mesh::HalfedgeMesh& mesh() const { return mesh_; }
  bool embedded() const { return !positions_.empty(); }
  const std::vector<Point3>& positions() const { return positions_; }
  const Expr& squared_length(Index e) const { return sq_len_[static_cast<size_t>(e)]; }
  /// Certified double bounds of squared_length(e) (its expression's cached
  /// enclosure), kept in one array: the geodesic solver and the vertex
  /// classification read every edge's, and reading them through the
  /// expressions' scattered nodes costs cache misses.
  const exact::Enclosure& squared_length_bounds(Index e) const { return sq_len_bounds_[static_cast<size_t>(e)]; }
  /// Length of edge e (sqrt of the squared length; rational when a square).
  Expr length(Index e) const { return exact::sqrt(squared_length(e)); }

  /// h_f = 16·area(f)², from the squared lengths (Heron). Non-negative.
  Expr heron16(Index f) const;
  /// heron16(f) as a rational when all three squared lengths are rational
  /// (every embedded mesh), without making an expression; else nullopt.
  std::optional<exact::Rational> heron16_rational(Index f) const;
  /// The first face of zero area (decided exactly; double intervals settle
  /// almost every face first), or mesh::kNone.
  Index first_zero_area_face() const;
  /// √h_f, the positive root: exact::sqrt(heron16(f)) unless roots were
  /// supplied with set_sqrt_heron16 (an intrinsic triangulation gives them as
  /// values of the input's field, so nothing built on them nests radicals).
  Expr sqrt_heron16(Index f) const;
  /// Supplies √h_f for every face. Throws std::logic_error if one is not
  /// compatible with heron16(f) (certified enclosures of both disagree).
  void set_sqrt_heron16(std::vector<Expr> roots);
  /// Whether the roots were supplied (set_sqrt_heron16).
  bool roots_supplied() const { return !sqrt_h16_.empty(); }
  /// Area of face f: √h_f / 4.
  Expr area(Index f) const;
  /// Total area (exact expression).
  Expr total_area() const;

  /// Optional names of vertices (intrinsic inputs) and the input name.
  std::vector<std::string> vertex_names;
  std::string name;

 private:
  void check_triangles() const;
  mesh::HalfedgeMesh mesh_;
  std::vector<Point3> positions_;
  std::vector<Expr> sq_len_;
  std::vector<exact::Enclosure> sq_len_bounds_;  // by edge, made with sq_len_ (keep_bounds)
  void keep_bounds();
  std::vector<Expr> sqrt_h16_;  // optional
};

/// Squared distance between two exact points.
Rational squared_distance(const Point3& a, const Point3& b);

}  // namespace systole::geometry

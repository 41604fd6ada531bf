// Intrinsic triangulations (layer intrinsic/, DESIGN.md): the same surface
// and metric as the input, other edges — geodesic segments between input
// vertices that may cross input triangles.
//
// Every intrinsic edge e records its *normal coordinate* n(e): how many times
// input edges cross it (Gillespie, Sharp & Crane 2021, "Integer coordinates
// for intrinsic geometry processing"), as an exact::Integer (64-bit, promoted
// to GMP, never wrapping), plus whether it coincides with an input edge
// ("shared"). Inside one intrinsic triangle the input edges are straight
// segments of two kinds: corner arcs (cutting off a corner) and arcs
// emanating from a corner to the opposite side; at most one corner of a
// triangle has emanating arcs (two cevians from different corners cross), and
// none then cuts it off, so the three n's determine every count (see
// corner_counts). Each intrinsic halfedge also keeps its *roundabout*: where
// it leaves its origin among the input halfedges there (cyclic index in
// input.mesh().outgoing(v)). Together they make tracing unambiguous.
//
// Edge lengths: every edge keeps a certified double interval of its squared
// length, updated on each flip from the quadrilateral (a filter, never a
// decision by itself). Exact squared lengths are made when a decision needs
// them — by unfolding the input faces the edge crosses (its crossing
// sequence comes from the normal coordinates), so values stay in the
// non-nested field Q(√h_f) (DESIGN.md, Numbers §2) — or directly when the
// flip formula folds to a rational (flat lattices such as Fibonacci tori).
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "systole/exact/expr.hpp"
#include "systole/exact/integer.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geometry/surface.hpp"

namespace systole::intrinsic {

using exact::Expr;
using exact::Integer;
using geometry::Surface;
using mesh::HalfedgeMesh;
using mesh::Index;

/// Counts of input-edge arcs inside one intrinsic triangle, by corner.
/// Corner k is origin(s_k) for s_0 = the given halfedge, s_1 = next, s_2 =
/// next of next. corner[k]: arcs cutting off corner k; emanating[k]: arcs
/// from corner k to the opposite side s_{k+1}. Along side s_k from its
/// origin: corner[k] arcs, then emanating[k+2], then corner[k+1].
struct CornerCounts {
  Integer corner[3], emanating[3];
};

/// Counts from the three normal coordinates n_k of the sides s_k.
CornerCounts corner_counts_of(const Integer n[3]);

/// The flip of the edge between triangles A (corners i, j, k, given from the
/// halfedge i→j) and B (corners j, i, l, from j→i): crossings of the new
/// edge kl, whether kl is an input edge, and the input halfedges at k (after
/// k→i) and at l (after l→j) that come before the new edge.
struct FlipCounts {
  Integer n, before_k, before_l;
  bool shared = false;
};
FlipCounts flip_counts(const CornerCounts& A, const CornerCounts& B, bool diagonal_shared);

class IntrinsicTriangulation {
 public:
  /// Starts equal to the input (every edge shared). Throws
  /// UnsupportedSurface naming the face if an input face has zero area
  /// (degenerate triangles have no angles to flip by).
  ///
  /// With per_input_edge_counts, every intrinsic edge also keeps how many
  /// times it crosses each input edge, updated exactly on each flip (the flip
  /// formula holds for each input edge alone) — counts without enumerating
  /// the crossings (e.g. ~10²¹ on the Fibonacci torus T(100)).
  explicit IntrinsicTriangulation(const Surface& input, bool per_input_edge_counts = false);

  const Surface& input() const { return *input_; }
  const HalfedgeMesh& mesh() const { return mesh_; }

  /// Number of input-edge crossings of intrinsic edge e (0 when shared).
  const Integer& normal_coordinate(Index e) const { return n_[static_cast<size_t>(e)]; }
  /// True when intrinsic edge e is an input edge.
  bool shared(Index e) const { return shared_[static_cast<size_t>(e)] != 0; }
  /// Index, in input.mesh().outgoing(origin(h)), of the first input halfedge
  /// at or counterclockwise after h's direction.
  std::int32_t roundabout(Index h) const { return round_[static_cast<size_t>(h)]; }
  /// The input halfedge that intrinsic halfedge h coincides with, or kNone.
  Index shared_input_halfedge(Index h) const;
  CornerCounts corner_counts(Index h) const;

  /// (input edge, number of crossings) for intrinsic edge e, sorted by input
  /// edge; empty for shared edges. Only with per_input_edge_counts.
  using PerInput = std::vector<std::pair<Index, Integer>>;
  const PerInput& crossings_per_input_edge(Index e) const;
  bool has_crossings_per_input_edge() const { return per_input_ != nullptr; }

  /// Certified enclosure of the squared length of e.
  exact::Enclosure squared_length_bounds(Index e) const { return len2_[static_cast<size_t>(e)]; }
  /// Exact squared length of e (made and cached on first use).
  const Expr& exact_squared_length(Index e) const;
  /// Whether the exact value is already known.
  bool has_exact_squared_length(Index e) const { return exact_[static_cast<size_t>(e)].has_value(); }

  /// Input halfedges crossed by intrinsic halfedge h from origin to tip, each
  /// given as the halfedge of the face h is in before crossing (the
  /// convention of geometry::unfold_strip), and the input halfedge whose face
  /// h starts in. Throws NumericLimit beyond `limit` crossings.
  struct CrossingSequence {
    Index start = mesh::kNone;  // input halfedge out of origin(h): h starts in its face
    std::vector<Index> crossed;
  };
  CrossingSequence crossing_sequence(Index h, std::uint64_t limit = kDefaultCrossingLimit) const;
  static constexpr std::uint64_t kDefaultCrossingLimit = 1u << 22;

  /// Walks input halfedge a across the intrinsic triangulation from its
  /// origin to its tip, calling visit(s, p) for every intrinsic edge it
  /// crosses, in order: s is the intrinsic halfedge of the face being left
  /// and p the crossing's position along s from origin(s) (1-based). Returns
  /// the intrinsic halfedge a coincides with (no crossings), or kNone.
  Index walk_input_edge(Index a, const std::function<void(Index, std::int64_t)>& visit) const;

  /// Exact test that the quadrilateral around e is strictly convex (so e can
  /// be flipped without degenerating a triangle). False for boundary edges
  /// and edges with one face on both sides.
  bool flippable(Index e);
  /// Flips e (which must be flippable: the caller has decided it). Halfedge
  /// 2e runs from the opposite corner of its old face's twin side to the
  /// other opposite corner afterwards (HalfedgeMesh::flip).
  void flip(Index e);
  /// Number of flips done so far.
  std::uint64_t flips() const { return flips_; }

  /// How decisions were made (for reports): predicates settled by the
  /// double intervals, predicates that needed exact values, exact lengths
  /// made by unfolding (with the input faces crossed), lengths made by the
  /// rational flip formula, intervals re-tightened.
  struct Counters {
    std::uint64_t interval_decisions = 0, exact_decisions = 0;
    std::uint64_t unfolded_lengths = 0, faces_unfolded = 0, rational_lengths = 0, tightened = 0;
  };
  const Counters& counters() const { return counters_; }

  /// Sign of cot(angle at the corner opposite h) + cot(angle opposite
  /// twin(h)), decided exactly (filtered): > 0 strictly Delaunay,
  /// 0 co-circular, < 0 not Delaunay. Boundary edges count as Delaunay (+1).
  int delaunay_sign(Index e);

  /// The corner angle opposite h in its face, in doubles (for reports).
  double opposite_angle(Index h) const;

  /// The intrinsic surface (connectivity and exact squared lengths), for the
  /// geodesic engine. Computes every exact length.
  Surface surface();

  /// Checks the invariants a triangulation keeps through its flips; returns
  /// "" or the first violation, naming the element: the mesh's connectivity;
  /// normal coordinates >= 0, and 0 on input edges; in every triangle, arc
  /// counts >= 0 that add up to its sides' coordinates, with arcs from one
  /// corner at most (input edges do not cross); roundabouts within their
  /// input vertex's degree; the squared-length enclosures ordered, positive,
  /// and not surely against the triangle inequality; the per-input-edge
  /// counts summing to the normal coordinates. For tests and fuzzing: O(n).
  std::string check_invariants() const;

  /// Largest normal coordinate (bits and value).
  Integer max_normal_coordinate() const;

 private:
  Integer side_n(Index h) const { return n_[static_cast<size_t>(HalfedgeMesh::edge(h))]; }
  std::int32_t input_degree(Index v) const { return in_offset_[static_cast<size_t>(v) + 1] - in_offset_[static_cast<size_t>(v)]; }
  /// The k-th input halfedge out of v (k taken cyclically).
  Index input_outgoing(Index v, std::int64_t k) const;
  /// Follows the input edge crossing side s (a halfedge, positions counted
  /// from its origin, 1-based) at position p into face(s) until it reaches
  /// the vertex it starts from; returns that input halfedge.
  Index walk_to_origin(Index s, std::int64_t p) const;
  void tighten(Index e);
  void recompute_after_flip(Index e, const exact::Enclosure q[5]);
  void update_per_input(Index e, const Integer& n_total);
  /// Sign of the sum of two cotangents in the quadrilateral of e: which = 0
  /// the corners opposite e (Delaunay), 1 the two corners at origin(2e),
  /// 2 the two corners at tip(2e) (convexity).
  int cot_pair_sign(Index e, int which);

  const Surface* input_;
  HalfedgeMesh mesh_;
  std::vector<Integer> n_;
  std::vector<char> shared_;
  std::vector<std::int32_t> round_;
  std::vector<exact::Enclosure> len2_;
  mutable std::vector<std::optional<Expr>> exact_;  // a cache
  std::vector<std::int32_t> in_offset_;             // CSR: input outgoing halfedges per vertex
  std::vector<Index> in_out_;
  std::vector<std::int32_t> in_index_;  // position of each input halfedge in its vertex's list
  std::uint64_t flips_ = 0;
  bool lattice_metric_ = false;  // rational lengths, areas in one √r·Q (constructor)
  std::unique_ptr<std::vector<PerInput>> per_input_;
  mutable Counters counters_;
};

}  // namespace systole::intrinsic

// Intrinsic triangulation with normal coordinates and roundabouts; see the
// header. The flip update of the normal coordinates is derived from the arc
// types inside the two triangles (the same bookkeeping as Gillespie, Sharp &
// Crane 2021, §4, written with explicit emanating counts):
//
//   quad i, j (the edge), k (opposite in face A = ijk), l (opposite in
//   B = jil); along ij from i, A has corner_i(A) arcs on the i side, then
//   emanating_k(A) arcs from k, then corner_j(A); B likewise with l. An arc
//   crosses the new edge kl iff it joins the i half of the quad to the j half:
//     n(kl) = corner_k(A) + eman_i(A) + eman_j(A) + corner_l(B) + eman_i(B) + eman_j(B)
//           + max(0, corner_i(A) - corner_i(B) - eman_l(B))
//           + max(0, corner_i(B) - corner_i(A) - eman_k(A))
//           + [ij is an input edge]
//   and kl is an input edge iff an arc from k and an arc from l meet on ij.
#include "systole/intrinsic/intrinsic_triangulation.hpp"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geometry/layout.hpp"
#include "systole/intrinsic/tracing.hpp"

namespace systole::intrinsic {

namespace {
// Intervals without per-operation rounding-mode switches: every function
// that computes with them holds a Protect_FPU_rounding scope (one switch
// per predicate instead of one per operation).
using Interval = CGAL::Interval_nt<false>;
using Protect = CGAL::Protect_FPU_rounding<true>;

// A squared length above this relative width is re-tightened from its exact
// value, so the filter does not decay along chains of flips.
constexpr double kWide = 1e-7;

Interval iv(const exact::Enclosure& b) {
  return Interval(b.lo, b.hi);
}
Interval isqrt(const Interval& x) {
  if (x.sup() <= 0) return Interval(0);
  return CGAL::sqrt(x.inf() < 0 ? Interval(0, x.sup()) : x);
}
// 16·area² from squared side lengths (Heron).
template <class T>
T heron16(const T& a, const T& b, const T& c) {
  return T(2) * (a * b + b * c + c * a) - (a * a + b * b + c * c);
}
Integer max0(const Integer& x) {
  return x.sign() > 0 ? x : Integer(0);
}
Integer imin(const Integer& a, const Integer& b) {
  return a < b ? a : b;
}
std::int64_t small(const Integer& x, const char* what) {
  auto v = x.to_int64();
  if (!v) throw NumericLimit(std::string("intrinsic tracing: ") + what + " does not fit in 64 bits");
  return *v;
}
}  // namespace

FlipCounts flip_counts(const CornerCounts& A, const CornerCounts& B, bool diagonal_shared) {
  // A: corners i, j, k; B: corners j, i, l.
  const Integer &cAi = A.corner[0], &cAj = A.corner[1], &cAk = A.corner[2];
  const Integer &eAi = A.emanating[0], &eAj = A.emanating[1], &eAk = A.emanating[2];
  const Integer &cBj = B.corner[0], &cBi = B.corner[1], &cBl = B.corner[2];
  const Integer &eBj = B.emanating[0], &eBi = B.emanating[1], &eBl = B.emanating[2];
  FlipCounts r;
  r.n = cAk + eAi + eAj + cBl + eBi + eBj + max0(cAi - cBi - eBl) + max0(cBi - cAi - eAk) + Integer(diagonal_shared ? 1 : 0);
  // Arcs from k and from l meeting on ij are one input edge: kl itself.
  r.shared = (imin(cAi + eAk, cBi + eBl) - (cAi < cBi ? cBi : cAi)).sign() > 0;
  // Roundabouts: arcs from k that pass ij on the i half of kl come before kl
  // counterclockwise at k (after k→i); likewise at l after l→j.
  r.before_k = max0(imin(cAi + eAk, cBi) - cAi);
  r.before_l = max0(imin(cBj + eBl, cAj) - cBj);
  return r;
}

IntrinsicTriangulation::IntrinsicTriangulation(const Surface& input, bool per_input_edge_counts) : input_(&input), mesh_(input.mesh()) {
  const auto& m = input.mesh();
  Protect guard;
  if (Index f = input.first_zero_area_face(); f != mesh::kNone)
    throw UnsupportedSurface("face " + std::to_string(f) + " has zero area: an intrinsic triangulation needs non-degenerate triangles");
  // A flat lattice metric — rational squared lengths, every face's 16·area²
  // in one square class r·Q² (r = 1: planar lattices; r = 3: hexagonal
  // tori) — keeps both under flips, so new lengths are made exactly by the
  // flip formula (flip()); otherwise they are left to the unfolding, when a
  // decision needs them.
  lattice_metric_ = true;
  for (Index e = 0; e < m.num_edges() && lattice_metric_; ++e) lattice_metric_ = input.squared_length(e).is_rational();
  if (lattice_metric_ && m.num_faces() > 0) {
    const Expr h0 = input.heron16(0);
    exact::Rational root;
    for (Index f = 0; f < m.num_faces() && lattice_metric_; ++f) {
      const Expr h = input.heron16(f);
      lattice_metric_ = h0.is_rational() && h.is_rational() && exact::rational_sqrt(exact::Rational(h0.rational() * h.rational()), &root);
    }
  }
  const auto E = static_cast<size_t>(m.num_edges());
  n_.assign(E, Integer(0));
  shared_.assign(E, 1);
  len2_.resize(E);
  exact_.resize(E);
  for (size_t e = 0; e < E; ++e) {
    const Expr& x = input.squared_length(static_cast<Index>(e));
    len2_[e] = {x.lo(), x.hi()};
    exact_[e] = x;
  }
  if (per_input_edge_counts) per_input_ = std::make_unique<std::vector<PerInput>>(E);
  round_.assign(static_cast<size_t>(m.num_halfedges()), 0);
  in_offset_.assign(static_cast<size_t>(m.num_vertices()) + 1, 0);
  in_out_.reserve(static_cast<size_t>(m.num_halfedges()));
  in_index_.assign(static_cast<size_t>(m.num_halfedges()), 0);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    auto out = m.outgoing(v);
    for (size_t k = 0; k < out.size(); ++k) {
      round_[static_cast<size_t>(out[k])] = static_cast<std::int32_t>(k);
      in_index_[static_cast<size_t>(out[k])] = static_cast<std::int32_t>(k);
      in_out_.push_back(out[k]);
    }
    in_offset_[static_cast<size_t>(v) + 1] = static_cast<std::int32_t>(in_out_.size());
  }
}

Index IntrinsicTriangulation::input_outgoing(Index v, std::int64_t k) const {
  std::int64_t d = input_degree(v);
  std::int64_t r = k % d;
  if (r < 0) r += d;
  return in_out_[static_cast<size_t>(in_offset_[static_cast<size_t>(v)] + r)];
}

Index IntrinsicTriangulation::shared_input_halfedge(Index h) const {
  if (!shared(HalfedgeMesh::edge(h))) return mesh::kNone;
  return input_outgoing(mesh_.origin(h), roundabout(h));
}

CornerCounts IntrinsicTriangulation::corner_counts(Index h) const {
  const Index s[3] = {h, mesh_.next(h), mesh_.prev(h)};
  const Integer n[3] = {side_n(s[0]), side_n(s[1]), side_n(s[2])};
  return corner_counts_of(n);
}

std::string IntrinsicTriangulation::check_invariants() const {
  if (std::string bad = mesh_.check_invariants(); !bad.empty()) return "mesh: " + bad;
  auto at = [](const char* what, Index id) { return std::string(what) + " " + std::to_string(id) + ": "; };
  for (Index e = 0; e < mesh_.num_edges(); ++e) {
    const Integer& n = n_[static_cast<size_t>(e)];
    if (n.sign() < 0) return at("edge", e) + "normal coordinate " + n.to_string() + " < 0";
    if (shared(e) && n.sign() != 0) return at("edge", e) + "an input edge with normal coordinate " + n.to_string();
    const exact::Enclosure& b = len2_[static_cast<size_t>(e)];
    if (!(b.lo <= b.hi) || !(b.hi > 0))
      return at("edge", e) + "squared length enclosure [" + std::to_string(b.lo) + ", " + std::to_string(b.hi) + "]";
    if (per_input_) {
      Integer sum = 0;
      for (const auto& [input_edge, count] : (*per_input_)[static_cast<size_t>(e)]) sum += count;
      if (!(sum == n)) return at("edge", e) + "per-input-edge counts sum to " + sum.to_string() + ", not " + n.to_string();
    }
  }
  const HalfedgeMesh& im = input_->mesh();
  for (Index h = 0; h < mesh_.num_halfedges(); ++h) {
    if (mesh_.is_boundary(h)) continue;
    const std::int32_t r = roundabout(h);
    const auto degree = static_cast<std::int32_t>(im.outgoing(mesh_.origin(h)).size());
    if (r < 0 || r >= degree) return at("halfedge", h) + "roundabout " + std::to_string(r) + " outside 0.." + std::to_string(degree - 1);
    if (h > mesh_.next(h) || h > mesh_.prev(h)) continue;  // each face once, from its least halfedge
    const Index s[3] = {h, mesh_.next(h), mesh_.prev(h)};
    const CornerCounts cc = corner_counts(h);
    int from_corners = 0;
    for (int k = 0; k < 3; ++k) {
      if (cc.corner[k].sign() < 0 || cc.emanating[k].sign() < 0) return at("face", mesh_.face(h)) + "a negative arc count";
      if (cc.emanating[k].sign() > 0) ++from_corners;
      const Integer along = cc.corner[k] + cc.emanating[(k + 2) % 3] + cc.corner[(k + 1) % 3];
      if (!(along == side_n(s[k])))
        return at("face", mesh_.face(h)) + "its arcs cross side " + std::to_string(k) + " " + along.to_string() +
               " times, its normal coordinate says " + side_n(s[k]).to_string();
    }
    if (from_corners > 1) return at("face", mesh_.face(h)) + "arcs from two corners (input edges would cross)";
    // lengths from the enclosures, rounded outward by a relative 2^-50
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      const exact::Enclosure& b = len2_[static_cast<size_t>(HalfedgeMesh::edge(s[k]))];
      lo[k] = std::sqrt((std::max)(b.lo, 0.0)) * (1 - 0x1p-50);
      hi[k] = std::sqrt(b.hi) * (1 + 0x1p-50);
    }
    for (int k = 0; k < 3; ++k)
      if (lo[k] > (hi[(k + 1) % 3] + hi[(k + 2) % 3]) * (1 + 0x1p-50))
        return at("face", mesh_.face(h)) + "side " + std::to_string(k) + " surely longer than the other two";
  }
  return "";
}

CornerCounts corner_counts_of(const Integer n[3]) {
  CornerCounts cc;
  for (int k = 0; k < 3; ++k) cc.emanating[k] = max0(n[(k + 1) % 3] - n[k] - n[(k + 2) % 3]);
  Integer m[3];
  for (int k = 0; k < 3; ++k) m[k] = n[k] - cc.emanating[(k + 2) % 3];
  for (int k = 0; k < 3; ++k) cc.corner[k] = (m[k] + m[(k + 2) % 3] - m[(k + 1) % 3]).half();
  return cc;
}

Index IntrinsicTriangulation::walk_to_origin(Index s, std::int64_t p) const {
  // Each step moves along the input edge towards its origin, so the loop
  // ends; the bound only guards against corrupted coordinates.
  const std::uint64_t guard = 4ull * static_cast<std::uint64_t>(mesh_.num_edges()) + 1000000ull;
  for (std::uint64_t step = 0; step < guard; ++step) {
    CornerCounts cc = corner_counts(s);
    std::int64_t c0 = small(cc.corner[0], "a corner count"), e2 = small(cc.emanating[2], "an emanating count");
    if (p <= c0) {  // cuts off origin(s): continue across prev(s), same distance from that corner
      s = HalfedgeMesh::twin(mesh_.prev(s));
    } else if (p <= c0 + e2) {  // starts at the corner opposite s
      Index g = mesh_.prev(s);
      return input_outgoing(mesh_.origin(g), roundabout(g) + (shared(HalfedgeMesh::edge(g)) ? 1 : 0) + (p - c0 - 1));
    } else {                                                             // cuts off tip(s): continue across next(s)
      std::int64_t q = small(side_n(s), "a normal coordinate") - p + 1;  // from tip(s)
      Index g = mesh_.next(s);
      p = small(side_n(g), "a normal coordinate") - q + 1;
      s = HalfedgeMesh::twin(g);
    }
    SYSTOLE_ASSERT(!(mesh_.is_boundary(s)), "intrinsic tracing: an input edge crosses the boundary");
  }
  throw std::logic_error("intrinsic tracing: walk did not end (inconsistent normal coordinates)");
}

Index IntrinsicTriangulation::walk_input_edge(Index a, const std::function<void(Index, std::int64_t)>& visit) const {
  const auto& m = input_->mesh();
  Index v = m.origin(a);
  const std::int64_t d = input_degree(v), idx = in_index_[static_cast<size_t>(a)];
  // The corner holding a: among the intrinsic halfedges g out of v, those
  // with the fewest input halfedges between g and a counterclockwise
  // (several when no input halfedge separates them); a emanates into the
  // face of one of them.
  Index s = mesh::kNone;
  std::int64_t p = 0, best_t = d;
  const Index g0 = mesh_.vertex_halfedge(v);
  auto t_of = [&](Index g) {
    bool sh = shared(HalfedgeMesh::edge(g));
    return ((idx - roundabout(g) - (sh ? 1 : 0)) % d + d) % d;
  };
  Index g = g0;
  do {
    // A boundary input edge coincides with a boundary intrinsic halfedge.
    if (shared(HalfedgeMesh::edge(g)) && input_outgoing(v, roundabout(g)) == a) return g;
    if (!mesh_.is_boundary(g)) best_t = std::min(best_t, t_of(g));
    g = mesh_.rotate_ccw(g);
  } while (g != g0);
  g = g0;
  do {
    if (!mesh_.is_boundary(g) && t_of(g) == best_t) {
      CornerCounts cc = corner_counts(g);
      if (best_t < small(cc.emanating[0], "an emanating count")) {
        s = mesh_.next(g);
        p = small(cc.corner[1], "a corner count") + best_t + 1;
        break;
      }
    }
    g = mesh_.rotate_ccw(g);
  } while (g != g0);
  SYSTOLE_ASSERT(!(s == mesh::kNone), "walk_input_edge: input halfedge " + std::to_string(a) + " leaves no intrinsic corner");
  const std::uint64_t guard = 4ull * static_cast<std::uint64_t>(mesh_.num_edges()) + 1000000ull;
  for (std::uint64_t step = 0; step < guard; ++step) {
    visit(s, p);
    // Enter the next face through twin(s).
    std::int64_t q = small(side_n(s), "a normal coordinate") - p + 1;
    s = HalfedgeMesh::twin(s);
    SYSTOLE_ASSERT(!(mesh_.is_boundary(s)), "walk_input_edge: an input edge crosses the boundary");
    CornerCounts cc = corner_counts(s);
    std::int64_t c0 = small(cc.corner[0], "a corner count"), e2 = small(cc.emanating[2], "an emanating count");
    if (q <= c0) {  // cuts off origin(s): leave through prev(s), counted from its origin
      Index x = mesh_.prev(s);
      p = small(side_n(x), "a normal coordinate") - q + 1;
      s = x;
    } else if (q <= c0 + e2) {  // ends at the corner opposite s
      SYSTOLE_ASSERT(!(mesh_.origin(mesh_.prev(s)) != m.tip(a)), "walk_input_edge: ended at the wrong vertex");
      return mesh::kNone;
    } else {  // cuts off tip(s): leave through next(s), counted from its origin tip(s)
      p = small(side_n(s), "a normal coordinate") - q + 1;
      s = mesh_.next(s);
    }
  }
  throw std::logic_error("walk_input_edge: walk did not end (inconsistent normal coordinates)");
}

IntrinsicTriangulation::CrossingSequence IntrinsicTriangulation::crossing_sequence(Index h, std::uint64_t limit) const {
  CrossingSequence cs;
  Index i = mesh_.origin(h);
  if (shared(HalfedgeMesh::edge(h))) {
    cs.start = shared_input_halfedge(h);
    return cs;
  }
  const Integer& n = side_n(h);
  auto nn = n.to_int64();
  if (!nn || static_cast<std::uint64_t>(*nn) > limit)
    throw NumericLimit("intrinsic edge " + std::to_string(HalfedgeMesh::edge(h)) + " crosses " + n.to_string() +
                       " input edges, more than the enumeration limit " + std::to_string(limit));
  cs.start = input_outgoing(i, static_cast<std::int64_t>(roundabout(h)) - 1);
  cs.crossed.reserve(static_cast<size_t>(*nn));
  // h's positions count from its origin; each crossing input edge starts on
  // h's left (the walk goes through face(h)), so h enters the face of that
  // input halfedge a: the halfedge of the face before crossing is twin(a).
  // Two ways, the cheaper one: walk each crossing back to its input edge's
  // origin (cost ~ n × the pieces' lengths: quadratic for long edges such as
  // the Fibonacci tori's), or walk every input edge across the whole
  // triangulation once and keep the crossings of h (cost ~ Σ n over edges).
  const std::uint64_t n64 = static_cast<std::uint64_t>(*nn);
  std::uint64_t total = 0;
  if (n64 > 256)
    for (const auto& x : n_) {
      auto v = x.to_int64();
      total += v ? static_cast<std::uint64_t>(*v) : limit;
      if (total > n64 * n64) break;
    }
  if (n64 > 256 && total <= n64 * n64) {
    cs.crossed.assign(static_cast<size_t>(n64), mesh::kNone);
    const Index e = HalfedgeMesh::edge(h);
    const auto& m = input_->mesh();
    for (Index a = 0; a < m.num_edges(); ++a) {
      Index ha = HalfedgeMesh::halfedge(a);
      walk_input_edge(ha, [&](Index sh, std::int64_t p) {
        if (HalfedgeMesh::edge(sh) != e) return;
        // ha leaves face(sh) through sh: it crosses sh from its left.
        std::int64_t along = sh == h ? p : *nn - p + 1;
        cs.crossed[static_cast<size_t>(along - 1)] = sh == h ? HalfedgeMesh::twin(ha) : ha;
      });
    }
    for (Index g : cs.crossed)
      SYSTOLE_ASSERT(!(g == mesh::kNone), "crossing_sequence: a crossing was not reached by any input edge");
    return cs;
  }
  for (std::int64_t p = 1; p <= *nn; ++p) cs.crossed.push_back(HalfedgeMesh::twin(walk_to_origin(h, p)));
  return cs;
}

const Expr& IntrinsicTriangulation::exact_squared_length(Index e) const {
  auto& slot = exact_[static_cast<size_t>(e)];
  if (slot) return *slot;
  Index h = HalfedgeMesh::halfedge(e);
  CrossingSequence cs = crossing_sequence(h);
  geometry::Unfolding u = geometry::unfold_strip(*input_, cs.start, cs.crossed);
  if (u.vertices.back() != mesh_.tip(h) || u.vertices.front() != mesh_.origin(h))
    throw std::logic_error("intrinsic edge " + std::to_string(e) + ": crossing sequence ends at the wrong vertex");
  slot = u.squared_distance(0, u.points.size() - 1);
  ++counters_.unfolded_lengths;
  counters_.faces_unfolded += u.faces.size() + 1;
  return *slot;
}

void IntrinsicTriangulation::tighten(Index e) {
  ++counters_.tightened;
  exact::Enclosure b = exact::enclose(exact_squared_length(e), 80);
  len2_[static_cast<size_t>(e)] = {b.lo, b.hi};
}

int IntrinsicTriangulation::cot_pair_sign(Index e, int which) {
  Index h = HalfedgeMesh::halfedge(e), t = HalfedgeMesh::twin(h);
  if (mesh_.is_boundary(h) || mesh_.is_boundary(t)) return 1;
  // a = ij, b = jk, c = ki (face of h); d = il, f = lj (face of t).
  const Index ids[5] = {e, mesh_.edge(mesh_.next(h)), mesh_.edge(mesh_.prev(h)), mesh_.edge(mesh_.next(t)), mesh_.edge(mesh_.prev(t))};
  auto numerators = [which](const auto& a, const auto& b, const auto& c, const auto& d, const auto& f) {
    using T = std::decay_t<decltype(a)>;
    if (which == 0) return std::pair<T, T>(b + c - a, d + f - a);
    if (which == 1) return std::pair<T, T>(a + c - b, a + d - f);
    return std::pair<T, T>(a + b - c, a + f - d);
  };
  {
    Protect guard;
    Interval x[5];
    for (int k = 0; k < 5; ++k) x[k] = iv(len2_[static_cast<size_t>(ids[k])]);
    auto [nA, nB] = numerators(x[0], x[1], x[2], x[3], x[4]);
    Interval s = nA * isqrt(heron16(x[0], x[3], x[4])) + nB * isqrt(heron16(x[0], x[1], x[2]));
    if (s.inf() > 0 || s.sup() < 0) {
      ++counters_.interval_decisions;
      return s.inf() > 0 ? 1 : -1;
    }
  }
  ++counters_.exact_decisions;
  Expr x[5];
  bool rational = true;
  for (int k = 0; k < 5; ++k) {
    x[k] = exact_squared_length(ids[k]);
    rational = rational && x[k].is_rational();
  }
  auto [nA, nB] = numerators(x[0], x[1], x[2], x[3], x[4]);
  Expr hA = heron16(x[0], x[1], x[2]), hB = heron16(x[0], x[3], x[4]);
  if (rational && nA.is_rational() && nB.is_rational() && hA.is_rational() && hB.is_rational())
    return exact::sign_sum_sqrt(nA.rational(), hB.rational(), nB.rational(), hA.rational());
  return exact::sign_sum_sqrt(nA, hB, nB, hA);
}

int IntrinsicTriangulation::delaunay_sign(Index e) {
  return cot_pair_sign(e, 0);
}

bool IntrinsicTriangulation::flippable(Index e) {
  Index h = HalfedgeMesh::halfedge(e), t = HalfedgeMesh::twin(h);
  if (mesh_.is_boundary(h) || mesh_.is_boundary(t) || mesh_.face(h) == mesh_.face(t)) return false;
  return cot_pair_sign(e, 1) > 0 && cot_pair_sign(e, 2) > 0;
}

void IntrinsicTriangulation::flip(Index e) {
  Index h = HalfedgeMesh::halfedge(e), t = HalfedgeMesh::twin(h);
  if (mesh_.is_boundary(h) || mesh_.is_boundary(t) || mesh_.face(h) == mesh_.face(t))
    throw std::logic_error("IntrinsicTriangulation::flip: edge " + std::to_string(e) + " cannot be flipped");
  const Index s2 = mesh_.prev(h), t2 = mesh_.prev(t);  // k→i and l→j
  const Index k = mesh_.origin(s2), l = mesh_.origin(t2);
  CornerCounts A = corner_counts(h), B = corner_counts(t);
  FlipCounts fc = flip_counts(A, B, shared(e));
  const Integer& n_new = fc.n;
  const bool new_shared = fc.shared;
  SYSTOLE_ASSERT(!(new_shared && n_new.sign() != 0), "flip: a shared edge with crossings");
  const Integer &before_k = fc.before_k, &before_l = fc.before_l;
  if (per_input_) update_per_input(e, n_new);
  std::int64_t r_kl = (roundabout(s2) + (shared(mesh_.edge(s2)) ? 1 : 0) + before_k.mod(input_degree(k))) % input_degree(k);
  std::int64_t r_lk = (roundabout(t2) + (shared(mesh_.edge(t2)) ? 1 : 0) + before_l.mod(input_degree(l))) % input_degree(l);

  // Geometry of the quad before the flip: a = ij, b = jk, c = ki, d = il, f = lj.
  const Index ids[5] = {e, mesh_.edge(mesh_.next(h)), mesh_.edge(s2), mesh_.edge(mesh_.next(t)), mesh_.edge(t2)};
  exact::Enclosure q[5];
  for (int j = 0; j < 5; ++j) q[j] = len2_[static_cast<size_t>(ids[j])];
  std::optional<Expr> exact_new;
  {
    // Rational sides (a lattice metric): the new diagonal is |kl|² = ((c − b − d + f)² + h_A + h_B
    // + 2√(h_A·h_B)) / (4a), rational exactly when h_A·h_B is a rational
    // square — both faces' areas in one √r·Q, as on every flat lattice
    // surface (hexagonal tori: multiples of √3). Then it is the number the
    // unfolding gives, with no nesting, so it is kept.
    const exact::Rational* x[5];
    bool rational = lattice_metric_;
    for (int j = 0; j < 5 && rational; ++j) {
      const auto& v = exact_[static_cast<size_t>(ids[j])];
      rational = v && v->is_rational();
      if (rational) x[j] = &v->rational();
    }
    if (rational) {
      const exact::Rational &a = *x[0], &b = *x[1], &c = *x[2], &d = *x[3], &f = *x[4];
      auto heron = [](const exact::Rational& p, const exact::Rational& side, const exact::Rational& r) {
        const exact::Rational u = p + side - r;
        return exact::Rational(4 * p * side - u * u);
      };
      const exact::Rational hA = heron(a, b, c), hB = heron(a, d, f);
      exact::Rational root;
      if (exact::rational_sqrt(exact::Rational(hA * hB), &root)) {
        const exact::Rational dx = c - b - d + f;
        exact_new = Expr(exact::Rational((dx * dx + hA + hB + 2 * root) / (4 * a)));
        ++counters_.rational_lengths;
      }
    }
  }

  mesh_.flip(e);  // h: l→k, t: k→l
  n_[static_cast<size_t>(e)] = n_new;
  shared_[static_cast<size_t>(e)] = new_shared ? 1 : 0;
  round_[static_cast<size_t>(t)] = static_cast<std::int32_t>(r_kl);
  round_[static_cast<size_t>(h)] = static_cast<std::int32_t>(r_lk);
  ++flips_;
  exact_[static_cast<size_t>(e)] = exact_new;
  if (exact_new) {
    len2_[static_cast<size_t>(e)] = {exact_new->lo(), exact_new->hi()};
    if (len2_[static_cast<size_t>(e)].hi - len2_[static_cast<size_t>(e)].lo > kWide * len2_[static_cast<size_t>(e)].hi) tighten(e);
    return;
  }
  if (new_shared) {
    Index a = shared_input_halfedge(h);
    exact_[static_cast<size_t>(e)] = input_->squared_length(HalfedgeMesh::edge(a));
    const Expr& x = *exact_[static_cast<size_t>(e)];
    len2_[static_cast<size_t>(e)] = {x.lo(), x.hi()};
    return;
  }
  recompute_after_flip(e, q);
}

void IntrinsicTriangulation::recompute_after_flip(Index e, const exact::Enclosure q[5]) {
  // |kl|² = ((c - b - d + f)² + (√h_A + √h_B)²) / (4a) with the quad laid
  // out along ij; evaluated in intervals, it is a certified filter value.
  exact::Enclosure& out = len2_[static_cast<size_t>(e)];
  {
    Protect guard;
    Interval a = iv(q[0]), b = iv(q[1]), c = iv(q[2]), d = iv(q[3]), f = iv(q[4]);
    Interval dx = c - b - d + f;
    Interval dy = isqrt(heron16(a, b, c)) + isqrt(heron16(a, d, f));
    Interval v = (CGAL::square(dx) + CGAL::square(dy)) / (Interval(4) * a);
    out = {std::max(0.0, v.inf()), v.sup()};
  }
  if (!(out.hi - out.lo <= kWide * out.hi)) tighten(e);
}

double IntrinsicTriangulation::opposite_angle(Index h) const {
  auto mid = [this](Index g) {
    const exact::Enclosure& b = len2_[static_cast<size_t>(HalfedgeMesh::edge(g))];
    return 0.5 * (b.lo + b.hi);
  };
  double a = mid(h), b = mid(mesh_.next(h)), c = mid(mesh_.prev(h));
  double cosv = (b + c - a) / (2 * std::sqrt(b * c));
  return std::acos(std::clamp(cosv, -1.0, 1.0));
}

Surface IntrinsicTriangulation::surface() {
  std::vector<Expr> sq(static_cast<size_t>(mesh_.num_edges()));
  for (Index e = 0; e < mesh_.num_edges(); ++e) sq[static_cast<size_t>(e)] = exact_squared_length(e);
  Surface s(mesh_, std::move(sq));
  // √h of every face in the input's field: rational when 16·area² is a
  // rational square (flat lattices), else laid out through the input strips.
  // Faces whose sides cross too many input edges to unfold keep the nested
  // √(heron) (exact, but ties among such values may be out of reach).
  std::vector<Expr> roots(static_cast<size_t>(mesh_.num_faces()));
  for (Index f = 0; f < mesh_.num_faces(); ++f) {
    Expr h = s.heron16(f);
    exact::Rational q;
    Index a = mesh_.face_halfedge(f);
    auto n_ok = [&](Index g) {
      auto n = side_n(g).to_int64();
      return n && static_cast<std::uint64_t>(*n) <= kDefaultCrossingLimit;
    };
    if (h.is_rational() && exact::rational_sqrt(h.rational(), &q))
      roots[static_cast<size_t>(f)] = Expr(q);
    else if (n_ok(a) && n_ok(mesh_.rotate_ccw(a)))
      roots[static_cast<size_t>(f)] = intrinsic_sqrt_heron16(*this, f);
    else
      roots[static_cast<size_t>(f)] = exact::sqrt(h);
  }
  s.set_sqrt_heron16(std::move(roots));
  s.name = input_->name;
  s.vertex_names = input_->vertex_names;
  return s;
}

// The flip formula holds for any family of disjoint input edges, in
// particular for each input edge alone: its counts are updated with its own
// corner counts (Σ over the family must give n, which is checked).
void IntrinsicTriangulation::update_per_input(Index e, const Integer& n_total) {
  Index h = HalfedgeMesh::halfedge(e), t = HalfedgeMesh::twin(h);
  const Index sides[5] = {h, mesh_.next(h), mesh_.prev(h), mesh_.next(t), mesh_.prev(t)};
  auto& P = *per_input_;
  std::vector<Index> family;
  for (Index g : sides) {
    for (auto& [a, c] : P[static_cast<size_t>(HalfedgeMesh::edge(g))]) family.push_back(a);
    if (shared(HalfedgeMesh::edge(g))) family.push_back(HalfedgeMesh::edge(shared_input_halfedge(g)));
  }
  std::sort(family.begin(), family.end());
  family.erase(std::unique(family.begin(), family.end()), family.end());
  auto count = [&](Index g, Index a) {
    for (auto& [b, c] : P[static_cast<size_t>(HalfedgeMesh::edge(g))])
      if (b == a) return c;
    return Integer(0);
  };
  PerInput out;
  Integer sum(0);
  for (Index a : family) {
    const Integer nA[3] = {count(h, a), count(sides[1], a), count(sides[2], a)};
    const Integer nB[3] = {count(t, a), count(sides[3], a), count(sides[4], a)};
    bool diag_is_a = shared(e) && HalfedgeMesh::edge(shared_input_halfedge(h)) == a;
    Integer k = flip_counts(corner_counts_of(nA), corner_counts_of(nB), diag_is_a).n;
    if (k.sign() > 0) {
      sum += k;
      out.push_back({a, k});
    }
  }
  SYSTOLE_ASSERT(!(sum != n_total), "per-input-edge crossing counts do not add up to the normal coordinate");
  P[static_cast<size_t>(e)] = std::move(out);
}

const IntrinsicTriangulation::PerInput& IntrinsicTriangulation::crossings_per_input_edge(Index e) const {
  SYSTOLE_ASSERT(!(!per_input_), "per-input-edge crossing counts were not requested at construction");
  return (*per_input_)[static_cast<size_t>(e)];
}

Integer IntrinsicTriangulation::max_normal_coordinate() const {
  Integer best(0);
  for (const auto& x : n_)
    if (best < x) best = x;
  return best;
}

}  // namespace systole::intrinsic

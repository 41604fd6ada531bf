#include "systole/geometry/angles.hpp"

#include <CGAL/Interval_nt.h>

#include <array>
#include <cmath>
#include <optional>
#include <unordered_map>
#include <vector>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"

namespace systole::geometry {

namespace {
// (x, y) with atan2(y, x) the corner angle at origin(h): x = B + A' - C,
// y = √h_f, from the squared lengths of the two sides at the corner (B, A')
// and of the opposite side (C).
std::pair<Expr, Expr> corner_vector(const Surface& s, Index h) {
  const auto& m = s.mesh();
  const Expr& b = s.squared_length(m.edge(h));
  const Expr& a = s.squared_length(m.edge(m.prev(h)));
  const Expr& c = s.squared_length(m.edge(m.next(h)));
  return {s.sqrt_heron16(m.face(h)), b + a - c};
}

std::vector<std::pair<Expr, Expr>> corners_at(const Surface& s, Index v) {
  std::vector<std::pair<Expr, Expr>> out;
  for (Index h : s.mesh().outgoing(v))
    if (!s.mesh().is_boundary(h)) out.push_back(corner_vector(s, h));
  return out;
}

// Positions over one common denominator, as integer vectors: the star tests
// below then never pay the gcd of rational arithmetic. Scaling by a positive
// constant changes no coplanarity, direction or sign. Coordinates below 2^39
// use 128-bit integers (the tests are of degree ≤ 3 in the coordinates),
// others GMP integers.
__extension__ typedef __int128 Int128;  // GCC/Clang; exact for |values| < 2^127

template <class I>
struct StarGeometry {
  using V3 = std::array<I, 3>;
  const Surface& s;
  std::vector<V3> z;                        // all vertices, or
  std::unordered_map<Index, V3> local;      // just one vertex's closed star
  std::vector<std::optional<V3>> normals;   // per face, computed once (all-vertex mode)
  std::unordered_map<Index, V3> local_normals;
  std::vector<Index> out_;  // scratch, reused from vertex to vertex (no allocation per vertex)
  std::vector<V3> r_;

  const V3& at(Index v) const { return local.empty() ? z[static_cast<size_t>(v)] : local.at(v); }
  V3 rel(Index from, Index to) const {
    const V3 &a = at(from), &b = at(to);
    return {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  }
  static V3 cross(const V3& u, const V3& w) {
    return {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  }
  static I dot(const V3& u, const V3& w) { return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]; }
  static int sign(const I& x) { return x > 0 ? 1 : x < 0 ? -1 : 0; }
  static bool is_zero(const V3& u) { return sign(u[0]) == 0 && sign(u[1]) == 0 && sign(u[2]) == 0; }
  // Twice the area vector of the face of h (the same from any corner).
  const V3& normal(Index h) {
    const auto& m = s.mesh();
    const Index f = m.face(h);
    auto make = [&] { return cross(rel(m.origin(h), m.tip(h)), rel(m.origin(h), m.origin(m.prev(h)))); };
    if (normals.empty()) {
      auto it = local_normals.find(f);
      if (it == local_normals.end()) it = local_normals.emplace(f, make()).first;
      return it->second;
    }
    auto& n = normals[static_cast<size_t>(f)];
    if (!n) n = make();
    return *n;
  }
  // Faces out[from..to-1] (indices mod k) around v lie in one plane with one
  // orientation: every vertex of them in the plane of the first (degree 3),
  // and each normal nonzero on the side of the first — for parallel vectors
  // the sign of one nonzero coordinate says which side.
  bool planar_fan(Index v, const std::vector<Index>& out, size_t from, size_t to) {
    const size_t k = out.size();
    const auto& m = s.mesh();
    const V3 n0 = normal(out[from % k]);
    if (is_zero(n0)) return false;
    size_t c = sign(n0[0]) ? 0 : sign(n0[1]) ? 1 : 2;
    for (size_t f = from; f < to; ++f) {
      Index h = out[f % k];
      if (sign(dot(n0, rel(v, m.tip(h)))) != 0 || sign(dot(n0, rel(v, m.origin(m.prev(h))))) != 0) return false;
      if (sign(normal(h)[c]) != sign(n0[c])) return false;
    }
    return true;
  }
  // Every face at interior vertex v in one plane, one orientation.
  bool coplanar(Index v) { return interior_star(v) && planar_fan(v, out_, 0, out_.size()); }
  // out_ = the outgoing halfedges of v, counterclockwise; false at the boundary.
  bool interior_star(Index v) {
    const auto& m = s.mesh();
    out_.clear();
    const Index start = m.vertex_halfedge(v);
    if (start == mesh::kNone) return false;
    Index h = start;
    do {
      if (m.is_boundary(h)) return false;
      out_.push_back(h);
      h = m.rotate_ccw(h);
    } while (h != start && out_.size() <= static_cast<size_t>(m.num_halfedges()));
    return true;
  }
  // An interior vertex strictly inside the straight segment between two of its
  // neighbours u, w, with the faces on each side of the segment in one plane
  // (subdivided creases, the midpoints of Loop/1-to-4 subdivision): each side
  // turns by π modulo 2π, so the angle sum is 2π modulo 2π.
  bool crease(Index v) {
    const auto& m = s.mesh();
    if (!interior_star(v)) return false;
    const std::vector<Index>& out = out_;
    const size_t k = out.size();
    if (k < 4) return false;
    for (size_t i = 0; i < k; ++i)  // rotational order: face i spans tip(out[i]) and tip(out[i+1])
      if (m.origin(m.prev(out[i])) != m.tip(out[(i + 1) % k])) return false;
    std::vector<V3>& r = r_;
    r.resize(k);
    for (size_t i = 0; i < k; ++i) r[i] = rel(v, m.tip(out[i]));
    for (size_t i = 0; i < k; ++i)
      for (size_t j = i + 2; j < k; ++j) {
        if (i == 0 && j == k - 1) continue;  // adjacent around the vertex
        if (!is_zero(cross(r[i], r[j])) || sign(dot(r[i], r[j])) >= 0) continue;  // not a segment through v
        if (planar_fan(v, out, i, j) && planar_fan(v, out, j, i + k)) return true;
      }
    return false;
  }
};

// Both star tests over integer coordinates, built once per surface (or per
// vertex when only one is classified).
class ScaledStar {
 public:
  ScaledStar(const Surface& s, Index only) {
    std::vector<Index> vs;
    if (only == mesh::kNone) {
      for (Index v = 0; v < s.mesh().num_vertices(); ++v) vs.push_back(v);
    } else {
      vs.push_back(only);
      for (Index h : s.mesh().outgoing(only)) vs.push_back(s.mesh().tip(h));
    }
    // Coordinates read from decimal or binary files mostly have power-of-two
    // denominators (every double does): then the common denominator is the
    // largest of them and scaling is a shift, with no gcd (at 104K vertices
    // the lcm chain took most of the classification's time).
    bool dyadic = true;
    mp_bitcnt_t max_shift = 0;
    for (Index v : vs)
      for (const Rational& c : s.positions()[static_cast<size_t>(v)]) {
        const mpz_srcptr den = c.get_den_mpz_t();
        const mp_bitcnt_t k = mpz_scan1(den, 0);
        if (mpz_sizeinbase(den, 2) != k + 1) dyadic = false;  // not a power of two
        max_shift = (std::max)(max_shift, k);
      }
    mpz_class d = 1;
    if (dyadic) {
      mpz_mul_2exp(d.get_mpz_t(), d.get_mpz_t(), max_shift);
    } else {
      // few distinct denominators (decimal files: 10^k, halved by midpoints)
      for (Index v : vs)
        for (const Rational& c : s.positions()[static_cast<size_t>(v)])
          if (!mpz_divisible_p(d.get_mpz_t(), c.get_den_mpz_t())) mpz_lcm(d.get_mpz_t(), d.get_mpz_t(), c.get_den_mpz_t());
    }
    mpz_class last_den = 0, last_factor = 0;  // d / den of the previous coordinate
    std::vector<std::array<mpz_class, 3>> z(vs.size());
    bool small = true;
    for (size_t i = 0; i < vs.size(); ++i) {
      const Point3& p = s.positions()[static_cast<size_t>(vs[i])];
      for (size_t c = 0; c < 3; ++c) {
        if (dyadic) mpz_mul_2exp(z[i][c].get_mpz_t(), p[c].get_num_mpz_t(), max_shift - mpz_scan1(p[c].get_den_mpz_t(), 0));
        else {
          if (p[c].get_den() != last_den) last_den = p[c].get_den(), last_factor = d / last_den;
          z[i][c] = p[c].get_num() * last_factor;
        }
        small = small && mpz_sizeinbase(z[i][c].get_mpz_t(), 2) < 39;
      }
    }
    auto fill = [&](auto& g) {
      using I = typename std::decay_t<decltype(g)>::V3::value_type;
      auto conv = [](const mpz_class& x) {
        if constexpr (std::is_same_v<I, mpz_class>) return x;
        else return static_cast<I>(x.get_si());
      };
      for (size_t i = 0; i < vs.size(); ++i) {
        typename std::decay_t<decltype(g)>::V3 p{conv(z[i][0]), conv(z[i][1]), conv(z[i][2])};
        if (only == mesh::kNone) g.z.push_back(p);
        else g.local.emplace(vs[i], p);
      }
      if (only == mesh::kNone) g.normals.resize(static_cast<size_t>(s.mesh().num_faces()));
    };
    if (small) fill(small_.emplace(StarGeometry<Int128>{s, {}, {}, {}, {}, {}, {}}));
    else fill(big_.emplace(StarGeometry<mpz_class>{s, {}, {}, {}, {}, {}, {}}));
  }
  bool flat_star(Index v) {
    if (small_) return small_->coplanar(v) || small_->crease(v);
    return big_->coplanar(v) || big_->crease(v);
  }

 private:
  std::optional<StarGeometry<Int128>> small_;
  std::optional<StarGeometry<mpz_class>> big_;
};
}  // namespace

AngleEnclosure corner_angle(const Surface& s, Index h) {
  auto e = exact::atan2_sum({corner_vector(s, h)});
  return {e.lo, e.hi};
}

AngleEnclosure cone_angle(const Surface& s, Index v) {
  auto e = exact::atan2_sum(corners_at(s, v));
  return {e.lo, e.hi};
}

std::string cone_angle_over_pi(const Surface& s, Index v, int digits) {
  return exact::atan2_sum_over_pi(corners_at(s, v), digits);
}

namespace {
// Π (x_k + i·y_k) over the corners at v: its argument is the cone angle.
std::pair<Expr, Expr> corner_product(const std::vector<std::pair<Expr, Expr>>& corners) {
  Expr re = 1, im = 0;
  for (const auto& [y, x] : corners) {
    Expr r = re * x - im * y;
    Expr i = re * y + im * x;
    re = r;
    im = i;
  }
  return {re, im};
}
}  // namespace

std::optional<long> cone_angle_in_pi(const Surface& s, Index v) {
  auto corners = corners_at(s, v);
  auto e = exact::atan2_sum(corners);
  double k = std::round(e.lo / M_PI);
  // The enclosure must pin down a unique candidate kπ.
  if (!(e.lo > (k - 0.5) * M_PI && e.hi < (k + 0.5) * M_PI)) return std::nullopt;
  auto [re, im] = corner_product(corners);
  if (exact::sign(im) != 0) return std::nullopt;
  // The product is real; its sign tells even (positive) or odd (negative) k.
  int sr = exact::sign(re);
  long kk = static_cast<long>(k);
  if ((kk % 2 == 0) != (sr > 0)) return std::nullopt;
  return kk;
}

namespace {
// A cheap enclosure of the cone angle at v from double intervals of the
// squared lengths: each corner angle atan2(√h, b + a - c) is monotone in both
// arguments (increasing in y > 0, decreasing in x), so the corners of the
// box bound it; libm's atan2 is accurate to a few ulps, far inside the 1e-12
// slack added per corner. Empty when some face is too flat to bound.
// `sq` gives certified double bounds of an edge's squared length.
// The interval arithmetic runs unprotected with the rounding upward for the
// whole star (a mode switch per operation cost as much as the rest), libm's
// atan2 afterwards, at the default rounding.
struct SquaredLengthBounds {
  std::vector<double> lo, hi;  // by edge; empty: read the expressions
};
std::optional<exact::Enclosure> quick_cone_angle(const Surface& s, Index v, const SquaredLengthBounds& bounds,
                                                 std::vector<std::array<double, 4>>& box) {
  using I = CGAL::Interval_nt<false>;
  const auto& m = s.mesh();
  auto sq = [&](Index h) {
    const size_t e = static_cast<size_t>(m.edge(h));
    if (!bounds.lo.empty()) return I(bounds.lo[e], bounds.hi[e]);
    const Expr& x = s.squared_length(m.edge(h));
    return I(x.lo(), x.hi());
  };
  box.clear();
  {
    CGAL::Protect_FPU_rounding<true> upward;
    const Index start = m.vertex_halfedge(v);
    Index h = start;
    do {
      if (!m.is_boundary(h)) {
        I b = sq(h), a = sq(m.prev(h)), c = sq(m.next(h));
        I x = b + a - c;
        I h16 = 4 * a * b - x * x;
        if (!(h16.inf() > 0) || !std::isfinite(h16.sup()) || !std::isfinite(x.inf()) || !std::isfinite(x.sup()))
          return std::nullopt;
        I y = CGAL::sqrt(h16);
        box.push_back({y.inf(), y.sup(), x.inf(), x.sup()});
      }
      h = m.rotate_ccw(h);
    } while (h != start && box.size() <= static_cast<size_t>(m.num_halfedges()));
  }
  double lo = 0, hi = 0;
  for (const auto& [ylo, yhi, xlo, xhi] : box) {
    lo += std::atan2(ylo, xhi) - 1e-12;
    hi += std::atan2(yhi, xlo) + 1e-12;
  }
  return exact::Enclosure{lo, hi};
}
SquaredLengthBounds all_squared_length_bounds(const Surface& s) {
  SquaredLengthBounds b;
  const size_t E = static_cast<size_t>(s.mesh().num_edges());
  b.lo.resize(E);
  b.hi.resize(E);
  for (size_t e = 0; e < E; ++e) {
    const Expr& x = s.squared_length(static_cast<Index>(e));
    b.lo[e] = x.lo();
    b.hi[e] = x.hi();
  }
  return b;
}
}  // namespace

namespace {
// `whole`: classifying every vertex (the scaled coordinates are shared).
Curvature classify(const Surface& s, Index v, std::optional<ScaledStar>& star, bool whole, const SquaredLengthBounds& bounds,
                   std::vector<std::array<double, 4>>& scratch) {
  if (s.mesh().vertex_halfedge(v) == mesh::kNone) return Curvature::kPositive;  // isolated: an empty star
  const bool boundary = s.mesh().is_boundary_vertex(v);
  auto star_flat = [&] {
    if (!star) star.emplace(s, whole ? mesh::kNone : v);
    return star->flat_star(v);
  };
  const double target = boundary ? M_PI : 2 * M_PI;
  // Clear cases from double intervals (margins far above rounding), without
  // building an expression.
  if (auto q = quick_cone_angle(s, v, bounds, scratch)) {
    if (q->hi < target - 1e-9) return Curvature::kPositive;
    if (q->lo > target + 1e-9) return Curvature::kNegative;
    // Within 1e-6 of 2π, the exact rational star tests below pin 2πk to 2π.
    if (!boundary && q->lo > target - 1e-6 && q->hi < target + 1e-6 && s.embedded() &&
        star_flat())
      return Curvature::kFlat;
  }
  auto corners = corners_at(s, v);
  auto e = exact::atan2_sum(corners);
  // Clear cases first (the enclosure is certified; M_PI is within 1 ulp of π,
  // so keep a margin of a few ulps).
  const double margin = 1e-12;
  if (e.hi < target - margin) return Curvature::kPositive;
  if (e.lo > target + margin) return Curvature::kNegative;
  // Embedded fast path, all in Q: if every face at an interior vertex lies in
  // one plane with the same orientation, the faces turn around v by exactly
  // 2πk, and the enclosure — within `margin` of 2π — says k = 1. (At the
  // boundary coplanarity says nothing about the angle sum.)
  if (!boundary && s.embedded() && star_flat()) return Curvature::kFlat;
  // Near the target: the product of the corner vectors has argument equal to
  // the cone angle; its imaginary part decides the sign of (angle - 2π),
  // and of -(angle - π) at the boundary.
  Expr im = corner_product(corners).second;
  int sg = exact::sign(im);
  if (boundary) sg = -sg;
  if (sg == 0) return Curvature::kFlat;
  return sg > 0 ? Curvature::kNegative : Curvature::kPositive;
}
}  // namespace

Curvature classify_vertex(const Surface& s, Index v) {
  std::optional<ScaledStar> star;
  std::vector<std::array<double, 4>> scratch;
  return classify(s, v, star, false, SquaredLengthBounds{}, scratch);
}

std::vector<Curvature> classify_vertices(const Surface& s) {
  std::optional<ScaledStar> star;
  std::vector<Curvature> out;
  out.reserve(static_cast<size_t>(s.mesh().num_vertices()));
  const SquaredLengthBounds bounds = all_squared_length_bounds(s);
  std::vector<std::array<double, 4>> scratch;
  for (Index v = 0; v < s.mesh().num_vertices(); ++v) out.push_back(classify(s, v, star, true, bounds, scratch));
  return out;
}

}  // namespace systole::geometry

#include "systole/geometry/angles.hpp"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <array>
#include <cfenv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <optional>
#include <unordered_map>
#include <vector>

#include "../exact/upward_interval.hpp"
#include "scaled_coordinates.hpp"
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

// The star tests run on positions scaled to integers over one denominator
// (scaled_coordinates.hpp). They are of degree ≤ 3 in differences of
// positions within a star, so 128-bit integers are exact while those
// differences are below 2^40; a star with a longer one (checked on every
// difference) is tested again in GMP integers. Stars are small even where
// the coordinates are not (subdivided meshes have large coordinates over
// short edges), so the bound is on differences, not coordinates.
using detail::Int128;

template <class I>
struct StarGeometry {
  using V3 = std::array<I, 3>;
  explicit StarGeometry(const Surface& surface) : s(surface) {}
  const Surface& s;
  std::vector<V3> z;                    // all vertices, or
  std::unordered_map<Index, V3> local;  // just one vertex's closed star
  std::vector<Index> out_;              // scratch, reused from vertex to vertex (no allocation per vertex)
  std::vector<V3> r_;                   // r_[i]: tip(out_[i]) relative to the vertex
  std::vector<std::array<double, 3>> rd_;

  bool too_far = false;  // a difference reached 2^40 (128-bit only): the results are void
  // Every coordinate is below 2^39 in magnitude, so no difference reaches
  // 2^40 and none needs the check (128-bit only; the check per difference
  // is a large share of the classification's work).
  bool near = false;

  const V3& at(Index v) const { return local.empty() ? z[static_cast<size_t>(v)] : local.at(v); }
  V3 rel(Index from, Index to) {
    const V3 &a = at(from), &b = at(to);
    V3 d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    if constexpr (std::is_same_v<I, Int128>) {
      if (near) return d;
      constexpr Int128 kLimit = Int128(1) << 40;
      bool far = false;
      for (const Int128& x : d) far = far || x >= kLimit || x <= -kLimit;
      if (far) {
        too_far = true;
        return {};  // zeros: nothing downstream can overflow before the results are dropped
      }
    }
    return d;
  }
  static V3 cross(const V3& u, const V3& w) { return {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]}; }
  static I dot(const V3& u, const V3& w) { return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]; }
  static int sign(const I& x) { return x > 0 ? 1 : x < 0 ? -1 : 0; }
  static bool is_zero(const V3& u) { return sign(u[0]) == 0 && sign(u[1]) == 0 && sign(u[2]) == 0; }
  // One coordinate of cross(u, w).
  static I cross_at(const V3& u, const V3& w, size_t c) {
    const size_t a = (c + 1) % 3, b = (c + 2) % 3;
    return u[a] * w[b] - u[b] * w[a];
  }
  // Faces from..to-1 (indices mod k) of v's star lie in one plane with one
  // orientation: every vertex of them in the plane of the first (degree 3),
  // and each face's normal nonzero on the side of the first's — for
  // parallel vectors the sign of one nonzero coordinate says which side.
  // Face i spans r_[i] and r_[i + 1] (the star is cyclic, checked by the
  // callers), so its normal is their cross product and each side is tested
  // once. (The normals come from the star's own vectors: a per-face cache
  // of 56 bytes a face cost more in memory traffic than the products.)
  bool planar_fan(size_t from, size_t to) const {
    const size_t k = r_.size();
    const V3 n0 = cross(r_[from % k], r_[(from + 1) % k]);
    if (is_zero(n0)) return false;
    const size_t c = sign(n0[0]) ? 0 : sign(n0[1]) ? 1 : 2;
    const int side = sign(n0[c]);
    for (size_t f = from + 1; f < to; ++f) {  // (the first face holds r_[from + 1] and its own side)
      if (sign(dot(n0, r_[(f + 1) % k])) != 0) return false;
      if (sign(cross_at(r_[f % k], r_[(f + 1) % k], c)) != side) return false;
    }
    return true;
  }
  // Either star test proves the interior vertex v flat (the star is walked
  // once for both). Coplanar: every face in one plane, one orientation, so
  // the faces turn around v by exactly 2πk (the callers know k = 1 from an
  // enclosure). Or a crease (crease_in_star).
  bool flat(Index v) {
    if (!interior_star(v) || !cyclic(v)) return false;
    const auto& m = s.mesh();
    r_.resize(out_.size());
    for (size_t i = 0; i < out_.size(); ++i) r_[i] = rel(v, m.tip(out_[i]));
    return planar_fan(0, out_.size()) || crease_in_star();
  }
  // The faces of out_ in rotational order: face i spans tip(out[i]) and
  // tip(out[i+1]), so the turns of the faces add up around v.
  bool cyclic(Index) const {
    const auto& m = s.mesh();
    const size_t k = out_.size();
    for (size_t i = 0; i < k; ++i)
      if (m.origin(m.prev(out_[i])) != m.tip(out_[(i + 1) % k])) return false;
    return true;
  }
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
  // turns by π modulo 2π, so the angle sum is 2π modulo 2π. (out_ holds
  // v's cyclic star, r_ its vectors.)
  bool crease_in_star() {
    const size_t k = r_.size();
    if (k < 4) return false;
    const std::vector<V3>& r = r_;
    // The pairs surely not parallel are passed over in doubles first. For
    // parallel integer vectors u, w the cross product of their doubles is
    // within 8·2⁻⁵³·|u||w| of the exact 0 (a relative error of 2⁻⁵³ per
    // coordinate and per rounded step), so |c|² > 2⁻⁶⁰·|u|²|w|² proves the
    // pair is not parallel: only pairs the doubles cannot rule out get the
    // exact test. (A pair passed over wrongly would cost speed only: the
    // classification then decides the vertex from the exact angle sum.)
    std::vector<std::array<double, 3>>& rd = rd_;
    if constexpr (std::is_same_v<I, Int128>) {
      rd.resize(k);
      for (size_t i = 0; i < k; ++i)
        for (size_t c = 0; c < 3; ++c)  // (below 2^40 when near: through 64 bits, inline)
          rd[i][c] = near ? static_cast<double>(static_cast<std::int64_t>(r[i][c])) : static_cast<double>(r[i][c]);
    }
    auto surely_not_parallel = [&](size_t i, size_t j) {
      const auto &u = rd[i], &w = rd[j];
      const double c0 = u[1] * w[2] - u[2] * w[1], c1 = u[2] * w[0] - u[0] * w[2], c2 = u[0] * w[1] - u[1] * w[0];
      const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
      return c0 * c0 + c1 * c1 + c2 * c2 > 0x1p-60 * uu * ww;
    };
    for (size_t i = 0; i < k; ++i)
      for (size_t j = i + 2; j < k; ++j) {
        if (i == 0 && j == k - 1) continue;  // adjacent around the vertex
        if constexpr (std::is_same_v<I, Int128>)
          if (surely_not_parallel(i, j)) continue;
        if (!is_zero(cross(r[i], r[j])) || sign(dot(r[i], r[j])) >= 0) continue;  // not a segment through v
        if (planar_fan(i, j) && planar_fan(j, i + k)) return true;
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
    if (only != mesh::kNone) {
      vs.push_back(only);
      for (Index h : s.mesh().outgoing(only)) vs.push_back(s.mesh().tip(h));
    }
    detail::ScaledCoordinates sc = *detail::scale_to_integers(s.positions(), only == mesh::kNone ? nullptr : &vs);
    auto fill = [&](auto& g, auto& z) {
      if constexpr (std::is_same_v<std::decay_t<decltype(g)>, StarGeometry<Int128>>) {
        constexpr Int128 kHalf = Int128(1) << 39;
        g.near = std::all_of(z.begin(), z.end(), [&](const auto& p) {
          return std::all_of(p.begin(), p.end(), [&](const Int128& x) { return x < kHalf && x > -kHalf; });
        });
      }
      if (only == mesh::kNone) {
        g.z = std::move(z);
      } else {
        for (size_t i = 0; i < vs.size(); ++i) g.local.emplace(vs[i], z[i]);
      }
    };
    if (sc.small)
      fill(small_.emplace(StarGeometry<Int128>{s}), sc.narrow);
    else
      fill(big_.emplace(StarGeometry<mpz_class>{s}), sc.wide);
  }
  bool flat_star(Index v) {
    if (!small_) return big_->flat(v);
    small_->too_far = false;
    const bool flat = small_->flat(v);
    if (!small_->too_far) return flat;
    // A long edge in this star: its coordinates in GMP integers.
    const Surface& s = small_->s;
    StarGeometry<mpz_class> g{s};
    auto put = [&](Index u) {
      std::array<mpz_class, 3>& p = g.local[u];
      for (size_t c = 0; c < 3; ++c) detail::set_mpz(p[c], small_->at(u)[c]);
    };
    put(v);
    for (Index h : s.mesh().outgoing(v)) put(s.mesh().tip(h));
    return g.flat(v);
  }

 private:
  std::optional<StarGeometry<Int128>> small_;
  std::optional<StarGeometry<mpz_class>> big_;
};
}  // namespace

exact::Enclosure corner_angle(const Surface& s, Index h) {
  auto e = exact::atan2_sum({corner_vector(s, h)});
  return {e.lo, e.hi};
}

exact::Enclosure cone_angle(const Surface& s, Index v) {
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
// A quick verdict on the cone angle at v from double intervals of the
// squared lengths, with no transcendental function: the running product
// z_k = Π_{j≤k} (x_j + i·y_j) of the corner vectors (y_j = √h > 0, so each
// factor turns z by the corner's angle, in (0, π)) in interval arithmetic,
// counting the turns: the angle passes a multiple of 2π exactly when z goes
// from below the real axis to on or above it. Where an intermediate z_k is
// too close to the real axis for its interval, it is safe only near the
// negative half (an angle near an odd multiple of π: a corner turns by less
// than π, so whether it passed 2πm on the way there is read from the side of
// the imaginary axis it came from); near the positive half the verdict is
// kUnknown. At the end, near the positive half is kNear: the angle sum is
// within rounding of 2π·m, and m = 1 (interior) is for the exact tests.
// (libm's atan2, two per corner, was half the classification's time.)
// `sq` gives certified double bounds of an edge's squared length. The
// interval arithmetic runs unprotected with the rounding upward for the
// whole star (a mode switch per operation cost as much as the rest).
enum class Quick { kPositive, kNegative, kNear, kUnknown };
using UpInterval = CGAL::Interval_nt<false>;  // for stretches run with the rounding upward
// The corner vector (x, y) = (b + a − c, √(4ab − x²)) at the corner where h
// starts, from double intervals of its squared side lengths, with the
// rounding upward; false when y cannot be bounded away from 0 (a face too
// flat for the intervals) or a bound is not finite.
bool corner_vector_bounds(const Surface& s, Index h, UpInterval& x, UpInterval& y) {
  const auto& m = s.mesh();
  auto sq = [&](Index g) {
    const exact::Enclosure& b = s.squared_length_bounds(m.edge(g));
    return UpInterval(b.lo, b.hi);
  };
  const UpInterval b = sq(h), a = sq(m.prev(h)), c = sq(m.next(h));
  x = b + a - c;
  // (a, b > 0: their product and x² by the sign-aware inline products; ×4 is exact)
  const UpInterval ab = exact::detail::times_positive_up(a, b);
  const UpInterval h16 = UpInterval(4 * ab.inf(), 4 * ab.sup()) - exact::detail::square_up(x);
  if (!(h16.inf() > 0) || !std::isfinite(h16.sup()) || !std::isfinite(x.inf()) || !std::isfinite(x.sup())) return false;
  y = exact::detail::sqrt_up(h16);  // (no rounding-mode switch, unlike CGAL::sqrt)
  return true;
}
Quick quick_cone_angle(const Surface& s, Index v, bool boundary) {
  using I = UpInterval;
  const auto& m = s.mesh();
  CGAL::Protect_FPU_rounding<true> upward;
  I re(1), im(0), prev_re(1);
  bool below = false;  // z_k strictly below the real axis
  long turns = 0;      // passes of 2π so far
  const Index start = m.vertex_halfedge(v);
  Index h = start;
  Index corners = 0;
  do {
    if (!m.is_boundary(h)) {
      if (++corners > m.num_halfedges()) return Quick::kUnknown;
      I x, y;
      if (!corner_vector_bounds(s, h, x, y)) return Quick::kUnknown;
      // (y > 0: two of the four products by the inline sign-aware one)
      I r = re * x - exact::detail::times_positive_up(im, y), i = exact::detail::times_positive_up(re, y) + im * x;
      // Rescale by a power of two (exact): the argument is unchanged and the
      // product never overflows.
      const double big = (std::max)((std::max)(std::fabs(r.inf()), std::fabs(r.sup())), (std::max)(std::fabs(i.inf()), std::fabs(i.sup())));
      if (!(big > 0) || !std::isfinite(big)) return Quick::kUnknown;
      if (big > 0x1p256 || big < 0x1p-256) {
        int e = 0;
        std::frexp(big, &e);
        const double scale = std::ldexp(1.0, -e);
        r *= scale;
        i *= scale;
      }
      re = r;
      im = i;
      const bool last = m.rotate_ccw(h) == start;
      bool now_below, pass;  // pass: this corner took the angle past a multiple of 2π
      if (im.sup() < 0) {
        now_below = true;
        pass = false;
      } else if (im.inf() > 0) {
        now_below = false;
        pass = below;
      } else if (re.sup() < 0) {
        // Near an odd multiple of π. From below the axis, a corner (under π)
        // reaches 2πm + π only from just below 2πm, right of the imaginary
        // axis; from its left it is just past 2πm − π, with no pass.
        now_below = false;
        if (!below)
          pass = false;
        else if (prev_re.inf() > 0)
          pass = true;
        else if (prev_re.sup() < 0)
          pass = false;
        else
          return Quick::kUnknown;
      } else if (last && re.inf() > 0) {
        // 2π·m with m = turns + 1: from below the axis the last corner either
        // passed 2π·(turns + 1) or stopped just short of it; from above it
        // reached just short of it.
        const long mult = turns + 1;
        if (boundary) return Quick::kNegative;  // ≥ 2π > π
        return mult == 1 ? Quick::kNear : Quick::kNegative;
      } else {
        return Quick::kUnknown;
      }
      if (pass) ++turns;
      below = now_below;
      prev_re = re;
    }
    h = m.rotate_ccw(h);
  } while (h != start);
  if (corners == 0) return Quick::kPositive;
  // The angle is 2π·turns + θ, θ in (0, 2π) and not near 0 or 2π.
  if (!boundary) return turns == 0 ? Quick::kPositive : Quick::kNegative;
  if (turns > 0 || below) return Quick::kNegative;  // beyond 2π, or θ in (π, 2π)
  if (im.inf() > 0) return Quick::kPositive;        // θ in (0, π)
  return Quick::kUnknown;                           // near π
}
}  // namespace

namespace {
// `whole`: classifying every vertex (the scaled coordinates are shared).
Curvature classify(const Surface& s, Index v, std::optional<ScaledStar>& star, bool whole) {
  if (s.mesh().vertex_halfedge(v) == mesh::kNone) return Curvature::kPositive;  // isolated: an empty star
  const bool boundary = s.mesh().is_boundary_vertex(v);
  // The exact star tests (coplanar, or a crease) prove an interior vertex of
  // an embedded surface flat in the coordinates alone. (At the boundary
  // coplanarity says nothing about the angle sum.) Run at most once.
  const bool embedded_interior = !boundary && s.embedded();
  std::optional<bool> flat_by_star;
  auto star_flat = [&] {
    if (!star) star.emplace(s, whole ? mesh::kNone : v);
    if (!flat_by_star) flat_by_star = star->flat_star(v);
    return *flat_by_star;
  };
  const double target = boundary ? M_PI : 2 * M_PI;
  // Clear cases from double intervals, without building an expression.
  switch (quick_cone_angle(s, v, boundary)) {
    case Quick::kPositive: return Curvature::kPositive;
    case Quick::kNegative: return Curvature::kNegative;
    case Quick::kNear:
      if (embedded_interior && star_flat()) return Curvature::kFlat;
      break;
    case Quick::kUnknown: break;
  }
  auto corners = corners_at(s, v);
  auto e = exact::atan2_sum(corners);
  // Clear cases first (the enclosure is certified; M_PI is within 1 ulp of π,
  // so keep a margin of a few ulps).
  const double margin = 1e-12;
  if (e.hi < target - margin) return Curvature::kPositive;
  if (e.lo > target + margin) return Curvature::kNegative;
  if (embedded_interior && star_flat()) return Curvature::kFlat;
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

std::vector<exact::Enclosure> corner_angles(const Surface& s) {
  const auto& m = s.mesh();
  const Index H = m.num_halfedges();
  std::vector<exact::Enclosure> out(static_cast<size_t>(H));
  std::vector<Index> exact_ones;
  // In blocks: the boxes with the rounding upward (unprotected, one mode
  // switch per block), then libm's atan2 at the default rounding.
  constexpr Index kBlock = 4096;
  std::vector<std::array<double, 4>> box(kBlock);  // y_lo, y_hi, x_lo, x_hi
  for (Index h0 = 0; h0 < H; h0 += kBlock) {
    const Index h1 = (std::min)(H, h0 + kBlock);
    {
      CGAL::Protect_FPU_rounding<true> upward;
      for (Index h = h0; h < h1; ++h) {
        auto& bx = box[static_cast<size_t>(h - h0)];
        bx = {0, 0, 0, 0};
        if (m.is_boundary(h)) continue;
        UpInterval x, y;
        if (!corner_vector_bounds(s, h, x, y)) {
          exact_ones.push_back(h);
          continue;
        }
        bx = {y.inf(), y.sup(), x.inf(), x.sup()};
      }
    }
    // atan2(y, x) for y > 0 increases with y and decreases with x, so the
    // box's corners bound it; libm's atan2 is accurate to an ulp or two, far
    // inside a relative slack of 2e-15 (relative, so that needles' tiny
    // angles keep their digits; the absolute term covers subnormal results).
    // A box too wide to give the angle to 1e-9 (a needle's y, from 4ab − x²
    // cancelling in doubles) is left to the exact enclosure.
    for (Index h = h0; h < h1; ++h) {
      const auto& [ylo, yhi, xlo, xhi] = box[static_cast<size_t>(h - h0)];
      if (!(ylo > 0)) continue;
      const exact::Enclosure a{(std::max)(0.0, std::atan2(ylo, xhi) * (1 - 2e-15) - 1e-322), std::atan2(yhi, xlo) * (1 + 2e-15) + 1e-322};
      if (a.hi - a.lo <= 1e-9 * a.hi)
        out[static_cast<size_t>(h)] = a;
      else if (!m.is_boundary(h))
        exact_ones.push_back(h);
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Index h : exact_ones)
    out[static_cast<size_t>(h)] = exact::sign(s.heron16(m.face(h))) == 0 ? exact::Enclosure{nan, nan} : corner_angle(s, h);
  return out;
}

exact::Enclosure smallest_corner_angle(const Surface& s, const std::vector<exact::Enclosure>& corners) {
  const auto& m = s.mesh();
  exact::Enclosure least{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    if (m.is_boundary(h)) continue;
    const exact::Enclosure& a = corners[static_cast<size_t>(h)];
    if (std::isnan(a.lo)) return {0, 0};  // a zero-area face: its corners are 0, 0 and π
    least.lo = (std::min)(least.lo, a.lo);
    least.hi = (std::min)(least.hi, a.hi);
  }
  return least;
}

std::array<double, 2> degrees(const exact::Enclosure& a) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  // kDeg and the product are each within half an ulp: two ulps outward cover both.
  double lo = a.lo * kDeg, hi = a.hi * kDeg;
  lo = std::nextafter(std::nextafter(lo, -INFINITY), -INFINITY);
  hi = std::nextafter(std::nextafter(hi, INFINITY), INFINITY);
  return {a.lo == 0 ? 0.0 : lo, hi};
}

std::string degrees_text(const exact::Enclosure& a) {
  const std::array<double, 2> d = degrees(a);
  if (!std::isfinite(d[1])) return "none";
  if (d[1] == 0) return "0";
  // Six digits when the whole enclosure rounds to them (with a margin for
  // this check's own roundings), else the bounds, each rounded outward
  // (glibc's printf honours the rounding mode).
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", 0.5 * (d[0] + d[1]));
  const double m = std::strtod(buf, nullptr);
  const double half = 0.49 * std::pow(10.0, std::floor(std::log10(std::fabs(m))) - 5);
  if (m != 0 && d[0] > m - half && d[1] < m + half) return buf;
  auto print = [](double x, int mode) {
    char out[40];
    const int old = std::fegetround();
    std::fesetround(mode);
    std::snprintf(out, sizeof out, "%.6g", x);
    std::fesetround(old);
    return std::string(out);
  };
  return "[" + print(d[0], FE_DOWNWARD) + ", " + print(d[1], FE_UPWARD) + "]";
}

std::vector<exact::Enclosure> cone_angles(const Surface& s, const std::vector<exact::Enclosure>& corners) {
  const auto& m = s.mesh();
  std::vector<exact::Enclosure> out(static_cast<size_t>(m.num_vertices()));
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Index start = m.vertex_halfedge(v);
    if (start == mesh::kNone) continue;
    double lo = 0, hi = 0;
    Index h = start;
    do {
      if (!m.is_boundary(h)) {
        // each sum rounded to nearest, then widened by an ulp: certified
        lo = std::nextafter(lo + corners[static_cast<size_t>(h)].lo, -HUGE_VAL);
        hi = std::nextafter(hi + corners[static_cast<size_t>(h)].hi, HUGE_VAL);
      }
      h = m.rotate_ccw(h);
    } while (h != start);
    out[static_cast<size_t>(v)] = {lo, hi};
  }
  return out;
}

Curvature classify_vertex(const Surface& s, Index v) {
  std::optional<ScaledStar> star;
  return classify(s, v, star, false);
}

std::vector<Curvature> classify_vertices(const Surface& s) {
  std::optional<ScaledStar> star;
  std::vector<Curvature> out;
  out.reserve(static_cast<size_t>(s.mesh().num_vertices()));
  for (Index v = 0; v < s.mesh().num_vertices(); ++v) out.push_back(classify(s, v, star, true));
  return out;
}

}  // namespace systole::geometry

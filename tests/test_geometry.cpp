#include <gtest/gtest.h>
#include <mpfr.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geometry/angles.hpp"
#include "systole/geometry/layout.hpp"
#include "systole/geometry/surface_point.hpp"
#include "systole/io/input.hpp"
#include "test_support.hpp"

using namespace systole;
using exact::Expr;
using exact::Rational;
using geometry::Surface;
using mesh::Index;

namespace {
Surface make(const std::string& kind, builtin::Params p = {}) {
  return io::to_surface(builtin::make(kind, p).input);
}

// Halfedges to cross for a strip of `faces` faces starting at face_halfedge(f0):
// from each face leave through an edge not yet used, alternating sides, never
// revisiting a face. Returns the crossings.
std::vector<Index> strip(const Surface& s, Index h0, int faces) {
  const auto& m = s.mesh();
  std::set<Index> seen{m.face(h0)};
  std::vector<Index> crossed;
  Index entry = h0;  // halfedge of the current face we entered by (or start)
  bool left = true;
  while (static_cast<int>(crossed.size()) + 1 < faces) {
    Index a = left ? m.next(entry) : m.prev(entry), b = left ? m.prev(entry) : m.next(entry);
    Index pick = mesh::kNone;
    for (Index c : {a, b}) {
      Index t = mesh::HalfedgeMesh::twin(c);
      if (!m.is_boundary(t) && !seen.count(m.face(t))) {
        pick = c;
        break;
      }
    }
    if (pick == mesh::kNone) break;
    crossed.push_back(pick);
    entry = mesh::HalfedgeMesh::twin(pick);
    seen.insert(m.face(entry));
    left = !left;
  }
  return crossed;
}

// Reverse strip: start in the last face (at the halfedge we entered it by)
// and cross back to the first.
std::vector<Index> reversed(const std::vector<Index>& crossed) {
  std::vector<Index> r;
  for (size_t i = crossed.size(); i-- > 0;) r.push_back(mesh::HalfedgeMesh::twin(crossed[i]));
  return r;
}

// Squared distance, forward and backward, between the first corner of the
// first face and the last apex: the same two points of the same development.
std::pair<Expr, Expr> both_ways(const Surface& s, Index h0, const std::vector<Index>& crossed) {
  geometry::Unfolding fw = geometry::unfold_strip(s, h0, crossed);
  geometry::Unfolding bw = geometry::unfold_strip(s, mesh::HalfedgeMesh::twin(crossed.back()), reversed(crossed));
  EXPECT_EQ(bw.faces.front(), fw.faces.back());
  EXPECT_EQ(bw.faces.back(), fw.faces.front());
  Index a = fw.vertices.front(), b = fw.vertices.back();
  size_t ia = 0, ib = 0;
  for (size_t i = 0; i < 3; ++i)
    if (bw.vertices[i] == b) ib = i;
  for (size_t i = bw.points.size() - 3; i < bw.points.size(); ++i)
    if (bw.vertices[i] == a) ia = i;
  EXPECT_EQ(bw.vertices[ia], a);
  EXPECT_EQ(bw.vertices[ib], b);
  return {fw.squared_distance(0, fw.points.size() - 1), bw.squared_distance(ia, ib)};
}

Rational embedded_sq(const Surface& s, Index a, Index b) {
  return geometry::squared_distance(s.positions()[static_cast<size_t>(a)], s.positions()[static_cast<size_t>(b)]);
}
}  // namespace

TEST(Geometry, FlatTorusIsFlatWithExactArea) {
  Surface s = make("flat-torus", {{"basis", "2,1/3;sqrt(2),3"}});
  EXPECT_EQ(s.mesh().num_vertices(), 1);
  EXPECT_EQ(geometry::classify_vertex(s, 0), geometry::Curvature::kFlat);
  EXPECT_EQ(geometry::cone_angle_in_pi(s, 0), 2);
  // area = |det| = 6 - sqrt(2)/3
  EXPECT_EQ(exact::compare(s.total_area(), Expr(6) - exact::sqrt(Expr(2)) / Expr(3)), 0);
}

TEST(Geometry, OctagonHasOneConePointOfAngleSixPi) {
  Surface s = make("polygon", {{"sides", "8"}});
  ASSERT_EQ(s.mesh().num_vertices(), 1);
  EXPECT_EQ(geometry::cone_angle_in_pi(s, 0), 6);
  EXPECT_EQ(geometry::cone_angle_over_pi(s, 0, 15).substr(0, 8), "6.000000");
  EXPECT_EQ(geometry::classify_vertex(s, 0), geometry::Curvature::kNegative);
  // Regular octagon of circumradius 1: area 2√2, a tie of nested radicals.
  exact::Decision d = exact::decide_compare(s.total_area(), Expr(2) * exact::sqrt(Expr(2)));
  EXPECT_EQ(d.sign, 0);
  EXPECT_FALSE(d.probabilistic());
}

TEST(Geometry, CornerAnglesOfTheUnitRightTriangle) {
  Surface s = make("grid", {{"nx", "1"}, {"ny", "1"}});
  // Face 0 = (0,0),(1,0),(1,1): angle at (1,0) is π/2.
  Index h = s.mesh().face_halfedge(0);
  auto a = geometry::corner_angle(s, s.mesh().next(h));
  EXPECT_LE(a.lo, M_PI / 2 + 1e-15);
  EXPECT_GE(a.hi, M_PI / 2 - 1e-15);
  EXPECT_LT(a.hi - a.lo, 1e-14);
}

TEST(Geometry, GridVerticesClassifiedExactly) {
  for (const char* slope : {"0", "1", "1/3"}) {
    Surface s = make("grid", {{"nx", "3"}, {"ny", "2"}, {"slope", slope}});
    int flat = 0, convex = 0;
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
      auto c = geometry::classify_vertex(s, v);
      flat += c == geometry::Curvature::kFlat;
      convex += c == geometry::Curvature::kPositive;
    }
    // 4 corners are convex (angle π/2 < π); every other vertex is flat.
    EXPECT_EQ(convex, 4) << slope;
    EXPECT_EQ(flat, 12 - 4) << slope;
  }
}

TEST(Geometry, IcosphereIsConvexEverywhere) {
  Surface s = make("icosphere", {{"subdivisions", "1"}});
  for (Index v = 0; v < s.mesh().num_vertices(); ++v) EXPECT_EQ(geometry::classify_vertex(s, v), geometry::Curvature::kPositive);
}

TEST(Geometry, StripTieOnFlatGridIsExact) {
  // A 100-face strip of the flat integer grid: h_f = 4 is a square, so the
  // unfolding never leaves Q and the tie is decided by rational arithmetic.
  Surface s = make("grid", {{"nx", "50"}, {"ny", "1"}});
  Index h0 = s.mesh().face_halfedge(0);
  auto crossed = strip(s, h0, 100);
  ASSERT_GE(crossed.size(), 97u);
  auto [fw, bw] = both_ways(s, h0, crossed);
  EXPECT_TRUE(fw.is_rational());
  exact::Decision d = exact::decide_compare(fw, bw);
  EXPECT_EQ(d.sign, 0);
  geometry::Unfolding u = geometry::unfold_strip(s, h0, crossed);
  EXPECT_EQ(exact::compare(fw, Expr(embedded_sq(s, u.vertices.front(), u.vertices.back()))), 0);
}

TEST(Geometry, StripTieOnInclinedGridDecidedQuickly) {
  // On the plane z = x + y, h_f = 12 for every face: the field is Q(√3), and
  // the unfolded distance equals the 3D distance (the strip is planar).
  Surface s = make("grid", {{"nx", "50"}, {"ny", "1"}, {"slope", "1"}});
  Index h0 = s.mesh().face_halfedge(0);
  auto crossed = strip(s, h0, 100);
  ASSERT_GE(crossed.size(), 97u);
  auto t0 = std::chrono::steady_clock::now();
  auto [fw, bw] = both_ways(s, h0, crossed);
  // √3 enters the coordinates (the frame is not rational) ...
  geometry::Unfolding u0 = geometry::unfold_strip(s, h0, crossed);
  bool irrational = false;
  for (auto& p : u0.points) irrational = irrational || !p.x.is_rational() || !p.y.is_rational();
  EXPECT_TRUE(irrational);
  // ... and the tie is still decided exactly.
  exact::Decision tie = exact::decide_compare(fw, bw);
  EXPECT_EQ(tie.sign, 0);
  EXPECT_FALSE(tie.probabilistic());
  geometry::Unfolding u = geometry::unfold_strip(s, h0, crossed);
  exact::Decision emb = exact::decide_compare(fw, Expr(embedded_sq(s, u.vertices.front(), u.vertices.back())));
  EXPECT_EQ(emb.sign, 0);
  EXPECT_FALSE(emb.probabilistic());
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("inclined_strip_tie_ms", std::to_string(ms));
}

namespace {
// Independent high-precision computation of an unfolding (MPFR, 2000 bits),
// from the same squared lengths but without the expression graph.
struct MP {
  mpfr_t v;
  MP() { mpfr_init2(v, 2000); }
  explicit MP(const Rational& q) : MP() { mpfr_set_q(v, q.get_mpq_t(), MPFR_RNDN); }
  MP(const MP& o) : MP() { mpfr_set(v, o.v, MPFR_RNDN); }
  MP& operator=(const MP& o) {
    mpfr_set(v, o.v, MPFR_RNDN);
    return *this;
  }
  ~MP() { mpfr_clear(v); }
};
MP op(const MP& a, const MP& b, int (*f)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t)) {
  MP r;
  f(r.v, a.v, b.v, MPFR_RNDN);
  return r;
}
MP add(const MP& a, const MP& b) {
  return op(a, b, mpfr_add);
}
MP sub(const MP& a, const MP& b) {
  return op(a, b, mpfr_sub);
}
MP mul(const MP& a, const MP& b) {
  return op(a, b, mpfr_mul);
}
MP dvd(const MP& a, const MP& b) {
  return op(a, b, mpfr_div);
}
MP msqrt(const MP& a) {
  MP r;
  mpfr_sqrt(r.v, a.v, MPFR_RNDN);
  return r;
}

// Plain-coordinate unfolding (first edge on the x axis, true lengths).
MP mp_unfold_sq_distance(const Surface& s, Index h0, const std::vector<Index>& crossed) {
  const auto& m = s.mesh();
  auto sq = [&](Index h) { return MP(s.squared_length(m.edge(h)).rational()); };
  auto apex = [&](const MP* p, const MP* q, Index h, MP* out) {
    // triangle on the left of p→q (halfedge h), apex opposite
    MP pq2 = sq(h), to_p = sq(m.prev(h)), to_q = sq(m.next(h));
    MP t = dvd(add(sub(to_p, to_q), pq2), add(pq2, pq2));
    MP dx = sub(q[0], p[0]), dy = sub(q[1], p[1]);
    MP base = msqrt(pq2);
    MP area16 = MP(s.heron16(m.face(h)).rational());
    MP height = dvd(msqrt(area16), mul(MP(Rational(2)), base));  // 2A/|pq| = √h/(2|pq|)
    MP ux = dvd(dx, base), uy = dvd(dy, base);
    out[0] = sub(add(p[0], mul(t, dx)), mul(height, uy));
    out[1] = add(add(p[1], mul(t, dy)), mul(height, ux));
  };
  std::vector<std::array<MP, 2>> pts(3);
  pts[0] = {MP(Rational(0)), MP(Rational(0))};
  pts[1] = {msqrt(sq(h0)), MP(Rational(0))};
  MP o[2];
  apex(pts[0].data(), pts[1].data(), h0, o);
  pts[2] = {o[0], o[1]};
  Index cur[3] = {h0, m.next(h0), m.prev(h0)};
  size_t idx[3] = {0, 1, 2};
  for (Index g : crossed) {
    int k = 0;
    while (cur[k] != g) ++k;
    Index t = mesh::HalfedgeMesh::twin(g);
    size_t pa = idx[k], pb = idx[(k + 1) % 3];
    apex(pts[pb].data(), pts[pa].data(), t, o);
    pts.push_back({o[0], o[1]});
    cur[0] = t, cur[1] = m.next(t), cur[2] = m.prev(t);
    idx[0] = pb, idx[1] = pa, idx[2] = pts.size() - 1;
  }
  MP dx = sub(pts.back()[0], pts[0][0]), dy = sub(pts.back()[1], pts[0][1]);
  return add(mul(dx, dx), mul(dy, dy));
}
}  // namespace

TEST(Geometry, GenericComparisonOnElephantStrip) {
  SYSTOLE_REQUIRE_SHARED("elephant.off");
  Surface s = io::load_surface(test::shared_mesh("elephant.off"));
  Index h0 = s.mesh().face_halfedge(0);
  auto crossed = strip(s, h0, 100);
  ASSERT_GE(crossed.size(), 99u);
  geometry::Unfolding fw = geometry::unfold_strip(s, h0, crossed);
  Expr d = fw.squared_distance(0, fw.points.size() - 1);
  MP ref = mp_unfold_sq_distance(s, h0, crossed);
  // Compare d against ref ± 1e-30·ref, rationals close to d: double
  // intervals of d are far too wide for that.
  MP eps = mul(ref, MP(*exact::parse_rational("1e-30")));
  for (int sgn_ = -1; sgn_ <= 1; sgn_ += 2) {
    MP target = sgn_ < 0 ? sub(ref, eps) : add(ref, eps);
    Rational q;
    mpfr_get_q(q.get_mpq_t(), target.v);
    EXPECT_GT(d.hi() - d.lo(), std::fabs(exact::to_double(q)) * 1e-30) << "double intervals would have sufficed";
    exact::Decision dec = exact::decide_compare(d, Expr(q));
    EXPECT_EQ(dec.method, exact::Method::kBall);
    EXPECT_EQ(dec.sign, -sgn_);
  }
  // Forward against backward: a true tie in a field with ~100 radicals,
  // settled by the modular test (flagged probabilistic) in milliseconds.
  Expr d_bw = both_ways(s, h0, crossed).second;
  exact::Decision fb = exact::decide_compare(d, d_bw);
  EXPECT_EQ(fb.sign, 0);
  EXPECT_TRUE(fb.probabilistic());
  // And a 1e-40 perturbation of the tie is ordered correctly.
  EXPECT_EQ(exact::compare(d + exact::parse_expr("1e-40"), d_bw), 1);
}

TEST(Geometry, HeronAndTriangleInequality) {
  // 3-4-5 triangle glued to itself along nothing: a single triangle with boundary.
  mesh::HalfedgeMesh m = mesh::HalfedgeMesh::from_gluing(3, {{0, 1, 2}});
  Surface s(m, std::vector<Expr>{Expr(9), Expr(16), Expr(25)});
  EXPECT_EQ(s.heron16(0).rational(), Rational(16 * 36));  // area 6
  ASSERT_TRUE(s.heron16_rational(0).has_value());
  EXPECT_EQ(*s.heron16_rational(0), Rational(16 * 36));
  EXPECT_EQ(exact::compare(s.total_area(), Expr(6)), 0);
  EXPECT_THROW(Surface(m, std::vector<Expr>{Expr(1), Expr(1), Expr(9)}), InvalidInput);
  // Equality (degenerate) is accepted and has zero area.
  Surface flat(m, std::vector<Expr>{Expr(1), Expr(1), Expr(4)});
  EXPECT_EQ(exact::sign(flat.heron16(0)), 0);
}

TEST(SurfacePoint, ParseValidateAndPosition) {
  Surface s = make("grid", {{"nx", "2"}, {"ny", "2"}, {"slope", "1/2"}});
  auto p = geometry::parse_surface_point("f:3:1/3,1/3,1/3");
  EXPECT_EQ(p.kind, geometry::SurfacePoint::Kind::kFace);
  EXPECT_NO_THROW(geometry::validate(p, s));
  auto pos = geometry::position(p, s);
  EXPECT_EQ(pos[2], (pos[0] + pos[1]) / 2);  // on the plane z = (x+y)/2
  EXPECT_EQ(geometry::parse_surface_point("e:7:0.25").t, Rational(1, 4));
  EXPECT_EQ(geometry::parse_surface_point("v:12").to_string(), "v:12");
  for (const char* bad : {"x:1", "v", "v:-1", "f:1:1/2,1/2", "e:1", "v:1:2", "f:1:a,b,c"})
    EXPECT_THROW(geometry::parse_surface_point(bad), InvalidInput) << bad;
  EXPECT_THROW(geometry::validate(geometry::parse_surface_point("f:3:1/2,1/2,1/2"), s), InvalidInput);
  EXPECT_THROW(geometry::validate(geometry::parse_surface_point("f:999:1,0,0"), s), InvalidInput);
  EXPECT_THROW(geometry::validate(geometry::parse_surface_point("e:0:3/2"), s), InvalidInput);
  EXPECT_THROW(geometry::validate(geometry::parse_surface_point("f:0:-1,1,1"), s), InvalidInput);
}

// Midpoint (1-to-4) subdivision of an octahedron: every edge midpoint lies on
// a straight segment between two neighbours with a planar fan on each side,
// so it is flat (decided in Q by the crease test); the six old vertices keep
// their positive curvature. Cross-checked against the certified cone angle.
// Both integer paths of the star tests: small coordinates (128-bit) and
// larger ones (2^50, 2^100, 2^200/7: GMP).
TEST(Geometry, SubdividedCreaseVerticesAreFlat) {
  for (Rational scale : {Rational(1), Rational(mpz_class(1) << 50), Rational(mpz_class(1) << 100), Rational(mpz_class("1") << 200, 7)}) {
    std::vector<geometry::Point3> X = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (auto& p : X)
      for (auto& c : p) c *= scale;
    std::vector<std::array<Index, 3>> T = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    std::vector<std::array<Index, 3>> F = T;
    systole::test::midpoint_subdivide(X, F);
    Surface s(mesh::HalfedgeMesh::from_triangles(static_cast<Index>(X.size()), F), X);
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
      auto want = v < 6 ? geometry::Curvature::kPositive : geometry::Curvature::kFlat;
      EXPECT_EQ(geometry::classify_vertex(s, v), want) << v;
      exact::Enclosure e = geometry::cone_angle(s, v);
      if (v >= 6) {
        EXPECT_TRUE(e.lo <= 2 * M_PI + 1e-12 && e.hi >= 2 * M_PI - 1e-12) << v;
      }
    }
    std::vector<geometry::Curvature> all = geometry::classify_vertices(s);
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) EXPECT_EQ(all[static_cast<size_t>(v)], geometry::classify_vertex(s, v)) << v;
  }
}

// Planar stars that go around their vertex twice: every face lies in one
// plane with one orientation, yet the cone angle is 4π (a saddle). The star
// tests alone would call them flat (they prove 2πk); the quick test must
// count the turns of its running product of corner vectors to say k = 2.
// One is a fully planar star of 8 faces (turns 90·3 + 135 + 90·3 + 45
// degrees); the other a crease whose one side turns by 3π (4 faces of 135
// degrees) and the other by π in a second plane. Small coordinates and
// coordinates of 2^100.
TEST(Geometry, PlanarStarsWindingTwiceAreSaddles) {
  for (Rational scale : {Rational(1), Rational(mpz_class(1) << 100)}) {
    auto check = [&](std::vector<geometry::Point3> X, const char* what) {
      for (auto& p : X)
        for (auto& c : p) c *= scale;
      const Index n = static_cast<Index>(X.size()) - 1;  // neighbours 1..n around vertex 0
      std::vector<std::array<Index, 3>> F;
      for (Index i = 1; i <= n; ++i) F.push_back({0, i, i % n + 1});
      Surface s(mesh::HalfedgeMesh::from_triangles(n + 1, F), X);
      exact::Enclosure e = geometry::cone_angle(s, 0);
      EXPECT_TRUE(e.lo <= 4 * M_PI + 1e-12 && e.hi >= 4 * M_PI - 1e-12) << what << ": " << e.lo;
      EXPECT_EQ(geometry::classify_vertex(s, 0), geometry::Curvature::kNegative) << what;
      EXPECT_EQ(geometry::classify_vertices(s)[0], geometry::Curvature::kNegative) << what;
    };
    check({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {2, 2, 0}, {-2, 2, 0}, {-2, -2, 0}, {2, -2, 0}}, "planar");
    check({{0, 0, 0}, {1, 0, 0}, {-2, 2, 0}, {0, -2, 0}, {3, 3, 0}, {-1, 0, 0}, {0, 0, 1}}, "crease");
  }
}

// Stars a hair from flat, whose exact star tests run in GMP integers: the
// coordinates (2^50) fit the 128-bit scaled positions, but the differences
// within the star pass the 2^40 bound of the 128-bit star tests, so those
// are redone in GMP. Eight neighbours on a square of half-side R, the centre
// lifted by 1 (convex: cone angle 2π − O(R^-2), about 1e-30 at R = 2^50, far
// below what the double intervals resolve) or the neighbours alternately at
// height ±1 (a saddle by as little). Neither star is coplanar nor a crease:
// a fall-back that wrongly called either flat fails here. R = 2^30 runs the
// same stars through the 128-bit tests.
TEST(Geometry, NearlyFlatStarsWithLongEdgesAreNotFlat) {
  for (int bits : {30, 50}) {
    const Rational R(mpz_class(1) << bits);
    const int dx[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
    auto star = [&](bool saddle) {
      std::vector<geometry::Point3> X = {{Rational(0), Rational(0), Rational(saddle ? 0 : 1)}};
      for (int k = 0; k < 8; ++k) X.push_back({dx[k] * R, dy[k] * R, Rational(saddle ? (k % 2 ? -1 : 1) : 0)});
      std::vector<std::array<Index, 3>> F;
      for (Index i = 1; i <= 8; ++i) F.push_back({0, i, i % 8 + 1});
      return Surface(mesh::HalfedgeMesh::from_triangles(9, F), X);
    };
    for (bool saddle : {false, true}) {
      const Surface s = star(saddle);
      const auto want = saddle ? geometry::Curvature::kNegative : geometry::Curvature::kPositive;
      exact::Enclosure e = geometry::cone_angle(s, 0);
      EXPECT_TRUE(e.lo <= 2 * M_PI + 1e-12 && e.hi >= 2 * M_PI - 1e-12) << bits << " " << saddle;
      EXPECT_EQ(geometry::classify_vertex(s, 0), want) << bits << " " << saddle;
      EXPECT_EQ(geometry::classify_vertices(s)[0], want) << bits << " " << saddle;
    }
  }
}

// The whole-surface corner and cone angles (double intervals, as `systole
// info` reports them) contain the exact enclosures and are at most 2.1e-12
// wide per corner; boundary halfedges are {0, 0}; a zero-area
// face's corners are NaN. On a mesh with boundary (holes.off) and a grid
// with a collinear (zero-area) triangle.
TEST(Geometry, WholeSurfaceCornerAndConeAnglesEncloseTheExactOnes) {
  SYSTOLE_REQUIRE_SHARED("holes.off");
  Surface s = io::load_surface(test::shared_mesh("holes.off"));
  const auto corners = geometry::corner_angles(s);
  const auto cones = geometry::cone_angles(s, corners);
  const auto& m = s.mesh();
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    const auto& c = corners[static_cast<size_t>(h)];
    if (m.is_boundary(h)) {
      EXPECT_TRUE(c.lo == 0 && c.hi == 0) << h;
      continue;
    }
    // the exact enclosure is some 1e-15 wide, well inside the 1e-12 slack
    const auto e = geometry::corner_angle(s, h);
    ASSERT_TRUE(c.lo <= e.lo && e.hi <= c.hi) << h;
    EXPECT_LE(c.hi - c.lo, 2.1e-12) << h;
  }
  for (Index v = 0; v < m.num_vertices(); v += 7) {
    const auto e = geometry::cone_angle(s, v);
    const auto& c = cones[static_cast<size_t>(v)];
    ASSERT_TRUE(c.lo <= e.lo && e.hi <= c.hi) << v;
    EXPECT_LE(c.hi - c.lo, 1e-10) << v;
  }
  // (0,0), (1,0), (2,0) collinear: face 1 has zero area.
  std::vector<geometry::Point3> X = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}};
  Surface flat(mesh::HalfedgeMesh::from_triangles(4, {{0, 1, 3}, {0, 2, 1}, {1, 2, 3}}), X);
  const auto fc = geometry::corner_angles(flat);
  const Index h1 = flat.mesh().face_halfedge(1);
  EXPECT_TRUE(std::isnan(fc[static_cast<size_t>(h1)].lo));
  const Index h0 = flat.mesh().face_halfedge(0);
  EXPECT_FALSE(std::isnan(fc[static_cast<size_t>(h0)].lo));
}

// The quick test's turn counting against the certified angle sum (Arb's
// atan2, an independent computation) on 400 random closed fans: neighbours
// in directions from a set of integer vectors 15–45 degrees apart, so that
// partial sums often land exactly on multiples of π (collinear neighbours),
// lifted by random heights, which makes convex, flat and saddle stars (cone
// angles up to about 4π). Planar ones must be flat.
TEST(Geometry, RandomFansClassifiedAsTheirCertifiedAngleSums) {
  const std::vector<std::array<int, 2>> dirs = {{1, 0},  {2, 1},   {1, 1},   {1, 2},   {0, 1},  {-1, 2}, {-1, 1}, {-2, 1},
                                                {-1, 0}, {-2, -1}, {-1, -1}, {-1, -2}, {0, -1}, {1, -2}, {1, -1}, {2, -1}};
  std::mt19937 rng(20261215);
  int flat = 0, convex = 0, saddle = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // a walk around the circle, once or twice, in steps of 1..7 directions (< 180 degrees)
    const int laps = trial % 5 == 4 ? 2 : 1;
    std::vector<int> at;
    for (int d = 0; d < 16 * laps; d += 1 + static_cast<int>(rng() % 7)) at.push_back(d % 16);
    if (at.size() < 3 || (16 * laps - (at.back() + 16 * (laps - 1))) % 16 > 7) continue;
    const bool planar = trial % 3 == 0;
    std::vector<geometry::Point3> X = {{0, 0, 0}};
    for (size_t i = 0; i < at.size(); ++i) {
      const Rational r(1 + static_cast<int>(i % 3));
      const Rational z = planar ? Rational(0) : Rational(static_cast<int>(rng() % 5) - 2, 4);
      X.push_back({r * dirs[static_cast<size_t>(at[i])][0], r * dirs[static_cast<size_t>(at[i])][1], z});
    }
    const Index n = static_cast<Index>(at.size());
    std::vector<std::array<Index, 3>> F;
    for (Index i = 1; i <= n; ++i) F.push_back({0, i, i % n + 1});
    Surface s(mesh::HalfedgeMesh::from_triangles(n + 1, F), X);
    if (s.first_zero_area_face() != mesh::kNone) continue;
    const exact::Enclosure e = geometry::cone_angle(s, 0);
    const geometry::Curvature c = geometry::classify_vertex(s, 0);
    EXPECT_EQ(geometry::classify_vertices(s)[0], c) << trial;
    if (planar && laps == 1) {
      EXPECT_EQ(c, geometry::Curvature::kFlat) << trial;
    } else if (e.hi < 2 * M_PI - 1e-9) {
      EXPECT_EQ(c, geometry::Curvature::kPositive) << trial << " " << e.lo;
    } else if (e.lo > 2 * M_PI + 1e-9) {
      EXPECT_EQ(c, geometry::Curvature::kNegative) << trial << " " << e.lo;
    }
    flat += c == geometry::Curvature::kFlat;
    convex += c == geometry::Curvature::kPositive;
    saddle += c == geometry::Curvature::kNegative;
  }
  // every kind occurs (the walk's laps make saddles even when planar)
  EXPECT_GT(flat, 20);
  EXPECT_GT(convex, 20);
  EXPECT_GT(saddle, 20);
}

// Squared edge lengths of an embedded surface, computed over one common
// denominator, equal the rational squared distances exactly: on a shared
// mesh (decimal coordinates, 128-bit integers), at 2^70 times its scale
// (GMP integers), and on a strip whose vertices have 60 distinct prime
// denominators (their common one exceeds 256 bits: rational arithmetic).
TEST(Geometry, EmbeddedSquaredLengthsAreExact) {
  SYSTOLE_REQUIRE_SHARED("elephant.off");
  auto check = [](const Surface& s, const char* what) {
    const auto& m = s.mesh();
    for (Index e = 0; e < m.num_edges(); ++e) {
      const Index h = mesh::HalfedgeMesh::halfedge(e);
      const Rational want =
          geometry::squared_distance(s.positions()[static_cast<size_t>(m.origin(h))], s.positions()[static_cast<size_t>(m.tip(h))]);
      ASSERT_TRUE(s.squared_length(e).is_rational()) << what << " " << e;
      ASSERT_EQ(s.squared_length(e).rational(), want) << what << " " << e;
    }
  };
  Surface el = io::load_surface(test::shared_mesh("elephant.off"));
  check(el, "elephant");
  std::vector<geometry::Point3> big = el.positions();
  for (auto& p : big)
    for (auto& c : p) c *= Rational(mpz_class(1) << 70, 3);
  check(Surface(mesh::HalfedgeMesh(el.mesh()), big), "elephant scaled");
  std::vector<geometry::Point3> X;
  std::vector<std::array<Index, 3>> F;
  long prime = 1;
  auto next_prime = [&] {
    for (++prime;; ++prime) {
      bool ok = prime > 1;
      for (long d = 2; d * d <= prime && ok; ++d) ok = prime % d != 0;
      if (ok) return prime;
    }
  };
  for (Index i = 0; i < 30; ++i) {
    X.push_back({Rational(i), Rational(1, next_prime()), Rational(0)});
    X.push_back({Rational(i), Rational(next_prime() + 1, next_prime()), Rational(1, 7)});
  }
  for (Index i = 0; i + 1 < 30; ++i) {
    F.push_back({2 * i, 2 * i + 2, 2 * i + 1});
    F.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
  }
  check(Surface(mesh::HalfedgeMesh::from_triangles(60, F), X), "prime denominators");
}

// An isolated vertex has an empty star (it turns by 0): classified without
// touching the mesh around it (regression: classify_vertices read out of
// bounds there, found by AddressSanitizer).
TEST(Geometry, IsolatedVertexIsClassifiedAsConvex) {
  std::vector<geometry::Point3> X = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
  Surface s(mesh::HalfedgeMesh::from_triangles(4, {{0, 1, 2}}), X);
  std::vector<geometry::Curvature> c = geometry::classify_vertices(s);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[3], geometry::Curvature::kPositive);
  EXPECT_EQ(geometry::classify_vertex(s, 3), geometry::Curvature::kPositive);
  for (Index v = 0; v < 3; ++v) EXPECT_EQ(c[static_cast<size_t>(v)], geometry::Curvature::kPositive);  // boundary corners < π
}

// Flatness decided exactly on a real CAD mesh: fandisk's planar regions
// have vertices of angle sum exactly 2π, which a tolerance (a common MMP
// implementation calls every vertex within 1e-5 of 2π a saddle) turns into
// pseudo-sources. Every verdict of classify_vertices must agree with the
// certified angle sums — the whole-surface enclosures, or where those cannot
// tell, the single vertex's tighter one (an independent computation: Arb's
// atan2 of the corners) — and a vertex neither can tell from 2π must be flat.
TEST(Geometry, FandiskFlatVerticesAreFlatNotSaddles) {
  SYSTOLE_REQUIRE_SHARED("fandisk.off");
  Surface s = io::load_surface(test::shared_mesh("fandisk.off"));
  const auto& m = s.mesh();
  const auto cones = geometry::cone_angles(s, geometry::corner_angles(s));
  const auto verdict = geometry::classify_vertices(s);
  const double below = 2 * M_PI, above = std::nextafter(2 * M_PI, 10.0);  // 2π lies between these doubles
  size_t saddles = 0, flat = 0, within_1e5 = 0, interior = 0;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (m.is_boundary_vertex(v)) continue;
    ++interior;
    exact::Enclosure c = cones[static_cast<size_t>(v)];
    if (!(c.lo > above || c.hi < below)) c = geometry::cone_angle(s, v);
    const auto want = c.lo > above   ? geometry::Curvature::kNegative
                      : c.hi < below ? geometry::Curvature::kPositive
                                     : geometry::Curvature::kFlat;
    EXPECT_EQ(verdict[static_cast<size_t>(v)], want) << "vertex " << v << " [" << c.lo << ", " << c.hi << "]";
    saddles += verdict[static_cast<size_t>(v)] == geometry::Curvature::kNegative;
    flat += verdict[static_cast<size_t>(v)] == geometry::Curvature::kFlat;
    within_1e5 += c.hi > 2 * M_PI - 1e-5;  // what the tolerance would call a saddle
  }
  std::printf("fandisk: %zu interior vertices, %zu saddles, %zu flat; a 1e-5 tolerance: %zu saddles\n", interior, saddles, flat,
              within_1e5);
  // the tolerance would make pseudo-sources of the flat vertices, about twice the true saddles
  EXPECT_GT(flat, interior / 4);
  EXPECT_GE(within_1e5, saddles + flat);
}

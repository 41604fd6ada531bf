// Surfaces with closed-form geodesics and expectations shared by the geodesic
// tests (tests/geodesic/).
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "../test_support.hpp"
#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/geodesic/trace.hpp"
#include "systole/io/input.hpp"

namespace systole::test::geodesic_cases {
using exact::Expr;
using exact::Rational;
using geodesic::Mode;
using geometry::SurfacePoint;
using mesh::Index;

// The engine's three number policies, for tests parameterized over them
// (TEST_P with INSTANTIATE_TEST_SUITE_P(..., ::testing::ValuesIn(kEngineModes), engine_mode_name)).
struct EngineMode {
  const char* name;
  Mode mode;
  bool filter;  // Checks::filter: off builds every value as an expression
};
inline const EngineMode kEngineModes[] = {
    {"Exact", Mode::kExact, true}, {"Fast", Mode::kFast, true}, {"ExactUnfiltered", Mode::kExact, false}};
inline geodesic::Options options_for(const EngineMode& m) {
  geodesic::Options o;
  o.mode = m.mode;
  o.checks.filter = m.filter;
  return o;
}
inline std::string engine_mode_name(const ::testing::TestParamInfo<EngineMode>& info) {
  return info.param.name;
}

// A mesh surface from OFF text (named `name` in messages).
inline geometry::Surface surface_from_off(const std::string& off, const std::string& name) {
  return io::to_surface(io::input_from_mesh(io::read_off(off, name)));
}

inline geometry::Surface surf(const std::string& kind, builtin::Params p = {}) {
  return io::to_surface(builtin::make(kind, p).input);
}

// An n×n grid of unit squares with opposite sides glued: a flat torus with n²
// vertices, as an intrinsic surface (squared lengths 1, 1, 2).
inline geometry::Surface torus_grid(int n) {
  io::IntrinsicData d;
  auto H = [&](int i, int j) { return ((j % n) * n + (i % n)) * 3; };  // 3 edges per vertex: right, up, diagonal
  d.num_edges = 3 * n * n;
  for (int k = 0; k < n * n; ++k) {
    d.squared_lengths.push_back(Expr(1));
    d.squared_lengths.push_back(Expr(1));
    d.squared_lengths.push_back(Expr(2));
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // square (i,j): right edge r = H(i,j), up edge u = H(i,j)+1, diagonal g = H(i,j)+2
      Index r = H(i, j), u = H(i, j) + 1, g = H(i, j) + 2;
      Index up_of_right = H(i + 1, j) + 1, right_of_up = H(i, j + 1);
      d.triangles.push_back({r, up_of_right, -g - 1});       // (i,j)→(i+1,j)→(i+1,j+1)→back
      d.triangles.push_back({g, -right_of_up - 1, -u - 1});  // (i,j)→(i+1,j+1)→(i,j+1)→back
    }
  return io::to_surface(io::input_from_intrinsic(d));
}

// The unit cube as a mesh of 6 squares (12 triangles after the split).
inline geometry::Surface unit_cube() {
  auto m = io::read_off(
      "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n",
      "cube.off");
  return io::to_surface(io::input_from_mesh(m));
}

// Query point i's exact distance (exact mode) must equal want, with the
// decision certified (not probabilistic).
inline void expect_exact_length(const geodesic::DistanceField& d, size_t i, const Expr& want, const std::string& what) {
  ASSERT_LT(i, d.query_paths.size()) << what;
  ASSERT_TRUE(d.query_paths[i].reachable()) << what;
  exact::Decision dec = exact::decide_compare(d.query_paths[i].length, want);
  EXPECT_EQ(dec.sign, 0) << what;
  EXPECT_FALSE(dec.probabilistic()) << what;
}
inline void expect_exact_vertex(const geodesic::DistanceField& d, Index v, const Expr& want, const std::string& what) {
  ASSERT_TRUE(d.exact[static_cast<size_t>(v)].has_value()) << what;
  exact::Decision dec = exact::decide_compare(*d.exact[static_cast<size_t>(v)], want);
  EXPECT_EQ(dec.sign, 0) << what << ": vertex " << v;
  EXPECT_FALSE(dec.probabilistic()) << what;
}
// The edge of m joining vertices a and b (-1 if none).
inline Index edge_between(const mesh::HalfedgeMesh& m, Index a, Index b) {
  for (Index e = 0; e < m.num_edges(); ++e) {
    Index x = m.origin(2 * e), y = m.tip(2 * e);
    if ((x == a && y == b) || (x == b && y == a)) return e;
  }
  return -1;
}

// Planar position of a face point of the two-triangle flat torus
// (face 0 = (0, u, u+v), face 1 = (0, u+v, v); see builtin::flat_torus).
inline std::array<double, 2> torus_point(const SurfacePoint& p, double ux, double uy, double vx, double vy) {
  double b1 = exact::to_double(p.bary[1]), b2 = exact::to_double(p.bary[2]);
  if (p.element == 0) return {b1 * ux + b2 * (ux + vx), b1 * uy + b2 * (uy + vy)};
  return {b1 * (ux + vx) + b2 * vx, b1 * (uy + vy) + b2 * vy};
}
inline double nearest_image(std::array<double, 2> p, std::array<double, 2> q, double ux, double uy, double vx, double vy, int* bi = nullptr,
                            int* bj = nullptr) {
  double best = 1e300;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      double dx = q[0] - p[0] + i * ux + j * vx, dy = q[1] - p[1] + i * uy + j * vy;
      const double len = std::sqrt(dx * dx + dy * dy);
      if (len < best) {
        best = len;
        if (bi) *bi = i, *bj = j;
      }
    }
  return best;
}

// Ties between geodesic distances on an embedded mesh are √A = √B with A, B
// in the field of the face roots: a source on an edge of the icosphere lying
// in its mirror plane x = 0 (the double-rounded coordinates keep that
// symmetry exactly) makes every vertex and its mirror image a true tie.
// They are proven exactly — nested roots eliminated by squaring — where,
// without that stage, Calcium took 42 s on this solve and left four ties to
// the probabilistic test.
// An open prism over a polygon of n rational points of the unit circle
// ((1−t², 2t)/(1+t²)), `rings` rings 1/2 apart along x, its rectangles split
// in two: every rim vertex has angle exactly π (the rim is straight on the
// surface, so not a pseudo-source), and the plane z = 0 is a plane of
// symmetry through vertex 0 (mirror-image ties).
// With `nudge`, vertex 1 (on the rim) moves by 2^-60 along x: its rim
// angles are no longer π, and the ties there become near ties.
inline geometry::Surface rational_prism(int n, int rings, bool nudge) {
  std::vector<std::array<Rational, 2>> ring;
  for (int j = 0; j < n; ++j) {
    // t = tan(θ/2) for θ = 2πj/n, rounded to a rational with denominator 1000
    const double th = 2 * M_PI * j / n;
    if (2 * j == n) {
      ring.push_back({Rational(-1), Rational(0)});
      continue;
    }
    const Rational t(static_cast<long>(std::lround(1000 * std::tan(th / 2))), 1000);
    ring.push_back({(1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)});
  }
  std::vector<geometry::Point3> X;
  for (int r = 0; r < rings; ++r)
    for (int j = 0; j < n; ++j) X.push_back({Rational(r, 2), ring[static_cast<size_t>(j)][0], ring[static_cast<size_t>(j)][1]});
  if (nudge) X[1][0] = Rational(mpq_class(1, mpz_class(1) << 60));
  std::vector<std::array<Index, 3>> T;
  auto id = [&](int r, int j) { return static_cast<Index>(r * n + (j % n)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int j = 0; j < n; ++j) {
      T.push_back({id(r, j), id(r, j + 1), id(r + 1, j + 1)});
      T.push_back({id(r, j), id(r + 1, j + 1), id(r + 1, j)});
    }
  return geometry::Surface(mesh::HalfedgeMesh::from_triangles(static_cast<Index>(X.size()), T), X);
}

}  // namespace systole::test::geodesic_cases

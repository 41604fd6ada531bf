#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geometry/angles.hpp"
#include "systole/io/info.hpp"

using namespace systole;
using exact::Expr;
using geometry::Surface;
using mesh::Index;

namespace {
Surface surf(const std::string& kind, builtin::Params p = {}) {
  return io::to_surface(builtin::make(kind, p).input);
}
long genus(const Surface& s) {
  const auto& m = s.mesh();
  long chi = long(m.num_vertices()) - m.num_edges() + m.num_faces();
  return (2 - chi - m.num_boundary_loops()) / 2;
}
}  // namespace

TEST(Builtin, CosPiOverKMatchesLibm) {
  for (int k : {1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 40, 64})
    EXPECT_NEAR(builtin::cos_pi_over(k).to_double(), std::cos(M_PI / k), 1e-15) << k;
  EXPECT_THROW(builtin::cos_pi_over(7), InvalidInput);
}

TEST(Builtin, GluedPolygonsHaveTheirGenusAndConeAngles) {
  struct Case {
    int sides;
    long genus;
    Index vertices;
    long cone_in_pi;  // at every vertex
  } cases[] = {{4, 1, 1, 2}, {6, 1, 2, 2}, {8, 2, 1, 6}, {10, 2, 2, 4}, {12, 3, 1, 10}};
  for (const auto& c : cases) {
    Surface s = surf("polygon", {{"sides", std::to_string(c.sides)}});
    EXPECT_EQ(genus(s), c.genus) << c.sides;
    ASSERT_EQ(s.mesh().num_vertices(), c.vertices) << c.sides;
    for (Index v = 0; v < c.vertices; ++v) EXPECT_EQ(geometry::cone_angle_in_pi(s, v), c.cone_in_pi) << c.sides;
    // Area of the regular n-gon of circumradius 1: (n/2)·sin(2π/n).
    double area = c.sides / 2.0 * std::sin(2 * M_PI / c.sides);
    EXPECT_NEAR(s.total_area().to_double(), area, 1e-13) << c.sides;
  }
  EXPECT_THROW(builtin::make("polygon", {{"sides", "7"}}), InvalidInput);
  EXPECT_THROW(builtin::make("polygon", {{"sides", "14"}}), InvalidInput);  // cos(π/7) is not constructible
}

TEST(Builtin, FibonacciToriAreUnitSquareTori) {
  for (int n : {1, 2, 5, 20, 100}) {
    auto t0 = std::chrono::steady_clock::now();
    Surface s = surf("fibonacci-torus", {{"n", std::to_string(n)}});
    EXPECT_EQ(genus(s), 1);
    EXPECT_EQ(exact::compare(s.total_area(), Expr(1)), 0) << n;
    EXPECT_EQ(geometry::classify_vertex(s, 0), geometry::Curvature::kFlat) << n;
    EXPECT_EQ(geometry::cone_angle_in_pi(s, 0), 2) << n;
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    RecordProperty("fibonacci_" + std::to_string(n) + "_ms", std::to_string(ms));
  }
  // F(101) has 21 digits: far beyond 64 bits, still exact.
  auto d = builtin::fibonacci_torus(100);
  EXPECT_EQ(d.squared_lengths[0].rational().get_num().get_str(),
            "453973694165307953197296969697410619233826");  // F(101)² + F(100)² = F(201)
}

TEST(Builtin, FlatTorusBasisValidation) {
  EXPECT_THROW(builtin::make("flat-torus", {{"basis", "1,2;2,4"}}), InvalidInput);  // parallel
  EXPECT_THROW(builtin::make("flat-torus", {{"basis", "1,2"}}), InvalidInput);
  EXPECT_THROW(builtin::make("flat-torus", {{"nope", "1"}}), InvalidInput);
  // Clockwise basis is reordered: still a valid torus of area |det|.
  Surface s = surf("flat-torus", {{"basis", "0,1;1,0"}});
  EXPECT_EQ(exact::compare(s.total_area(), Expr(1)), 0);
  Surface hex = surf("flat-torus", {{"basis", "1,0;1/2,sqrt(3)/2"}});
  EXPECT_EQ(exact::compare(hex.total_area(), exact::sqrt(Expr(3)) / Expr(2)), 0);
}

TEST(Builtin, MeshesHaveTheirTopologyAndArea) {
  for (int g = 1; g <= 3; ++g) {
    auto gen = builtin::make("multi-torus", {{"genus", std::to_string(g)}});
    auto r = io::info(gen.input);
    ASSERT_EQ(r.components.size(), 1u);
    EXPECT_EQ(r.components[0].genus, g);
    EXPECT_EQ(r.reoriented_faces, 0);
    Surface s = io::to_surface(gen.input);
    EXPECT_EQ(exact::compare(s.total_area(), Expr(18 * g + 14)), 0);
    EXPECT_EQ(gen.known.at("area"), std::to_string(18 * g + 14));
  }
  auto torus = builtin::make("torus");
  auto rt = io::info(torus.input);
  EXPECT_EQ(rt.components[0].genus, 1);
  EXPECT_EQ(rt.reoriented_faces, 0);
  for (int k = 0; k <= 2; ++k) {
    auto ico = builtin::make("icosphere", {{"subdivisions", std::to_string(k)}});
    EXPECT_EQ(ico.input.soup.triangles.size(), size_t(20) << (2 * k));
    auto ri = io::info(ico.input);
    EXPECT_EQ(ri.components[0].genus, 0);
    EXPECT_EQ(ri.reoriented_faces, 0);
    EXPECT_EQ(ri.geometry->convex_vertices, ri.vertices);
  }
  Surface g = surf("grid", {{"nx", "3"}, {"ny", "2"}, {"slope", "1"}});
  EXPECT_EQ(exact::compare(g.total_area(), Expr(6) * exact::sqrt(Expr(3))), 0);
}

TEST(Builtin, SpecsAndUnknownKinds) {
  auto g = builtin::make_from_spec("builtin:flat-torus:basis=2,0;0,3");
  EXPECT_EQ(exact::compare(io::to_surface(g.input).total_area(), Expr(6)), 0);
  EXPECT_EQ(g.input.path, "builtin:flat-torus:basis=2,0;0,3");
  EXPECT_THROW(builtin::make_from_spec("builtin:klein"), InvalidInput);
  EXPECT_THROW(builtin::make_from_spec("builtin:polygon:sides"), InvalidInput);
  EXPECT_THROW(builtin::make("grid", {{"nx", "-1"}}), InvalidInput);
}

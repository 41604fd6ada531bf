// Flat lattice metrics whose areas are irrational (hexagonal tori: multiples
// of √3) keep rational lengths under flips, and are flipped in Q.
#include <gtest/gtest.h>

#include <numbers>

#include "systole/builtin/surfaces.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/intrinsic/delaunay.hpp"
#include "systole/io/input.hpp"

using namespace systole;
using mesh::Index;

TEST(LatticeFlips, RationalValuesOfSumsOverRoots) {
  // (1292√3 + 1597√3/2)² + 313679521/4, as the flat torus's basis spells it
  const exact::Expr x = exact::parse_expr("(1292*sqrt(3)+1597*sqrt(3)/2)*(1292*sqrt(3)+1597*sqrt(3)/2)+313679521/4");
  ASSERT_FALSE(x.is_rational());  // not folded by construction
  const auto q = exact::as_rational(x);
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(*q, exact::Rational(91530451));  // (1292 + 1597/2)²·3 + 313679521/4
  EXPECT_FALSE(exact::as_rational(exact::sqrt(exact::Expr(2)) + exact::Expr(1)).has_value());
}

TEST(LatticeFlips, ScrambledHexagonalTorusFlipsInRationals) {
  // The hexagonal torus scrambled by the Fibonacci matrix of F(19), F(18),
  // F(17): a needle of aspect ratio ~1e7 whose Delaunay triangulation is the
  // equilateral one (60 degrees).
  const geometry::Surface s = io::to_surface(builtin::make("flat-torus", {{"basis", "5473,1292*sqrt(3);6765/2,1597*sqrt(3)/2"}}).input);
  for (Index e = 0; e < s.mesh().num_edges(); ++e) EXPECT_TRUE(s.squared_length(e).is_rational()) << e;
  intrinsic::IntrinsicTriangulation t(s);
  const intrinsic::DelaunayStats st = intrinsic::flip_to_delaunay(t);
  EXPECT_GT(st.flips, 10u);
  EXPECT_EQ(t.counters().rational_lengths, st.flips);  // every new diagonal made in Q
  EXPECT_TRUE(intrinsic::is_delaunay(t));
  EXPECT_LE(st.min_angle_after.lo, std::numbers::pi / 3);
  EXPECT_GE(st.min_angle_after.hi, std::numbers::pi / 3);
  EXPECT_GT(st.min_angle_after.lo, std::numbers::pi / 3 - 1e-12);
}

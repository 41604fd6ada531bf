// Shortest nontrivial closed geodesics, exactly: flat tori from lattice
// bases (the shortest lattice vector), the glued octagon (its side), and
// never longer than the edge graph's cycle.
#include "../support/topology_cases.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/topology/geodesic_cycles.hpp"

namespace systole::test {
namespace {
using namespace topology_cases;
using exact::Expr;
using exact::Rational;
using topology::GeodesicCycle;
using topology::Nontrivial;

void expect_systole(const geometry::Surface& s, const Expr& want, const std::string& what) {
  for (Nontrivial kind : {Nontrivial::kNoncontractible, Nontrivial::kNonseparating}) {
    const GeodesicCycle c = topology::shortest_geodesic_cycle(s, kind);
    const std::string w = what + " " + to_string(kind);
    ASSERT_TRUE(c.found) << w;
    EXPECT_EQ(exact::compare(c.length, want), 0) << w << ": " << c.length_value << " against " << want.to_double();
    EXPECT_LE(exact::compare(c.length, c.graph.length), 0) << w;
    const topology::CurveTopology t(s.mesh());
    ASSERT_NO_THROW(t.check_closed_walk(c.walk)) << w;
    EXPECT_FALSE(t.contractible(c.walk)) << w;
    if (kind == Nontrivial::kNonseparating) EXPECT_FALSE(t.separating(c.walk)) << w;
  }
}

TEST(GeodesicCycles, FlatToriHaveTheShortestLatticeVector) {
  expect_systole(surf("flat-torus", {{"basis", "1,0;0,1"}}), Expr(1), "square torus");
  expect_systole(surf("flat-torus", {{"basis", "1,0;7/10,2/5"}}), Expr(Rational(1, 2)), "skewed torus (1,0),(7/10,2/5)");
  expect_systole(surf("flat-torus", {{"basis", "2,1;3,2"}}), Expr(1), "square torus in the basis (2,1),(3,2)");
  expect_systole(surf("flat-torus", {{"basis", "1,0;1/2,sqrt(3)/2"}}), Expr(1), "hexagonal torus");
  expect_systole(geodesic_cases::torus_grid(3), Expr(3), "3x3 grid torus (nine vertices)");
  for (int n : {3, 6, 9})
    expect_systole(surf("fibonacci-torus", {{"n", std::to_string(n)}}), Expr(1), "Fibonacci torus T(" + std::to_string(n) + ")");
}

TEST(GeodesicCycles, GluedOctagonItsSide) {
  // the regular octagon of circumradius 1: side √(2 − √2)
  expect_systole(surf("polygon"), exact::sqrt(Expr(2) - exact::sqrt(Expr(2))), "glued octagon");
}

// A mesh in space with saddles: never longer than the edge graph's cycle, of
// its kind by the toolkit, and the two halves' lengths add up.
TEST(GeodesicCycles, ThreeTorusMeshIsShorterThanItsGraphCycle) {
  SYSTOLE_REQUIRE_SHARED("3torus.off");
  const geometry::Surface s = io::load_surface(test::shared_mesh("3torus.off"));
  const GeodesicCycle c = topology::shortest_geodesic_cycle(s, Nontrivial::kNoncontractible);
  ASSERT_TRUE(c.found);
  EXPECT_LT(exact::compare(c.length, c.graph.length), 0) << c.length_value << " against the graph's " << c.graph.length_value;
  EXPECT_EQ(c.stats.undecided, 0u);
  const topology::CurveTopology t(s.mesh());
  EXPECT_FALSE(t.contractible(c.walk));
  ASSERT_TRUE(c.half_a.reachable() && c.half_b.reachable());
  // each half is no longer than the half of the curve it starts (they stop before the antipode)
  EXPECT_LE(c.half_a.length_value + c.half_b.length_value, c.length_value * (1 + 1e-12));
}

}  // namespace
}  // namespace systole::test

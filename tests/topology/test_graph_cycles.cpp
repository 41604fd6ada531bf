// Shortest nontrivial cycles of the edge graph: closed forms, the
// topology toolkit on every answer, pruning and threads against brute force.
#include "../support/topology_cases.hpp"
#include "systole/topology/graph_cycles.hpp"

namespace systole::test {
namespace {
using namespace topology_cases;
using exact::Expr;
using topology::GraphCycle;
using topology::GraphCycleOptions;
using topology::Nontrivial;

// The answer is a closed walk, simple, of the kind asked for, and its
// length is the sum of its edges' lengths exactly.
void expect_valid(const geometry::Surface& s, const GraphCycle& c, Nontrivial kind, bool unweighted, const std::string& what) {
  ASSERT_TRUE(c.found) << what;
  const topology::CurveTopology t(s.mesh());
  ASSERT_NO_THROW(t.check_closed_walk(c.halfedges)) << what;
  std::vector<char> seen(static_cast<size_t>(s.mesh().num_vertices()), 0);
  for (Index h : c.halfedges) {
    EXPECT_FALSE(seen[static_cast<size_t>(s.mesh().origin(h))]) << what << ": the cycle passes a vertex twice";
    seen[static_cast<size_t>(s.mesh().origin(h))] = 1;
  }
  EXPECT_FALSE(t.contractible(c.halfedges)) << what;
  EXPECT_EQ(t.separating(c.halfedges), c.separating) << what;
  if (kind == Nontrivial::kNonseparating) EXPECT_FALSE(c.separating) << what;
  Expr sum(0);
  for (Index h : c.halfedges) sum += unweighted ? Expr(1) : s.length(HalfedgeMesh::edge(h));
  EXPECT_EQ(exact::compare(sum, c.length), 0) << what;
  EXPECT_LE(c.length_lower, c.length_value);
  EXPECT_GE(c.length_upper, c.length_value);
}

TEST(GraphCycles, FlatTorusGridsHaveSystoleN) {
  for (int n : {3, 4, 5}) {
    const geometry::Surface s = geodesic_cases::torus_grid(n);
    for (Nontrivial kind : {Nontrivial::kNoncontractible, Nontrivial::kNonseparating})
      for (bool unweighted : {false, true}) {
        GraphCycleOptions o;
        o.unweighted = unweighted;
        const GraphCycle c = topology::shortest_graph_cycle(s, kind, o);
        const std::string what = "grid torus " + std::to_string(n) + " " + to_string(kind) + (unweighted ? " unweighted" : "");
        expect_valid(s, c, kind, unweighted, what);
        EXPECT_EQ(exact::compare(c.length, Expr(n)), 0) << what << ": " << c.length_value;
      }
  }
}

TEST(GraphCycles, TorusOfRevolutionItsMeridian) {
  // 24 × 12 vertices, R = 2, r = 1: the meridian's 12 chords of 2·sin(π/12)
  // are shorter than the inner equator's 24 of 2·sin(π/24).
  const geometry::Surface s = surf("torus", {});
  for (Nontrivial kind : {Nontrivial::kNoncontractible, Nontrivial::kNonseparating}) {
    const GraphCycle c = topology::shortest_graph_cycle(s, kind);
    expect_valid(s, c, kind, false, to_string(kind));
    EXPECT_EQ(c.halfedges.size(), 12u);
    EXPECT_NEAR(c.length_value, 24 * std::sin(M_PI / 12), 1e-6);
  }
}

TEST(GraphCycles, NoneOnASphereOrADisk) {
  for (const geometry::Surface& s : {surf("icosphere"), surf("grid")})
    for (Nontrivial kind : {Nontrivial::kNoncontractible, Nontrivial::kNonseparating})
      EXPECT_FALSE(topology::shortest_graph_cycle(s, kind).found);
}

// An annulus: its core separates the two boundary loops, so there is a
// noncontractible cycle (round the hole) and no nonseparating one.
TEST(GraphCycles, AnnulusHasOnlyASeparatingOne) {
  const geometry::Surface s = geodesic_cases::surface_from_off(
      "OFF\n8 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n", "annulus.off");
  const GraphCycle c = topology::shortest_graph_cycle(s, Nontrivial::kNoncontractible);
  expect_valid(s, c, Nontrivial::kNoncontractible, false, "annulus");
  EXPECT_TRUE(c.separating);
  EXPECT_EQ(exact::compare(c.length, Expr(4)), 0) << c.length_value;
  EXPECT_FALSE(topology::shortest_graph_cycle(s, Nontrivial::kNonseparating).found);
}

// Pruned, threaded: the same cycle as every whole tree from every basepoint.
TEST(GraphCycles, PruningAndThreadsGiveTheBruteForceAnswer) {
  std::vector<std::pair<std::string, geometry::Surface>> cases;
  cases.push_back({"genus-2 cube surface", surf("multi-torus", {{"genus", "2"}})});
  cases.push_back({"genus-3 cube surface", surf("multi-torus", {{"genus", "3"}})});
  cases.push_back({"torus of revolution", surf("torus", {{"around", "10"}, {"tube", "7"}})});
  for (const char* name : {"eight.off", "3torus.off", "double-torus-example.off"}) {
    SYSTOLE_REQUIRE_SHARED(name);
    cases.push_back({name, io::load_surface(test::shared_mesh(name))});
  }
  for (const auto& [what, s] : cases)
    for (Nontrivial kind : {Nontrivial::kNoncontractible, Nontrivial::kNonseparating})
      for (bool unweighted : {false, true}) {
        GraphCycleOptions brute;
        brute.prune = false;
        brute.unweighted = unweighted;
        GraphCycleOptions fast = brute;
        fast.prune = true;
        fast.threads = 2;
        const GraphCycle a = topology::shortest_graph_cycle(s, kind, brute), b = topology::shortest_graph_cycle(s, kind, fast);
        const std::string w = what + " " + to_string(kind) + (unweighted ? " unweighted" : "");
        expect_valid(s, a, kind, unweighted, w);
        EXPECT_EQ(a.halfedges, b.halfedges) << w;
        EXPECT_EQ(a.basepoint, b.basepoint) << w;
        EXPECT_EQ(exact::compare(a.length, b.length), 0) << w;
        EXPECT_LE(b.stats.vertices_reached, a.stats.vertices_reached) << w;
        if (kind == Nontrivial::kNonseparating) {
          // nonseparating cycles are noncontractible: never shorter than the shortest of those
          const GraphCycle nc = topology::shortest_graph_cycle(s, Nontrivial::kNoncontractible, fast);
          EXPECT_LE(exact::compare(nc.length, a.length), 0) << w;
        }
      }
}

TEST(GraphCycles, BadArgumentsAreRefused) {
  const geometry::Surface s = surf("torus", {});
  GraphCycleOptions o;
  o.basepoints = {s.mesh().num_vertices()};
  EXPECT_THROW(topology::shortest_graph_cycle(s, Nontrivial::kNoncontractible, o), InvalidInput);
}

}  // namespace
}  // namespace systole::test

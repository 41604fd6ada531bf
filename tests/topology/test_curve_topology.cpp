// Tree-cotree decompositions, homology and contractibility of closed walks.
#include "../support/topology_cases.hpp"

namespace systole::test {
namespace {
using namespace topology_cases;
using topology::CurveTopology;
using topology::TreeCotree;

// Exact determinant of an integer matrix (fraction-free Gaussian elimination).
long long determinant(std::vector<std::vector<long long>> a) {
  const size_t n = a.size();
  long long prev = 1, sign = 1;
  for (size_t k = 0; k < n; ++k) {
    size_t p = k;
    while (p < n && a[p][k] == 0) ++p;
    if (p == n) return 0;
    if (p != k) std::swap(a[p], a[k]), sign = -sign;
    for (size_t i = k + 1; i < n; ++i)
      for (size_t j = k + 1; j < n; ++j) a[i][j] = (a[i][j] * a[k][k] - a[i][k] * a[k][j]) / prev;
    prev = a[k][k];
  }
  return sign * a[n - 1][n - 1];
}

struct Named {
  const char* what;
  geometry::Surface s;
  int rank;  // 2g + b − 1 summed over components (b ≥ 1), 2g closed
};
std::vector<Named> surfaces() {
  std::vector<Named> v;
  v.push_back({"icosphere", surf("icosphere"), 0});
  v.push_back({"torus of revolution", surf("torus", {{"around", "8"}, {"tube", "5"}}), 2});
  v.push_back({"genus-2 cube surface", surf("multi-torus", {{"genus", "2"}}), 4});
  v.push_back({"genus-3 cube surface", surf("multi-torus", {{"genus", "3"}}), 6});
  v.push_back({"glued octagon", surf("polygon"), 4});
  v.push_back({"flat torus grid", geodesic_cases::torus_grid(3), 2});
  v.push_back({"disk (grid)", surf("grid"), 0});
  // an annulus: a 4×1 strip of squares with its ends glued (a ring of 8 triangles)
  v.push_back({"annulus",
               geodesic_cases::surface_from_off("OFF\n8 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                                                "4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n",
                                                "annulus.off"),
               1});
  return v;
}

TEST(TreeCotree, LeftoverEdgesAreTwiceTheGenusPlusBoundaryLoopsLessOne) {
  for (const Named& c : surfaces()) {
    const HalfedgeMesh& m = c.s.mesh();
    const TreeCotree tc = topology::tree_cotree(m);
    EXPECT_EQ(static_cast<int>(tc.leftover.size()), c.rank) << c.what;
    size_t tree = 0, cotree = 0;
    for (auto p : tc.part) tree += p == TreeCotree::kTree, cotree += p == TreeCotree::kCotree;
    EXPECT_EQ(tree, static_cast<size_t>(m.num_vertices() - 1)) << c.what;
    // closed: a tree on the faces; with boundary, on the faces and the outside
    EXPECT_EQ(cotree, static_cast<size_t>(m.num_faces() - (m.num_boundary_loops() == 0 ? 1 : 0))) << c.what;
    const CurveTopology t(m);
    EXPECT_EQ(2 * t.genus_at(0) + (std::max)(t.boundary_loops_at(0) - 1, 0), c.rank) << c.what;
  }
}

// The tree loops of one decomposition, in the coordinates of another (a
// different tree and cotree): a basis over Z (determinant ±1) and mod 2.
TEST(CurveTopology, TreeLoopsOfAnotherDecompositionAreABasisOverZ) {
  for (const Named& c : surfaces()) {
    if (c.rank == 0) continue;
    const HalfedgeMesh& m = c.s.mesh();
    const CurveTopology t(m);
    // another tree: breadth first from the last vertex; another cotree: by weights
    std::vector<Index> parent(static_cast<size_t>(m.num_vertices()), mesh::kNone);
    std::vector<char> seen(parent.size(), 0);
    std::vector<Index> queue = {m.num_vertices() - 1};
    seen.back() = 1;
    for (size_t i = 0; i < queue.size(); ++i)
      for (Index h : m.outgoing(queue[i]))
        if (!seen[static_cast<size_t>(m.tip(h))])
          seen[static_cast<size_t>(m.tip(h))] = 1, parent[static_cast<size_t>(m.tip(h))] = h, queue.push_back(m.tip(h));
    std::vector<double> w(static_cast<size_t>(m.num_edges()));
    for (size_t e = 0; e < w.size(); ++e) w[e] = static_cast<double>((e * 7919) % 101);
    const TreeCotree other = topology::tree_cotree(m, &parent, &w);
    ASSERT_EQ(other.leftover.size(), t.rank()) << c.what;
    std::vector<std::vector<long long>> a;
    for (Index e : other.leftover) {
      const std::vector<std::int64_t> x = t.homology(tree_loop(m, other, e));
      a.emplace_back(x.begin(), x.end());
    }
    const long long det = determinant(a);
    EXPECT_TRUE(det == 1 || det == -1) << c.what << ": determinant " << det;
    for (Index e : other.leftover) EXPECT_FALSE(t.contractible(tree_loop(m, other, e))) << c.what << " loop of edge " << e;
  }
}

TEST(CurveTopology, FaceBoundariesAndVertexLinksAreContractible) {
  for (const Named& c : surfaces()) {
    const HalfedgeMesh& m = c.s.mesh();
    const CurveTopology t(m);
    for (Index f = 0; f < m.num_faces(); ++f) {
      const Index h = m.face_halfedge(f);
      const std::vector<Index> w = {h, m.next(h), m.prev(h)};
      EXPECT_TRUE(t.contractible(w)) << c.what << " face " << f;
      EXPECT_TRUE(t.separating(w)) << c.what << " face " << f;
    }
    for (Index v = 0; v < m.num_vertices(); ++v) {
      if (m.is_boundary_vertex(v)) continue;
      EXPECT_TRUE(t.contractible(link_of(m, v))) << c.what << " vertex " << v;
    }
  }
}

// Random homotopies keep the class: a tree loop and its image are both
// noncontractible with the same homology; a contractible walk stays so.
TEST(CurveTopology, HomotopiesKeepTheClass) {
  std::mt19937 rng(7);
  for (const Named& c : surfaces()) {
    if (c.rank == 0) continue;
    const HalfedgeMesh& m = c.s.mesh();
    const CurveTopology t(m);
    for (Index e : t.tree_cotree().leftover) {
      const std::vector<Index> loop = tree_loop(m, t.tree_cotree(), e);
      for (int trial = 0; trial < 5; ++trial) {
        const std::vector<Index> moved = homotoped(m, loop, 40, rng);
        ASSERT_NO_THROW(t.check_closed_walk(moved));
        EXPECT_EQ(t.homology(moved), t.homology(loop)) << c.what;
        EXPECT_FALSE(t.contractible(moved)) << c.what;
        // the loop there and back: contractible, however it was moved
        EXPECT_TRUE(t.contractible(joined(moved, reversed(homotoped(m, loop, 40, rng))))) << c.what;
      }
    }
  }
}

// A commutator of two basis loops is null-homologous; contractible on a
// torus (its group is abelian), not on genus 2 or 3 (any two of the
// generators generate a free group: Magnus' Freiheitssatz).
TEST(CurveTopology, CommutatorsSeparateButAreContractibleOnlyOnTheTorus) {
  std::mt19937 rng(11);
  for (const Named& c : surfaces()) {
    if (c.rank < 2) continue;
    const HalfedgeMesh& m = c.s.mesh();
    const CurveTopology t(m);
    const auto& L = t.tree_cotree().leftover;
    for (size_t i = 0; i < L.size(); ++i)
      for (size_t j = i + 1; j < L.size(); ++j) {
        const std::vector<Index> a = tree_loop(m, t.tree_cotree(), L[i]), b = tree_loop(m, t.tree_cotree(), L[j]);
        const std::vector<Index> k = homotoped(m, joined(joined(a, b), joined(reversed(a), reversed(b))), 30, rng);
        EXPECT_TRUE(t.separating(k)) << c.what;
        EXPECT_EQ(t.contractible(k), t.genus_at(0) == 1) << c.what << " loops " << i << ", " << j;
      }
  }
}

TEST(CurveTopology, BadWalksAreRefusedWithTheStep) {
  const geometry::Surface s = surf("torus", {{"around", "8"}, {"tube", "5"}});
  const CurveTopology t(s.mesh());
  EXPECT_THROW(t.contractible({}), InvalidInput);
  try {
    t.contractible({0, 2});
    ADD_FAILURE() << "an open walk was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos) << e.what();
  }
  EXPECT_THROW(t.homology({s.mesh().num_halfedges()}), InvalidInput);
}

}  // namespace
}  // namespace systole::test

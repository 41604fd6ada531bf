#include <gtest/gtest.h>

#include <random>

#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/mesh/gluing.hpp"
#include "systole/mesh/halfedge_mesh.hpp"
#include "systole/mesh/soup_analysis.hpp"

using namespace systole;
using mesh::HalfedgeMesh;
using mesh::Index;

namespace {
long euler(const HalfedgeMesh& m) {
  return long(m.num_vertices()) - m.num_edges() + m.num_faces();
}

mesh::TriangleSoup soup(Index nv, std::vector<std::array<Index, 3>> t) {
  mesh::TriangleSoup s;
  s.num_vertices = nv;
  s.triangles = std::move(t);
  return s;
}
const std::vector<std::array<Index, 3>> kTetra = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
}  // namespace

TEST(HalfedgeMesh, Tetrahedron) {
  HalfedgeMesh m = HalfedgeMesh::from_triangles(4, kTetra);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.num_edges(), 6);
  EXPECT_EQ(m.num_faces(), 4);
  EXPECT_EQ(euler(m), 2);
  EXPECT_EQ(m.num_boundary_loops(), 0);
  for (Index v = 0; v < 4; ++v) EXPECT_EQ(m.degree(v), 3);
}

TEST(HalfedgeMesh, SingleTriangleHasOneBoundaryLoop) {
  HalfedgeMesh m = HalfedgeMesh::from_triangles(3, {{0, 1, 2}});
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.num_boundary_loops(), 1);
  for (Index v = 0; v < 3; ++v) {
    EXPECT_TRUE(m.is_boundary_vertex(v));
    EXPECT_EQ(m.degree(v), 2);
  }
  EXPECT_FALSE(m.flip(0));
}

TEST(HalfedgeMesh, OneVertexTorusFromGluing) {
  HalfedgeMesh m = HalfedgeMesh::from_gluing(3, {{0, 1, -3}, {2, -1, -2}});
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.num_vertices(), 1);
  EXPECT_EQ(euler(m), 0);
  EXPECT_EQ(m.degree(0), 6);
  // Every edge is a self-loop; flips keep it a valid Δ-complex.
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(m.flip(i % 3));
    ASSERT_EQ(m.check_invariants(), "");
    ASSERT_EQ(m.num_vertices(), 1);
  }
}

TEST(HalfedgeMesh, FlipTwiceRestoresAndSplitsKeepInvariants) {
  auto g = builtin::make("icosphere", {{"subdivisions", "2"}});
  HalfedgeMesh m = mesh::require_manifold(g.input.soup, "icosphere");
  auto faces_before = std::vector<std::array<Index, 3>>();
  for (Index f = 0; f < m.num_faces(); ++f) faces_before.push_back(m.face_vertices(f));
  std::mt19937 rng(7);
  for (int i = 0; i < 500; ++i) {
    Index e = static_cast<Index>(rng() % static_cast<unsigned>(m.num_edges()));
    if (!m.flip(e)) continue;
    ASSERT_EQ(m.check_invariants(), "") << "after flip " << i;
    // Flipping turns the edge a quarter turn inside its quadrilateral: twice
    // reverses it, four times restores every halfedge exactly.
    HalfedgeMesh copy = m;
    ASSERT_TRUE(copy.flip(e));
    ASSERT_TRUE(copy.flip(e));
    ASSERT_EQ(copy.check_invariants(), "");
    EXPECT_EQ(copy.origin(2 * e), m.tip(2 * e));
    EXPECT_EQ(copy.tip(2 * e), m.origin(2 * e));
    ASSERT_TRUE(copy.flip(e));
    ASSERT_TRUE(copy.flip(e));
    for (Index h = 0; h < m.num_halfedges(); ++h) {
      ASSERT_EQ(copy.origin(h), m.origin(h));
      ASSERT_EQ(copy.next(h), m.next(h));
    }
  }
  EXPECT_EQ(euler(m), 2);
  Index V = m.num_vertices(), E = m.num_edges(), F = m.num_faces();
  Index v = m.split_face(0);
  EXPECT_EQ(v, V);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.degree(v), 3);
  EXPECT_EQ(m.num_edges(), E + 3);
  EXPECT_EQ(m.num_faces(), F + 2);
  Index w = m.split_edge(5);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.degree(w), 4);
  EXPECT_EQ(euler(m), 2);
}

TEST(HalfedgeMesh, SplitBoundaryEdge) {
  HalfedgeMesh m = HalfedgeMesh::from_triangles(3, {{0, 1, 2}});
  Index v = m.split_edge(0);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.num_edges(), 5);
  EXPECT_TRUE(m.is_boundary_vertex(v));
  EXPECT_EQ(m.degree(v), 3);
  EXPECT_EQ(m.num_boundary_loops(), 1);
}

TEST(SoupAnalysis, ReportsNonmanifoldEdge) {
  auto r = mesh::analyze_soup(soup(5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
  ASSERT_EQ(r.nonmanifold_edges.size(), 1u);
  EXPECT_EQ(r.nonmanifold_edges[0], (std::array<Index, 2>{0, 1}));
  EXPECT_FALSE(r.manifold());
  EXPECT_THROW(mesh::require_manifold(soup(5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}), "x"), UnsupportedSurface);
}

TEST(SoupAnalysis, ReportsNonmanifoldVertexAndRefuses) {
  // Two triangles touching at vertex 0 only (a bowtie).
  auto s = soup(5, {{0, 1, 2}, {0, 3, 4}});
  auto r = mesh::analyze_soup(s);
  ASSERT_EQ(r.nonmanifold_vertices, std::vector<Index>{0});
  try {
    mesh::require_manifold(s, "bowtie.off");
    FAIL();
  } catch (const UnsupportedSurface& e) {
    EXPECT_NE(std::string(e.what()).find("nonmanifold vertices: 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bowtie.off"), std::string::npos);
  }
  // Two closed tetrahedra sharing a vertex: no boundary, still nonmanifold.
  std::vector<std::array<Index, 3>> t = kTetra;
  for (auto f : kTetra) t.push_back({f[0] == 0 ? 0 : f[0] + 3, f[1] == 0 ? 0 : f[1] + 3, f[2] == 0 ? 0 : f[2] + 3});
  EXPECT_EQ(mesh::analyze_soup(soup(7, t)).nonmanifold_vertices, std::vector<Index>{0});
  EXPECT_THROW(HalfedgeMesh::from_triangles(7, t), UnsupportedSurface);
}

TEST(SoupAnalysis, MoebiusStripIsNonorientable) {
  // A strip of 6 triangles glued with a half twist.
  std::vector<std::array<Index, 3>> t = {{0, 1, 3}, {1, 4, 3}, {1, 2, 4}, {2, 5, 4}, {2, 3, 5}, {3, 0, 5}};
  // The last square joins (2,5) to (3,0): top 3..5, bottom 0..2, glued (3,0) with a twist.
  auto r = mesh::analyze_soup(soup(6, t));
  EXPECT_FALSE(r.orientable);
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_FALSE(r.components[0].orientable);
  EXPECT_EQ(r.components[0].euler, 0);
  EXPECT_EQ(r.components[0].boundary_loops, 1);
  EXPECT_THROW(mesh::require_manifold(soup(6, t), "moebius"), UnsupportedSurface);
}

TEST(SoupAnalysis, InconsistentOrientationIsRepaired) {
  auto t = kTetra;
  std::swap(t[2][1], t[2][2]);
  auto r = mesh::analyze_soup(soup(4, t));
  EXPECT_TRUE(r.orientable);
  EXPECT_TRUE(r.manifold());
  EXPECT_EQ(r.reoriented_faces.size(), 1u);
  HalfedgeMesh m = mesh::require_manifold(soup(4, t), "tetra");
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(euler(m), 2);
}

TEST(SoupAnalysis, RepeatedVertexAndIsolatedVertex) {
  auto r = mesh::analyze_soup(soup(5, {{0, 1, 2}, {0, 0, 3}}));
  EXPECT_EQ(r.repeated_vertex_faces, std::vector<Index>{1});
  EXPECT_EQ(r.isolated_vertices, std::vector<Index>{4});
  EXPECT_FALSE(r.manifold());
}

// A vertex id out of range is an input error naming the face, in both the
// soup analysis and the halfedge construction. A fan of 40 triangles around
// one vertex (a bucket of the edge grouping larger than its short sort)
// and a face with a repeated vertex: the degenerate face is reported, the
// fan's edges counted once each.
TEST(SoupAnalysis, VertexIdOutOfRangeAndLargeFans) {
  try {
    mesh::analyze_soup(soup(3, {{0, 1, 2}, {0, 2, 7}}));
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("face 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(HalfedgeMesh::from_triangles(3, {{0, 1, 2}, {0, 2, -1}}), InvalidInput);
  std::vector<std::array<Index, 3>> fan;
  const Index n = 40;
  for (Index i = 1; i <= n; ++i) fan.push_back({0, i, i % n + 1});
  fan.push_back({1, 1, 2});
  mesh::SoupReport r = mesh::analyze_soup(soup(n + 1, fan));
  EXPECT_EQ(r.repeated_vertex_faces, std::vector<Index>{n});
  EXPECT_EQ(r.edges, 2 * n);
  EXPECT_EQ(r.boundary_edges, n);
  // The fan is a disc (41 - 80 + 40); the degenerate face shares vertices
  // (no edge) with it, so the space is one component, nonmanifold.
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_EQ(r.components[0].faces, n + 1);
  EXPECT_EQ(r.components[0].vertices, n + 1);
  EXPECT_EQ(r.components[0].boundary_loops, 1);
  EXPECT_FALSE(r.components[0].manifold);
  fan.pop_back();
  HalfedgeMesh m = HalfedgeMesh::from_triangles(n + 1, fan);
  EXPECT_EQ(m.num_edges(), 2 * n);
  EXPECT_EQ(static_cast<Index>(m.outgoing(0).size()), n);
  EXPECT_TRUE(mesh::analyze_soup(soup(n + 1, fan)).nonmanifold_vertices.empty());
}

TEST(Gluing, SameSignTwiceIsReorientedOrNonorientable) {
  // Torus with the second triangle written clockwise: reorientable.
  std::vector<std::array<Index, 3>> f = {{0, 1, -3}, mesh::reverse_face({2, -1, -2})};
  auto r = mesh::analyze_gluing(3, f, true);
  EXPECT_TRUE(r.orientable);
  EXPECT_EQ(r.reoriented_faces.size(), 1u);
  EXPECT_NO_THROW(HalfedgeMesh::from_gluing(3, f));
  // Klein bottle: a square a b ~a b (two triangles) is not orientable.
  std::vector<std::array<Index, 3>> k = {{0, 1, 2}, {-3, -1, 1}};
  // labels: 0=a, 1=b, 2=diagonal; second triangle uses b again with + sign
  auto rk = mesh::analyze_gluing(3, k, false);
  EXPECT_FALSE(rk.orientable);
}

TEST(Components, OfHalfedgeMeshes) {
  // Two disjoint tetrahedra, and a one-vertex torus from a gluing.
  std::vector<std::array<Index, 3>> t = kTetra;
  for (auto f : kTetra) t.push_back({f[0] + 4, f[1] + 4, f[2] + 4});
  auto cs = mesh::components(HalfedgeMesh::from_triangles(8, t));
  ASSERT_EQ(cs.size(), 2u);
  for (auto& c : cs) {
    EXPECT_EQ(c.vertices, 4);
    EXPECT_EQ(c.edges, 6);
    EXPECT_EQ(c.faces, 4);
    EXPECT_EQ(c.genus, 0);
  }
  auto torus = mesh::components(HalfedgeMesh::from_gluing(3, {{0, 1, -3}, {2, -1, -2}}));
  ASSERT_EQ(torus.size(), 1u);
  EXPECT_EQ(torus[0].vertices, 1);
  EXPECT_EQ(torus[0].genus, 1);
  auto tri = mesh::components(HalfedgeMesh::from_triangles(3, {{0, 1, 2}}));
  EXPECT_EQ(tri[0].boundary_loops, 1);
  EXPECT_EQ(tri[0].genus, 0);
}

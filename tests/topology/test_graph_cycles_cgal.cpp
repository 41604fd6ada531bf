// Two independent methods must agree: our shortest noncontractible cycle of
// the edge graph against CGAL's Curves_on_surface_topology (Surface Mesh
// Topology), weighted by edge length and unweighted, on the same
// triangulated graph; and CGAL's contractibility test on our cycles.
#include <CGAL/Curves_on_surface_topology.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Path_on_surface.h>
#include <CGAL/Surface_mesh.h>
#include <gtest/gtest.h>

#include <map>

#include "systole/io/input.hpp"
#include "systole/topology/curve_topology.hpp"
#include "systole/topology/graph_cycles.hpp"
#include "test_support.hpp"

using namespace systole;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<K::Point_3>;
namespace SMT = CGAL::Surface_mesh_topology;

namespace {

// Our surface as a CGAL Surface_mesh with the same vertices and triangles,
// and the map from our halfedges to its halfedges.
struct Twin {
  CgalMesh cm;
  std::map<std::pair<mesh::Index, mesh::Index>, CgalMesh::Halfedge_index> by_ends;
};
void to_cgal(const geometry::Surface& s, Twin& t) {
  const mesh::HalfedgeMesh& m = s.mesh();
  std::vector<CgalMesh::Vertex_index> vs;
  for (mesh::Index v = 0; v < m.num_vertices(); ++v) {
    const auto& p = s.positions()[static_cast<size_t>(v)];
    vs.push_back(t.cm.add_vertex(K::Point_3(exact::to_double(p[0]), exact::to_double(p[1]), exact::to_double(p[2]))));
  }
  for (mesh::Index f = 0; f < m.num_faces(); ++f) {
    const auto c = m.face_vertices(f);
    ASSERT_NE(t.cm.add_face(vs[static_cast<size_t>(c[0])], vs[static_cast<size_t>(c[1])], vs[static_cast<size_t>(c[2])]),
              CgalMesh::null_face());
  }
  for (auto h : t.cm.halfedges())
    t.by_ends[{static_cast<mesh::Index>(t.cm.source(h).idx()), static_cast<mesh::Index>(t.cm.target(h).idx())}] = h;
}

double cgal_length(const Twin& t, const SMT::Path_on_surface<CgalMesh>& p, bool unweighted) {
  if (unweighted) return static_cast<double>(p.length());
  double sum = 0;
  for (std::size_t i = 0; i < p.length(); ++i)
    sum += std::sqrt(CGAL::squared_distance(t.cm.point(t.cm.source(p[i])), t.cm.point(t.cm.target(p[i]))));
  return sum;
}

void agree(const std::string& name, bool unweighted) {
  const geometry::Surface s = io::load_surface(test::shared_mesh(name));
  Twin t;
  to_cgal(s, t);
  SMT::Curves_on_surface_topology<CgalMesh> cst(t.cm);
  SMT::Path_on_surface<CgalMesh> theirs(t.cm);
  if (unweighted)
    theirs = cst.compute_shortest_non_contractible_cycle();
  else
    theirs = cst.compute_shortest_non_contractible_cycle(SMT::Euclidean_length_weight_functor<CgalMesh>(t.cm));
  topology::GraphCycleOptions opt;
  opt.unweighted = unweighted;
  opt.threads = 2;
  const topology::GraphCycle ours = topology::shortest_graph_cycle(s, topology::Nontrivial::kNoncontractible, opt);
  ASSERT_TRUE(ours.found) << name;
  ASSERT_FALSE(theirs.is_empty()) << name;
  const double c = cgal_length(t, theirs, unweighted);
  EXPECT_NEAR(ours.length_value, c, 1e-12 * c) << name << (unweighted ? " unweighted" : " weighted");
  EXPECT_LE(ours.length_lower, ours.length_value);
  EXPECT_GE(ours.length_upper, ours.length_value);
  // CGAL's own test: our cycle is not contractible.
  SMT::Path_on_surface<CgalMesh> mine(t.cm);
  const mesh::HalfedgeMesh& m = s.mesh();
  for (mesh::Index h : ours.halfedges) mine.push_back(t.by_ends.at({m.origin(h), m.tip(h)}));
  ASSERT_TRUE(mine.is_closed()) << name;
  EXPECT_FALSE(cst.is_contractible(mine)) << name;
  // and ours agrees
  const topology::CurveTopology topo(m);
  EXPECT_FALSE(topo.contractible(ours.halfedges)) << name;
}

}  // namespace

TEST(GraphCyclesVsCgal, Eight) {
  SYSTOLE_REQUIRE_SHARED("eight.off");
  agree("eight.off", false);
  agree("eight.off", true);
}
TEST(GraphCyclesVsCgal, DoubleTorus) {
  SYSTOLE_REQUIRE_SHARED("double-torus-example.off");
  agree("double-torus-example.off", false);
  agree("double-torus-example.off", true);
}
TEST(GraphCyclesVsCgal, ThreeTorus) {
  SYSTOLE_REQUIRE_SHARED("3torus.off");
  agree("3torus.off", false);
  agree("3torus.off", true);
}
TEST(GraphCyclesVsCgal, Elephant) {
  SYSTOLE_REQUIRE_SHARED("elephant.off");
  agree("elephant.off", false);
}

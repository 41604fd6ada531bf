// bench_cycles: shortest nontrivial cycles of the edge graph against CGAL's
// Surface_mesh_topology, side by side in one run (wall-clock seconds; CGAL
// runs on one thread, systole on --threads).
//   ./build/bench/bench_cycles [--threads N] [mesh names...]
// Names are meshes of ../shared/meshes; "eight+3torus" is the two meshes
// side by side as one two-component surface.
#include <CGAL/Curves_on_surface_topology.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "systole/io/input.hpp"
#include "systole/topology/graph_cycles.hpp"

using namespace systole;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<K::Point_3>;
namespace SMT = CGAL::Surface_mesh_topology;

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

io::Input load(const std::string& name) {
  const std::string dir = SYSTOLE_SHARED_MESHES;
  const auto plus = name.find('+');
  if (plus == std::string::npos) return io::read_input(dir + "/" + name + ".off");
  io::MeshData a = io::read_mesh(dir + "/" + name.substr(0, plus) + ".off"), b = io::read_mesh(dir + "/" + name.substr(plus + 1) + ".off");
  const auto offset = static_cast<mesh::Index>(a.positions.size());
  for (auto p : b.positions) {
    p[0] += exact::Rational(1000);
    a.positions.push_back(p);
  }
  for (auto poly : b.polygons) {
    for (auto& v : poly) v += offset;
    a.polygons.push_back(poly);
    a.polygon_lines.push_back(0);
  }
  return io::input_from_mesh(a);
}

CgalMesh to_cgal(const geometry::Surface& s) {
  CgalMesh cm;
  const mesh::HalfedgeMesh& m = s.mesh();
  std::vector<CgalMesh::Vertex_index> vs;
  for (const auto& p : s.positions())
    vs.push_back(cm.add_vertex(K::Point_3(exact::to_double(p[0]), exact::to_double(p[1]), exact::to_double(p[2]))));
  for (mesh::Index f = 0; f < m.num_faces(); ++f) {
    const auto c = m.face_vertices(f);
    cm.add_face(vs[static_cast<size_t>(c[0])], vs[static_cast<size_t>(c[1])], vs[static_cast<size_t>(c[2])]);
  }
  return cm;
}

double cgal_length(const CgalMesh& cm, const SMT::Path_on_surface<CgalMesh>& p, bool unweighted) {
  if (unweighted) return static_cast<double>(p.length());
  double sum = 0;
  for (std::size_t i = 0; i < p.length(); ++i)
    sum += std::sqrt(CGAL::squared_distance(cm.point(cm.source(p[i])), cm.point(cm.target(p[i]))));
  return sum;
}
}  // namespace

int main(int argc, char** argv) {
  int threads = 2;
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else
      names.push_back(argv[i]);
  }
  if (names.empty()) names = {"eight", "knot1", "eight+3torus", "cheese"};
  std::printf("%-14s %7s %-9s | %10s %12s | %10s %12s %12s | %8s  %s\n", "mesh", "faces", "weights", "CGAL s", "CGAL length", "systole s",
              "noncontr.", "nonsep. s", "CGAL/ours", "basepoints reached");
  for (const std::string& name : names) {
    const geometry::Surface s = io::to_surface(load(name));
    const CgalMesh cm = to_cgal(s);
    for (bool unweighted : {false, true}) {
      double t = now();
      SMT::Curves_on_surface_topology<CgalMesh> cst(cm);
      const SMT::Path_on_surface<CgalMesh> theirs =
          unweighted ? cst.compute_shortest_non_contractible_cycle()
                     : cst.compute_shortest_non_contractible_cycle(SMT::Euclidean_length_weight_functor<CgalMesh>(cm));
      const double cgal = now() - t;
      topology::GraphCycleOptions o;
      o.threads = threads;
      o.unweighted = unweighted;
      t = now();
      const topology::GraphCycle nc = topology::shortest_graph_cycle(s, topology::Nontrivial::kNoncontractible, o);
      const double ours = now() - t;
      t = now();
      const topology::GraphCycle ns = topology::shortest_graph_cycle(s, topology::Nontrivial::kNonseparating, o);
      const double ours_ns = now() - t;
      std::printf("%-14s %7d %-9s | %10.3f %12.6f | %10.3f %12.6f %12.3f | %8.1f  %.1f%% of %zu (%.6f vs %.6f)\n", name.c_str(),
                  static_cast<int>(s.mesh().num_faces()), unweighted ? "unit" : "length", cgal, cgal_length(cm, theirs, unweighted), ours,
                  nc.length_value, ours_ns, cgal / ours,
                  100.0 * static_cast<double>(nc.stats.vertices_reached) /
                      (static_cast<double>(nc.stats.basepoints) * static_cast<double>(s.mesh().num_vertices())),
                  nc.stats.basepoints, nc.length_value, ns.length_value);
      std::fflush(stdout);
    }
  }
}

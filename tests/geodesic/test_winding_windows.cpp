// Windows that cannot hold a shortest path are not propagated: none winds
// once round a vertex. Round the apex of a thin cone such windows would otherwise turn
// hundreds of times, and the exact ties between them grow with every turn.
#include <gtest/gtest.h>

#include <cmath>

#include "systole/builtin/surfaces.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/io/input.hpp"

using namespace systole;

namespace {
// The icosahedron with vertex 0 moved to height z: a cone whose apex angle
// is about 5/z radians.
io::Input needle_cone(long z) {
  io::Input in = builtin::make("icosphere", {{"subdivisions", "0"}}).input;
  in.mesh.positions[0][2] = exact::Rational(z);
  return io::input_from_mesh(in.mesh);
}
// The same cone given by its squared edge lengths only.
geometry::Surface intrinsic_copy(const geometry::Surface& s) {
  std::vector<exact::Expr> sq;
  for (mesh::Index e = 0; e < s.mesh().num_edges(); ++e) sq.push_back(s.squared_length(e));
  return geometry::Surface(s.mesh(), sq);
}
}  // namespace

TEST(WindingWindows, ThinConesAreCheapAndCertified) {
  for (long z : {1000L, 50000000L, 1000000000L}) {
    const geometry::Surface embedded = io::to_surface(needle_cone(z));
    const geometry::Surface intrinsic = intrinsic_copy(embedded);
    ASSERT_TRUE(embedded.embedded());
    ASSERT_FALSE(intrinsic.embedded());
    // From a base vertex to the apex the shortest path is the edge between
    // them: no path on the surface is shorter than the chord.
    const auto& p0 = embedded.positions()[0];
    const auto& p1 = embedded.positions()[1];
    exact::Expr chord2(0);
    for (int k = 0; k < 3; ++k) chord2 = chord2 + exact::Expr((p0[k] - p1[k]) * (p0[k] - p1[k]));
    const exact::Enclosure chord = exact::enclose(exact::sqrt(chord2), 80);
    std::vector<geodesic::DistanceField> runs;
    for (const geometry::Surface* s : {&embedded, &intrinsic}) {
      geodesic::Options o;
      o.exact_values = false;
      exact::reset_decision_counters();
      runs.push_back(geodesic::vertex_distances(*s, {geometry::SurfacePoint::vertex(1)}, o));
      const geodesic::Stats& st = runs.back().stats;
      EXPECT_LT(st.windows_created, 1000u) << "z = " << z << (s->embedded() ? " embedded" : " intrinsic");
      EXPECT_EQ(st.undecided, 0u) << z;
      EXPECT_EQ(exact::decision_counters().by_method[static_cast<int>(exact::Method::kModular)], 0u) << z;
      EXPECT_LE(runs.back().lower[0], chord.hi) << z;
      EXPECT_GE(runs.back().upper[0], chord.lo) << z;
    }
    // Both runs (positions, or squared lengths only) give the same certified
    // distances.
    for (size_t v = 0; v < runs[0].value.size(); ++v) {
      EXPECT_LE(runs[0].lower[v], runs[1].upper[v]) << "z = " << z << ", v" << v;
      EXPECT_LE(runs[1].lower[v], runs[0].upper[v]) << "z = " << z << ", v" << v;
    }
  }
}

TEST(WindingWindows, FastModeOnThinConesStaysSmall) {
  // Windows turning round the apex for ever would be 249 million here.
  const geometry::Surface s = io::to_surface(needle_cone(50000000L));
  geodesic::Options o;
  o.mode = geodesic::Mode::kFast;
  const geodesic::DistanceField d = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(1)}, o);
  EXPECT_LT(d.stats.windows_created, 1000u);
  for (double x : d.value) EXPECT_TRUE(std::isfinite(x));
}

TEST(WindingWindows, OrdinaryMeshesKeepTheirDistances) {
  // On an icosphere (angles near 2π) and on a genus-2 surface of unit cubes
  // (corners of 3π/2, saddles of 5π/2 and 3π) no window winds round a vertex
  // (a full turn needs an angle below π): the pruning must not change a
  // single certified distance. d(u, v) from one run and d(v, u) from
  // another, which reach the pair through different windows, agree.
  for (const char* name : {"icosphere", "multi-torus"}) {
    const geometry::Surface s = io::to_surface(builtin::make(name, {}).input);
    geodesic::Options o;
    o.exact_values = false;
    const mesh::Index n = s.mesh().num_vertices();
    std::vector<geodesic::DistanceField> from;
    for (mesh::Index v = 0; v < n; ++v) from.push_back(geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(v)}, o));
    for (size_t u = 0; u < from.size(); ++u)
      for (size_t v = 0; v < from.size(); ++v) {
        EXPECT_LE(from[u].lower[v], from[v].upper[u]) << name << ": v" << u << ", v" << v;
        EXPECT_LE(from[v].lower[u], from[u].upper[v]) << name << ": v" << u << ", v" << v;
      }
  }
}

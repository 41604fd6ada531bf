// Example: the intrinsic Delaunay triangulation of a skinny torus and of a
// curved mesh. The Fibonacci torus T(60) has needle triangles; 60 exact
// flips turn it into the square torus, and the normal coordinates say how
// often the new edges cross the old ones (numbers of ~F(60) size, counted,
// never enumerated). On a torus of revolution, a flipped edge is traced back
// onto the input with exact crossing parameters, and a geodesic path found
// on the iDT is reported on the input.
#include <iostream>

#include "systole/builtin/surfaces.hpp"
#include "systole/geodesic/delaunay_geodesics.hpp"
#include "systole/intrinsic/delaunay.hpp"
#include "systole/intrinsic/tracing.hpp"

int main() {
  using namespace systole;
  geometry::Surface fib = io::to_surface(builtin::make("fibonacci-torus", {{"n", "60"}}).input);
  intrinsic::IntrinsicTriangulation t(fib, /*per_input_edge_counts=*/true);
  intrinsic::DelaunayStats st = intrinsic::flip_to_delaunay(t);
  std::cout << "T(60): " << st.flips << " flips, min angle " << geometry::degrees_text(st.min_angle_before) << " -> "
            << geometry::degrees_text(st.min_angle_after) << " degrees\n";
  for (mesh::Index e = 0; e < t.mesh().num_edges(); ++e) {
    std::cout << "  edge " << e << ": squared length " << t.exact_squared_length(e).to_string() << ", crosses";
    for (auto& [a, k] : t.crossings_per_input_edge(e)) std::cout << " input edge " << a << " x" << k.to_string();
    std::cout << "\n";
  }

  geometry::Surface torus = io::to_surface(builtin::make("torus", {{"around", "9"}, {"tube", "4"}, {"R", "5/2"}}).input);
  geodesic::DelaunayGeodesics dg(torus);
  const auto& idt = dg.triangulation();
  for (mesh::Index e = 0; e < idt.mesh().num_edges(); ++e) {
    if (idt.shared(e)) continue;
    intrinsic::InputCurve c = intrinsic::trace_edge(idt, 2 * e);
    std::cout << "torus: intrinsic edge " << e << " crosses input edge " << c.points[1].element << " at t = " << c.points[1].t.decimal(25)
              << "\n";
    break;
  }
  geodesic::Options opt;
  opt.targets = {torus.mesh().num_vertices() / 2};
  geodesic::DistanceField d = dg.solve({geometry::SurfacePoint::vertex(0)}, opt);
  const geodesic::Path& p = d.target_paths[0];
  std::cout << "torus: shortest path 0 -> " << opt.targets[0] << " has length " << p.length.decimal(25) << " and crosses "
            << p.edges_crossed.size() << " input edges (computed on the iDT, " << dg.delaunay_stats().flips << " flips)\n";
  return 0;
}

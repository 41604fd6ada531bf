// Intrinsic Delaunay triangulation with exact predicates and normal
// coordinates, side by side with CGAL's Intrinsic_Delaunay_triangulation_3
// (the floating-point iDT of CGAL's heat method: lengths only, no normal
// coordinates, lengths mollified) in one run; then the common subdivision.
// Each measurement runs in a forked child; memory is the child's peak minus
// what it inherited. CGAL's time is its iDT construction alone (no file reading).
//   ./build/bench/bench_intrinsic [mesh names...]
// Names: a file of ../shared/meshes without .off, then +sub (1-to-4),
// +loop (Loop subdivision), +split3 (1-to-3 centroid split), in order.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Heat_method_3/internal/Intrinsic_Delaunay_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cstring>

#include "bench_support.hpp"
#include "systole/intrinsic/common_subdivision.hpp"
#include "systole/intrinsic/delaunay.hpp"
#include "systole/io/input.hpp"
#include "systole/io/writers.hpp"

using namespace systole;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<K::Point_3>;
using CgalIdt = CGAL::Heat_method_3::Intrinsic_Delaunay_triangulation_3<CgalMesh, K>;

int main(int argc, char** argv) {
  std::vector<std::string> names;
  bool subdivision = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-subdivision"))
      subdivision = false;
    else
      names.push_back(argv[i]);
  }
  if (names.empty()) names = {"fandisk", "bunny00", "armadillo+loop+loop+split3"};
  const std::string dir = SYSTOLE_SHARED_MESHES;
  std::printf("%-28s %8s | %8s %8s %8s %8s | %8s %8s | %8s | %9s %8s\n", "mesh", "faces", "flips", "iDT s", "KB/face", "exact%", "CGAL s",
              "KB/face", "CGAL/iDT", "subdiv s", "KB/face");
  for (const std::string& name : names) {
    std::string base = name.substr(0, name.find('+'));
    io::MeshData md = bench::refine_by_name(io::read_mesh(dir + "/" + base + ".off"), name);
    io::Input in = io::input_from_mesh(md);
    geometry::Surface s = io::to_surface(in);
    const double F = s.mesh().num_faces();
    std::string off = "/tmp/systole-bench-idt-" + std::to_string(getpid()) + ".off";
    io::write_mesh(off, io::mesh_output(md, in.soup));

    bench::Result ours = bench::measure(
        [&](double* v) {
          intrinsic::IntrinsicTriangulation t(s);
          auto st = intrinsic::flip_to_delaunay(t);
          const auto& c = t.counters();
          v[0] = double(st.flips);
          v[1] = 100.0 * double(c.exact_decisions) / double(c.exact_decisions + c.interval_decisions);
          v[2] = double(t.max_normal_coordinate().bit_length());
          std::fprintf(stderr,
                       "  %s: %llu flips, %llu predicates by intervals, %llu exact, %llu lengths unfolded (%llu faces), %llu tightened, "
                       "min angle %s -> %s\n",
                       name.c_str(), (unsigned long long)st.flips, (unsigned long long)c.interval_decisions,
                       (unsigned long long)c.exact_decisions, (unsigned long long)c.unfolded_lengths, (unsigned long long)c.faces_unfolded,
                       (unsigned long long)c.tightened, geometry::degrees_text(st.min_angle_before).c_str(),
                       geometry::degrees_text(st.min_angle_after).c_str());
        },
        0);
    bench::Result cg = bench::measure(
        [&](double* v) {
          CgalMesh cm;
          CGAL::IO::read_polygon_mesh(off, cm);
          std::clock_t c0 = std::clock();
          CgalIdt idt(cm);
          v[0] = double(std::clock() - c0) / CLOCKS_PER_SEC;  // construction alone, without reading the file
        },
        0);
    bench::Result sub;
    if (subdivision)
      sub = bench::measure(
          [&](double* v) {
            intrinsic::IntrinsicTriangulation t(s);
            intrinsic::flip_to_delaunay(t);
            std::clock_t c0 = std::clock();
            auto cs = intrinsic::common_subdivision(t, false);  // combinatorics + double parameters
            v[0] = double(std::clock() - c0) / CLOCKS_PER_SEC;
            v[1] = double(cs.triangles.size());
          },
          0);
    std::remove(off.c_str());
    std::printf("%-28s %8.0f | %8.0f %8.3f %8.2f %7.2f%% | %8.3f %8.2f | %8.2f | %9.3f %8.2f\n", name.c_str(), F, ours.value[0], ours.cpu,
                double(ours.extra_kb) / F, ours.value[1], cg.value[0], double(cg.extra_kb) / F, cg.value[0] / ours.cpu,
                subdivision ? sub.value[0] : -1.0, subdivision ? double(sub.extra_kb) / F : 0.0);
    std::fflush(stdout);
  }
  return 0;
}

// Single source to all vertices: systole (fast and exact) side by side with
// CGAL's Surface_mesh_shortest_path (Epick) in one run. Each measurement runs
// in a forked child, so its peak memory (ru_maxrss) is its own. The three
// jobs run in rounds (fast, exact, CGAL; again), and each reports its least
// CPU time: the machine's noise (30–50% between single runs here) only ever
// adds time. By default a mesh gets at least 3 rounds and more while its
// rounds have taken under 20 s (at most 15: the small meshes, whose
// sub-0.1 s runs the noise moves most); rounds stop once CGAL took more than
// a minute (the 832K mesh: one round). --rounds N fixes the count.
//   ./build/bench/bench_geodesic [--exact-limit SECONDS] [--rounds N] [mesh names...]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>

#include "bench_support.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/io/input.hpp"
#include "systole/io/writers.hpp"

using namespace systole;
using bench::measure;
using bench::Result;
using mesh::Index;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<K::Point_3>;
using SP = CGAL::Surface_mesh_shortest_path<CGAL::Surface_mesh_shortest_path_traits<K, CgalMesh>>;

constexpr Index kExactMaxFaces = 1000000;  // exact mode past this is skipped (0.87 KB per face and about 7 s at 832K faces)

int main(int argc, char** argv) {
  int exact_limit = 120, rounds = 0;  // 0: by the time the rounds take
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--exact-limit") && i + 1 < argc)
      exact_limit = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc)
      rounds = (std::max)(1, std::atoi(argv[++i]));
    else
      names.push_back(argv[i]);
  }
  constexpr double kOneRoundAbove = 60;  // CGAL CPU seconds past which a mesh gets one round
  if (names.empty()) names = {"fandisk", "camel", "armadillo", "bunny00", "armadillo+sub", "armadillo+sub+sub"};
  const std::string dir = SYSTOLE_SHARED_MESHES;
  std::printf("%-20s %8s | %10s %8s | %10s %8s %6s | %10s %8s | %s\n", "mesh", "faces", "fast s", "KB/face", "exact s", "KB/face", "esc%",
              "CGAL s", "KB/face", "CGAL/fast  CGAL/exact");
  for (const std::string& name : names) {
    std::string base = name.substr(0, name.find('+'));
    io::MeshData md = io::read_mesh(dir + "/" + base + ".off");
    md = bench::refine_by_name(std::move(md), name);
    io::Input in = io::input_from_mesh(md);
    geometry::Surface s = io::to_surface(in);
    const double F = s.mesh().num_faces();
    std::string off = "/tmp/systole-bench-" + std::to_string(getpid()) + ".off";
    io::write_mesh(off, io::mesh_output(md, in.soup));
    // The children inherit what the parent holds: only the surface, as in
    // `systole distance` (the file's data and the freed heap returned to the
    // system, so the peaks below are the job's own plus the surface).
    md = {};
    in = {};
    bench::trim_and_settle_heap();
    bool report = true;  // the statistics, from the first round only
    auto ours = [&](geodesic::Mode mode) {
      geodesic::Options o;
      o.mode = mode;
      o.exact_values = false;  // certified doubles; expressions are built only for undecided comparisons
      exact::reset_decision_counters();
      auto d = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, o);
      double sum = 0;
      for (double v : d.value) sum += v;
      if (mode == geodesic::Mode::kExact) {
        auto& c = exact::decision_counters();
        if (report) {
          std::fprintf(
              stderr,
              "  %s exact: %zu windows, %zu interval-undecided comparisons decided exactly (%zu ties proven directly), %zu windows "
              "re-tightened; general exact decisions: %llu (%llu beyond doubles, %llu probabilistic), %zu undecided ties\n",
              name.c_str(), d.stats.windows_created, d.stats.replays, d.stats.direct_ties, d.stats.refreshes, (unsigned long long)c.total(),
              (unsigned long long)c.escalated(), (unsigned long long)c.probabilistic(), d.stats.undecided);
        }
        return sum + 1e-300 * double(c.escalated()) / double(c.total() + 1);
      }
      if (report)
        std::fprintf(stderr, "  %s fast: %zu windows, %zu saddles\n", name.c_str(), d.stats.windows_created, d.stats.saddle_vertices);
      return sum;
    };
    Result fast, ex, cg;
    ex.timed_out = true;
    constexpr int kMinRounds = 3, kMaxRounds = 15;
    constexpr double kRoundsBudget = 20;  // CPU seconds of one mesh's rounds, past which no more start
    double spent = 0;
    int done = 0;  // rounds run
    for (int round = 0; rounds ? round < rounds : round < kMinRounds || (round < kMaxRounds && spent < kRoundsBudget); ++round) {
      const Result rf = measure([&](double* v) { v[0] = ours(geodesic::Mode::kFast); }, 0);
      fast = bench::best_of(fast, rf);
      spent += (std::max)(rf.cpu, 0.0);
      if (F <= kExactMaxFaces) {
        const Result rx = measure([&](double* v) { v[0] = ours(geodesic::Mode::kExact); }, exact_limit);
        ex = bench::best_of(ex, rx);
        spent += rx.timed_out ? exact_limit : (std::max)(rx.cpu, 0.0);
      }
      report = false;
      const Result rc = measure(
          [&](double* out) {
            CgalMesh cm;
            CGAL::IO::read_polygon_mesh(off, cm);
            bench::restart_clock();  // reading text is not CGAL's job (ours starts from a built surface too)
            SP sp(cm);
            sp.add_source_point(*vertices(cm).begin());
            double sum = 0;
            for (auto v : vertices(cm)) sum += sp.shortest_distance_to_source_points(v).first;
            out[0] = sum;
          },
          0);
      cg = bench::best_of(cg, rc);
      ++done;
      spent += (std::max)(rc.cpu, 0.0);
      if (cg.cpu > kOneRoundAbove) break;
    }
    std::remove(off.c_str());
    auto kb = [&](const Result& r) { return r.rss_kb / F; };
    char exs[32], exr[32];
    if (ex.timed_out)
      std::snprintf(exs, sizeof exs, "%s", F <= kExactMaxFaces ? ">limit" : "skipped"), std::snprintf(exr, sizeof exr, "-");
    else
      std::snprintf(exs, sizeof exs, "%.3f", ex.cpu), std::snprintf(exr, sizeof exr, "%.2f", cg.cpu / ex.cpu);
    std::printf("%-20s %8.0f | %10.3f %8.2f | %10s %8.2f %6s | %10.3f %8.2f | %6.2f     %s   (sum diff %.2e, %d rounds)\n", name.c_str(), F,
                fast.cpu, kb(fast), exs, kb(ex), "", cg.cpu, kb(cg), cg.cpu / fast.cpu, exr,
                std::fabs(fast.value[0] - cg.value[0]) / cg.value[0], done);
    std::fflush(stdout);
  }
  return 0;
}

// The geodesic engine on arbitrary intrinsic surfaces (Δ-complexes: one
// vertex, self-glued faces, boundaries, saddles). Oracles: the list rules
// change no distance (pruned against unpruned runs, fast mode, and exact mode
// on small inputs through a certified enclosure of the difference); distances
// obey d(v) ≤ d(u) + |uv| along every edge; the source is at 0. Only
// systole::Error may escape; a failed oracle aborts.
#include <cmath>
#include <cstdlib>

#include "systole/errors.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/io/input.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace systole;
  return fuzz::run_intrinsic(data, size, 40, [](const geometry::Surface& s, size_t faces) {
    geodesic::GeodesicSolver solver(s);
    const auto& m = s.mesh();
    for (geodesic::Mode mode : {geodesic::Mode::kFast, geodesic::Mode::kExact}) {
      if (mode == geodesic::Mode::kExact && faces > 12) continue;
      geodesic::Options on, off;
      on.mode = off.mode = mode;
      // needles make shortest paths cross edges ~aspect-ratio times: a
      // limit (NumericLimit, a systole::Error) instead of a timeout
      on.max_windows = off.max_windows = 200000;
      off.prune = false;
      auto a = solver.solve({geometry::SurfacePoint::vertex(0)}, on);
      auto b = solver.solve({geometry::SurfacePoint::vertex(0)}, off);
      if (a.value[0] != 0 || b.value[0] != 0) std::abort();
      for (mesh::Index v = 0; v < m.num_vertices(); ++v) {
        double x = a.value[static_cast<size_t>(v)], y = b.value[static_cast<size_t>(v)];
        if (std::isfinite(x) != std::isfinite(y)) std::abort();
        if (std::isfinite(x) && std::fabs(x - y) > 1e-9 * (1 + std::fabs(y))) std::abort();
        if (mode == geodesic::Mode::kExact && a.exact[static_cast<size_t>(v)]) {
          exact::Enclosure e = exact::enclose(*a.exact[static_cast<size_t>(v)] - *b.exact[static_cast<size_t>(v)], 80);
          if (std::fabs(e.lo) > 1e-20 || std::fabs(e.hi) > 1e-20) std::abort();
        }
      }
      for (mesh::Index e = 0; e < m.num_edges(); ++e) {
        double len = std::sqrt(s.squared_length(e).to_double());
        double du = a.value[static_cast<size_t>(m.origin(2 * e))], dv = a.value[static_cast<size_t>(m.tip(2 * e))];
        if (std::isfinite(du) && !(dv <= du + len + 1e-9 * (1 + du + len))) std::abort();
        if (std::isfinite(dv) && !(du <= dv + len + 1e-9 * (1 + dv + len))) std::abort();
      }
    }
  });
}

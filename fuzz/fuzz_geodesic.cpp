// The geodesic engine on arbitrary intrinsic surfaces (Δ-complexes: one
// vertex, self-glued faces, boundaries, saddles). Oracles: the list rules and
// the pseudo-sources' sectors change no distance (against a run with neither,
// fast mode, and exact mode on small inputs through a certified enclosure of
// the difference); a stop at
// a radius gives the same distances within it and none beyond; distances
// obey d(v) ≤ d(u) + |uv| along every edge; the source is at 0. Only
// systole::Error may escape; a failed oracle aborts.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "fuzz_common.hpp"
#include "systole/errors.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/geometry/angles.hpp"
#include "systole/io/input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace systole;
  using mesh::Index;
  return fuzz::run_intrinsic(data, size, 40, [](const geometry::Surface& s, size_t faces) {
    geodesic::GeodesicSolver solver(s);
    const auto& m = s.mesh();
    // Fast mode promises nothing on needles (a corner below 0.01°, where the
    // CLI says so): doubles were measured off by 1.5e-8 relative on a cone of
    // height 5e7, enough to break the oracles' 1e-9. There exact mode is
    // checked instead, on surfaces of up to 24 faces.
    const std::vector<exact::Enclosure> corners = geometry::corner_angles(s);
    bool needle = false;
    for (Index h = 0; h < m.num_halfedges(); ++h)
      needle = needle || (!m.is_boundary(h) && corners[static_cast<size_t>(h)].hi < 0.01 * M_PI / 180);
    for (geodesic::Mode mode : {geodesic::Mode::kFast, geodesic::Mode::kExact}) {
      if (mode == geodesic::Mode::kFast && needle) continue;
      if (mode == geodesic::Mode::kExact && faces > (needle ? 24u : 12u)) continue;
      geodesic::Options on, off;
      on.mode = off.mode = mode;
      // needles make shortest paths cross edges ~aspect-ratio times: a
      // limit (NumericLimit, a systole::Error) instead of a timeout
      on.max_windows = off.max_windows = 200000;
      off.checks.prune = false;
      off.checks.pseudo_source_sectors = false;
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
      // An early stop at a radius (the median distance) gives exactly the
      // whole run's distances within it, and none beyond it.
      std::vector<double> finite;
      for (double x : a.value)
        if (std::isfinite(x)) finite.push_back(x);
      std::sort(finite.begin(), finite.end());
      geodesic::Options ro = on;
      ro.radius = finite[finite.size() / 2];
      auto r = solver.solve({geometry::SurfacePoint::vertex(0)}, ro);
      for (mesh::Index v = 0; v < m.num_vertices(); ++v) {
        const size_t i = static_cast<size_t>(v);
        const double full = a.value[i], got = r.value[i];
        if (mode == geodesic::Mode::kExact) {
          // Certified: the enclosures of both runs overlap, a vertex surely
          // within is given, and one given is not surely beyond (a vertex
          // within its enclosure's width of the radius may be, Options::radius).
          if (std::isfinite(got) && (r.lower[i] > a.upper[i] || a.lower[i] > r.upper[i])) std::abort();
          if (a.upper[i] < ro.radius && !std::isfinite(got)) std::abort();
          if (std::isfinite(got) && r.lower[i] > ro.radius) std::abort();
          continue;
        }
        if (std::isfinite(got) && std::fabs(got - full) > 1e-12 * (1 + full)) std::abort();  // a tentative value
        if (full < ro.radius * (1 - 1e-9) && !std::isfinite(got)) std::abort();              // a vertex within, missing
        if (full > ro.radius * (1 + 1e-9) + 1e-300 && std::isfinite(got)) std::abort();      // a vertex beyond, given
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

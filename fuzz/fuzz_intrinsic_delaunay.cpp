// Intrinsic surfaces from arbitrary JSON (Δ-complexes: one vertex,
// self-glued faces, boundaries) through the whole intrinsic layer: Delaunay
// flipping, crossing sequences against normal coordinates, per-input-edge
// counts, tracing, the common subdivision. Only systole::Error may escape;
// a broken invariant (std::logic_error) or a crash is a finding.
#include <cstdlib>

#include "fuzz_common.hpp"
#include "systole/errors.hpp"
#include "systole/intrinsic/common_subdivision.hpp"
#include "systole/intrinsic/delaunay.hpp"
#include "systole/io/input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace systole;
  return fuzz::run_intrinsic(data, size, 40, [](const geometry::Surface& s, size_t) {
    intrinsic::IntrinsicTriangulation t(s, true);
    if (!t.check_invariants().empty()) std::abort();
    intrinsic::flip_to_delaunay(t);
    if (!intrinsic::is_delaunay(t)) std::abort();
    if (!t.check_invariants().empty()) std::abort();
    if (t.max_normal_coordinate() > exact::Integer(2000)) return;
    for (mesh::Index e = 0; e < t.mesh().num_edges(); ++e) {
      auto n = t.crossing_sequence(2 * e).crossed.size();
      if (exact::Integer(static_cast<std::int64_t>(n)) != t.normal_coordinate(e)) std::abort();
      exact::Integer sum(0);
      for (auto& [a, k] : t.crossings_per_input_edge(e)) sum += k;
      if (sum != t.normal_coordinate(e)) std::abort();
      (void)intrinsic::trace_edge(t, 2 * e);
    }
    auto cs = intrinsic::common_subdivision(t, true);
    if (cs.triangles.empty()) std::abort();
  });
}

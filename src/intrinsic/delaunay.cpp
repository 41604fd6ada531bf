#include "systole/intrinsic/delaunay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

namespace systole::intrinsic {

double min_angle_degrees(const IntrinsicTriangulation& t) {
  // The smallest angle has the largest cosine: one acos at the end.
  const auto& m = t.mesh();
  double best_cos = -1;
  bool any = false;
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    if (m.is_boundary(h)) continue;
    auto mid = [&](Index g) {
      Bounds b = t.squared_length_bounds(m.edge(g));
      return 0.5 * (b.lo + b.hi);
    };
    double a = mid(h), b = mid(m.next(h)), c = mid(m.prev(h));
    best_cos = std::max(best_cos, (b + c - a) / (2 * std::sqrt(b * c)));
    any = true;
  }
  if (!any) return 0;
  return std::acos(std::clamp(best_cos, -1.0, 1.0)) * 180 / std::numbers::pi;
}

DelaunayStats flip_to_delaunay(IntrinsicTriangulation& t, const std::function<void(std::uint64_t)>& progress) {
  auto t0 = std::chrono::steady_clock::now();
  DelaunayStats st;
  st.min_angle_before = min_angle_degrees(t);
  const auto& m = t.mesh();
  std::vector<Index> stack;
  std::vector<char> queued(static_cast<size_t>(m.num_edges()), 1);
  stack.reserve(static_cast<size_t>(m.num_edges()));
  for (Index e = m.num_edges() - 1; e >= 0; --e) stack.push_back(e);
  const std::uint64_t start_flips = t.flips();
  while (!stack.empty()) {
    Index e = stack.back();
    stack.pop_back();
    queued[static_cast<size_t>(e)] = 0;
    ++st.edges_tested;
    if (t.delaunay_sign(e) >= 0) continue;
    Index h = mesh::HalfedgeMesh::halfedge(e), tw = mesh::HalfedgeMesh::twin(h);
    const Index sides[4] = {m.edge(m.next(h)), m.edge(m.prev(h)), m.edge(m.next(tw)), m.edge(m.prev(tw))};
    t.flip(e);
    for (Index s : sides)
      if (!queued[static_cast<size_t>(s)]) {
        queued[static_cast<size_t>(s)] = 1;
        stack.push_back(s);
      }
    if (progress && ((t.flips() - start_flips) & 0xffff) == 0) progress(t.flips() - start_flips);
  }
  st.flips = t.flips() - start_flips;
  st.min_angle_after = min_angle_degrees(t);
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

bool is_delaunay(IntrinsicTriangulation& t, Index* offending) {
  for (Index e = 0; e < t.mesh().num_edges(); ++e)
    if (t.delaunay_sign(e) < 0) {
      if (offending) *offending = e;
      return false;
    }
  return true;
}

}  // namespace systole::intrinsic

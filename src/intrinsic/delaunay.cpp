#include "systole/intrinsic/delaunay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

namespace systole::intrinsic {

geometry::AngleEnclosure min_angle(IntrinsicTriangulation& t) {
  // Only the squared lengths: each face's root is then √(16·area²) itself,
  // which the angle enclosures need only where intervals do not settle.
  std::vector<Expr> squared(static_cast<size_t>(t.mesh().num_edges()));
  for (Index e = 0; e < t.mesh().num_edges(); ++e) squared[static_cast<size_t>(e)] = t.exact_squared_length(e);
  const geometry::Surface s(t.mesh(), std::move(squared));
  return geometry::smallest_corner_angle(s, geometry::corner_angles(s));
}

DelaunayStats flip_to_delaunay(IntrinsicTriangulation& t, const std::function<void(std::uint64_t)>& progress) {
  auto t0 = std::chrono::steady_clock::now();
  DelaunayStats st;
  st.min_angle_before = min_angle(t);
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
  st.min_angle_after = min_angle(t);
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

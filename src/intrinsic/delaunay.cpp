#include "systole/intrinsic/delaunay.hpp"

#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace systole::intrinsic {

exact::Enclosure min_angle(IntrinsicTriangulation& t) {
  // Each corner from the triangulation's intervals of its squared lengths
  // (atan2(√(4bc − x²), x), x = b + c − a, increasing in y and decreasing in
  // x, so the box's corners bound it); exactly (Arb, from the exact lengths)
  // only where that box is loose and the corner may be the smallest. Exact
  // lengths of flipped edges cost an unfolding each, so they are not all made.
  using I = CGAL::Interval_nt<false>;  // the rounding upward, set once for the whole pass
  const auto& m = t.mesh();
  struct Corner {
    Index h;
    exact::Enclosure box;
  };
  std::vector<std::array<double, 4>> boxes(static_cast<size_t>(m.num_halfedges()), {0, 0, 0, 0});  // y_lo, y_hi, x_lo, x_hi
  {
    CGAL::Protect_FPU_rounding<true> upward;
    auto sq = [&](Index g) {
      const exact::Enclosure b = t.squared_length_bounds(m.edge(g));
      return I(b.lo, b.hi);
    };
    for (Index h = 0; h < m.num_halfedges(); ++h) {
      if (m.is_boundary(h)) continue;
      const I a = sq(m.next(h)), b = sq(h), c = sq(m.prev(h));  // a opposite the corner at origin(h)
      const I x = b + c - a, h16 = 4 * b * c - x * x;
      if (!(h16.inf() > 0 && std::isfinite(h16.sup()) && std::isfinite(x.inf()) && std::isfinite(x.sup()))) continue;
      const I y = CGAL::sqrt(h16);
      boxes[static_cast<size_t>(h)] = {y.inf(), y.sup(), x.inf(), x.sup()};
    }
  }
  std::vector<Corner> loose;
  double least_hi = std::numeric_limits<double>::infinity(), least_lo = least_hi;
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    if (m.is_boundary(h)) continue;
    const auto& [ylo, yhi, xlo, xhi] = boxes[static_cast<size_t>(h)];
    exact::Enclosure box{0, std::numbers::pi};
    if (ylo > 0) box = {(std::max)(0.0, std::atan2(ylo, xhi) * (1 - 2e-15) - 1e-322), std::atan2(yhi, xlo) * (1 + 2e-15) + 1e-322};
    if (box.hi - box.lo <= 1e-9 * box.hi) {
      least_lo = (std::min)(least_lo, box.lo);
      least_hi = (std::min)(least_hi, box.hi);
    } else {
      loose.push_back({h, box});
    }
  }
  for (const Corner& k : loose) {
    if (k.box.lo > least_hi) continue;  // cannot be the smallest
    const Expr& a = t.exact_squared_length(m.edge(m.next(k.h)));
    const Expr& b = t.exact_squared_length(m.edge(k.h));
    const Expr& c = t.exact_squared_length(m.edge(m.prev(k.h)));
    const Expr x = b + c - a, h16 = Expr(4) * b * c - x * x;
    if (exact::sign(h16) <= 0) return {0, 0};  // a zero-area face: its corners are 0, 0 and π
    const exact::Enclosure e = exact::atan2_sum({{exact::sqrt(h16), x}});
    least_lo = (std::min)(least_lo, e.lo);
    least_hi = (std::min)(least_hi, e.hi);
  }
  return {least_lo, least_hi};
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

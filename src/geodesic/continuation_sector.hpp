// Where a shortest path can go on from a vertex it passes through: the angle
// bookkeeping behind the engine's pseudo-source sectors
// (engine_pseudo_sources.cpp, Engine::continuation_sector).
//
// A shortest path turns at a vertex by at least π on both sides (Mitchell,
// Mount & Papadimitriou 1987). Given a way in, the directions out are those
// at least π from it both ways round: a sector of width θ − 2π at an
// interior vertex of cone angle θ; at a boundary vertex, whose directions run
// from one boundary edge to the other over [0, θ], those at least π from the
// way in on the side they lie. This says which corners (faces) and which
// edges at the vertex meet that sector, from upper bounds of the corner
// angles and bounds of the way in: a corner or edge is left out only when it
// surely misses it.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace systole::geodesic::detail {

// Sums of angle bounds stop growing past kSumCap: beyond 2π + π they decide
// nothing (every corner lies within π of their end), and small sums keep the
// rounding of each step (≤ 2·10⁻¹⁵) far below the bounds' widening.
inline constexpr double kSumCap = 8;

// corner_hi[c]: upper bounds of the corner angles, counterclockwise, none
// above π. The way in lies in corner j at an angle in [beta_lo, beta_hi]
// from that corner's start. boundary: the corners run from the first one's
// start to the last one's end (the boundary edges); else they close up.
// Sets face[c] for each corner, and edge[e] for each edge direction: edge e
// starts corner e, and on a boundary edge m ends the last one. ahead_end and
// behind_start are scratch. Sums are formed in doubles rounded to nearest
// from bounds widened well beyond their rounding (the engine widens by
// 1e-12), and capped past kSumCap, so they stay upper bounds (a capped sum
// is still more than π).
inline void continuation_sector(const std::vector<double>& corner_hi, std::size_t j, double beta_lo, double beta_hi, bool boundary,
                                std::vector<char>& face, std::vector<char>& edge, std::vector<double>& ahead_end,
                                std::vector<double>& behind_start) {
  const std::size_t m = corner_hi.size();
  face.assign(m, 0);
  edge.assign(boundary ? m + 1 : m, 0);
  if (m == 0 || j >= m) return;
  // Upper bounds of the angles (CCW) from the way in to each corner's end
  // (ahead) and from each corner's start to the way in (behind).
  auto add = [](double s, double a) { return s > kSumCap ? s : s + a; };
  ahead_end.assign(m, 0);
  behind_start.assign(m, 0);
  ahead_end[j] = corner_hi[j] - beta_lo;
  behind_start[j] = beta_hi;
  for (std::size_t t = 1; t < m; ++t) {
    const std::size_t c = boundary ? j + t : (j + t) % m;
    if (c >= m) break;
    ahead_end[c] = add(ahead_end[(c + m - 1) % m], corner_hi[c]);
  }
  for (std::size_t t = 1; t < m; ++t) {
    if (boundary && t > j) break;
    const std::size_t c = (j + m - t) % m;
    behind_start[c] = add(behind_start[(c + 1) % m], corner_hi[c]);
  }
  const double ahead_start_j = boundary ? 0 : ahead_end[(j + m - 1) % m];  // interior: round to corner j's start
  // an upper bound of an angle: surely below π when below M_PI (< π)
  auto reaches_pi = [](double bound) { return !(bound < M_PI); };
  for (std::size_t c = 0; c < m; ++c) {
    const double ahead_start = c == j ? ahead_start_j : ahead_end[(c + m - 1) % m];
    if (c == j) {
      // its part ahead of the way in, or its part behind
      face[c] = reaches_pi(ahead_end[j]) || reaches_pi(behind_start[j]);
      edge[c] = !boundary && reaches_pi(ahead_start) && reaches_pi(behind_start[j]);
    } else if (boundary) {
      face[c] = c > j ? reaches_pi(ahead_end[c]) : reaches_pi(behind_start[c]);
      edge[c] = c > j ? reaches_pi(ahead_start) : reaches_pi(behind_start[c]);
    } else {
      face[c] = reaches_pi(ahead_end[c]) && reaches_pi(behind_start[c]);
      edge[c] = reaches_pi(ahead_start) && reaches_pi(behind_start[c]);
    }
  }
  if (boundary) edge[m] = reaches_pi(ahead_end[m - 1]);  // the last direction, ahead of the way in
}

// Within corner c, the directions continuation_sector's sums allow: at
// angles in [lo, hi] from the corner's start (lo at most, hi at least every
// allowed angle's; lo = 0 and hi = +inf where no bound is known). A
// shortest path from the vertex through the corner leaves along one of them,
// so only the part of the opposite edge they reach carries one (the engine's
// spawned windows cover that part alone). Call after continuation_sector
// with its j, boundary, ahead_end and behind_start. At an interior vertex a
// direction in the way in's own corner is within π of it one way round, so
// that corner (kept only by the bounds' slack) gets no bound.
struct CornerDirections {
  double lo, hi;
};
inline CornerDirections sector_in_corner(std::size_t c, std::size_t j, bool boundary, const std::vector<double>& ahead_end,
                                         const std::vector<double>& behind_start) {
  const std::size_t m = ahead_end.size();
  CornerDirections r{0, HUGE_VAL};
  if (c == j || c >= m) return r;
  // M_PI is below π, and the margin covers the subtraction's rounding: lo
  // stays below, hi above. A capped sum bounds nothing (and needs not: lo
  // would be below 0, hi past the corner).
  const bool ahead = boundary ? c > j : true, behind = boundary ? c < j : true;
  if (ahead) {
    const double start = ahead_end[(c + m - 1) % m];  // from the way in to corner c's start, CCW
    if (start <= kSumCap) r.lo = (std::max)(0.0, M_PI - start - 1e-12);
  }
  if (behind && behind_start[c] <= kSumCap) r.hi = behind_start[c] - M_PI + 1e-12;
  return r;
}

}  // namespace systole::geodesic::detail

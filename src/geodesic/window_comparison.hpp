// The window arithmetic of the geodesic engine (engine.hpp) that
// stands on its own: a window's values, its distance function along its
// edge, and the test of one window beating another on a segment of the edge
// (the list rules' domination and trimming), for any number type — doubles
// (fast mode), the engine's double intervals (exact mode, the FPU rounding
// upward), exact expressions.
//
// Frames: a window lies on an edge of squared length L2, in the frame that
// puts the edge's ends at (0, 0) and (L2, 0) (the plane scaled by √L2); its
// source image S = (sx, sy) lies below the axis, its interval is [p0, p1]
// (parameters along the edge), σ is the distance at S. Its distance at the
// point of parameter t is σ + |S − (t·L2, 0)| / √L2.
#pragma once

#include <cmath>
#include <type_traits>

#include "engine_interval.hpp"

namespace systole::geodesic::detail {

// Squares and quotients by squared lengths (> 0), for any number type; the
// engine's intervals use the sign-aware inline versions (engine_interval.hpp).
template <class U>
U squared(const U& x) {
  return x * x;
}
inline Interval squared(const Interval& x) {
  return square(x);
}
template <class U>
U div_positive(const U& a, const U& b) {
  return a / b;
}
inline Interval div_positive(const Interval& a, const Interval& b) {
  return over_positive(a, b);
}
// a·b where b > 0 is known (apex heights, squared lengths)
template <class U>
U times_pos(const U& a, const U& b) {
  return a * b;
}
inline Interval times_pos(const Interval& a, const Interval& b) {
  return times_by_positive(a, b);
}

// |(dx, dy)| in true length for (dx, dy) in a frame scaled by √L2 (every
// frame of the engine: engine.hpp, Geo), in any number type:
// √((dx² + dy²)/L2); exact-mode intervals fused (engine_interval.hpp),
// doubles clamped at 0.
template <class U>
U frame_length(const U& dx, const U& dy, const U& L2) {
  return sqrt(div_positive(squared(dx) + squared(dy), L2));  // exact::sqrt or the balls' sqrt
}
inline double frame_length(double dx, double dy, double L2) {
  const double q = (dx * dx + dy * dy) / L2;
  return std::sqrt(q > 0 ? q : 0);
}
inline Interval frame_length(const Interval& dx, const Interval& dy, const Interval& L2) {
  return length_over(dx, dy, L2);
}
// The same from inv = 1/L2 (an enclosure of it for intervals): products
// instead of quotients.
template <class U>
U frame_length_times(const U& dx, const U& dy, const U& inv) {
  return sqrt((squared(dx) + squared(dy)) * inv);
}
inline double frame_length_times(double dx, double dy, double inv) {
  const double q = (dx * dx + dy * dy) * inv;
  return std::sqrt(q > 0 ? q : 0);
}
inline Interval frame_length_times(const Interval& dx, const Interval& dy, const Interval& inv) {
  return length_times(dx, dy, inv);
}
// 1/L2 for L2 > 0 in any number type (an enclosure for intervals).
template <class U>
U reciprocal(const U& L2) {
  return U(1) / L2;
}
inline Interval reciprocal(const Interval& L2) {
  return reciprocal_positive(L2);
}

// Exact mode keeps the source image S also as a disc: rotating a box (two
// coordinate intervals) from frame to frame over-covers it by up to √2 per
// step (the wrapping effect), which compounded to relative widths of 1e-7
// on S over a few hundred windows; a rotated disc is a disc, so its radius
// grows only by rounding. The boxes sx, sy always contain the disc.
struct NoDisc {};
struct Disc {
  double cx = 0, cy = 0, r = -1;  // S ∈ disc((cx, cy), r) when r ≥ 0; r < 0: use the box
};
template <class U>
struct WindowValues {
  U sx, sy, p0, p1, sigma;
  [[no_unique_address]] std::conditional_t<std::is_same_v<U, Interval>, Disc, NoDisc> disc{};
};

// The window's distance at the axis point X = t·L2: σ + |S − (X, 0)| in
// true length; distance_at takes the parameter t.
template <class U>
U distance_at_x(const WindowValues<U>& w, const U& X, const U& L2) {
  return w.sigma + frame_length(w.sx - X, w.sy, L2);
}
template <class U>
U distance_at(const WindowValues<U>& w, const U& t, const U& L2) {
  return distance_at_x(w, times_pos(t, L2), L2);
}

// Two windows on one edge (frame of the edge, points X = t·L2 on the axis):
// d_i(X) = σ_i + |S_i - X| / √L2. f = d_1 - d_2 vanishes only where
// |S_1 - X| - |S_2 - X| = k with k² = (σ_2 - σ_1)²·L2; squaring twice turns
// that into a quadratic Q(X) = A X² + B X + C (every zero of f is a root of
// Q). So if f > 0 at both ends of an interval, f > 0 on the whole interval
// unless Q has two distinct roots inside it — decided by signs only.
template <class U>
struct Bisector {
  U A, B, C;
};
template <class U>
Bisector<U> bisector_quadratic(const WindowValues<U>& w1, const WindowValues<U>& w2, const U& L2) {
  // Squares as squares (the intervals' inline, sign-aware square).
  U k2 = times_pos(squared(w2.sigma - w1.sigma), L2);
  U alpha = U(-2) * (w1.sx - w2.sx);
  U beta = squared(w1.sx) + squared(w1.sy) - squared(w2.sx) - squared(w2.sy) - k2;
  U four_k2 = U(4) * k2;
  return {squared(alpha) - four_k2, U(2) * alpha * beta + U(2) * four_k2 * w2.sx,
          squared(beta) - four_k2 * (squared(w2.sx) + squared(w2.sy))};
}

// Whether window b is strictly shorter than window a on [ta, tb] (the caller
// has made sure it lies within both intervals), on an edge of squared length
// L2 and length len. same_root: both descend from the same spawn, so have
// the same σ. sure(x): the sign of x where the number type settles it, else
// 2; an unsettled sign means "no" (no pruning), never a guess.
template <class U, class Sure>
bool beaten_on(const WindowValues<U>& a, const WindowValues<U>& b, bool same_root, const U& ta, const U& tb, const U& L2, const U& len,
               Sure&& sure) {
  const WindowValues<U>& w1 = a;
  const WindowValues<U>& w2 = b;
  auto pos = [&](const U& x) { return sure(x) == 1; };
  if (same_root) {
    // Same σ: compare squared distances (no radical); the bisector is a
    // line, which meets the edge once at most, so both ends suffice.
    auto sq_diff = [&](const U& t) {
      const U x = times_pos(t, L2);
      U dx1 = w1.sx - x, dx2 = w2.sx - x;
      return squared(dx1) + squared(w1.sy) - squared(dx2) - squared(w2.sy);
    };
    return pos(sq_diff(ta)) && pos(sq_diff(tb));
  }
  const U xa = times_pos(ta, L2), xb = times_pos(tb, L2);
  const U d1a = distance_at_x(w1, xa, L2), d2a = distance_at_x(w2, xa, L2);
  if (!pos(d1a - d2a)) return false;
  const U d1b = distance_at_x(w1, xb, L2), d2b = distance_at_x(w2, xb, L2);
  if (!pos(d1b - d2b)) return false;
  // f = d_1 − d_2 > 0 at both ends. Two cheap sufficient tests come before
  // the quadratic below (costly in intervals, and blind where its roots are
  // spurious, from the squarings: a window longer throughout by far can
  // still have two roots of Q on the segment). First: a's least distance on
  // [ta, tb] exceeds b's greatest, which is at an end (b's distance is
  // convex); a's least is at an end when the foot of its image is outside
  // the segment, else the distance to the edge's line.
  {
    const U low1 = sure(w1.sx - xa) == -1 ? d1a : sure(w1.sx - xb) == 1 ? d1b : w1.sigma + frame_length(U(0), w1.sy, L2);
    if (pos(low1 - d2a) && pos(low1 - d2b)) return true;
    // The slopes along the edge, in true length: d_i' = (X − sx_i)/|S_i − X|
    // ∈ [−1, 1], increasing (d_i is convex), so f' = d_1' − d_2' lies in
    // [m_lo, m_hi] = [d_1'(ta) − d_2'(tb), d_1'(tb) − d_2'(ta)] on [ta, tb].
    // With f(ta), f(tb) > 0: f' ≥ 0 or f' ≤ 0 throughout gives f > 0; else f
    // lies above the lines of slopes m_lo < 0 from ta and m_hi > 0 from tb,
    // whose meeting point is above 0 when f(ta)·m_hi − f(tb)·m_lo > −D·m_hi·m_lo
    // (D the segment's true length). Cheaper than the quadratic, and it
    // settles nearly every case first.
    auto slope = [&](const U& x, const WindowValues<U>& w, const U& d) { return (x - w.sx) / times_pos(d - w.sigma, len); };
    const U m_lo = slope(xa, w1, d1a) - slope(xb, w2, d2b), m_hi = slope(xb, w1, d1b) - slope(xa, w2, d2a);
    const int lo = sure(m_lo), hi = sure(m_hi);
    if (lo == 0 || lo == 1 || hi == 0 || hi == -1) return true;
    const U D = times_pos(tb - ta, len);
    if (pos((d1a - d2a) * m_hi - (d1b - d2b) * m_lo + D * m_hi * m_lo)) return true;
  }
  // Else beaten throughout unless Q has two roots strictly inside.
  const Bisector<U> q = bisector_quadratic(w1, w2, L2);
  const int sA = sure(q.A);
  if (sA == 2) return false;
  if (sA == 0) {
    int sB = sure(q.B), sC = sure(q.C);
    return (sB == 1 || sB == -1) || (sC == 1 || sC == -1);  // Q not identically zero: one root at most
  }
  auto signed_sure = [&](const U& x) {
    int s = sure(x);
    return s == 2 ? 2 : sA * s;
  };
  auto at_most_zero = [](int s) { return s == 0 || s == -1; };
  auto at_least_zero = [](int s) { return s == 0 || s == 1; };
  if (at_most_zero(signed_sure((q.A * xa + q.B) * xa + q.C))) return true;
  if (at_most_zero(signed_sure((q.A * xb + q.B) * xb + q.C))) return true;
  if (at_most_zero(sure(q.B * q.B - U(4) * q.A * q.C))) return true;
  // Two real roots, Q of the sign of A at both ends: both inside iff the vertex is.
  if (at_least_zero(signed_sure(U(2) * q.A * xa + q.B))) return true;
  if (at_most_zero(signed_sure(U(2) * q.A * xb + q.B))) return true;
  return false;
}

}  // namespace systole::geodesic::detail

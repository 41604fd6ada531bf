// Exact mode's double intervals, as the geodesic engine uses them.
//
// The engine does not switch the rounding mode per operation (as CGAL's
// unprotected intervals do not; switching costs more than the arithmetic): it works with the
// FPU rounding upward for a whole solve (RoundUpward), and every step that
// leaves the intervals — balls, expressions, conversions from expressions,
// user callbacks — goes back to rounding to nearest (ToNearest). Both are RAII
// guards, so exceptions restore the mode.
//
// With the FPU rounding upward, a rounded double result is an upper bound of
// the exact one and −((−a)·b) a lower bound of a·b. The helpers below use that
// for the operands whose signs the engine knows (squared lengths are > 0,
// squares ≥ 0): CGAL's general operators branch on both operands' signs and
// are not inlined, and the engine's geometry is mostly such operations.
#pragma once

#include <CGAL/Interval_nt.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "../exact/upward_interval.hpp"

namespace systole::geodesic::detail {

using Interval = CGAL::Interval_nt<false>;

struct ToNearest {
  CGAL::Protect_FPU_rounding<true> guard{CGAL_FE_TONEAREST};
};
struct RoundUpward {
  CGAL::Protect_FPU_rounding<true> guard{CGAL_FE_UPWARD};
};

using exact::detail::sqrt_up;  // (the FPU rounding upward)

// x² (tighter than x·x, which does not know both factors are the same).
inline Interval square(const Interval& x) {
  return exact::detail::square_up(x);
}

// s·x for a double s.
inline Interval scale(double s, const Interval& x) {
  if (s >= 0) return Interval(-((-x.inf()) * s), x.sup() * s);
  return Interval(-((-s) * x.sup()), s * x.inf());
}

// a·b for b ≥ 0 (b.inf() ≥ 0) and a of any sign: each end from one product
// (the engine's apex heights and squared lengths are such b).
inline Interval times_by_positive(const Interval& a, const Interval& b) {
  return exact::detail::times_positive_up(a, b);
}

// a / b for b > 0 (b.inf() > 0: the engine's squared lengths).
inline Interval over_positive(const Interval& a, const Interval& b) {
  const double lo = a.inf() >= 0 ? -((-a.inf()) / b.sup()) : -((-a.inf()) / b.inf());
  const double hi = a.sup() >= 0 ? a.sup() / b.inf() : a.sup() / b.sup();
  return Interval(lo, hi);
}

// √((dx² + dy²)·k) for a factor k > 0, fused: the squares' ends from |dx|
// and |dy| (no sign cases for the sum), one scaling per end, one root per
// end. up(S) is S·k rounded up with k's upper end; down(N), for N ≤ 0 an
// upper bound of −S, is N·k rounded up with k's lower end (so −down(N) is a
// lower bound of S·k).
template <class Up, class Down>
Interval scaled_length(const Interval& dx, const Interval& dy, Up&& up, Down&& down) {
  auto abs_ends = [](const Interval& x, double& lo, double& hi) {
    if (x.inf() >= 0)
      lo = x.inf(), hi = x.sup();
    else if (x.sup() <= 0)
      lo = -x.sup(), hi = -x.inf();
    else
      lo = 0, hi = (std::max)(-x.inf(), x.sup());
  };
  double xl, xh, yl, yh;
  abs_ends(dx, xl, xh);
  abs_ends(dy, yl, yh);
  const double hi = std::sqrt(up(xh * xh + yh * yh));  // every step rounded up
  // lower end: each step rounded down by negation, then the root's predecessor
  const double q = -down((-xl) * xl + (-yl) * yl);
  if (!(hi >= 0)) return Interval(0, std::numeric_limits<double>::infinity());  // NaN: no information
  if (!(q > 0)) return Interval(0, hi);
  const double r = std::sqrt(q);
  return Interval(std::bit_cast<double>(std::bit_cast<std::uint64_t>(r) - 1), hi);
}
// √((dx² + dy²)/L2) for L2 > 0.
inline Interval length_over(const Interval& dx, const Interval& dy, const Interval& L2) {
  return scaled_length(
      dx, dy, [&](double x) { return x / L2.inf(); }, [&](double n) { return n / L2.sup(); });
}
// The same from an enclosure inv of 1/L2 (inv.inf() > 0): products instead
// of quotients (the quotient's latency is on the path of every distance the
// engine forms).
inline Interval length_times(const Interval& dx, const Interval& dy, const Interval& inv) {
  return scaled_length(
      dx, dy, [&](double x) { return x * inv.sup(); }, [&](double n) { return n * inv.inf(); });
}
// An enclosure of 1/L2 for L2 > 0 (the FPU rounding upward: the lower end through a negation).
inline Interval reciprocal_positive(const Interval& L2) {
  return Interval(-((-1.0) / L2.sup()), 1.0 / L2.inf());
}

}  // namespace systole::geodesic::detail

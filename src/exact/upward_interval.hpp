// Double-interval operations while the FPU rounds upward (internal; shared by
// the curvature classification and the geodesic engine, which both run
// stretches of interval arithmetic with the rounding upward): √, and the
// products whose operand signs the caller knows. With the rounding upward a
// rounded result is an upper bound of the exact one and −((−a)·b) a lower
// bound of a·b; CGAL's general operators branch on both operands' signs and
// are not inlined.
#pragma once

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace systole::exact::detail {

// √x: the upper end is the upward-rounded root, the lower end the double just
// below it (below the true root unless that is the double itself; one ulp
// looser than the best). CGAL's sqrt switches the rounding mode twice per call
// to round the lower end down unless built for AVX-512, which we cannot assume.
// Only valid with the FPU rounding upward.
inline CGAL::Interval_nt<false> sqrt_up(const CGAL::Interval_nt<false>& x) {
  using I = CGAL::Interval_nt<false>;
  if (!(x.sup() >= 0)) return I(0, std::numeric_limits<double>::infinity());  // NaN: no information
  const double hi = std::sqrt(x.sup());
  if (!(x.inf() > 0)) return I(0, hi);
  const double r = std::sqrt(x.inf());  // > 0: its predecessor is one less in the bits
  return I(std::bit_cast<double>(std::bit_cast<std::uint64_t>(r) - 1), hi);
}

// x² (tighter than x·x, which does not know both factors are the same).
inline CGAL::Interval_nt<false> square_up(const CGAL::Interval_nt<false>& x) {
  double lo, hi;
  if (x.inf() >= 0) {
    lo = x.inf(), hi = x.sup();
  } else if (x.sup() <= 0) {
    lo = -x.sup(), hi = -x.inf();
  } else {
    lo = 0, hi = (std::max)(-x.inf(), x.sup());
  }
  return CGAL::Interval_nt<false>(-((-lo) * lo), hi * hi);
}

// a·b for b ≥ 0 (b.inf() ≥ 0) and a of any sign: each end from one product.
inline CGAL::Interval_nt<false> times_positive_up(const CGAL::Interval_nt<false>& a, const CGAL::Interval_nt<false>& b) {
  const double lo = a.inf() >= 0 ? -((-a.inf()) * b.inf()) : -((-a.inf()) * b.sup());
  const double hi = a.sup() >= 0 ? a.sup() * b.sup() : a.sup() * b.inf();
  return CGAL::Interval_nt<false>(lo, hi);
}

}  // namespace systole::exact::detail

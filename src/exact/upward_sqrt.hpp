// √ of a double interval while the FPU rounds upward (internal; shared by the
// curvature classification and the geodesic engine, which both run stretches
// of interval arithmetic with the rounding upward).
#pragma once

#include <CGAL/Interval_nt.h>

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

}  // namespace systole::exact::detail

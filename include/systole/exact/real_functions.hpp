// Certified enclosures of transcendental functions of exact values (Arb).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "systole/exact/expr.hpp"

namespace systole::exact {

/// Certified double bounds [lo, hi].
struct Enclosure {
  double lo = 0, hi = 0;
  double mid() const { return 0.5 * (lo + hi); }
};

/// Enclosure of x itself, at least `bits` of relative accuracy when possible.
Enclosure enclose(const Expr& x, long bits = 80);

/// Σ atan2(y_k, x_k) (radians), certified; none of the (x_k, y_k) may be (0, 0).
Enclosure atan2_sum(const std::vector<std::pair<Expr, Expr>>& yx);

/// Σ atan2(y_k, x_k) / π to `digits` correct digits (Arb's convention).
std::string atan2_sum_over_pi(const std::vector<std::pair<Expr, Expr>>& yx, int digits);

}  // namespace systole::exact

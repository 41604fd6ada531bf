// Positions over one common denominator, as integer vectors (internal).
//
// Rational arithmetic pays a gcd per operation; scaled to integers over one
// denominator D, the exact tests on positions (coplanarity, orientation,
// squared distances) are integer arithmetic, and scaling by the positive
// constant D changes no sign, direction or ratio. Shared by the star tests
// of the curvature classification and the squared edge lengths of an
// embedded surface.
#pragma once
#include <array>
#include <optional>
#include <vector>

#include "systole/geometry/surface.hpp"

namespace systole::geometry::detail {

__extension__ typedef __int128 Int128;  // GCC/Clang; exact for |values| < 2^127

struct ScaledCoordinates {
  /// Every scaled coordinate is below 2^61 in magnitude: `narrow` holds them
  /// (differences stay below 2^62 and sums of three squares of them below
  /// 2^127; tests of higher degree bound their own differences); else `wide`.
  bool small = true;
  mpz_class denominator = 1;  ///< D > 0: position = coordinate / D
  std::vector<std::array<Int128, 3>> narrow;
  std::vector<std::array<mpz_class, 3>> wide;
};

/// The positions of `which` (all of them when null), in that order, over
/// their least common denominator. With max_denominator_bits, nullopt when
/// that denominator is longer (positions with many unrelated denominators:
/// the lcm grows with their number, file coordinates are decimals).
std::optional<ScaledCoordinates> scale_to_integers(const std::vector<Point3>& positions, const std::vector<Index>* which = nullptr,
                                                   std::size_t max_denominator_bits = static_cast<std::size_t>(-1));

/// x as a GMP integer.
void set_mpz(mpz_class& out, Int128 x);

/// |a - b|² of two scaled positions of one ScaledCoordinates, exact: an
/// integer, over D².
void squared_distance_scaled(const ScaledCoordinates& sc, size_t a, size_t b, mpz_class& out);

}  // namespace systole::geometry::detail

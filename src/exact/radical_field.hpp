// Formal arithmetic in Q(√g_1, ..., √g_k) for a few positive integers g_j:
// an element is Σ_S c_S·√g_S over subsets S (√g_S = Π_{j∈S} √g_j, the
// positive roots), c_S rational, and products reduce √g_j² = g_j. Every
// operation is an identity of real numbers, so an element whose
// coefficients all cancel is exactly zero — whether or not the √g_S are
// linearly independent. (They are when no product of generators is a
// square; the coprime base of expr_multiquadratic.cpp makes sure of it, at a
// cost this class avoids: it proves zeros only, and a caller treats "not
// shown zero" as "ask the general test".) Radicands are registered as they
// come: equal ones, and ones whose product with a generator is a square,
// share that generator, so the subdivided faces of one flat triangle (equal
// areas) give one √.
//
// The geodesic engine's orientation ties (a window's boundary ray through a
// vertex meeting the next apex exactly, on subdivided meshes) are elements
// of Q(√h_f) for the two or three faces their unfolding crosses: proving them
// here costs a few dozen rational operations instead of an expression graph
// and the general field test (280K instructions a tie on the 208K subdivided
// armadillo, a fifth of the exact mode's work).
#pragma once
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "systole/exact/rational.hpp"

namespace systole::exact::detail {

class RadicalField {
 public:
  using Mask = std::uint32_t;
  // Terms sorted by subset, no zero coefficient.
  struct Elem {
    std::vector<std::pair<Mask, Rational>> t;
    bool is_zero() const { return t.empty(); }
  };

  explicit RadicalField(std::size_t max_generators = 8) : max_(max_generators) {}

  static Elem rational(const Rational& q);
  /// √q for a rational q ≥ 0; nullopt when q < 0 or a new generator would
  /// exceed the limit.
  std::optional<Elem> sqrt(const Rational& q);

  static Elem add(const Elem& a, const Elem& b);
  static Elem sub(const Elem& a, const Elem& b);
  static Elem scale(const Elem& a, const Rational& q);
  Elem mul(const Elem& a, const Elem& b) const;

  const std::vector<mpz_class>& generators() const { return gens_; }

 private:
  std::size_t max_;
  std::vector<mpz_class> gens_;
};

}  // namespace systole::exact::detail

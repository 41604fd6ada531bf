// Formal arithmetic in Q(√r_1, ..., √r_n) for a few positive integer
// radicands given up front, with integer coefficients only: an element is
// Σ_S c_S·√g_S over subsets S of generators g_j (√g_S = Π_{j∈S} √g_j, the
// positive roots), and products reduce √g_j² = g_j. Every operation is an
// identity of real numbers, so an element whose coefficients all cancel is
// exactly zero — whether or not the √g_S are linearly independent. (They
// are when no product of generators is a square; the coprime base of
// expr_multiquadratic.cpp makes sure of it, at a cost this class avoids: it
// proves zeros only, and a caller treats "not shown zero" as "ask the
// general test".)
//
// Radicands of one square class (r_i·r_k a square: the subdivided faces of
// one flat triangle have equal areas) share one generator, their gcd g, and
// each is c²·g with an integer c, so √r_i = c·√g stays integral; perfect
// squares are integers.
//
// The geodesic engine's ties on subdivided meshes (a window's boundary ray
// through a vertex meeting the next apex exactly; two windows reaching a
// vertex equally far) are elements of Q(√h_f) for the few faces their
// unfoldings cross: proving them here costs a few dozen integer operations
// instead of an expression graph and the general field test (hundreds of
// thousands of instructions a tie, on meshes where such ties are a large
// share of the exact mode's work).
#pragma once
#include <gmpxx.h>

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace systole::exact::detail {

/// Formal multiquadratic terms Σ c_S·√b_S, sorted by subset S (a bit mask).
using Terms = std::vector<std::pair<std::uint32_t, mpz_class>>;
/// Their product over the base b: every pair of terms multiplied, √b_j²
/// reduced to b_j, equal subsets combined, zero coefficients dropped.
/// Shared by RadicalField and the general field test (expr_multiquadratic.cpp).
Terms multiply_terms(const Terms& a, const Terms& b, const std::vector<mpz_class>& base);

class RadicalField {
 public:
  using Mask = std::uint32_t;
  // Terms sorted by subset, no zero coefficient.
  struct Elem {
    Terms t;
    bool is_zero() const { return t.empty(); }
  };

  /// The field of the square roots of these positive integers; nullopt if
  /// one is not positive or they need more than max_generators generators.
  static std::optional<RadicalField> of(const std::vector<mpz_class>& radicands, std::size_t max_generators = 8);

  /// √r_i of the i-th radicand given.
  const Elem& root(std::size_t i) const { return roots_[i]; }
  const std::vector<mpz_class>& generators() const { return gens_; }

  static Elem integer(const mpz_class& c);
  static Elem add(const Elem& a, const Elem& b);
  static Elem sub(const Elem& a, const Elem& b);
  static Elem scale(const Elem& a, const mpz_class& k);
  /// a·b; past max_products term products (elements of hundreds of terms:
  /// deep unfoldings over many generators) it gives up: the result is
  /// empty and overflowed() is set, after which no zero may be claimed.
  Elem mul(const Elem& a, const Elem& b) const;
  bool overflowed() const { return overflow_; }
  static constexpr std::size_t kMaxProducts = 4096;

 private:
  std::vector<mpz_class> gens_;
  std::vector<Elem> roots_;
  mutable bool overflow_ = false;
};

}  // namespace systole::exact::detail

// Combinatorial integers (normal coordinates, homology vectors, counts):
// 64-bit while they fit, promoted to GMP on overflow. They never wrap
// (DESIGN.md, Numbers §7).
#pragma once
#include <gmpxx.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace systole::exact {

class Integer {
 public:
  Integer() = default;
  Integer(std::int64_t v) : small_(v) {}  // NOLINT: implicit by design
  explicit Integer(const mpz_class& v);

  bool is_small() const { return !big_; }
  /// The value as int64 if it fits.
  std::optional<std::int64_t> to_int64() const;
  mpz_class to_mpz() const;
  std::string to_string() const;
  int sign() const;

  Integer& operator+=(const Integer& o);
  Integer& operator-=(const Integer& o);
  Integer& operator*=(const Integer& o);
  friend Integer operator+(Integer a, const Integer& b) { return a += b; }
  friend Integer operator-(Integer a, const Integer& b) { return a -= b; }
  friend Integer operator*(Integer a, const Integer& b) { return a *= b; }
  Integer operator-() const;
  /// Exact half; throws std::logic_error if the value is odd (callers use it
  /// where parity is an invariant, e.g. corner coordinates of normal curves).
  Integer half() const;
  /// Residue in [0, m) for m > 0.
  std::int64_t mod(std::int64_t m) const;
  /// Number of bits of |value| (0 for zero).
  std::size_t bit_length() const;
  friend bool operator==(const Integer& a, const Integer& b);
  friend bool operator<(const Integer& a, const Integer& b);
  friend bool operator!=(const Integer& a, const Integer& b) { return !(a == b); }
  friend bool operator>(const Integer& a, const Integer& b) { return b < a; }
  friend bool operator<=(const Integer& a, const Integer& b) { return !(b < a); }
  friend bool operator>=(const Integer& a, const Integer& b) { return !(a < b); }

 private:
  void normalize();  // demote to 64 bits when the value fits again
  std::int64_t small_ = 0;
  std::optional<mpz_class> big_;
};

}  // namespace systole::exact

// Certified high-precision balls (Arb) with value semantics, for numeric
// replays of exact constructions: where a double interval has grown loose,
// the same formulas evaluated in balls give a tight certified enclosure
// without building an expression graph (DESIGN.md, Numbers §3).
#pragma once
#include <arb.h>

#include <string>

#include "systole/exact/expr.hpp"
#include "systole/exact/real_functions.hpp"

namespace systole::exact {

/// Outward-rounded double bounds of an Arb ball.
Enclosure bounds_of(const arb_t b);

class Ball {
 public:
  /// Working precision (bits) of the arithmetic below.
  static constexpr slong kPrecision = 192;

  Ball() { arb_init(b_); }
  Ball(int k) {  // NOLINT: integer constants in templated formulas
    arb_init(b_);
    arb_set_si(b_, k);
  }
  /// An enclosure of x at kPrecision bits.
  explicit Ball(const Expr& x);
  Ball(const Ball& o) {
    arb_init(b_);
    arb_set(b_, o.b_);
  }
  Ball(Ball&& o) noexcept {
    arb_init(b_);
    arb_swap(b_, o.b_);
  }
  Ball& operator=(const Ball& o) {
    arb_set(b_, o.b_);
    return *this;
  }
  Ball& operator=(Ball&& o) noexcept {
    arb_swap(b_, o.b_);
    return *this;
  }
  ~Ball() { arb_clear(b_); }

  friend Ball operator+(const Ball& a, const Ball& b) { return op(arb_add, a, b); }
  friend Ball operator-(const Ball& a, const Ball& b) { return op(arb_sub, a, b); }
  friend Ball operator*(const Ball& a, const Ball& b) { return op(arb_mul, a, b); }
  friend Ball operator/(const Ball& a, const Ball& b) { return op(arb_div, a, b); }
  friend Ball operator-(const Ball& a) {
    Ball r;
    arb_neg(r.b_, a.b_);
    return r;
  }
  friend Ball sqrt(const Ball& a) {
    Ball r;
    arb_sqrtpos(r.b_, a.b_, kPrecision);
    return r;
  }
  /// Relative accuracy in bits (Arb's measure; large when exact).
  slong accuracy_bits() const { return arb_rel_accuracy_bits(b_); }
  bool finite() const { return arb_is_finite(b_) != 0; }
  /// 1 or -1 when the ball excludes 0, else 2 (undecided).
  int sign() const { return arb_is_positive(b_) ? 1 : arb_is_negative(b_) ? -1 : 2; }
  /// Outward-rounded double bounds.
  Enclosure bounds() const { return bounds_of(b_); }
  /// `digits` correct significant digits, as Expr::decimal prints them, or ""
  /// when the ball is not accurate enough for them.
  std::string decimal(int digits) const;

 private:
  template <class F>
  static Ball op(F f, const Ball& a, const Ball& b) {
    Ball r;
    f(r.b_, a.b_, b.b_, kPrecision);
    return r;
  }
  arb_t b_;
};

}  // namespace systole::exact

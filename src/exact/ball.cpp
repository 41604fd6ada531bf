#include "ball.hpp"

#include <cmath>

#include "expr_arb.hpp"

namespace systole::exact {

Ball::Ball(const Expr& x) {
  arb_init(b_);
  arb_set(b_, detail::eval_arb(x.node(), kPrecision));
}

std::string Ball::decimal(int digits) const {
  if (digits < 1) digits = 1;
  // The accuracy Expr::decimal asks for, so both print the same digits.
  const slong want = static_cast<slong>(std::ceil(digits * 3.3219280948873623)) + 16;
  if (!(arb_is_exact(b_) || arb_rel_accuracy_bits(b_) >= want)) return "";
  char* s = arb_get_str(b_, digits, ARB_STR_NO_RADIUS);
  std::string out(s);
  flint_free(s);
  return out;
}

Enclosure bounds_of(const arb_t b) {
  arf_t t;
  arf_init(t);
  arb_get_lbound_arf(t, b, 64);
  double lo = arf_get_d(t, ARF_RND_FLOOR);
  arb_get_ubound_arf(t, b, 64);
  double hi = arf_get_d(t, ARF_RND_CEIL);
  arf_clear(t);
  return {lo, hi};
}

}  // namespace systole::exact

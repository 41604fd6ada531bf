#include "systole/exact/real_functions.hpp"

#include "ball.hpp"

#include <cmath>

#include "expr_arb.hpp"
#include "systole/errors.hpp"

namespace systole::exact {

namespace {

// Arb ball of Σ atan2 at precision prec (result in `out`).
void sum_atan2(arb_t out, const std::vector<std::pair<Expr, Expr>>& yx, slong prec) {
  arb_zero(out);
  arb_t t;
  arb_init(t);
  for (const auto& [y, x] : yx) {
    slong p = prec + static_cast<slong>((std::max)(x.depth(), y.depth()) / 8);
    arb_atan2(t, detail::eval_arb(y.node(), p), detail::eval_arb(x.node(), p), prec);
    arb_add(out, out, t, prec);
  }
  arb_clear(t);
}
}  // namespace

Enclosure enclose(const Expr& x, long bits) {
  for (slong prec = bits + x.depth() / 8; prec < (1L << 20); prec *= 2) {
    const arb_struct* b = detail::eval_arb(x.node(), prec);
    if (arb_rel_accuracy_bits(b) >= bits || arb_is_exact(b) || prec > 16 * (bits + x.depth() / 8)) return bounds_of(b);
  }
  return {x.lo(), x.hi()};
}

Enclosure atan2_sum(const std::vector<std::pair<Expr, Expr>>& yx) {
  arb_t s;
  arb_init(s);
  sum_atan2(s, yx, 96);
  Enclosure e = bounds_of(s);
  arb_clear(s);
  return e;
}

std::string atan2_sum_over_pi(const std::vector<std::pair<Expr, Expr>>& yx, int digits) {
  slong want = static_cast<slong>(digits * 3.33) + 16;
  arb_t s, pi;
  arb_init(s);
  arb_init(pi);
  std::string out;
  for (slong prec = want + 32; prec < (1L << 20); prec *= 2) {
    sum_atan2(s, yx, prec);
    arb_const_pi(pi, prec);
    arb_div(s, s, pi, prec);
    if (arb_rel_accuracy_bits(s) >= want) {
      char* c = arb_get_str(s, digits, ARB_STR_NO_RADIUS);
      out = c;
      flint_free(c);
      break;
    }
  }
  arb_clear(s);
  arb_clear(pi);
  if (out.empty()) throw NumericLimit("could not print the angle to the requested digits");
  return out;
}

}  // namespace systole::exact

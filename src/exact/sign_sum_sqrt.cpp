#include "systole/exact/predicates.hpp"

namespace systole::exact {

int sign_sum_sqrt(const Expr& a, const Expr& p, const Expr& b, const Expr& q) {
  int ta = sign(p) > 0 ? sign(a) : 0;
  int tb = sign(q) > 0 ? sign(b) : 0;
  if (ta == 0) return tb;
  if (tb == 0 || ta == tb) return ta;
  // Opposite signs: |a|√p vs |b|√q, compared by their squares.
  return ta * sign(a * a * p - b * b * q);
}

}  // namespace systole::exact

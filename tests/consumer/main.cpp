// Uses the installed library: a flat torus built in code, its exact area.
#include <systole/builtin/surfaces.hpp>
#include <systole/exact/predicates.hpp>
#include <systole/io/input.hpp>

#include <iostream>

int main() {
  using namespace systole;
  auto surface = io::to_surface(builtin::make("flat-torus", {{"basis", "1,0;1/2,sqrt(3)/2"}}).input);
  exact::Expr area = surface.total_area();
  bool ok = exact::compare(area, exact::sqrt(exact::Expr(3)) / exact::Expr(2)) == 0;
  std::cout << "area " << area.decimal(20) << (ok ? " ok" : " WRONG") << "\n";
  return ok ? 0 : 1;
}

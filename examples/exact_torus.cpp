// Example: a hexagonal flat torus given intrinsically, its exact area and the
// exact flatness of its single vertex; then an exact tie between two
// different expressions of the same number.
#include <iostream>

#include "systole/builtin/surfaces.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geometry/angles.hpp"

int main() {
  using namespace systole;
  using exact::Expr;
  geometry::Surface torus = io::to_surface(builtin::make("flat-torus", {{"basis", "1,0;1/2,sqrt(3)/2"}}).input);
  Expr area = torus.total_area();
  std::cout << "area = " << area.to_string() << " = " << area.decimal(30) << "\n";
  std::cout << "vertex 0 is " << (geometry::classify_vertex(torus, 0) == geometry::Curvature::kFlat ? "flat" : "curved")
            << ", cone angle = " << geometry::cone_angle_over_pi(torus, 0, 20) << " pi\n";
  // √2·√3 and √6 are different graph nodes; the filter escalates to exact
  // arithmetic in Q(√2, √3) (nested radicals would go to Calcium).
  exact::Decision d = exact::decide_compare(exact::sqrt(Expr(2)) * exact::sqrt(Expr(3)), exact::sqrt(Expr(6)));
  std::cout << "sqrt(2)*sqrt(3) vs sqrt(6): sign " << d.sign << " decided by " << exact::method_name(d.method) << "\n";
  return 0;
}

// The surface-point syntax of the CLI (v:ID, e:ID:T, f:ID:B0,B1,B2), parsed
// and validated against a small built-in surface; a valid point is then used
// as a geodesic source (fast mode) and as a trace start.
#include <cstddef>
#include <cstdint>
#include <string>

#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/geodesic/trace.hpp"
#include "systole/geometry/surface_point.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 256) return 0;
  static const systole::geometry::Surface s = systole::io::to_surface(systole::builtin::make("grid", {{"nx", "3"}, {"ny", "2"}}).input);
  std::string spec(reinterpret_cast<const char*>(data), size);
  try {
    auto p = systole::geometry::parse_surface_point(spec);
    systole::geometry::validate(p, s);
    systole::geodesic::Options o;
    o.mode = systole::geodesic::Mode::kFast;
    (void)systole::geodesic::vertex_distances(s, {p}, o);
    if (p.kind == systole::geometry::SurfacePoint::Kind::kFace)
      (void)systole::geodesic::trace_straightest(s, p, systole::exact::Expr(1), systole::exact::Expr(2), systole::exact::Expr(5));
  } catch (const systole::Error&) {
  }
  return 0;
}

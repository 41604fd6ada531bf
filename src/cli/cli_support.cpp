#include "cli_support.hpp"

#include "systole/geometry/surface_point.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"

namespace systole::cli {

void protect_input(io::OutputFiles& outputs, const std::string& spec) {
  if (!builtin::is_builtin_spec(spec)) outputs.protect_input(io::split_format(spec).second);
}

double parse_nonnegative(const std::string& text, const std::string& option, bool allow_inf) {
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const bool ok = !text.empty() && used == text.size() && !std::isnan(x) && x >= 0 && (allow_inf || std::isfinite(x));
  if (!ok) throw UsageError(option + " " + quote_input(text) + ": expected a number >= 0" + (allow_inf ? " (or inf)" : ""));
  return x;
}

std::size_t parse_count(const std::string& text, const std::string& option) {
  const bool digits = !text.empty() && text.size() <= 19 && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) throw UsageError(option + " " + quote_input(text) + ": expected a whole number >= 0 (at most 19 digits)");
  return static_cast<std::size_t>(std::stoull(text));
}

std::string Certification::text() const {
  if (fast_mode) return "not certified: fast mode decides in double precision (use --exact for certified answers)";
  if (certified()) return "certified: every decision was proven";
  std::string s = "NOT fully certified: ";
  if (undecided)
    s += std::to_string(undecided) + (undecided == 1 ? " comparison" : " comparisons") +
         " the exact filter could not settle at its precision cap (taken as ties)";
  if (undecided && probabilistic) s += ", ";
  if (probabilistic)
    s += std::to_string(probabilistic) + (probabilistic == 1 ? " tie" : " ties") +
         " declared by the probabilistic modular test (wrong with negligible probability)";
  s += "; the answer is exact if those ties are true ties, and may otherwise be off by the difference they hide. "
       "--require-certified makes this exit 4";
  return s;
}

nlohmann::ordered_json Certification::json() const {
  return {{"certified", certified()}, {"mode", fast_mode ? "fast" : "exact"}, {"undecided", undecided}, {"probabilistic", probabilistic}};
}

int finish(const Certification& c, bool require_certified) {
  if (c.certified() || c.fast_mode) return 0;
  std::cerr << "systole: warning: " << c.text() << "\n";
  return require_certified ? 4 : 0;
}

std::string seconds_text(double s) {
  char buf[32];
  if (!(s >= 0) || !std::isfinite(s)) return "? s";
  if (s >= 1)
    std::snprintf(buf, sizeof buf, "%.2f s", s);
  else if (s >= 1e-3)
    std::snprintf(buf, sizeof buf, "%.1f ms", s * 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.0f µs", s * 1e6);
  return buf;
}

std::array<double, 3> position_of(const geometry::Surface& s, const geodesic::PathPoint& q) {
  using mesh::Index;
  auto P = [&](Index v) {
    auto& x = s.positions()[static_cast<size_t>(v)];
    return std::array<double, 3>{exact::to_double(x[0]), exact::to_double(x[1]), exact::to_double(x[2])};
  };
  if (q.kind == geometry::SurfacePoint::Kind::kEdge) {
    Index h = mesh::HalfedgeMesh::halfedge(q.element);
    auto a = P(s.mesh().origin(h)), b = P(s.mesh().tip(h));
    return {a[0] + q.t_value * (b[0] - a[0]), a[1] + q.t_value * (b[1] - a[1]), a[2] + q.t_value * (b[2] - a[2])};
  }
  geometry::Point3 p = geometry::position(q.where, s);
  return {exact::to_double(p[0]), exact::to_double(p[1]), exact::to_double(p[2])};
}

}  // namespace systole::cli

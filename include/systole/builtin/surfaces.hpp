// Built-in surfaces with exactly known quantities, for tests, examples and
// `systole make` (README, "Built-in surfaces"). Layer: above io/ (they are
// produced as io::Input, like files), below cli/.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "systole/io/input.hpp"

namespace systole::builtin {

using Params = std::map<std::string, std::string>;

struct KindInfo {
  std::string name;
  std::string summary;
  std::vector<std::pair<std::string, std::string>> params;  // name, default
};
/// The most faces a built-in surface may have (make() refuses more, before
/// allocating anything): 4M faces take a few GB in the exact geodesic engine.
inline constexpr long kFaceBudget = 4000000;

/// Every built-in kind with its parameters and defaults.
const std::vector<KindInfo>& kinds();

struct Generated {
  io::Input input;
  /// Exactly known quantities, as text: "genus" -> "2", "area" -> "2*sqrt(2)", ...
  std::map<std::string, std::string> known;
};

/// Makes surface `kind` with `params` (unknown names are an error; missing
/// ones take their defaults). Throws InvalidInput on bad parameters.
Generated make(const std::string& kind, const Params& params = {});

/// "builtin:KIND" or "builtin:KIND:k=v,k=v" (as accepted where a FILE is).
bool is_builtin_spec(const std::string& s);
Generated make_from_spec(const std::string& spec);

// Individual generators (library API, used by tests).
/// Flat torus R²/(Zu + Zv) as two triangles; u, v exact (any sign of det).
io::IntrinsicData flat_torus(const exact::Expr& ux, const exact::Expr& uy, const exact::Expr& vx, const exact::Expr& vy);
/// Square flat torus with basis (F(n+1), F(n)), (F(n), F(n-1)).
io::IntrinsicData fibonacci_torus(int n);
/// Regular polygon with `sides` sides (even), unit circumradius, opposite
/// sides glued by translation, fanned from vertex 0.
io::IntrinsicData glued_polygon(int sides);
/// cos(π/k) as an exact expression, for k = 2^a·{1,3,5}.
exact::Expr cos_pi_over(int k);
io::MeshData torus_of_revolution(double R, double r, int around, int tube);
io::MeshData multi_torus(int genus);
io::MeshData icosphere(int subdivisions);
io::MeshData grid(int nx, int ny, const exact::Rational& slope);

}  // namespace systole::builtin

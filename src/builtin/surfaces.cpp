#include "systole/builtin/surfaces.hpp"

#include <cmath>
#include <map>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"

namespace systole::builtin {

using exact::Expr;
using exact::Rational;
using io::IntrinsicData;
using io::MeshData;
using mesh::Index;

const std::vector<KindInfo>& kinds() {
  static const std::vector<KindInfo> k = {
      {"flat-torus", "flat torus R^2/(Zu+Zv) as two triangles (intrinsic)", {{"basis", "1,0;0,1"}}},
      {"fibonacci-torus", "square flat torus with basis (F(n+1),F(n)), (F(n),F(n-1)): skinny triangles (intrinsic)", {{"n", "10"}}},
      {"polygon", "regular polygon, opposite sides glued; 8 sides: genus 2, one cone point of angle 6pi (intrinsic)", {{"sides", "8"}}},
      {"torus", "torus of revolution (mesh)", {{"R", "2"}, {"r", "1"}, {"around", "24"}, {"tube", "12"}}},
      {"multi-torus", "g-holed torus made of unit cubes (mesh)", {{"genus", "2"}}},
      {"icosphere", "subdivided icosahedron on the unit sphere (mesh)", {{"subdivisions", "1"}}},
      {"grid", "planar grid of nx*ny unit squares on z = slope*(x+y) (mesh)", {{"nx", "4"}, {"ny", "4"}, {"slope", "0"}}},
  };
  return k;
}

namespace {
[[noreturn]] void bad(const std::string& kind, const std::string& msg) {
  throw InvalidInput("builtin " + kind + ": " + msg);
}

long int_param(const std::string& kind, const Params& p, const std::string& name, long lo, long hi) {
  const std::string& s = p.at(name);
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
    bad(kind, name + "=\"" + s + "\" is not a non-negative integer");
  long v = std::stol(s);
  if (v < lo || v > hi) bad(kind, name + "=" + s + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

// Sizes are checked before anything is allocated: a mistyped parameter
// must end in a message, not in running out of memory.
void check_face_budget(const std::string& kind, long faces) {
  if (faces > kFaceBudget)
    throw InvalidInput(kind + ": these parameters make " + std::to_string(faces) + " faces, more than the built-in surfaces' budget of " +
                       std::to_string(kFaceBudget));
}

double real_param(const std::string& kind, const Params& p, const std::string& name) {
  std::string why;
  auto q = exact::parse_rational(p.at(name), &why);
  if (!q || sgn(*q) <= 0) bad(kind, name + "=\"" + p.at(name) + "\" must be a positive number");
  return exact::to_double(*q);
}

// A MeshData from double positions (stored as their exact rational values).
struct MeshBuilder {
  MeshData m;
  Index add(double x, double y, double z) {
    m.positions.push_back({exact::rational_from_double(x), exact::rational_from_double(y), exact::rational_from_double(z)});
    return static_cast<Index>(m.positions.size() - 1);
  }
  void tri(Index a, Index b, Index c) {
    m.polygons.push_back({a, b, c});
    m.polygon_lines.push_back(0);
  }
};
}  // namespace

IntrinsicData flat_torus(const Expr& ux, const Expr& uy, const Expr& vx, const Expr& vy) {
  Expr det = ux * vy - uy * vx;
  int s = exact::sign(det);
  if (s == 0) throw InvalidInput("flat torus: the basis vectors are parallel");
  Expr ax = ux, ay = uy, bx = vx, by = vy;
  if (s < 0) std::swap(ax, bx), std::swap(ay, by);
  Expr wx = ax + bx, wy = ay + by;
  IntrinsicData d;
  d.name = "flat torus";
  d.num_edges = 3;
  // Edge 0 = u, 1 = v, 2 = u + v; triangles (0, u, u+v) and (0, u+v, v).
  d.triangles = {{0, 1, -3}, {2, -1, -2}};
  d.squared_lengths = {ax * ax + ay * ay, bx * bx + by * by, wx * wx + wy * wy};
  d.corner_names = {{"o", "o", "o"}, {"o", "o", "o"}};
  return d;
}

IntrinsicData fibonacci_torus(int n) {
  if (n < 1) throw InvalidInput("fibonacci torus: n must be at least 1");
  mpz_class f0 = 0, f1 = 1;  // F(k-1), F(k) with k = 1
  for (int k = 1; k < n; ++k) {
    mpz_class t = f0 + f1;
    f0 = f1;
    f1 = t;
  }
  mpz_class f2 = f0 + f1;  // F(n+1)
  IntrinsicData d = flat_torus(Expr(Rational(f2)), Expr(Rational(f1)), Expr(Rational(f1)), Expr(Rational(f0)));
  d.name = "fibonacci torus T(" + std::to_string(n) + ")";
  return d;
}

Expr cos_pi_over(int k) {
  if (k < 1) throw InvalidInput("cos(pi/k) needs k >= 1");
  int m = k, halvings = 0;
  while (m % 2 == 0 && m > 1) m /= 2, ++halvings;
  Expr c;
  if (m == 1) {
    // k = 2^a: start from cos(π) = -1.
    c = Expr(-1);
  } else if (m == 3) {
    c = Expr(Rational(1, 2));
  } else if (m == 5) {
    c = (Expr(1) + exact::sqrt(Expr(5))) / Expr(4);
  } else {
    throw InvalidInput("cos(pi/" + std::to_string(k) + ") is not a square-root expression systole builds (k must be 2^a, 3*2^a or 5*2^a)");
  }
  for (int i = 0; i < halvings; ++i) c = exact::sqrt((Expr(1) + c) / Expr(2));  // cos(x/2) = √((1+cos x)/2)
  return c;
}

IntrinsicData glued_polygon(int sides) {
  if (sides < 4 || sides % 2) throw InvalidInput("polygon: sides must be even and at least 4");
  const int n = sides, k = n / 2;
  Expr c = cos_pi_over(k);
  // cos(jπ/k) by Chebyshev's recurrence; |v_i v_j|² = 2 - 2cos((j-i)π/k).
  std::vector<Expr> cj{Expr(1), c};
  for (int j = 2; j < n; ++j) cj.push_back(Expr(2) * c * cj[static_cast<size_t>(j - 1)] - cj[static_cast<size_t>(j - 2)]);
  auto chord2 = [&](int j) { return Expr(2) - Expr(2) * cj[static_cast<size_t>(j)]; };
  IntrinsicData d;
  d.name = "regular " + std::to_string(n) + "-gon, opposite sides glued";
  // Labels: side i (v_i → v_{i+1}) is label i for i < k and ~(i-k) for i ≥ k;
  // diagonal v_0 → v_j (2 ≤ j ≤ n-2) is label k + j - 2.
  auto side = [&](int i) -> Index { return i < k ? i : -(i - k) - 1; };
  auto diag = [&](int j) -> Index { return static_cast<Index>(k + j - 2); };
  d.num_edges = static_cast<Index>(k + (n - 3));
  for (int i = 0; i < k; ++i) d.squared_lengths.push_back(chord2(1));
  for (int j = 2; j <= n - 2; ++j) d.squared_lengths.push_back(chord2(j));
  for (int j = 1; j <= n - 2; ++j) {
    Index a = j == 1 ? side(0) : diag(j);
    Index b = side(j);
    Index cc = j == n - 2 ? side(n - 1) : -diag(j + 1) - 1;
    d.triangles.push_back({a, b, cc});
  }
  return d;
}

MeshData torus_of_revolution(double R, double r, int around, int tube) {
  if (!(R > r) || !(r > 0)) throw InvalidInput("torus: need R > r > 0");
  if (around < 3 || tube < 3) throw InvalidInput("torus: around and tube must be at least 3");
  MeshBuilder b;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      double th = 2 * M_PI * i / around, ph = 2 * M_PI * j / tube;
      b.add((R + r * std::cos(ph)) * std::cos(th), (R + r * std::cos(ph)) * std::sin(th), r * std::sin(ph));
    }
  auto id = [&](int i, int j) { return static_cast<Index>(((i % around) * tube) + (j % tube)); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      // Outward orientation: (θ, φ) increasing is counterclockwise seen from outside.
      b.tri(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      b.tri(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  b.m.path = "builtin:torus";
  return b.m;
}

MeshData multi_torus(int genus) {
  if (genus < 1 || genus > 1000) throw InvalidInput("multi-torus: genus must be in [1, 1000]");
  // Unit cubes at (x, y, 0), x < 3, y ≤ 2g, minus the holes (1, 2i+1).
  const int X = 3, Y = 2 * genus + 1;
  auto present = [&](int x, int y, int z) {
    if (x < 0 || x >= X || y < 0 || y >= Y || z != 0) return false;
    return !(x == 1 && y % 2 == 1);
  };
  MeshBuilder b;
  std::map<std::array<int, 3>, Index> ids;
  auto vid = [&](std::array<int, 3> p) {
    auto it = ids.find(p);
    if (it != ids.end()) return it->second;
    Index v = b.add(p[0], p[1], p[2]);
    ids[p] = v;
    return v;
  };
  for (int x = 0; x < X; ++x)
    for (int y = 0; y < Y; ++y) {
      if (!present(x, y, 0)) continue;
      for (int d = 0; d < 3; ++d)
        for (int s = -1; s <= 1; s += 2) {
          std::array<int, 3> cell{x, y, 0}, nb = cell;
          nb[static_cast<size_t>(d)] += s;
          if (present(nb[0], nb[1], nb[2])) continue;
          int u = (d + 1) % 3, v = (d + 2) % 3;
          std::array<int, 3> base = cell;
          if (s > 0) base[static_cast<size_t>(d)] += 1;
          std::array<std::array<int, 3>, 4> q{base, base, base, base};
          q[1][static_cast<size_t>(u)] += 1;
          q[2][static_cast<size_t>(u)] += 1;
          q[2][static_cast<size_t>(v)] += 1;
          q[3][static_cast<size_t>(v)] += 1;
          Index c0 = vid(q[0]), c1 = vid(q[1]), c2 = vid(q[2]), c3 = vid(q[3]);
          if (s > 0) {
            b.tri(c0, c1, c2);
            b.tri(c0, c2, c3);
          } else {
            b.tri(c0, c2, c1);
            b.tri(c0, c3, c2);
          }
        }
    }
  b.m.path = "builtin:multi-torus";
  return b.m;
}

MeshData icosphere(int subdivisions) {
  if (subdivisions < 0 || subdivisions > 8) throw InvalidInput("icosphere: subdivisions must be in [0, 8]");
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::vector<std::array<double, 3>> P;
  for (int s1 = -1; s1 <= 1; s1 += 2)
    for (int s2 = -1; s2 <= 1; s2 += 2) {
      P.push_back({0, double(s1), s2 * phi});
      P.push_back({double(s1), s2 * phi, 0});
      P.push_back({s2 * phi, 0, double(s1)});
    }
  auto d2 = [&](size_t a, size_t b) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += (P[a][k] - P[b][k]) * (P[a][k] - P[b][k]);
    return s;
  };
  std::vector<std::array<Index, 3>> T;
  for (size_t a = 0; a < 12; ++a)
    for (size_t b = a + 1; b < 12; ++b)
      for (size_t c = b + 1; c < 12; ++c)
        if (std::fabs(d2(a, b) - 4) < 1e-9 && std::fabs(d2(b, c) - 4) < 1e-9 && std::fabs(d2(a, c) - 4) < 1e-9) {
          // orient outward: normal · centroid > 0
          std::array<double, 3> u, v, n;
          for (int k = 0; k < 3; ++k) u[k] = P[b][k] - P[a][k], v[k] = P[c][k] - P[a][k];
          n = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
          double dot = n[0] * (P[a][0] + P[b][0] + P[c][0]) + n[1] * (P[a][1] + P[b][1] + P[c][1]) + n[2] * (P[a][2] + P[b][2] + P[c][2]);
          if (dot > 0)
            T.push_back({Index(a), Index(b), Index(c)});
          else
            T.push_back({Index(a), Index(c), Index(b)});
        }
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      std::array<double, 3> m;
      for (int k = 0; k < 3; ++k) m[k] = (P[size_t(a)][k] + P[size_t(b)][k]) / 2;
      P.push_back(m);
      return mid[key] = Index(P.size() - 1);
    };
    std::vector<std::array<Index, 3>> T2;
    for (auto& t : T) {
      Index ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      T2.push_back({t[0], ab, ca});
      T2.push_back({t[1], bc, ab});
      T2.push_back({t[2], ca, bc});
      T2.push_back({ab, bc, ca});
    }
    T = std::move(T2);
  }
  MeshBuilder b;
  for (auto& p : P) {
    double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    b.add(p[0] / n, p[1] / n, p[2] / n);
  }
  for (auto& t : T) b.tri(t[0], t[1], t[2]);
  b.m.path = "builtin:icosphere";
  return b.m;
}

MeshData grid(int nx, int ny, const Rational& slope) {
  if (nx < 1 || ny < 1) throw InvalidInput("grid: nx and ny must be at least 1");
  MeshData m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.positions.push_back({Rational(i), Rational(j), slope * (i + j)});
  auto id = [&](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.polygons.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.polygons.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      m.polygon_lines.push_back(0);
      m.polygon_lines.push_back(0);
    }
  m.path = "builtin:grid";
  return m;
}

Generated make(const std::string& kind, const Params& given) {
  const KindInfo* info = nullptr;
  for (auto& k : kinds())
    if (k.name == kind) info = &k;
  if (!info) {
    std::string names;
    for (auto& k : kinds()) names += (names.empty() ? "" : ", ") + k.name;
    throw InvalidInput("unknown built-in surface \"" + kind + "\" (known: " + names + ")");
  }
  Params p;
  for (auto& [n, def] : info->params) p[n] = def;
  for (auto& [n, v] : given) {
    if (!p.count(n)) bad(kind, "unknown parameter \"" + n + "\"");
    p[n] = v;
  }
  Generated g;
  auto& known = g.known;
  if (kind == "flat-torus") {
    // basis "ux,uy;vx,vy" with exact expressions
    const std::string& s = p["basis"];
    auto semi = s.find(';');
    if (semi == std::string::npos) bad(kind, "basis must be \"ux,uy;vx,vy\"");
    auto split = [&](const std::string& part) {
      auto comma = part.find(',');
      if (comma == std::string::npos) bad(kind, "basis must be \"ux,uy;vx,vy\"");
      return std::pair<Expr, Expr>{exact::parse_expr(part.substr(0, comma)), exact::parse_expr(part.substr(comma + 1))};
    };
    auto [ux, uy] = split(s.substr(0, semi));
    auto [vx, vy] = split(s.substr(semi + 1));
    IntrinsicData d = flat_torus(ux, uy, vx, vy);
    Expr det = ux * vy - uy * vx;
    known["area"] = (exact::sign(det) < 0 ? -det : det).to_string();
    known["genus"] = "1";
    known["vertices"] = "1";
    known["cone_angles"] = "2*pi (flat)";
    d.path = "builtin:flat-torus";
    g.input = io::input_from_intrinsic(d);
  } else if (kind == "fibonacci-torus") {
    int n = static_cast<int>(int_param(kind, p, "n", 1, 100000));
    IntrinsicData d = fibonacci_torus(n);
    known["area"] = "1";
    known["genus"] = "1";
    known["vertices"] = "1";
    known["cone_angles"] = "2*pi (flat)";
    known["systole"] = "1";
    d.path = "builtin:fibonacci-torus";
    g.input = io::input_from_intrinsic(d);
  } else if (kind == "polygon") {
    int sides = static_cast<int>(int_param(kind, p, "sides", 4, 4096));
    IntrinsicData d = glued_polygon(sides);
    int k = sides / 2;
    known["genus"] = std::to_string(k % 2 == 0 ? k / 2 : (k - 1) / 2);
    known["vertices"] = k % 2 == 0 ? "1" : "2";
    known["cone_angles"] =
        k % 2 == 0 ? std::to_string(sides - 2) + "*pi at the single vertex" : std::to_string(k - 1) + "*pi at each of the two vertices";
    known["area"] = std::to_string(sides) + "/2*sin(2*pi/" + std::to_string(sides) + ") (unit circumradius)";
    d.path = "builtin:polygon";
    g.input = io::input_from_intrinsic(d);
  } else if (kind == "torus") {
    const long around = int_param(kind, p, "around", 3, 100000), tube = int_param(kind, p, "tube", 3, 100000);
    check_face_budget(kind, 2 * around * tube);
    MeshData m = torus_of_revolution(real_param(kind, p, "R"), real_param(kind, p, "r"), static_cast<int>(around), static_cast<int>(tube));
    known["genus"] = "1";
    known["euler_characteristic"] = "0";
    g.input = io::input_from_mesh(m);
  } else if (kind == "multi-torus") {
    int genus = static_cast<int>(int_param(kind, p, "genus", 1, 1000));
    MeshData m = multi_torus(genus);
    known["genus"] = std::to_string(genus);
    known["euler_characteristic"] = std::to_string(2 - 2 * genus);
    // 5g+3 cubes: top and bottom 2(5g+3); sides = perimeter of the plate,
    // outer 2(3 + 2g+1) plus 4 per hole: 18g + 14 unit squares in all.
    known["area"] = std::to_string(18 * genus + 14);
    g.input = io::input_from_mesh(m);
  } else if (kind == "icosphere") {
    int s = static_cast<int>(int_param(kind, p, "subdivisions", 0, 8));
    MeshData m = icosphere(s);
    known["genus"] = "0";
    known["faces"] = std::to_string(20L << (2 * s));
    g.input = io::input_from_mesh(m);
  } else if (kind == "grid") {
    int nx = static_cast<int>(int_param(kind, p, "nx", 1, 100000)), ny = static_cast<int>(int_param(kind, p, "ny", 1, 100000));
    check_face_budget(kind, 2L * nx * ny);
    std::string why;
    auto slope = exact::parse_rational(p["slope"], &why);
    if (!slope) bad(kind, "slope=\"" + p["slope"] + "\": " + why);
    MeshData m = grid(nx, ny, *slope);
    known["genus"] = "0";
    known["boundary_loops"] = "1";
    Rational stretch = 1 + 2 * *slope * *slope;  // area factor² of z = s(x+y): 1 + s² + s²
    known["area"] = (exact::sqrt(Expr(stretch)) * Expr(nx * ny)).to_string();
    g.input = io::input_from_mesh(m);
  }
  return g;
}

bool is_builtin_spec(const std::string& s) {
  return s.rfind("builtin:", 0) == 0;
}

Generated make_from_spec(const std::string& spec) {
  std::string rest = spec.substr(8);
  std::string kind = rest.substr(0, rest.find(':'));
  Params p;
  if (rest.find(':') != std::string::npos) {
    std::string args = rest.substr(rest.find(':') + 1);
    size_t pos = 0;
    while (pos <= args.size()) {
      size_t comma = args.find(',', pos);
      // basis values contain commas: a piece without '=' continues the previous value
      std::string piece = args.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      auto eq = piece.find('=');
      if (eq == std::string::npos) {
        if (p.empty()) throw InvalidInput(spec + ": parameters must be name=value");
        p.rbegin()->second += "," + piece;
      } else {
        p[piece.substr(0, eq)] = piece.substr(eq + 1);
      }
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
  }
  Generated g = make(kind, p);
  g.input.path = spec;
  return g;
}

}  // namespace systole::builtin

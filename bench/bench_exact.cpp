// Exact number layer against its peer, CGAL's CORE::Expr (the number type of
// Epeck_with_sqrt), on the predicate geodesics need most: the squared
// distance across an unfolded strip of faces, compared with the same
// distance unfolded from the other end (a true tie) and with a rational
// 1e-30 away (a near tie). Both use the same unfolding formula.
//   ./build/bench/bench_exact --benchmark_counters_tabular=true
#include <CGAL/CORE_Expr.h>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <set>

#include "systole/builtin/surfaces.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geometry/layout.hpp"
#include "systole/io/input.hpp"

using namespace systole;
using mesh::HalfedgeMesh;
using mesh::Index;

namespace {
std::vector<Index> strip(const geometry::Surface& s, Index h0, int faces) {
  const auto& m = s.mesh();
  std::set<Index> seen{m.face(h0)};
  std::vector<Index> crossed;
  Index entry = h0;
  bool left = true;
  while (static_cast<int>(crossed.size()) + 1 < faces) {
    Index pick = mesh::kNone;
    for (Index c : {left ? m.next(entry) : m.prev(entry), left ? m.prev(entry) : m.next(entry)}) {
      Index t = HalfedgeMesh::twin(c);
      if (!m.is_boundary(t) && !seen.count(m.face(t))) {
        pick = c;
        break;
      }
    }
    if (pick == mesh::kNone) break;
    crossed.push_back(pick);
    entry = HalfedgeMesh::twin(pick);
    seen.insert(m.face(entry));
    left = !left;
  }
  return crossed;
}

// The unfolding of geometry/layout.cpp, for CORE::Expr.
CORE::Expr core_q(const exact::Rational& q) {
  return CORE::Expr(CORE::BigRat(q.get_mpq_t()));
}
CORE::Expr core_unfold(const geometry::Surface& s, Index h0, const std::vector<Index>& crossed) {
  const auto& m = s.mesh();
  struct P {
    CORE::Expr x, y;
  };
  auto sq = [&](Index h) { return core_q(s.squared_length(m.edge(h)).rational()); };
  auto apex = [&](const P& p, const P& q, Index h) {
    CORE::Expr pq2 = sq(h), two = pq2 * 2;
    CORE::Expr t = (sq(m.prev(h)) - sq(m.next(h)) + pq2) / two;
    CORE::Expr u = CORE::sqrt(core_q(s.heron16(m.face(h)).rational())) / two;
    CORE::Expr dx = q.x - p.x, dy = q.y - p.y;
    return P{p.x + t * dx - u * dy, p.y + t * dy + u * dx};
  };
  std::vector<P> pts{{0, 0}, {sq(h0), 0}};
  pts.push_back(apex(pts[0], pts[1], h0));
  Index cur[3] = {h0, m.next(h0), m.prev(h0)};
  size_t idx[3] = {0, 1, 2};
  for (Index g : crossed) {
    int k = 0;
    while (cur[k] != g) ++k;
    Index t = HalfedgeMesh::twin(g);
    size_t pa = idx[k], pb = idx[(k + 1) % 3];
    pts.push_back(apex(pts[pb], pts[pa], t));
    cur[0] = t, cur[1] = m.next(t), cur[2] = m.prev(t);
    idx[0] = pb, idx[1] = pa, idx[2] = pts.size() - 1;
  }
  CORE::Expr dx = pts.back().x - pts[0].x, dy = pts.back().y - pts[0].y;
  return (dx * dx + dy * dy) / sq(h0);
}

struct Case {
  geometry::Surface s;
  Index h0;
  std::vector<Index> crossed;
};
Case make_case(const std::string& which, int faces) {
  geometry::Surface s;
  if (which == "elephant")
    s = io::load_surface(std::string(SYSTOLE_SHARED_MESHES) + "/elephant.off");
  else
    s = io::to_surface(builtin::make("grid", {{"nx", std::to_string(faces / 2 + 1)}, {"ny", "1"}, {"slope", "1/3"}}).input);
  Index h0 = s.mesh().face_halfedge(0);
  return {s, h0, strip(s, h0, faces)};
}

void near_tie_systole(benchmark::State& st, const std::string& which) {
  Case c = make_case(which, static_cast<int>(st.range(0)));
  exact::reset_decision_counters();
  for (auto _ : st) {
    geometry::Unfolding u = geometry::unfold_strip(c.s, c.h0, c.crossed);
    exact::Expr d = u.squared_distance(0, u.points.size() - 1);
    exact::Expr target = d + exact::parse_expr("1e-30");
    benchmark::DoNotOptimize(exact::compare(d, target));
  }
  st.counters["faces"] = static_cast<double>(c.crossed.size() + 1);
  st.counters["escalated"] = static_cast<double>(exact::decision_counters().escalated());
}

void near_tie_core(benchmark::State& st, const std::string& which) {
  Case c = make_case(which, static_cast<int>(st.range(0)));
  for (auto _ : st) {
    CORE::Expr d = core_unfold(c.s, c.h0, c.crossed);
    CORE::Expr target =
        d + CORE::Expr(CORE::BigRat(1, 1)) / CORE::Expr(CORE::BigRat(mpq_class("1000000000000000000000000000000").get_mpq_t()));
    benchmark::DoNotOptimize((d - target).sign());
  }
  st.counters["faces"] = static_cast<double>(c.crossed.size() + 1);
}

void tie_systole(benchmark::State& st) {
  Case c = make_case("grid", static_cast<int>(st.range(0)));
  for (auto _ : st) {
    geometry::Unfolding u = geometry::unfold_strip(c.s, c.h0, c.crossed);
    exact::Expr d = u.squared_distance(0, u.points.size() - 1);
    exact::Expr d2 = u.squared_distance(0, u.points.size() - 1) * exact::Expr(3) / exact::Expr(3) + exact::Expr(0);
    benchmark::DoNotOptimize(
        exact::compare(d, d2 + exact::sqrt(exact::Expr(2)) * exact::sqrt(exact::Expr(3)) - exact::sqrt(exact::Expr(6))));
  }
  st.counters["faces"] = static_cast<double>(c.crossed.size() + 1);
}

void tie_core(benchmark::State& st) {
  Case c = make_case("grid", static_cast<int>(st.range(0)));
  for (auto _ : st) {
    CORE::Expr d = core_unfold(c.s, c.h0, c.crossed);
    CORE::Expr z = CORE::sqrt(CORE::Expr(2)) * CORE::sqrt(CORE::Expr(3)) - CORE::sqrt(CORE::Expr(6));
    benchmark::DoNotOptimize((d - (d + z)).sign());
  }
  st.counters["faces"] = static_cast<double>(c.crossed.size() + 1);
}
}  // namespace

BENCHMARK_CAPTURE(near_tie_systole, grid, std::string("grid"))->Arg(5)->Arg(10)->Arg(15)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(near_tie_core, grid, std::string("grid"))->Arg(5)->Arg(10)->Arg(15)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(near_tie_systole, elephant, std::string("elephant"))->Arg(5)->Arg(10)->Arg(15)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(near_tie_core, elephant, std::string("elephant"))->Arg(5)->Arg(10)->Arg(15)->Unit(benchmark::kMillisecond);
BENCHMARK(tie_systole)->Arg(5)->Arg(10)->Arg(15)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(tie_core)->Arg(5)->Arg(10)->Arg(15)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

// The public geodesic API (geodesic/distance.hpp): the solver classifies the
// pseudo-sources once and runs the engine (engine.hpp) in the number policy
// of the mode asked for.
#include <chrono>

#include "engine.hpp"

namespace systole::geodesic {

namespace {
using detail::ExactNum;
using detail::FastNum;
using detail::FilteredNum;
using detail::RoundingFor;
using detail::ToNearest;
using engine::Engine;
using mesh::HalfedgeMesh;

template <class N>
void solve_with(const Surface& s, const std::vector<char>& pseudo, const std::vector<SurfacePoint>& sources, const Options& opt,
                DistanceField& out) {
  exact::HashConsingScope no_table(false);  // many short-lived nodes: skip the table
  Engine<N> e(s, pseudo, out.stats, !opt.query_points.empty() || !opt.targets.empty(), opt.checks.prune);
  e.max_windows_ = opt.max_windows;
  e.direct_ties_ = opt.checks.direct_ties;
  e.matched_ties_ = opt.checks.matched_ties;
  e.sectors_ = opt.checks.pseudo_source_sectors;
  [[maybe_unused]] RoundingFor<N> mode;  // until the end: every use of the intervals (steps that leave them go to nearest)
  for (size_t i = 0; i < sources.size(); ++i) e.add_source(sources[i], static_cast<int>(i));
  for (const SurfacePoint& q : opt.query_points) e.add_query(q);
  e.run(opt);
  const size_t V = static_cast<size_t>(s.mesh().num_vertices());
  out.value.assign(e.dist_approx().begin(), e.dist_approx().end());
  out.nearest_source.assign(e.labels().begin(), e.labels().end());
  out.lower = out.value;
  out.upper = out.value;
  if (opt.mode != Mode::kFast) {
    if (opt.exact_values) out.exact.assign(V, std::nullopt);
    const char* phase = opt.exact_values ? "exact values" : opt.digits > 0 ? "certified digits" : "certified bounds";
    for (size_t v = 0; v < V; ++v) {
      if (opt.phase_progress && (v & 1023) == 0) {
        ToNearest n;
        opt.phase_progress(phase, v, V);
      }
      if (!e.reached(static_cast<Index>(v))) continue;
      if (opt.exact_values) {
        ToNearest n;
        out.exact[v] = e.exact_vertex(static_cast<Index>(v));
        const exact::Enclosure en = exact::enclose(*out.exact[v], 64);
        out.value[v] = out.exact[v]->to_double();
        out.lower[v] = en.lo, out.upper[v] = en.hi;
      } else {
        out.value[v] = e.value(static_cast<Index>(v), out.lower[v], out.upper[v]);
        if (opt.digits > 0) {
          if (out.digit_text.empty()) out.digit_text.assign(V, std::string()), out.digit_count = opt.digits;
          out.digit_text[v] = e.vertex_digits(static_cast<Index>(v), opt.digits);
        }
      }
    }
  }
  for (size_t i = 0; i < opt.query_points.size(); ++i) out.query_paths.push_back(e.query_path(i));
  for (Index v : opt.targets) out.target_paths.push_back(e.vertex_path(v));
}
}  // namespace

PathPoint edge_point(Index h, const Expr& t) {
  PathPoint p;
  p.kind = SurfacePoint::Kind::kEdge;
  p.element = HalfedgeMesh::edge(h);
  p.t = h == HalfedgeMesh::halfedge(p.element) ? t : Expr(1) - t;
  p.t_value = p.t.to_double();
  return p;
}

std::string DistanceField::digits(Index v, int n) const {
  if (mode != Mode::kFast && static_cast<size_t>(v) < exact.size() && exact[static_cast<size_t>(v)])
    return exact[static_cast<size_t>(v)]->decimal(n);
  if (n == digit_count && static_cast<size_t>(v) < digit_text.size() && !digit_text[static_cast<size_t>(v)].empty())
    return digit_text[static_cast<size_t>(v)];
  double d = value[static_cast<size_t>(v)];
  if (!std::isfinite(d)) return "inf";
  return exact::double_text(d);
}

std::size_t default_window_budget(const Surface& s) {
  return 10000000 + 1000 * static_cast<std::size_t>(s.mesh().num_faces());
}

GeodesicSolver::GeodesicSolver(const Surface& s) : s_(s) {
  const auto& m = s.mesh();
  // Unfolding across a zero-area face is undefined (its apex lies on the edge).
  if (Index f = s.first_zero_area_face(); f != mesh::kNone)
    throw UnsupportedSurface("face " + std::to_string(f) + " has zero area: geodesics need non-degenerate triangles");
  // The engine decides on double intervals: squared lengths whose squares
  // leave the double range make every interval infinite (and every decision
  // an exact replay of ever longer chains), so such surfaces are refused.
  for (Index e = 0; e < m.num_edges(); ++e) {
    const exact::Enclosure& q = s.squared_length_bounds(e);
    if (!(q.lo >= 0x1p-500 && q.hi <= 0x1p500))
      throw UnsupportedSurface("edge " + std::to_string(e) + " has squared length " + s.squared_length(e).decimal(6) +
                               ": geodesics need squared edge lengths between 2^-500 and 2^500 (about 3e-151 to 3e150)");
  }
  pseudo_.assign(static_cast<size_t>(m.num_vertices()), 0);
  const std::vector<geometry::Curvature> curvature = geometry::classify_vertices(s);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (m.vertex_halfedge(v) == mesh::kNone) continue;
    if (m.is_boundary_vertex(v)) {
      // Only a reflex boundary vertex (angle > π, decided exactly) can be
      // bent around; where the boundary is straight or convex (angle ≤ π),
      // every point beyond it is seen past it, and a shortest path through
      // it runs straight on. (Spawning at a straight rim makes exact ties
      // between the spawn's windows and the straight ones, for nothing.)
      if (curvature[static_cast<size_t>(v)] == geometry::Curvature::kNegative) {
        pseudo_[static_cast<size_t>(v)] = 1;
        ++boundary_;
      }
    } else if (curvature[static_cast<size_t>(v)] == geometry::Curvature::kNegative) {
      pseudo_[static_cast<size_t>(v)] = 1;
      ++saddles_;
    }
  }
}

DistanceField GeodesicSolver::solve(const std::vector<SurfacePoint>& sources, const Options& opt) const {
  SYSTOLE_CHECK_ARGUMENT(!sources.empty(), "no source given");
  auto t0 = std::chrono::steady_clock::now();
  DistanceField out;
  out.mode = opt.mode;
  switch (opt.mode) {
    case Mode::kExact:
      if (opt.checks.filter)
        solve_with<FilteredNum>(s_, pseudo_, sources, opt, out);
      else
        solve_with<ExactNum>(s_, pseudo_, sources, opt, out);
      break;
    case Mode::kFast: solve_with<FastNum>(s_, pseudo_, sources, opt, out); break;
  }
  out.stats.saddle_vertices = saddles_;
  out.stats.boundary_vertices = boundary_;
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

DistanceField vertex_distances(const Surface& s, const std::vector<SurfacePoint>& sources, const Options& opt) {
  return GeodesicSolver(s).solve(sources, opt);
}

}  // namespace systole::geodesic

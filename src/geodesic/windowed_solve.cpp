// WindowedSolve (windowed_solve.hpp): an exact solve with its windows logged.
#include "windowed_solve.hpp"

#include "engine.hpp"

namespace systole::geodesic::engine {

using detail::FilteredNum;
using detail::RoundingFor;
using detail::ToNearest;

WindowedSolve::WindowedSolve(const GeodesicSolver& solver, const std::vector<SurfacePoint>& sources, const Options& given) {
  SYSTOLE_CHECK_ARGUMENT(!sources.empty(), "no source given");
  Options opt = given;
  opt.mode = Mode::kExact;
  exact::HashConsingScope no_table(false);
  engine_ = std::make_unique<Engine<FilteredNum>>(solver.surface(), solver.pseudo_source_vertices(), stats_, true, opt.checks.prune);
  engine_->max_windows_ = opt.max_windows;
  engine_->window_log_ = &log_;
  engine_->whole_front_ = true;
  RoundingFor<FilteredNum> mode;  // the intervals' rounding, for the run
  for (size_t i = 0; i < sources.size(); ++i) engine_->add_source(sources[i], static_cast<int>(i));
  for (const SurfacePoint& q : opt.query_points) engine_->add_query(q);
  engine_->run(opt);
  engine_->window_log_ = nullptr;
}

WindowedSolve::~WindowedSolve() = default;

ExactWindow WindowedSolve::exact_window(std::int32_t record) {
  ToNearest n;
  const WindowValues<Expr>& w = engine_->exact_window_values(record);
  return {w.sx, w.sy, w.p0, w.p1, engine_->exact_window_sigma(record)};
}

std::int32_t WindowedSolve::origin(std::int32_t record) const {
  return engine_->window_origin(record);
}

Path WindowedSolve::path_to(std::int32_t record, const Expr& qx, const Expr& qy) {
  return engine_->window_path(record, qx, qy);
}

bool WindowedSolve::reached(mesh::Index v) const {
  return engine_->reached(v);
}

Expr WindowedSolve::vertex_distance(mesh::Index v) {
  SYSTOLE_CHECK_ARGUMENT(reached(v), "vertex " + std::to_string(v) + " was not reached");
  ToNearest n;
  return engine_->exact_vertex(v);
}

Path WindowedSolve::vertex_path(mesh::Index v) {
  return engine_->vertex_path(v);
}

std::vector<mesh::Index> WindowedSolve::walk_to_window(std::int32_t record) {
  return engine_->walk_to_window(record);
}
std::vector<mesh::Index> WindowedSolve::walk_to_vertex(mesh::Index v) {
  return engine_->walk_to_vertex(v);
}

void WindowedSolve::to_sibling_frame(mesh::Index h, mesh::Index g, const Expr& x, const Expr& y, Expr& X, Expr& Y) {
  engine_->to_sibling_frame(h, g, x, y, X, Y);
}

void WindowedSolve::apex(mesh::Index h, Expr& cx, Expr& cy) {
  ToNearest n;
  engine_->exact_apex(h, cx, cy);
}

Expr WindowedSolve::squared_length(mesh::Index h) {
  ToNearest n;
  return engine_->exact_squared_length(h);
}

}  // namespace systole::geodesic::engine

#include "systole/geodesic/delaunay_geodesics.hpp"

#include "systole/errors.hpp"
#include "systole/intrinsic/tracing.hpp"

namespace systole::geodesic {

namespace {
void require_vertex(const SurfacePoint& p, const char* what) {
  if (p.kind != SurfacePoint::Kind::kVertex)
    throw InvalidInput(std::string("geodesics on the intrinsic Delaunay triangulation: the ") + what + " " + p.to_string() +
                       " is not a vertex (use the input triangulation for edge and face points)");
}

PathPoint from_input_point(const intrinsic::InputPoint& q) {
  if (q.kind == intrinsic::InputPoint::Kind::kVertex) {
    PathPoint p;
    p.kind = SurfacePoint::Kind::kVertex;
    p.element = q.element;
    p.where = SurfacePoint::vertex(q.element);
    return p;
  }
  if (q.kind == intrinsic::InputPoint::Kind::kEdge) {
    PathPoint p = edge_point(mesh::HalfedgeMesh::halfedge(q.element), q.t);
    return p;
  }
  throw std::logic_error("a traced path point inside an input face");
}

Path to_input(const intrinsic::IntrinsicTriangulation& t, const Path& p, Mode mode) {
  if (!p.reachable()) return p;
  std::vector<intrinsic::IntrinsicPoint> pts;
  for (const auto& q : p.points) {
    if (q.kind == SurfacePoint::Kind::kVertex) {
      pts.push_back({true, q.where.element, Expr(0)});
    } else if (q.kind == SurfacePoint::Kind::kEdge) {
      Expr tt = mode == Mode::kFast ? Expr(exact::rational_from_double(q.t_value)) : q.t;
      pts.push_back({false, q.element, tt});
    } else {
      throw std::logic_error("a face point on a path between vertices");
    }
  }
  intrinsic::InputCurve c = intrinsic::trace_polyline(t, pts);
  Path out;
  out.source = p.source;
  out.length = p.length;
  out.length_value = p.length_value;
  out.vertices_passed = p.vertices_passed;
  out.edges_crossed = c.edges_crossed;
  // Points where the path crosses an intrinsic edge inside an input face are
  // interior points of a straight piece: the input path does not list them.
  for (const auto& q : c.points)
    if (q.kind != intrinsic::InputPoint::Kind::kFace) out.points.push_back(from_input_point(q));
  return out;
}
}  // namespace

DelaunayGeodesics::DelaunayGeodesics(const Surface& input) : input_(input), t_(std::make_unique<intrinsic::IntrinsicTriangulation>(input)) {
  stats_ = intrinsic::flip_to_delaunay(*t_);
  is_ = std::make_unique<Surface>(t_->surface());
  solver_ = std::make_unique<GeodesicSolver>(*is_);
}

DelaunayGeodesics::~DelaunayGeodesics() = default;

DistanceField DelaunayGeodesics::solve(const std::vector<SurfacePoint>& sources, const Options& opt) const {
  for (const auto& s : sources) {
    validate(s, input_);
    require_vertex(s, "source");
  }
  for (const auto& q : opt.query_points) {
    validate(q, input_);
    require_vertex(q, "query point");
  }
  DistanceField d = solver_->solve(sources, opt);
  for (auto& p : d.target_paths) p = to_input(*t_, p, opt.mode);
  for (auto& p : d.query_paths) p = to_input(*t_, p, opt.mode);
  return d;
}

DistanceField delaunay_vertex_distances(const Surface& s, const std::vector<SurfacePoint>& sources, const Options& opt) {
  return DelaunayGeodesics(s).solve(sources, opt);
}

}  // namespace systole::geodesic

// Shortest nontrivial closed geodesics (topology/geodesic_cycles.hpp).
#include "systole/topology/geodesic_cycles.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "../geodesic/windowed_solve.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geometry/angles.hpp"
#include "systole/topology/curve_topology.hpp"

namespace systole::topology {

namespace {

using geodesic::engine::WindowedSolve;
using mesh::HalfedgeMesh;

// Where a shortest path enters a face: through a window on one of its
// halfedges, or straight from a corner (the basepoint or a pseudo-source).
// Geometry in the frame of the face's first halfedge g0 (scaled by |g0|).
struct Entry {
  Index h;                  // the window's halfedge, or the corner's (origin = the corner vertex)
  std::int32_t record;      // -1 for a corner
  Expr sx, sy, sigma;       // the image and its distance
  Expr p0x, p0y, p1x, p1y;  // a window's interval ends (its cone's rays pass through them)
};

int sgn(const Expr& x) {
  return exact::sign(x);
}
Expr cross(const Expr& ax, const Expr& ay, const Expr& bx, const Expr& by) {
  return ax * by - ay * bx;
}

// y lies in the closed cone of the rays from S through P0 and P1.
bool in_cone(const Entry& e, const Expr& yx, const Expr& yy) {
  if (e.record < 0) return true;
  const Expr ux = e.p0x - e.sx, uy = e.p0y - e.sy, vx = e.p1x - e.sx, vy = e.p1y - e.sy, wx = yx - e.sx, wy = yy - e.sy;
  const int turn = sgn(cross(ux, uy, vx, vy));  // from ray 0 towards ray 1
  if (turn == 0) return sgn(cross(ux, uy, wx, wy)) == 0;
  return sgn(cross(ux, uy, wx, wy)) * turn >= 0 && sgn(cross(vx, vy, wx, wy)) * turn <= 0;
}

// The candidates' tests meet true ties by the thousand (an antipode exactly
// on an edge or on a window's boundary ray) in values with nested radicals
// (the distance between two images): Calcium's algebraic-number route can
// take minutes on one, and the field test seconds once its terms multiply.
// For the search they get small limits, then the modular test (reported as
// probabilistic decisions); what is still undecided is counted.
class CandidateFilter {
 public:
  CandidateFilter() : saved_(exact::filter_options()) {
    exact::FilterOptions& f = exact::filter_options();
    f.calcium_max_radicals = 0, f.calcium_max_nested = 0;
  }
  ~CandidateFilter() { exact::filter_options() = saved_; }
  CandidateFilter(const CandidateFilter&) = delete;
  CandidateFilter& operator=(const CandidateFilter&) = delete;

 private:
  exact::FilterOptions saved_;
};

}  // namespace

GeodesicCycle shortest_geodesic_cycle(const geometry::Surface& s, Nontrivial kind, const GeodesicCycleOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const HalfedgeMesh& m = s.mesh();
  GeodesicCycle best;
  best.graph = shortest_graph_cycle(s, kind);
  if (!best.graph.found) return best;  // no nontrivial cycle at all: none as a geodesic either
  const geodesic::GeodesicSolver solver(s);
  const CurveTopology topo(m);
  const CandidateFilter filter;
  std::vector<Index> basepoints = opt.basepoints;
  if (basepoints.empty()) {
    const std::vector<geometry::Curvature> k = geometry::classify_vertices(s);
    for (Index v = 0; v < m.num_vertices(); ++v) {
      if (m.vertex_halfedge(v) == mesh::kNone) continue;
      const bool boundary = m.is_boundary_vertex(v);
      if (k[static_cast<size_t>(v)] == geometry::Curvature::kNegative ||
          (!boundary && k[static_cast<size_t>(v)] == geometry::Curvature::kFlat))
        basepoints.push_back(v);
    }
  }
  // The bound to beat: the graph's cycle (a curve of the kind).
  Expr bound = best.graph.length;
  double bound_hi = best.graph.length_upper;
  bool have_geodesic = false;
  for (size_t bi = 0; bi < basepoints.size(); ++bi) {
    const Index x = basepoints[bi];
    geodesic::Options o;
    o.radius = bound_hi * (0.5 + 1e-9);  // the antipode is at most half the curve away
    WindowedSolve ws(solver, {geometry::SurfacePoint::vertex(x)}, o);
    ++best.stats.basepoints;
    best.stats.windows += ws.windows().size();
    // the entries of every face
    std::vector<std::vector<Entry>> entries(static_cast<size_t>(m.num_faces()));
    auto frame_point = [&](Index h, Index g0, const Expr& px, const Expr& py, Expr& X, Expr& Y) {
      // frame(h) → frame(g0) within one face: one sibling step, or two
      if (h == g0 || m.next(h) == g0 || m.prev(h) == g0) {
        ws.to_sibling_frame(h, g0, px, py, X, Y);
      } else {
        Expr ax, ay;
        ws.to_sibling_frame(h, m.next(h), px, py, ax, ay);
        ws.to_sibling_frame(m.next(h), g0, ax, ay, X, Y);
      }
    };
    for (const auto& fw : ws.windows()) {
      const Index f = m.face(fw.halfedge), g0 = m.face_halfedge(f);
      const geodesic::engine::ExactWindow w = ws.exact_window(fw.record);
      const Expr L2 = ws.squared_length(fw.halfedge);
      Entry e{fw.halfedge, fw.record, {}, {}, w.sigma, {}, {}, {}, {}};
      frame_point(fw.halfedge, g0, w.x, w.y, e.sx, e.sy);
      frame_point(fw.halfedge, g0, w.p0 * L2, Expr(0), e.p0x, e.p0y);
      frame_point(fw.halfedge, g0, w.p1 * L2, Expr(0), e.p1x, e.p1y);
      entries[static_cast<size_t>(f)].push_back(std::move(e));
    }
    for (Index f = 0; f < m.num_faces(); ++f) {
      const Index g0 = m.face_halfedge(f);
      Expr cx, cy;
      ws.apex(g0, cx, cy);
      const Expr L0 = ws.squared_length(g0);
      Index c = g0;
      for (int k = 0; k < 3; ++k, c = m.next(c)) {
        const Index w = m.origin(c);
        if (!(w == x || solver.pseudo_source_vertices()[static_cast<size_t>(w)]) || !ws.reached(w)) continue;
        Entry e{c, -1, k == 0 ? Expr(0) : k == 1 ? L0 : cx, k == 2 ? cy : Expr(0), ws.vertex_distance(w), {}, {}, {}, {}};
        entries[static_cast<size_t>(f)].push_back(std::move(e));
      }
      // the pairs of the face's entries (its windows, then its corners)
      const std::vector<Entry>& E = entries[static_cast<size_t>(f)];
      for (size_t i = 0; i < E.size(); ++i)
        for (size_t j = i + 1; j < E.size(); ++j) {
          const Entry &A = E[i], &B = E[j];
          const Expr dx = B.sx - A.sx, dy = B.sy - A.sy;
          const Expr d2 = (dx * dx + dy * dy) / L0;  // real squared distance of the images
          // a cheap bound first: σ_A + σ_B + |S_A S_B| must not exceed the bound
          const double lo = A.sigma.lo() + B.sigma.lo() + std::sqrt((std::max)(0.0, d2.lo()));
          if (!(lo <= bound_hi)) continue;
          ++best.stats.pairs;
          // (a test no exact method settles within its limits leaves the pair
          // undecided: counted, and the answer then is not certified)
          bool valid = false;
          Expr D, yx, yy;
          try {
            if (sgn(d2) == 0) continue;  // one image: no curve between them
            D = exact::sqrt(d2);
            const Expr gap = B.sigma - A.sigma;
            if (sgn(D - gap) < 0 || sgn(D + gap) < 0) continue;  // |σ_B − σ_A| > D: one way is shorter all along
            const Expr t = (D + gap) / (2 * D);
            yx = A.sx + t * dx, yy = A.sy + t * dy;
            // y in the closed face: left of O→B, B→C and C→O
            if (sgn(yy) < 0 || sgn(cross(cx - L0, cy, yx - L0, yy)) < 0 || sgn(cross(-cx, -cy, yx - cx, yy - cy)) < 0) continue;
            valid = in_cone(A, yx, yy) && in_cone(B, yx, yy);
          } catch (const NumericLimit&) {
            ++best.stats.undecided;
            continue;
          }
          if (!valid) continue;
          const Expr L = A.sigma + B.sigma + D;
          int vs;
          try {
            vs = exact::compare(L, bound);
          } catch (const NumericLimit&) {
            ++best.stats.undecided;
            continue;
          }
          if (vs > 0 || (vs == 0 && have_geodesic)) continue;
          // its class, from an edge walk homotopic to it
          std::vector<Index> walk = A.record >= 0 ? ws.walk_to_window(A.record) : ws.walk_to_vertex(m.origin(A.h));
          for (Index g = A.h; g != B.h; g = m.next(g)) walk.push_back(g);
          const std::vector<Index> back = B.record >= 0 ? ws.walk_to_window(B.record) : ws.walk_to_vertex(m.origin(B.h));
          for (size_t k = back.size(); k-- > 0;) walk.push_back(HalfedgeMesh::twin(back[k]));
          if (walk.empty()) continue;
          ++best.stats.curves_classified;
          const bool nontrivial = kind == Nontrivial::kNoncontractible ? !topo.contractible(walk) : !topo.separating(walk);
          if (!nontrivial) continue;
          have_geodesic = true;
          bound = L;
          const exact::Enclosure en = exact::enclose(L, 64);
          bound_hi = en.hi;
          best.found = true;
          best.length = L;
          best.length_lower = en.lo, best.length_upper = en.hi, best.length_value = L.to_double();
          best.basepoint = x;
          best.antipode_face = f;
          const Expr b2 = yy / cy, b1 = (yx - b2 * cx) / L0;
          best.antipode_barycentric = {Expr(1) - b1 - b2, b1, b2};
          best.walk = walk;
          best.separating = topo.separating(walk);
          auto half = [&](const Entry& e) {
            if (e.record < 0) return ws.vertex_path(m.origin(e.h));
            Expr qx, qy;
            frame_point(g0, e.h, yx, yy, qx, qy);
            return ws.path_to(e.record, qx, qy);
          };
          best.half_a = half(A), best.half_b = half(B);
        }
    }
    if (opt.progress) opt.progress(bi + 1, basepoints.size(), bound_hi);
  }
  if (!best.found) {
    // The graph's cycle is no longer than any curve found: it is the answer
    // as a closed curve of the kind (a geodesic one is no shorter).
    best.found = true;
    best.length = best.graph.length;
    best.length_value = best.graph.length_value, best.length_lower = best.graph.length_lower, best.length_upper = best.graph.length_upper;
    best.basepoint = best.graph.basepoint;
    best.walk = best.graph.halfedges;
    best.separating = best.graph.separating;
  }
  best.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace systole::topology

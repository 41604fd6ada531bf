#include "systole/intrinsic/common_subdivision.hpp"

#include <algorithm>
#include <stdexcept>

#include "systole/exact/predicates.hpp"
#include "systole/geometry/layout.hpp"

namespace systole::intrinsic {

namespace {
using geometry::Point2;
using HM = mesh::HalfedgeMesh;

Expr cross(const Point2& a, const Point2& b) { return a.x * b.y - a.y * b.x; }
Point2 sub(const Point2& a, const Point2& b) { return {a.x - b.x, a.y - b.y}; }

// A place on the boundary of one input face: corner k (0..2, in the order
// of face_halfedge) or a crossing vertex on a side.
struct Slot {
  bool corner;
  Index id;  // corner index or subdivision vertex
  bool operator==(const Slot& o) const { return corner == o.corner && id == o.id; }
};
struct Chord {
  Slot a, b;
};

int corner_of(const HalfedgeMesh& m, Index h) {
  Index f = m.face(h), fh = m.face_halfedge(f);
  if (h == fh) return 0;
  if (h == m.next(fh)) return 1;
  return 2;
}
}  // namespace

CommonSubdivision common_subdivision(const IntrinsicTriangulation& t) {
  const Surface& s = t.input();
  const auto& m = s.mesh();
  const auto& im = t.mesh();
  CommonSubdivision out;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    CommonSubdivision::Vertex x;
    x.on_input.kind = InputPoint::Kind::kVertex;
    x.on_input.element = v;
    x.on_intrinsic = {true, v, Expr(0)};
    out.vertices.push_back(std::move(x));
  }
  // Crossing vertices on each input edge, with their parameter along 2a.
  std::vector<std::vector<std::pair<Expr, Index>>> on_edge(static_cast<size_t>(m.num_edges()));
  std::vector<std::vector<Chord>> chords(static_cast<size_t>(m.num_faces()));
  for (Index e = 0; e < im.num_edges(); ++e) {
    if (t.shared(e)) continue;
    Index h = HM::halfedge(e);
    auto cs = t.crossing_sequence(h);
    Point2 Q;
    {
      geometry::StripBuilder probe(s, cs.start);
      for (Index g : cs.crossed) probe.cross(g);
      Q = probe.unfolding().points.back();
    }
    geometry::StripBuilder b(s, cs.start);
    Slot prev{true, corner_of(m, cs.start)};
    for (Index g : cs.crossed) {
      int k = b.side(g);
      const Point2& pa = b.corner(k);
      const Point2& pb = b.corner((k + 1) % 3);
      Point2 d = sub(pb, pa);
      Expr along_h = cross(pa, d) / cross(Q, d);     // where on h (from its origin)
      Expr along_g = cross(Q, pa) / cross(Q, sub(pa, pb));  // where on g (from its origin)
      CommonSubdivision::Vertex x;
      x.on_input.kind = InputPoint::Kind::kEdge;
      x.on_input.element = HM::edge(g);
      x.on_input.t = (g & 1) ? Expr(1) - along_g : along_g;
      x.on_intrinsic = {false, e, along_h};
      Index id = static_cast<Index>(out.vertices.size());
      on_edge[static_cast<size_t>(HM::edge(g))].push_back({x.on_input.t, id});
      out.vertices.push_back(std::move(x));
      chords[static_cast<size_t>(m.face(g))].push_back({prev, {false, id}});
      prev = {false, id};
      b.cross(g);
    }
    chords[static_cast<size_t>(m.face(b.cur(2)))].push_back({prev, {true, corner_of(m, b.cur(2))}});
  }
  for (auto& list : on_edge)
    std::sort(list.begin(), list.end(), [](const auto& x, const auto& y) { return exact::compare(x.first, y.first) < 0; });

  for (Index f = 0; f < m.num_faces(); ++f) {
    // The boundary cycle, counterclockwise, and the input sides each slot is on.
    std::vector<Slot> cyc;
    std::vector<std::array<int, 2>> sides;  // up to two sides of f (0..2), -1 for none
    Index fh = m.face_halfedge(f);
    Index hs[3] = {fh, m.next(fh), m.prev(fh)};
    for (int k = 0; k < 3; ++k) {
      cyc.push_back({true, k});
      sides.push_back({k, (k + 2) % 3});
      const auto& list = on_edge[static_cast<size_t>(HM::edge(hs[k]))];
      auto add = [&](Index id) {
        cyc.push_back({false, id});
        sides.push_back({k, -1});
      };
      if (hs[k] & 1)
        for (auto it = list.rbegin(); it != list.rend(); ++it) add(it->second);
      else
        for (const auto& p : list) add(p.second);
    }
    const int n = static_cast<int>(cyc.size());
    auto pos = [&](const Slot& sl) {
      for (int i = 0; i < n; ++i)
        if (cyc[static_cast<size_t>(i)] == sl) return i;
      throw std::logic_error("common subdivision: chord end not on its face");
    };
    // Outgoing edges per boundary position, sorted counterclockwise (for a
    // convex cycle: by cyclic offset of the other end).
    std::vector<std::vector<int>> outgoing(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      outgoing[static_cast<size_t>(i)].push_back((i + 1) % n);
      outgoing[static_cast<size_t>(i)].push_back((i + n - 1) % n);  // reversed boundary: outer face only
    }
    for (const auto& c : chords[static_cast<size_t>(f)]) {
      int a = pos(c.a), b = pos(c.b);
      outgoing[static_cast<size_t>(a)].push_back(b);
      outgoing[static_cast<size_t>(b)].push_back(a);
    }
    for (int i = 0; i < n; ++i) {
      auto& o = outgoing[static_cast<size_t>(i)];
      std::sort(o.begin(), o.end(), [&](int x, int y) { return (x - i + n) % n < (y - i + n) % n; });
      o.erase(std::unique(o.begin(), o.end()), o.end());
    }
    // Faces left of each directed edge (boundary edges ccw, chords both ways).
    std::vector<std::vector<char>> used(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      used[static_cast<size_t>(i)].assign(outgoing[static_cast<size_t>(i)].size(), 0);
      used[static_cast<size_t>(i)].back() = 1;  // the reversed boundary edge sorts last
    }
    auto slot_vertex = [&](int i) {
      const Slot& sl = cyc[static_cast<size_t>(i)];
      return sl.corner ? m.origin(hs[sl.id]) : sl.id;
    };
    for (int i = 0; i < n; ++i)
      for (size_t j = 0; j < outgoing[static_cast<size_t>(i)].size(); ++j) {
        if (used[static_cast<size_t>(i)][j]) continue;
        std::vector<int> poly;
        int u = i;
        size_t ju = j;
        for (int guard = 0; guard <= 2 * n + 2; ++guard) {
          used[static_cast<size_t>(u)][ju] = 1;
          poly.push_back(u);
          int v = outgoing[static_cast<size_t>(u)][ju];
          // At v, the edge just before v→u in counterclockwise order.
          const auto& ov = outgoing[static_cast<size_t>(v)];
          size_t back = static_cast<size_t>(std::find(ov.begin(), ov.end(), u) - ov.begin());
          if (back == ov.size()) throw std::logic_error("common subdivision: missing reverse edge");
          size_t nj = (back + ov.size() - 1) % ov.size();
          u = v;
          ju = nj;
          if (u == i && ju == j) break;
        }
        Index pid = static_cast<Index>(out.polygons.size());
        std::vector<Index> verts;
        for (int p : poly) verts.push_back(slot_vertex(p));
        out.polygons.push_back(verts);
        out.polygon_input_face.push_back(f);
        // Triangulate by clipping strictly convex corners; three slots are
        // collinear exactly when they share a side of f.
        std::vector<int> ring = poly;
        auto collinear = [&](int a, int b, int c) {
          for (int x : sides[static_cast<size_t>(b)])
            if (x >= 0) {
              auto on = [&](int q) {
                return sides[static_cast<size_t>(q)][0] == x || sides[static_cast<size_t>(q)][1] == x;
              };
              if (on(a) && on(c)) return true;
            }
          return false;
        };
        while (ring.size() > 3) {
          size_t r = ring.size(), k = 0;
          while (k < r && collinear(ring[(k + r - 1) % r], ring[k], ring[(k + 1) % r])) ++k;
          if (k == r) throw std::logic_error("common subdivision: polygon without a corner");
          out.triangles.push_back({slot_vertex(ring[(k + r - 1) % r]), slot_vertex(ring[k]), slot_vertex(ring[(k + 1) % r])});
          out.triangle_polygon.push_back(pid);
          ring.erase(ring.begin() + static_cast<long>(k));
        }
        if (ring.size() == 3) {
          if (collinear(ring[0], ring[1], ring[2])) throw std::logic_error("common subdivision: degenerate polygon");
          out.triangles.push_back({slot_vertex(ring[0]), slot_vertex(ring[1]), slot_vertex(ring[2])});
          out.triangle_polygon.push_back(pid);
        }
      }
  }
  return out;
}

}  // namespace systole::intrinsic

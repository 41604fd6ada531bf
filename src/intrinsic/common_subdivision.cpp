#include "systole/intrinsic/common_subdivision.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"

namespace systole::intrinsic {

namespace {
using HM = mesh::HalfedgeMesh;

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

// A crossing seen from the intrinsic edge: its vertex and the input halfedge
// it crosses, as the halfedge of the face 2e is in before the crossing.
struct Crossing {
  Index vertex = -1;
  Index crossed = -1;
};

// Double-precision layout along a strip (for positions and parameters).
struct P2 {
  double x, y;
};
P2 apex_d(P2 p, P2 q, double pq2, double to_p, double to_q) {
  double t = (to_p - to_q + pq2) / (2 * pq2);
  double h16 = 2 * (pq2 * to_p + to_p * to_q + to_q * pq2) - (pq2 * pq2 + to_p * to_p + to_q * to_q);
  double u = std::sqrt(std::max(0.0, h16)) / (2 * pq2);
  double dx = q.x - p.x, dy = q.y - p.y;
  return {p.x + t * dx - u * dy, p.y + t * dy + u * dx};
}
double crs(P2 a, P2 b) {
  return a.x * b.y - a.y * b.x;
}
}  // namespace

std::array<double, 3> CommonSubdivision::position(const Surface& s, size_t i) const {
  std::array<double, 3> r{0, 0, 0};
  if (!s.embedded()) return r;
  const Vertex& v = vertices[i];
  auto P = [&](Index x, int k) { return exact::to_double(s.positions()[static_cast<size_t>(x)][static_cast<size_t>(k)]); };
  if (v.on_input.kind == InputPoint::Kind::kVertex) {
    for (int k = 0; k < 3; ++k) r[static_cast<size_t>(k)] = P(v.on_input.element, k);
    return r;
  }
  Index a = s.mesh().origin(2 * v.on_input.element), b = s.mesh().tip(2 * v.on_input.element);
  for (int k = 0; k < 3; ++k) r[static_cast<size_t>(k)] = (1 - v.input_t) * P(a, k) + v.input_t * P(b, k);
  return r;
}

CommonSubdivision common_subdivision(const IntrinsicTriangulation& t, bool exact_parameters, std::uint64_t limit) {
  const Surface& s = t.input();
  const auto& m = s.mesh();
  const auto& im = t.mesh();
  CommonSubdivision out;
  out.exact_parameters = exact_parameters;
  out.polygon_offsets.push_back(0);
  // Slots of the crossings along every intrinsic edge (CSR, in order along 2e).
  std::vector<std::uint64_t> offset(static_cast<size_t>(im.num_edges()) + 1, 0);
  for (Index e = 0; e < im.num_edges(); ++e) {
    auto n = t.normal_coordinate(e).to_int64();
    if (!n || offset[static_cast<size_t>(e)] + static_cast<std::uint64_t>(*n) > limit)
      throw NumericLimit("common subdivision: more than " + std::to_string(limit) + " crossings (normal coordinate " +
                         t.normal_coordinate(e).to_string() + " on edge " + std::to_string(e) + ")");
    offset[static_cast<size_t>(e) + 1] = offset[static_cast<size_t>(e)] + static_cast<std::uint64_t>(*n);
  }
  std::vector<Crossing> slot(offset.back());
  out.vertices.reserve(static_cast<size_t>(m.num_vertices()) + slot.size());
  for (Index v = 0; v < m.num_vertices(); ++v) {
    CommonSubdivision::Vertex x;
    x.on_input.kind = InputPoint::Kind::kVertex;
    x.on_input.element = v;
    x.on_intrinsic = {true, v, Expr(0)};
    out.vertices.push_back(std::move(x));
  }
  // Walk every input edge: crossings in order along it (its side lists).
  std::vector<std::vector<Index>> on_edge(static_cast<size_t>(m.num_edges()));
  for (Index a = 0; a < m.num_edges(); ++a) {
    Index ha = HM::halfedge(a);
    t.walk_input_edge(ha, [&](Index sh, std::int64_t p) {
      Index e = HM::edge(sh);
      std::int64_t n = static_cast<std::int64_t>(offset[static_cast<size_t>(e) + 1] - offset[static_cast<size_t>(e)]);
      std::int64_t along = (sh & 1) ? n - p + 1 : p;  // 1-based along 2e
      Index id = static_cast<Index>(out.vertices.size());
      CommonSubdivision::Vertex x;
      x.on_input.kind = InputPoint::Kind::kEdge;
      x.on_input.element = a;
      x.on_intrinsic = {false, e, Expr(0)};
      out.vertices.push_back(std::move(x));
      on_edge[static_cast<size_t>(a)].push_back(id);
      // The walk leaves face(sh) through sh, so ha crosses sh from its left:
      // for sh = 2e, 2e then crosses ha from ha's right (face(twin ha)).
      Crossing& c = slot[offset[static_cast<size_t>(e)] + static_cast<std::uint64_t>(along - 1)];
      c.vertex = id;
      c.crossed = (sh & 1) ? ha : HM::twin(ha);
    });
  }
  // Chords: the pieces of every intrinsic edge inside input faces; and the
  // parameters of its crossings (doubles always, exact on request).
  std::vector<std::vector<Chord>> chords(static_cast<size_t>(m.num_faces()));
  std::vector<double> sq(static_cast<size_t>(m.num_edges()));
  for (Index e = 0; e < m.num_edges(); ++e) sq[static_cast<size_t>(e)] = s.squared_length(e).to_double();
  for (Index e = 0; e < im.num_edges(); ++e) {
    const size_t b0 = offset[static_cast<size_t>(e)], b1 = offset[static_cast<size_t>(e) + 1];
    if (b0 == b1) continue;
    // Pieces.
    Index first = slot[b0].crossed;
    chords[static_cast<size_t>(m.face(first))].push_back({{true, corner_of(m, m.prev(first))}, {false, slot[b0].vertex}});
    for (size_t k = b0; k + 1 < b1; ++k) {
      Index f = m.face(HM::twin(slot[k].crossed));
      chords[static_cast<size_t>(f)].push_back({{false, slot[k].vertex}, {false, slot[k + 1].vertex}});
    }
    Index last = HM::twin(slot[b1 - 1].crossed);
    chords[static_cast<size_t>(m.face(last))].push_back({{false, slot[b1 - 1].vertex}, {true, corner_of(m, m.prev(last))}});
    // Parameters in doubles: lay the strip out and intersect.
    {
      // Frame: origin(2e) = corner opposite `first` at (0,0); lay out face(first) from prev(first).
      Index h0 = m.prev(first);  // from the start corner to origin(first)
      double L2 = sq[static_cast<size_t>(m.edge(h0))];
      P2 p0{0, 0}, p1{L2, 0};
      P2 p2 = apex_d(p0, p1, L2, sq[static_cast<size_t>(m.edge(m.prev(h0)))], sq[static_cast<size_t>(m.edge(m.next(h0)))]);
      // Current face corners by halfedge origin: h0 → p0, next(h0) = first → p1, prev(h0) → p2.
      Index cur[3] = {h0, m.next(h0), m.prev(h0)};
      P2 at[3] = {p0, p1, p2};
      std::vector<std::pair<P2, P2>> ends;
      for (size_t k = b0; k < b1; ++k) {
        int j = 0;
        while (j < 3 && cur[j] != slot[k].crossed) ++j;
        SYSTOLE_ASSERT(!(j == 3), "common subdivision: strip out of step");
        P2 pa = at[j], pb = at[(j + 1) % 3];
        ends.push_back({pa, pb});
        Index tw = HM::twin(slot[k].crossed);
        P2 r = apex_d(pb, pa, sq[static_cast<size_t>(m.edge(tw))], sq[static_cast<size_t>(m.edge(m.prev(tw)))],
                      sq[static_cast<size_t>(m.edge(m.next(tw)))]);
        cur[0] = tw, cur[1] = m.next(tw), cur[2] = m.prev(tw);
        at[0] = pb, at[1] = pa, at[2] = r;
      }
      P2 Q = at[2];
      for (size_t k = b0; k < b1; ++k) {
        auto [pa, pb] = ends[k - b0];
        P2 d{pb.x - pa.x, pb.y - pa.y};
        double along_h = crs(pa, d) / crs(Q, d);
        double along_g = crs(Q, pa) / crs(Q, {pa.x - pb.x, pa.y - pb.y});
        auto& v = out.vertices[static_cast<size_t>(slot[k].vertex)];
        v.intrinsic_t = along_h;
        v.input_t = (slot[k].crossed & 1) ? 1 - along_g : along_g;
      }
    }
    if (exact_parameters) {
      std::vector<Index> seq;
      for (size_t k = b0; k < b1; ++k) seq.push_back(slot[k].crossed);
      auto ex = edge_crossings(s, m.prev(first), seq);
      for (size_t k = b0; k < b1; ++k) {
        auto& v = out.vertices[static_cast<size_t>(slot[k].vertex)];
        v.on_intrinsic.t = ex[k - b0].along_intrinsic;
        v.on_input.t = ex[k - b0].along_input;
      }
    }
  }

  // Buffers reused from face to face (most faces are small).
  std::vector<Slot> cyc;
  std::vector<std::array<int, 2>> sides;  // up to two sides of f (0..2), -1 for none
  std::vector<std::vector<int>> outgoing;
  std::vector<std::vector<char>> used;
  for (Index f = 0; f < m.num_faces(); ++f) {
    Index fh = m.face_halfedge(f);
    Index hs[3] = {fh, m.next(fh), m.prev(fh)};
    // An input face no intrinsic edge enters is a face of the subdivision.
    if (chords[static_cast<size_t>(f)].empty() && on_edge[static_cast<size_t>(HM::edge(hs[0]))].empty() &&
        on_edge[static_cast<size_t>(HM::edge(hs[1]))].empty() && on_edge[static_cast<size_t>(HM::edge(hs[2]))].empty()) {
      out.triangle_polygon.push_back(static_cast<Index>(out.polygon_input_face.size()));
      for (int k = 0; k < 3; ++k) out.polygon_vertices.push_back(m.origin(hs[k]));
      out.polygon_offsets.push_back(out.polygon_vertices.size());
      out.polygon_input_face.push_back(f);
      out.triangles.push_back({m.origin(hs[0]), m.origin(hs[1]), m.origin(hs[2])});
      continue;
    }
    // The boundary cycle, counterclockwise, and the input sides each slot is on.
    cyc.clear();
    sides.clear();
    for (int k = 0; k < 3; ++k) {
      cyc.push_back({true, k});
      sides.push_back({k, (k + 2) % 3});
      const auto& list = on_edge[static_cast<size_t>(HM::edge(hs[k]))];  // in order along 2a
      auto add = [&](Index id) {
        cyc.push_back({false, id});
        sides.push_back({k, -1});
      };
      if (hs[k] & 1)
        for (auto it = list.rbegin(); it != list.rend(); ++it) add(*it);
      else
        for (Index id : list) add(id);
    }
    const int n = static_cast<int>(cyc.size());
    auto pos = [&](const Slot& sl) {
      for (int i = 0; i < n; ++i)
        if (cyc[static_cast<size_t>(i)] == sl) return i;
      throw std::logic_error("common subdivision: chord end not on its face");
    };
    // Outgoing edges per boundary position, sorted counterclockwise (for a
    // convex cycle: by cyclic offset of the other end).
    if (outgoing.size() < static_cast<size_t>(n)) outgoing.resize(static_cast<size_t>(n)), used.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      outgoing[static_cast<size_t>(i)].clear();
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
          SYSTOLE_ASSERT(!(back == ov.size()), "common subdivision: missing reverse edge");
          size_t nj = (back + ov.size() - 1) % ov.size();
          u = v;
          ju = nj;
          if (u == i && ju == j) break;
        }
        Index pid = static_cast<Index>(out.polygon_input_face.size());
        for (int p : poly) out.polygon_vertices.push_back(slot_vertex(p));
        out.polygon_offsets.push_back(out.polygon_vertices.size());
        out.polygon_input_face.push_back(f);
        // Triangulate by clipping strictly convex corners; three slots are
        // collinear exactly when they share a side of f.
        std::vector<int> ring = poly;
        auto collinear = [&](int a, int b, int c) {
          for (int x : sides[static_cast<size_t>(b)])
            if (x >= 0) {
              auto on = [&](int q) { return sides[static_cast<size_t>(q)][0] == x || sides[static_cast<size_t>(q)][1] == x; };
              if (on(a) && on(c)) return true;
            }
          return false;
        };
        while (ring.size() > 3) {
          size_t r = ring.size(), k = 0;
          while (k < r && collinear(ring[(k + r - 1) % r], ring[k], ring[(k + 1) % r])) ++k;
          SYSTOLE_ASSERT(!(k == r), "common subdivision: polygon without a corner");
          out.triangles.push_back({slot_vertex(ring[(k + r - 1) % r]), slot_vertex(ring[k]), slot_vertex(ring[(k + 1) % r])});
          out.triangle_polygon.push_back(pid);
          ring.erase(ring.begin() + static_cast<long>(k));
        }
        if (ring.size() == 3) {
          SYSTOLE_ASSERT(!(collinear(ring[0], ring[1], ring[2])), "common subdivision: degenerate polygon");
          out.triangles.push_back({slot_vertex(ring[0]), slot_vertex(ring[1]), slot_vertex(ring[2])});
          out.triangle_polygon.push_back(pid);
        }
      }
  }
  return out;
}

}  // namespace systole::intrinsic

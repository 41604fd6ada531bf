#include "systole/mesh/soup_analysis.hpp"

#include <algorithm>
#include <numeric>

#include "edge_groups.hpp"
#include "orientation_parity.hpp"
#include "systole/errors.hpp"

namespace systole::mesh {

namespace {
struct DSU {
  std::vector<Index> p;
  explicit DSU(size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  Index find(Index x) {
    while (p[static_cast<size_t>(x)] != x) x = p[static_cast<size_t>(x)] = p[static_cast<size_t>(p[static_cast<size_t>(x)])];
    return x;
  }
  void unite(Index a, Index b) { p[static_cast<size_t>(find(a))] = find(b); }
};

std::string ids(const std::vector<Index>& v, size_t limit) {
  std::string s;
  for (size_t i = 0; i < v.size() && i < limit; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > limit) s += ", ... (" + std::to_string(v.size()) + " in all)";
  return s;
}
}  // namespace

std::vector<std::string> SoupReport::problems(size_t limit) const {
  std::vector<std::string> out;
  if (!repeated_vertex_faces.empty()) out.push_back("faces with a repeated vertex: " + ids(repeated_vertex_faces, limit));
  if (!nonmanifold_edges.empty()) {
    std::string s = "nonmanifold edges (more than two faces): ";
    for (size_t i = 0; i < nonmanifold_edges.size() && i < limit; ++i)
      s += (i ? ", " : "") + std::string("(") + std::to_string(nonmanifold_edges[i][0]) + "," + std::to_string(nonmanifold_edges[i][1]) +
           ")";
    if (nonmanifold_edges.size() > limit) s += ", ... (" + std::to_string(nonmanifold_edges.size()) + " in all)";
    out.push_back(s);
  }
  if (!nonmanifold_vertices.empty()) out.push_back("nonmanifold vertices: " + ids(nonmanifold_vertices, limit));
  if (!orientable) out.push_back("nonorientable: the faces cannot be oriented consistently (e.g. a Moebius strip)");
  return out;
}

SoupReport analyze_soup(const TriangleSoup& soup, std::vector<std::array<Index, 3>>* oriented) {
  SoupReport r;
  const auto& T = soup.triangles;
  const size_t F = T.size();
  const Index V = soup.num_vertices;
  std::vector<char> used(static_cast<size_t>(V), 0), degenerate(F, 0);
  for (size_t f = 0; f < F; ++f) {
    const auto& t = T[f];
    for (Index v : t) {
      SYSTOLE_CHECK_ARGUMENT(!(v < 0 || v >= V),
                             "face " + std::to_string(f) + " has a vertex index out of range (" + std::to_string(v) + ")");
      used[static_cast<size_t>(v)] = 1;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      degenerate[f] = 1;
      r.repeated_vertex_faces.push_back(static_cast<Index>(f));
    }
  }
  for (Index v = 0; v < V; ++v)
    if (!used[static_cast<size_t>(v)]) r.isolated_vertices.push_back(v);
  auto end_a = [&](std::uint32_t p) { return T[p / 3][p % 3]; };
  auto end_b = [&](std::uint32_t p) { return T[p / 3][(p % 3 + 1) % 3]; };
  // Every side with two distinct ends, by undirected edge. The edges of the
  // surface are those of the faces without a repeated vertex; the faces with
  // one still join the fans at their vertices (below).
  const detail::EdgeGroups groups = detail::group_sides(V, T, [&](std::uint32_t p) { return end_a(p) != end_b(p); });
  auto face_of = [](std::uint32_t p) { return static_cast<Index>(p / 3); };

  // Orientation by 2-colouring faces across manifold edges: neighbours that
  // traverse their shared edge in the same direction need opposite parity.
  // Fans: corner 3f + i (face f at its vertex t[i]) is joined to the corners
  // of the same vertex in the faces sharing an edge with f there; a vertex is
  // nonmanifold when its corners do not form a single class.
  std::vector<std::vector<std::pair<Index, int>>> adj(F);  // (neighbour, same-direction?)
  DSU comp(F), corner(3 * F);
  for (size_t f = 0; f < F; ++f)  // a vertex repeated in a face: one corner
    for (size_t i = 0; i < 3; ++i)
      for (size_t j = i + 1; j < 3; ++j)
        if (T[f][i] == T[f][j]) corner.unite(static_cast<Index>(3 * f + i), static_cast<Index>(3 * f + j));
  std::vector<std::uint32_t> list;       // the group's sides on faces without a repeated vertex
  std::vector<std::uint32_t> edge_side;  // per surface edge: one of its sides
  std::vector<std::uint32_t> edge_count;
  for (size_t g = 0; g < groups.size(); ++g) {
    list.clear();
    const std::uint32_t s0 = groups.side[groups.start[g]];
    const Index lo = (std::min)(end_a(s0), end_b(s0));
    Index first_lo = -1, first_hi = -1;
    for (std::uint32_t k = groups.start[g]; k < groups.start[g + 1]; ++k) {
      const std::uint32_t p = groups.side[k];
      const std::uint32_t f = p / 3, i = p % 3, j = (i + 1) % 3;
      // the corners of this face at the edge's smaller and larger end
      const Index c_lo = static_cast<Index>(3 * f + (end_a(p) == lo ? i : j)), c_hi = static_cast<Index>(3 * f + (end_a(p) == lo ? j : i));
      if (first_lo < 0) first_lo = c_lo, first_hi = c_hi;
      corner.unite(first_lo, c_lo);
      corner.unite(first_hi, c_hi);
      if (!degenerate[f]) list.push_back(p);
    }
    if (list.empty()) continue;
    edge_side.push_back(list[0]);
    edge_count.push_back(static_cast<std::uint32_t>(list.size()));
    if (list.size() == 1) ++r.boundary_edges;
    if (list.size() > 2) r.nonmanifold_edges.push_back({lo, (std::max)(end_a(s0), end_b(s0))});
    for (size_t i = 1; i < list.size(); ++i) comp.unite(face_of(list[0]), face_of(list[i]));
    if (list.size() == 2) {
      const int same = (end_a(list[0]) < end_b(list[0])) == (end_a(list[1]) < end_b(list[1]));
      adj[static_cast<size_t>(face_of(list[0]))].push_back({face_of(list[1]), same});
      adj[static_cast<size_t>(face_of(list[1]))].push_back({face_of(list[0]), same});
    }
  }
  r.edges = static_cast<Index>(edge_side.size());
  std::sort(r.nonmanifold_edges.begin(), r.nonmanifold_edges.end());
  {
    // A component is a connected piece of the space: faces that share only a
    // vertex (a bowtie) are one component, nonmanifold at that vertex.
    std::vector<Index> first_face(static_cast<size_t>(V), kNone);
    for (size_t f = 0; f < F; ++f)
      for (Index v : T[f]) {
        Index& g = first_face[static_cast<size_t>(v)];
        if (g == kNone)
          g = static_cast<Index>(f);
        else
          comp.unite(g, static_cast<Index>(f));
      }
  }
  std::vector<int> parity;
  std::vector<char> comp_orientable(F, 1);
  for (Index f : detail::orientation_parity(adj, parity)) comp_orientable[static_cast<size_t>(comp.find(f))] = 0;
  {
    std::vector<Index> fan(static_cast<size_t>(V), kNone);  // the class of the vertex's first corner
    std::vector<char> bad(static_cast<size_t>(V), 0);
    for (size_t c = 0; c < 3 * F; ++c) {
      const Index v = T[c / 3][c % 3];
      const Index k = corner.find(static_cast<Index>(c));
      Index& first = fan[static_cast<size_t>(v)];
      if (first == kNone)
        first = k;
      else if (first != k)
        bad[static_cast<size_t>(v)] = 1;
    }
    for (Index v = 0; v < V; ++v)
      if (bad[static_cast<size_t>(v)]) r.nonmanifold_vertices.push_back(v);
  }

  // Components (over faces, numbered in order of their first face) with
  // their Euler characteristic.
  std::vector<Index> cid(F, kNone);  // by root face
  for (size_t f = 0; f < F; ++f) {
    Index& c = cid[static_cast<size_t>(comp.find(static_cast<Index>(f)))];
    if (c == kNone) {
      c = static_cast<Index>(r.components.size());
      r.components.emplace_back();
    }
  }
  auto component_of = [&](Index f) { return cid[static_cast<size_t>(comp.find(f))]; };
  std::vector<Index> vcomp(static_cast<size_t>(V), kNone);
  for (size_t f = 0; f < F; ++f) {
    const Index id = component_of(static_cast<Index>(f));
    ComponentTopology& c = r.components[static_cast<size_t>(id)];
    ++c.faces;
    if (!comp_orientable[static_cast<size_t>(comp.find(static_cast<Index>(f)))]) c.orientable = false;
    for (Index v : T[f]) {
      Index& vc = vcomp[static_cast<size_t>(v)];
      if (vc != kNone) {
        if (vc != id) c.manifold = false;
        continue;
      }
      vc = id;
      ++c.vertices;
    }
  }
  // Boundary loops: components of the graph of boundary edges.
  DSU bl(static_cast<size_t>(V));
  std::vector<char> on_boundary(static_cast<size_t>(V), 0);
  for (size_t e = 0; e < edge_side.size(); ++e) {
    const std::uint32_t p = edge_side[e];
    ComponentTopology& c = r.components[static_cast<size_t>(component_of(face_of(p)))];
    ++c.edges;
    if (edge_count[e] > 2) c.manifold = false;
    if (edge_count[e] == 1) {
      const Index a = end_a(p), b = end_b(p);
      bl.unite(a, b);
      on_boundary[static_cast<size_t>(a)] = on_boundary[static_cast<size_t>(b)] = 1;
    }
  }
  std::vector<char> counted(static_cast<size_t>(V), 0);
  for (Index v = 0; v < V; ++v) {
    if (!on_boundary[static_cast<size_t>(v)]) continue;
    Index root = bl.find(v);
    if (counted[static_cast<size_t>(root)]) continue;
    counted[static_cast<size_t>(root)] = 1;
    ++r.components[static_cast<size_t>(vcomp[static_cast<size_t>(v)])].boundary_loops;
  }
  for (Index v : r.nonmanifold_vertices) r.components[static_cast<size_t>(vcomp[static_cast<size_t>(v)])].manifold = false;
  for (Index f : r.repeated_vertex_faces) r.components[static_cast<size_t>(component_of(f))].manifold = false;
  for (auto& c : r.components) {
    c.euler = static_cast<long>(c.vertices) - c.edges + c.faces;
    long k = 2 - c.euler - c.boundary_loops;
    c.genus = c.orientable ? k / 2 : k;
    if (!c.orientable) r.orientable = false;
  }
  if (r.orientable) {
    for (size_t f = 0; f < F; ++f)
      if (parity[f] == 1) r.reoriented_faces.push_back(static_cast<Index>(f));
    if (oriented) {
      *oriented = soup.triangles;
      for (Index f : r.reoriented_faces) std::swap((*oriented)[static_cast<size_t>(f)][1], (*oriented)[static_cast<size_t>(f)][2]);
    }
  }
  return r;
}

std::vector<ComponentTopology> components(const HalfedgeMesh& m) {
  // Label faces by component (flood fill across edges).
  std::vector<Index> comp(static_cast<size_t>(m.num_faces()), kNone);
  std::vector<ComponentTopology> cs;
  for (Index f0 = 0; f0 < m.num_faces(); ++f0) {
    if (comp[static_cast<size_t>(f0)] != kNone) continue;
    Index id = static_cast<Index>(cs.size());
    cs.emplace_back();
    std::vector<Index> stack{f0};
    comp[static_cast<size_t>(f0)] = id;
    while (!stack.empty()) {
      Index f = stack.back();
      stack.pop_back();
      ++cs[static_cast<size_t>(id)].faces;
      Index h = m.face_halfedge(f);
      for (int k = 0; k < 3; ++k, h = m.next(h)) {
        Index g = m.face(HalfedgeMesh::twin(h));
        if (g != kNone && comp[static_cast<size_t>(g)] == kNone) {
          comp[static_cast<size_t>(g)] = id;
          stack.push_back(g);
        }
      }
    }
  }
  // The component of a halfedge is that of its face, or of its twin's face.
  auto of = [&](Index h) { return comp[static_cast<size_t>(m.is_boundary(h) ? m.face(HalfedgeMesh::twin(h)) : m.face(h))]; };
  for (Index e = 0; e < m.num_edges(); ++e) ++cs[static_cast<size_t>(of(2 * e))].edges;
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (m.vertex_halfedge(v) != kNone) ++cs[static_cast<size_t>(of(m.vertex_halfedge(v)))].vertices;
  std::vector<char> seen(static_cast<size_t>(m.num_halfedges()), 0);
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    if (!m.is_boundary(h) || seen[static_cast<size_t>(h)]) continue;
    ++cs[static_cast<size_t>(of(h))].boundary_loops;
    for (Index g = h; !seen[static_cast<size_t>(g)]; g = m.next(g)) seen[static_cast<size_t>(g)] = 1;
  }
  for (auto& c : cs) {
    c.euler = static_cast<long>(c.vertices) - c.edges + c.faces;
    c.genus = (2 - c.euler - c.boundary_loops) / 2;
  }
  return cs;
}

HalfedgeMesh require_manifold(const TriangleSoup& soup, const std::string& what, SoupReport* report) {
  std::vector<std::array<Index, 3>> oriented;
  SoupReport r = analyze_soup(soup, &oriented);
  if (report) *report = r;
  std::vector<std::string> p = r.problems();
  if (!p.empty()) {
    std::string msg = what + ": not an orientable manifold surface";
    for (auto& s : p) msg += "; " + s;
    throw UnsupportedSurface(msg + " (run `systole info` for the full report)");
  }
  return HalfedgeMesh::from_triangles(soup.num_vertices, oriented);
}

}  // namespace systole::mesh

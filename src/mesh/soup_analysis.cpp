#include "systole/mesh/soup_analysis.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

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

std::uint64_t ukey(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

std::string ids(const std::vector<Index>& v, size_t limit) {
  std::string s;
  for (size_t i = 0; i < v.size() && i < limit; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > limit) s += ", ... (" + std::to_string(v.size()) + " in all)";
  return s;
}
}  // namespace

std::vector<std::string> SoupReport::problems(size_t limit) const {
  std::vector<std::string> out;
  if (!repeated_vertex_faces.empty())
    out.push_back("faces with a repeated vertex: " + ids(repeated_vertex_faces, limit));
  if (!nonmanifold_edges.empty()) {
    std::string s = "nonmanifold edges (more than two faces): ";
    for (size_t i = 0; i < nonmanifold_edges.size() && i < limit; ++i)
      s += (i ? ", " : "") + std::string("(") + std::to_string(nonmanifold_edges[i][0]) + "," +
           std::to_string(nonmanifold_edges[i][1]) + ")";
    if (nonmanifold_edges.size() > limit) s += ", ... (" + std::to_string(nonmanifold_edges.size()) + " in all)";
    out.push_back(s);
  }
  if (!nonmanifold_vertices.empty()) out.push_back("nonmanifold vertices: " + ids(nonmanifold_vertices, limit));
  if (!orientable) out.push_back("nonorientable: the faces cannot be oriented consistently (e.g. a Moebius strip)");
  return out;
}

SoupReport analyze_soup(const TriangleSoup& soup, std::vector<std::array<Index, 3>>* oriented) {
  SoupReport r;
  const size_t F = soup.triangles.size();
  const Index V = soup.num_vertices;
  // Undirected edges -> list of (face, +1 if the face runs a→b with a<b).
  std::unordered_map<std::uint64_t, std::vector<std::pair<Index, int>>> edges;
  edges.reserve(F * 2);
  std::vector<char> used(static_cast<size_t>(V), 0);
  for (size_t f = 0; f < F; ++f) {
    const auto& t = soup.triangles[f];
    for (Index v : t) used[static_cast<size_t>(v)] = 1;
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      r.repeated_vertex_faces.push_back(static_cast<Index>(f));
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      Index a = t[static_cast<size_t>(i)], b = t[static_cast<size_t>((i + 1) % 3)];
      edges[ukey(a, b)].push_back({static_cast<Index>(f), a < b ? 1 : -1});
    }
  }
  for (Index v = 0; v < V; ++v)
    if (!used[static_cast<size_t>(v)]) r.isolated_vertices.push_back(v);
  r.edges = static_cast<Index>(edges.size());

  // Orientation by 2-colouring faces across manifold edges: neighbours that
  // traverse their shared edge in the same direction need opposite parity.
  std::vector<std::vector<std::pair<Index, int>>> adj(F);  // (neighbour, same-direction?)
  DSU comp(F);
  for (auto& [k, list] : edges) {
    if (list.size() == 1) ++r.boundary_edges;
    if (list.size() > 2) {
      r.nonmanifold_edges.push_back({static_cast<Index>(k >> 32), static_cast<Index>(k & 0xffffffffu)});
    }
    for (size_t i = 1; i < list.size(); ++i) comp.unite(list[0].first, list[i].first);
    if (list.size() == 2) {
      int same = list[0].second == list[1].second;
      adj[static_cast<size_t>(list[0].first)].push_back({list[1].first, same});
      adj[static_cast<size_t>(list[1].first)].push_back({list[0].first, same});
    }
  }
  std::sort(r.nonmanifold_edges.begin(), r.nonmanifold_edges.end());
  std::vector<int> parity;
  std::vector<char> comp_orientable(F, 1);
  for (Index f : detail::orientation_parity(adj, parity)) comp_orientable[static_cast<size_t>(comp.find(f))] = 0;

  // Nonmanifold vertices: incident faces joined through edges at the vertex
  // must form a single fan.
  {
    std::vector<std::vector<Index>> vfaces(static_cast<size_t>(V));
    for (size_t f = 0; f < F; ++f)
      for (Index v : soup.triangles[f]) vfaces[static_cast<size_t>(v)].push_back(static_cast<Index>(f));
    for (Index v = 0; v < V; ++v) {
      auto& fs = vfaces[static_cast<size_t>(v)];
      if (fs.size() < 2) continue;
      std::sort(fs.begin(), fs.end());
      fs.erase(std::unique(fs.begin(), fs.end()), fs.end());
      std::map<Index, Index> local;
      for (size_t i = 0; i < fs.size(); ++i) local[fs[i]] = static_cast<Index>(i);
      DSU d(fs.size());
      // faces sharing an edge (v, w)
      std::unordered_map<Index, Index> first_with;
      for (Index f : fs) {
        const auto& t = soup.triangles[static_cast<size_t>(f)];
        for (Index w : t) {
          if (w == v) continue;
          auto it = first_with.find(w);
          if (it == first_with.end()) first_with[w] = f;
          else d.unite(local[f], local[it->second]);
        }
      }
      Index root = d.find(0);
      for (size_t i = 1; i < fs.size(); ++i)
        if (d.find(static_cast<Index>(i)) != root) {
          r.nonmanifold_vertices.push_back(v);
          break;
        }
    }
  }

  // Components (over faces) with their Euler characteristic.
  std::unordered_map<Index, size_t> cid;
  for (size_t f = 0; f < F; ++f) {
    Index c = comp.find(static_cast<Index>(f));
    if (!cid.count(c)) {
      cid[c] = r.components.size();
      r.components.emplace_back();
    }
  }
  std::vector<char> vseen(static_cast<size_t>(V), 0);
  std::vector<Index> vcomp(static_cast<size_t>(V), kNone);
  for (size_t f = 0; f < F; ++f) {
    ComponentTopology& c = r.components[cid[comp.find(static_cast<Index>(f))]];
    ++c.faces;
    if (!comp_orientable[static_cast<size_t>(comp.find(static_cast<Index>(f)))]) c.orientable = false;
    for (Index v : soup.triangles[f]) {
      if (vseen[static_cast<size_t>(v)]) {
        if (vcomp[static_cast<size_t>(v)] != static_cast<Index>(cid[comp.find(static_cast<Index>(f))])) c.manifold = false;
        continue;
      }
      vseen[static_cast<size_t>(v)] = 1;
      vcomp[static_cast<size_t>(v)] = static_cast<Index>(cid[comp.find(static_cast<Index>(f))]);
      ++c.vertices;
    }
  }
  // Boundary loops: components of the graph of boundary edges.
  DSU bl(static_cast<size_t>(V));
  std::vector<char> on_boundary(static_cast<size_t>(V), 0);
  for (auto& [k, list] : edges) {
    ComponentTopology& c = r.components[cid[comp.find(list[0].first)]];
    ++c.edges;
    if (list.size() > 2) c.manifold = false;
    if (list.size() == 1) {
      Index a = static_cast<Index>(k >> 32), b = static_cast<Index>(k & 0xffffffffu);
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
  for (Index f : r.repeated_vertex_faces) r.components[cid[comp.find(f)]].manifold = false;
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

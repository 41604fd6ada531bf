#include "systole/mesh/halfedge_mesh.hpp"

#include <numeric>

#include "edge_groups.hpp"
#include "systole/errors.hpp"

namespace systole::mesh {

namespace {
struct UnionFind {
  std::vector<Index> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  Index find(Index x) {
    while (parent[static_cast<size_t>(x)] != x) {
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  }
  void unite(Index a, Index b) { parent[static_cast<size_t>(find(a))] = find(b); }
};
}  // namespace

void HalfedgeMesh::set_face(Index f, Index h0, Index h1, Index h2) {
  link(h0, h1);
  link(h1, h2);
  link(h2, h0);
  for (Index h : {h0, h1, h2}) face_[static_cast<size_t>(h)] = f;
  face_he_[static_cast<size_t>(f)] = h0;
}

Index HalfedgeMesh::new_edge() {
  Index e = num_edges();
  for (int i = 0; i < 2; ++i) {
    next_.push_back(kNone);
    prev_.push_back(kNone);
    origin_.push_back(kNone);
    face_.push_back(kNone);
  }
  return e;
}

Index HalfedgeMesh::new_vertex(Index out) {
  vertex_he_.push_back(out);
  return num_vertices() - 1;
}

Index HalfedgeMesh::new_face() {
  face_he_.push_back(kNone);
  return num_faces() - 1;
}

// Links boundary halfedges into loops. A boundary halfedge b = twin(h) ends at
// origin(h); its successor is the boundary halfedge leaving origin(h), found by
// rotating from h through faces (this works for Δ-complexes too).
void HalfedgeMesh::finish_boundary_and_vertices(Index num_vertices_hint, bool from_labels) {
  const Index H = num_halfedges();
  for (Index b = 0; b < H; ++b) {
    if (!is_boundary(b)) continue;
    Index g = twin(b);
    SYSTOLE_CHECK_ARGUMENT(!is_boundary(g), "edge " + std::to_string(edge(b)) + " belongs to no face");
    for (Index guard = 0;; ++guard) {
      if (guard > H) throw UnsupportedSurface("boundary around vertex is not a simple fan");
      Index t = twin(prev(g));
      if (is_boundary(t)) {
        link(b, t);
        break;
      }
      g = t;
    }
  }
  if (from_labels) {
    // origin(next(h)) = tip(h) = origin(twin(h)) for every h: union corners.
    UnionFind uf(static_cast<size_t>(H));
    for (Index h = 0; h < H; ++h) uf.unite(next(h), twin(h));
    std::vector<Index> id(static_cast<size_t>(H), kNone);
    vertex_he_.clear();
    for (Index h = 0; h < H; ++h) {
      Index r = uf.find(h);
      if (id[static_cast<size_t>(r)] == kNone) id[static_cast<size_t>(r)] = new_vertex(h);
      origin_[static_cast<size_t>(h)] = id[static_cast<size_t>(r)];
    }
  } else {
    vertex_he_.assign(static_cast<size_t>(num_vertices_hint), kNone);
  }
  std::vector<Index> count(vertex_he_.size(), 0);
  for (Index h = 0; h < H; ++h) {
    Index v = origin(h);
    ++count[static_cast<size_t>(v)];
    Index& out = vertex_he_[static_cast<size_t>(v)];
    if (out == kNone || (is_boundary(h) && !is_boundary(out))) out = h;
  }
  for (Index v = 0; v < num_vertices(); ++v) {
    if (vertex_halfedge(v) == kNone) continue;  // isolated vertex: kept, so ids match the input
    Index n = static_cast<Index>(outgoing(v).size());
    if (n != count[static_cast<size_t>(v)])
      throw UnsupportedSurface("vertex " + std::to_string(v) + " is nonmanifold: its faces form more than one fan");
  }
}

HalfedgeMesh HalfedgeMesh::from_triangles(Index num_vertices, const std::vector<std::array<Index, 3>>& tris) {
  // Sides 3f + i (from t[i] to t[i + 1]) are checked in that order and the
  // first problem is reported: a vertex out of range or repeated, or a side
  // that finds its edge's halfedge in its direction taken.
  const std::uint32_t P = static_cast<std::uint32_t>(3 * tris.size());
  auto from = [&](std::uint32_t p) { return tris[p / 3][p % 3]; };
  auto to = [&](std::uint32_t p) { return tris[p / 3][(p % 3 + 1) % 3]; };
  std::uint32_t valid = P;  // sides before this one are well formed
  for (std::uint32_t p = 0; p < P && valid == P; ++p) {
    const Index u = from(p), v = to(p);
    if (u < 0 || u >= num_vertices || v < 0 || v >= num_vertices || u == v) valid = p;
  }
  const detail::EdgeGroups groups = detail::group_sides(num_vertices, tris, [&](std::uint32_t p) { return p < valid; });
  // Edges are numbered in the order of their first side; halfedge 2e runs
  // along that side, 2e + 1 the other way.
  std::vector<Index> group_at(valid, kNone);  // the group whose first side is p
  for (size_t g = 0; g < groups.size(); ++g) group_at[groups.side[groups.start[g]]] = static_cast<Index>(g);
  std::vector<Index> edge_of(groups.size(), kNone);
  Index edges = 0;
  for (std::uint32_t p = 0; p < valid; ++p)
    if (group_at[p] != kNone) edge_of[static_cast<size_t>(group_at[p])] = edges++;
  group_at = {};
  std::vector<Index> he(valid, kNone);
  std::uint32_t conflict = valid;  // the first side finding its halfedge taken
  for (size_t g = 0; g < groups.size(); ++g) {
    const std::uint32_t first = groups.side[groups.start[g]];
    const Index e = edge_of[g];
    bool twin_taken = false;
    he[first] = 2 * e;
    for (std::uint32_t k = groups.start[g] + 1; k < groups.start[g + 1]; ++k) {
      const std::uint32_t p = groups.side[k];
      if (from(p) == from(first) || twin_taken) {
        conflict = (std::min)(conflict, p);
        break;  // the sides after it in this group come later still
      }
      he[p] = 2 * e + 1;
      twin_taken = true;
    }
  }
  if (conflict < valid) {
    const std::uint32_t p = conflict;
    throw UnsupportedSurface("edge (" + std::to_string(from(p)) + "," + std::to_string(to(p)) + ") of face " + std::to_string(p / 3) +
                             " is used twice in the same direction: nonmanifold edge or inconsistent orientation");
  }
  if (valid < P) {
    const std::uint32_t p = valid;
    const Index u = from(p), v = to(p);
    if (u < 0 || u >= num_vertices || v < 0 || v >= num_vertices)
      throw InvalidInput("face " + std::to_string(p / 3) + " has a vertex index out of range");
    throw UnsupportedSurface("face " + std::to_string(p / 3) + " repeats vertex " + std::to_string(u));
  }
  HalfedgeMesh m;
  for (Index e = 0; e < edges; ++e) m.new_edge();
  for (size_t g = 0; g < groups.size(); ++g) {
    const std::uint32_t first = groups.side[groups.start[g]];
    const Index h = 2 * edge_of[g];
    m.origin_[static_cast<size_t>(h)] = from(first);
    m.origin_[static_cast<size_t>(h + 1)] = to(first);
  }
  m.face_he_.reserve(tris.size());
  for (size_t f = 0; f < tris.size(); ++f) {
    Index fi = m.new_face();
    m.set_face(fi, he[3 * f], he[3 * f + 1], he[3 * f + 2]);
  }
  m.finish_boundary_and_vertices(num_vertices, false);
  return m;
}

HalfedgeMesh HalfedgeMesh::from_gluing(Index num_edges, const std::vector<std::array<Index, 3>>& faces) {
  HalfedgeMesh m;
  for (Index e = 0; e < num_edges; ++e) m.new_edge();
  std::vector<char> used(static_cast<size_t>(2 * num_edges), 0);
  for (size_t f = 0; f < faces.size(); ++f) {
    std::array<Index, 3> hs{};
    for (int i = 0; i < 3; ++i) {
      Index l = faces[f][static_cast<size_t>(i)];
      Index e = l >= 0 ? l : -l - 1;
      SYSTOLE_CHECK_ARGUMENT(e < num_edges, "face " + std::to_string(f) + " uses unknown edge label " + std::to_string(e));
      Index h = l >= 0 ? 2 * e : 2 * e + 1;
      if (used[static_cast<size_t>(h)])
        throw UnsupportedSurface("edge label " + std::string(l >= 0 ? "" : "~") + std::to_string(e) +
                                 " is used twice with the same orientation (face " + std::to_string(f) +
                                 "): the gluing is not orientable as given");
      used[static_cast<size_t>(h)] = 1;
      hs[static_cast<size_t>(i)] = h;
    }
    Index fi = m.new_face();
    m.set_face(fi, hs[0], hs[1], hs[2]);
  }
  m.finish_boundary_and_vertices(0, true);
  return m;
}

std::array<Index, 3> HalfedgeMesh::face_vertices(Index f) const {
  Index h = face_halfedge(f);
  return {origin(h), origin(next(h)), origin(prev(h))};
}

std::vector<Index> HalfedgeMesh::outgoing(Index v) const {
  std::vector<Index> out;
  outgoing(v, out);
  return out;
}

void HalfedgeMesh::outgoing(Index v, std::vector<Index>& out) const {
  out.clear();
  Index start = vertex_halfedge(v);
  if (start == kNone) return;
  Index h = start;
  do {
    out.push_back(h);
    h = rotate_ccw(h);
  } while (h != start && out.size() <= origin_.size());
}

Index HalfedgeMesh::num_boundary_loops() const {
  std::vector<char> seen(origin_.size(), 0);
  Index loops = 0;
  for (Index h = 0; h < num_halfedges(); ++h) {
    if (!is_boundary(h) || seen[static_cast<size_t>(h)]) continue;
    ++loops;
    for (Index g = h; !seen[static_cast<size_t>(g)]; g = next(g)) seen[static_cast<size_t>(g)] = 1;
  }
  return loops;
}

bool HalfedgeMesh::flip(Index e) {
  Index h = 2 * e, t = 2 * e + 1;
  Index fh = face(h), ft = face(t);
  if (fh == kNone || ft == kNone || fh == ft) return false;
  Index h1 = next(h), h2 = next(h1), t1 = next(t), t2 = next(t1);
  Index a = origin(h), b = origin(t), c = origin(h2), d = origin(t2);
  if (vertex_he_[static_cast<size_t>(a)] == h) vertex_he_[static_cast<size_t>(a)] = t1;
  if (vertex_he_[static_cast<size_t>(b)] == t) vertex_he_[static_cast<size_t>(b)] = h1;
  origin_[static_cast<size_t>(h)] = d;
  origin_[static_cast<size_t>(t)] = c;
  set_face(fh, h, h2, t1);
  set_face(ft, t, t2, h1);
  return true;
}

Index HalfedgeMesh::split_face(Index f) {
  Index h0 = face_halfedge(f), h1 = next(h0), h2 = next(h1);
  Index a = origin(h0), b = origin(h1), c = origin(h2);
  Index ea = new_edge(), eb = new_edge(), ec = new_edge();
  Index A = 2 * ea, Ap = A + 1, B = 2 * eb, Bp = B + 1, C = 2 * ec, Cp = C + 1;
  Index v = new_vertex(Ap);
  origin_[static_cast<size_t>(A)] = a;
  origin_[static_cast<size_t>(B)] = b;
  origin_[static_cast<size_t>(C)] = c;
  origin_[static_cast<size_t>(Ap)] = origin_[static_cast<size_t>(Bp)] = origin_[static_cast<size_t>(Cp)] = v;
  Index f1 = new_face(), f2 = new_face();
  set_face(f, h0, B, Ap);
  set_face(f1, h1, C, Bp);
  set_face(f2, h2, A, Cp);
  return v;
}

Index HalfedgeMesh::split_edge(Index e) {
  Index h = 2 * e, t = 2 * e + 1;
  if (is_boundary(h) && is_boundary(t)) return kNone;
  Index b = origin(t);
  Index e2 = new_edge();
  Index H = 2 * e2, T = H + 1;  // H: m→b, T: b→m
  Index m = new_vertex(H);
  origin_[static_cast<size_t>(H)] = m;
  origin_[static_cast<size_t>(T)] = b;
  origin_[static_cast<size_t>(t)] = m;
  if (vertex_he_[static_cast<size_t>(b)] == t) vertex_he_[static_cast<size_t>(b)] = T;
  // Side of h (a→m→b), then side of t (b→m→a).
  for (int side = 0; side < 2; ++side) {
    Index x = side == 0 ? h : T;     // first half on this side, ends at m
    Index y = side == 0 ? H : t;     // second half on this side, starts at m
    Index orig = side == 0 ? h : t;  // the halfedge that carried the face before
    Index f = face(orig);
    if (f == kNone) {
      // Boundary: ... p → (x → y) → q ...
      Index p = prev(orig), q = next(orig);
      link(p, x);
      link(x, y);
      link(y, q);
      face_[static_cast<size_t>(x)] = face_[static_cast<size_t>(y)] = kNone;
      vertex_he_[static_cast<size_t>(m)] = y;
      continue;
    }
    Index o1 = next(orig), o2 = next(o1);  // orig: u→w, o1: w→c, o2: c→u
    Index c = origin(o2);
    Index en = new_edge();
    Index X = 2 * en, Xp = X + 1;  // X: m→c, Xp: c→m
    origin_[static_cast<size_t>(X)] = m;
    origin_[static_cast<size_t>(Xp)] = c;
    Index g = new_face();
    set_face(f, x, X, o2);
    set_face(g, y, o1, Xp);
  }
  return m;
}

std::string HalfedgeMesh::check_invariants() const {
  const Index H = num_halfedges();
  for (Index h = 0; h < H; ++h) {
    if (next(h) < 0 || next(h) >= H) return "halfedge " + std::to_string(h) + " has no next";
    if (prev(next(h)) != h) return "prev(next(" + std::to_string(h) + ")) != itself";
    if (tip(h) != origin(next(h))) return "halfedge " + std::to_string(h) + " does not end where next starts";
    if (face(h) != face(next(h))) return "halfedge " + std::to_string(h) + " and next disagree on face";
    if (!is_boundary(h) && next(next(next(h))) != h) return "face of halfedge " + std::to_string(h) + " is not a triangle";
    if (origin(h) < 0 || origin(h) >= num_vertices()) return "halfedge " + std::to_string(h) + " has bad origin";
  }
  for (Index f = 0; f < num_faces(); ++f)
    if (face(face_halfedge(f)) != f) return "face " + std::to_string(f) + " has a foreign halfedge";
  for (Index v = 0; v < num_vertices(); ++v) {
    Index h = vertex_halfedge(v);
    if (h != kNone && origin(h) != v) return "vertex " + std::to_string(v) + " has a foreign halfedge";
  }
  return "";
}

}  // namespace systole::mesh

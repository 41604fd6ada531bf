// Homology and homotopy of closed edge walks (topology/curve_topology.hpp).
#include "systole/topology/curve_topology.hpp"

#include <algorithm>

#include "systole/errors.hpp"

namespace systole::topology {

namespace {
// Slot of a signed letter ±(k + 1) in the successor tables.
size_t slot(int letter) {
  return 2 * static_cast<size_t>(std::abs(letter) - 1) + (letter < 0 ? 1 : 0);
}
}  // namespace

CurveTopology::CurveTopology(const HalfedgeMesh& m) : m_(m), tc_(topology::tree_cotree(m)) {
  const Index V = m.num_vertices(), F = m.num_faces();
  // Components (over edges) with their Euler characteristic and boundary loops.
  component_.assign(static_cast<size_t>(V), -1);
  int components = 0;
  std::vector<Index> queue, out;
  for (Index r = 0; r < V; ++r) {
    if (component_[static_cast<size_t>(r)] >= 0) continue;
    component_[static_cast<size_t>(r)] = components;
    queue.assign(1, r);
    for (size_t i = 0; i < queue.size(); ++i) {
      if (m.vertex_halfedge(queue[i]) == mesh::kNone) continue;
      m.outgoing(queue[i], out);
      for (Index h : out)
        if (component_[static_cast<size_t>(m.tip(h))] < 0)
          component_[static_cast<size_t>(m.tip(h))] = components, queue.push_back(m.tip(h));
    }
    ++components;
  }
  std::vector<long> chi(static_cast<size_t>(components), 0);
  boundary_.assign(static_cast<size_t>(components), 0);
  for (Index v = 0; v < V; ++v) ++chi[static_cast<size_t>(component_[static_cast<size_t>(v)])];
  for (Index e = 0; e < m.num_edges(); ++e) --chi[static_cast<size_t>(component_[static_cast<size_t>(m.origin(2 * e))])];
  for (Index f = 0; f < F; ++f) ++chi[static_cast<size_t>(component_[static_cast<size_t>(m.origin(m.face_halfedge(f)))])];
  std::vector<char> seen(static_cast<size_t>(m.num_halfedges()), 0);
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    if (!m.is_boundary(h) || seen[static_cast<size_t>(h)]) continue;
    ++boundary_[static_cast<size_t>(component_[static_cast<size_t>(m.origin(h))])];
    for (Index g = h; !seen[static_cast<size_t>(g)]; g = m.next(g)) seen[static_cast<size_t>(g)] = 1;
  }
  genus_.assign(static_cast<size_t>(components), 0);
  for (int c = 0; c < components; ++c)
    genus_[static_cast<size_t>(c)] = static_cast<int>((2 - boundary_[static_cast<size_t>(c)] - chi[static_cast<size_t>(c)]) / 2);
  // The dual forest's Euler tour: face g is below face f iff tin[f] <= tin[g] < tout[f].
  std::vector<std::vector<Index>> children(static_cast<size_t>(F));
  // (a face below the outside is a root of the tour)
  auto is_root = [&](Index f) {
    const Index h = tc_.dual_parent[static_cast<size_t>(f)];
    return h == mesh::kNone || m.is_boundary(HalfedgeMesh::twin(h));
  };
  for (Index f : tc_.dual_order)
    if (!is_root(f)) children[static_cast<size_t>(m.face(HalfedgeMesh::twin(tc_.dual_parent[static_cast<size_t>(f)])))].push_back(f);
  tin_.assign(static_cast<size_t>(F), -1);
  tout_.assign(static_cast<size_t>(F), -1);
  int clock = 0;
  std::vector<std::pair<Index, size_t>> stack;
  for (Index r : tc_.dual_order) {
    if (!is_root(r)) continue;
    stack.assign(1, {r, 0});
    tin_[static_cast<size_t>(r)] = clock++;
    while (!stack.empty()) {
      auto& [f, i] = stack.back();
      if (i < children[static_cast<size_t>(f)].size()) {
        const Index g = children[static_cast<size_t>(f)][i++];
        tin_[static_cast<size_t>(g)] = clock++;
        stack.push_back({g, 0});
      } else {
        tout_[static_cast<size_t>(f)] = clock;
        stack.pop_back();
      }
    }
  }
  // The relator of each closed component of genus ≥ 2: the leftover letters
  // round the boundary of the disk its faces make glued along the cotree.
  succ_.assign(2 * rank(), 0);
  succ_inv_.assign(2 * rank(), 0);
  std::vector<char> done(static_cast<size_t>(components), 0);
  for (Index h0 = 0; h0 < m.num_halfedges(); ++h0) {
    const int c = component_[static_cast<size_t>(m.origin(h0))];
    if (done[static_cast<size_t>(c)] || m.is_boundary(h0) || tc_.part[static_cast<size_t>(HalfedgeMesh::edge(h0))] == TreeCotree::kCotree)
      continue;
    done[static_cast<size_t>(c)] = 1;
    if (boundary_[static_cast<size_t>(c)] > 0 || genus_[static_cast<size_t>(c)] < 2) continue;
    Word r;
    Index cur = h0;
    do {
      const int k = tc_.letter[static_cast<size_t>(HalfedgeMesh::edge(cur))];
      if (k >= 0) r.push_back(cur == HalfedgeMesh::halfedge(HalfedgeMesh::edge(cur)) ? k + 1 : -(k + 1));
      Index g = m.next(cur);
      while (tc_.part[static_cast<size_t>(HalfedgeMesh::edge(g))] == TreeCotree::kCotree) g = m.next(HalfedgeMesh::twin(g));
      cur = g;
    } while (cur != h0);
    SYSTOLE_ASSERT(r.size() == 4 * static_cast<size_t>(genus_[static_cast<size_t>(c)]),
                   "the cut-open disk of a genus-" + std::to_string(genus_[static_cast<size_t>(c)]) + " component has " +
                       std::to_string(r.size()) + " letters round it");
    const size_t n = r.size();
    for (size_t i = 0; i < n; ++i) {
      succ_[slot(r[i])] = r[(i + 1) % n];
      // r⁻¹ reads −r[n−1], −r[n−2], ...: after −r[i] comes −r[i − 1]
      succ_inv_[slot(-r[i])] = -r[(i + n - 1) % n];
    }
  }
  make_boundary_basis();
}

void CurveTopology::make_boundary_basis() {
  // The boundary loops' classes mod 2, reduced to echelon form (pivot, row).
  std::vector<char> seen(static_cast<size_t>(m_.num_halfedges()), 0);
  for (Index h = 0; h < m_.num_halfedges(); ++h) {
    if (!m_.is_boundary(h) || seen[static_cast<size_t>(h)]) continue;
    std::vector<Index> loop;
    for (Index g = h; !seen[static_cast<size_t>(g)]; g = m_.next(g)) seen[static_cast<size_t>(g)] = 1, loop.push_back(g);
    std::vector<std::uint8_t> x;
    for (std::int64_t c : homology(loop)) x.push_back(static_cast<std::uint8_t>(c & 1));
    for (const auto& [pivot, row] : boundary_basis_)
      if (x[pivot])
        for (size_t k = 0; k < x.size(); ++k) x[k] ^= row[k];
    const auto it = std::find(x.begin(), x.end(), 1);
    if (it == x.end()) continue;
    const size_t pivot = static_cast<size_t>(it - x.begin());
    for (auto& [p, row] : boundary_basis_)
      if (row[pivot])
        for (size_t k = 0; k < x.size(); ++k) row[k] ^= x[k];
    boundary_basis_.push_back({pivot, std::move(x)});
  }
}

int CurveTopology::genus_at(Index v) const {
  return genus_[static_cast<size_t>(component_[static_cast<size_t>(v)])];
}
int CurveTopology::boundary_loops_at(Index v) const {
  return boundary_[static_cast<size_t>(component_[static_cast<size_t>(v)])];
}

void CurveTopology::check_closed_walk(const std::vector<Index>& walk) const {
  if (walk.empty()) throw InvalidInput("the closed walk is empty");
  for (size_t i = 0; i < walk.size(); ++i) {
    const Index h = walk[i];
    if (h < 0 || h >= m_.num_halfedges())
      throw InvalidInput("step " + std::to_string(i) + ": halfedge " + std::to_string(h) + " out of range (the surface has " +
                         std::to_string(m_.num_halfedges()) + ")");
  }
  for (size_t i = 0; i < walk.size(); ++i) {
    const Index a = walk[i], b = walk[(i + 1) % walk.size()];
    if (m_.tip(a) != m_.origin(b))
      throw InvalidInput("step " + std::to_string(i) + " ends at vertex " + std::to_string(m_.tip(a)) + " but step " +
                         std::to_string((i + 1) % walk.size()) + " starts at vertex " + std::to_string(m_.origin(b)) +
                         (i + 1 == walk.size() ? ": the walk is not closed" : ""));
  }
}

void CurveTopology::add_class(Index h, std::vector<std::int64_t>& x) const {
  auto below = [&](Index f, Index g) {  // face g in the dual subtree of f (g may be none)
    return g != mesh::kNone && tin_[static_cast<size_t>(f)] <= tin_[static_cast<size_t>(g)] &&
           tin_[static_cast<size_t>(g)] < tout_[static_cast<size_t>(f)];
  };
  const Index e = HalfedgeMesh::edge(h);
  switch (tc_.part[static_cast<size_t>(e)]) {
    case TreeCotree::kTree: break;
    case TreeCotree::kLeftover:
      x[static_cast<size_t>(tc_.letter[static_cast<size_t>(e)])] += h == HalfedgeMesh::halfedge(e) ? 1 : -1;
      break;
    case TreeCotree::kCotree: {
      // [hc] = −Σ_k ([face(2e_k) below f] − [face(2e_k + 1) below f])·u_k for
      // the child-side halfedge hc of the edge, f its face (the face
      // relations summed over f's subtree).
      const Index f =
          !m_.is_boundary(h) && tc_.dual_parent[static_cast<size_t>(m_.face(h))] == h ? m_.face(h) : m_.face(HalfedgeMesh::twin(h));
      const int sign = tc_.dual_parent[static_cast<size_t>(f)] == h ? 1 : -1;
      for (size_t k = 0; k < rank(); ++k) {
        const Index l = tc_.leftover[k];
        const int d = (below(f, m_.face(HalfedgeMesh::halfedge(l, 0))) ? 1 : 0) - (below(f, m_.face(HalfedgeMesh::halfedge(l, 1))) ? 1 : 0);
        x[k] -= sign * d;
      }
      break;
    }
  }
}

std::vector<std::int64_t> CurveTopology::homology(const std::vector<Index>& walk) const {
  check_closed_walk(walk);
  std::vector<std::int64_t> x(rank(), 0);
  for (Index h : walk) add_class(h, x);
  return x;
}

std::vector<std::uint64_t> CurveTopology::edge_classes_mod2() const {
  const size_t W = mod2_words();
  std::vector<std::uint64_t> out(static_cast<size_t>(m_.num_edges()) * W, 0);
  std::vector<std::int64_t> x(rank());
  for (Index e = 0; e < m_.num_edges(); ++e) {
    std::fill(x.begin(), x.end(), 0);
    add_class(HalfedgeMesh::halfedge(e), x);
    for (size_t k = 0; k < rank(); ++k)
      if (x[k] & 1) out[static_cast<size_t>(e) * W + k / 64] |= std::uint64_t{1} << (k % 64);
  }
  return out;
}

bool CurveTopology::null_mod2_capped(const std::uint64_t* bits) const {
  const size_t W = mod2_words();
  if (boundary_basis_.empty()) return std::all_of(bits, bits + W, [](std::uint64_t w) { return w == 0; });
  thread_local std::vector<std::uint64_t> x;
  x.assign(bits, bits + W);
  for (const auto& [pivot, row] : boundary_basis_)
    if (x[pivot / 64] >> (pivot % 64) & 1)
      for (size_t k = 0; k < rank(); ++k)
        if (row[k]) x[k / 64] ^= std::uint64_t{1} << (k % 64);
  return std::all_of(x.begin(), x.end(), [](std::uint64_t w) { return w == 0; });
}

bool CurveTopology::separating(const std::vector<Index>& walk) const {
  // Null mod 2 once the holes are capped: in the span of the boundary loops' classes.
  std::vector<std::uint8_t> x;
  for (std::int64_t c : homology(walk)) x.push_back(static_cast<std::uint8_t>(c & 1));
  for (const auto& [pivot, row] : boundary_basis_)
    if (x[pivot])
      for (size_t k = 0; k < x.size(); ++k) x[k] ^= row[k];
  return std::all_of(x.begin(), x.end(), [](std::uint8_t b) { return b == 0; });
}

void CurveTopology::reduce_into(Word& w, std::vector<std::uint16_t>& run_r, std::vector<std::uint16_t>& run_inv, int a, int comp) const {
  if (!w.empty() && w.back() == -a) {
    w.pop_back(), run_r.pop_back(), run_inv.pop_back();
    return;
  }
  const bool dehn = boundary_[static_cast<size_t>(comp)] == 0 && genus_[static_cast<size_t>(comp)] >= 2;
  if (!dehn) {
    w.push_back(a), run_r.push_back(1), run_inv.push_back(1);
    return;
  }
  const bool follows_r = !w.empty() && succ_[slot(w.back())] == a, follows_inv = !w.empty() && succ_inv_[slot(w.back())] == a;
  w.push_back(a);
  run_r.push_back(static_cast<std::uint16_t>(follows_r ? run_r.back() + 1 : 1));
  run_inv.push_back(static_cast<std::uint16_t>(follows_inv ? run_inv.back() + 1 : 1));
  const size_t half = 2 * static_cast<size_t>(genus_[static_cast<size_t>(comp)]);  // of a relator of 4g letters
  for (const bool inv : {false, true}) {
    const std::vector<std::uint16_t>& run = inv ? run_inv : run_r;
    if (run.back() <= half) continue;
    // The last 2g + 1 letters u are a piece of a relator u·v (cyclically):
    // u = v⁻¹, 2g − 1 letters.
    const std::vector<int>& succ = inv ? succ_inv_ : succ_;
    Word v;
    for (int x = succ[slot(a)]; v.size() + half + 1 < 2 * half; x = succ[slot(x)]) v.push_back(x);
    for (size_t i = 0; i <= half; ++i) w.pop_back(), run_r.pop_back(), run_inv.pop_back();
    for (size_t i = v.size(); i-- > 0;) reduce_into(w, run_r, run_inv, -v[i], comp);
    return;
  }
}

// Appends the word of halfedge h (its loop through the tree) to w, reduced.
void CurveTopology::append_word(Index h, Word& w, std::vector<std::uint16_t>& ra, std::vector<std::uint16_t>& rb, int comp) const {
  const Index e = HalfedgeMesh::edge(h);
  switch (tc_.part[static_cast<size_t>(e)]) {
    case TreeCotree::kTree: break;
    case TreeCotree::kLeftover: {
      const int k = tc_.letter[static_cast<size_t>(e)] + 1;
      reduce_into(w, ra, rb, h == HalfedgeMesh::halfedge(e) ? k : -k, comp);
      break;
    }
    case TreeCotree::kCotree:
      if (m_.face(h) != mesh::kNone && tc_.dual_parent[static_cast<size_t>(m_.face(h))] == h) {
        for (int a : word_of_cotree(h)) reduce_into(w, ra, rb, a, comp);
      } else {
        const Word& c = word_of_cotree(HalfedgeMesh::twin(h));
        for (size_t j = c.size(); j-- > 0;) reduce_into(w, ra, rb, -c[j], comp);
      }
      break;
  }
}

const CurveTopology::Word& CurveTopology::word_of_cotree(Index hc) const {
  return cotree_word_[static_cast<size_t>(m_.face(hc))];
}

void CurveTopology::make_words() const {
  if (words_made_) return;
  cotree_word_.assign(static_cast<size_t>(m_.num_faces()), Word());
  std::vector<std::uint16_t> ra, rb;
  for (size_t i = tc_.dual_order.size(); i-- > 0;) {
    const Index f = tc_.dual_order[i];
    const Index hc = tc_.dual_parent[static_cast<size_t>(f)];
    if (hc == mesh::kNone) continue;
    // The face relation hc·next·prev = 1: word(hc) = word(twin prev)·word(twin next).
    const int comp = component_[static_cast<size_t>(m_.origin(hc))];
    Word w;
    ra.clear(), rb.clear();
    for (Index x : {HalfedgeMesh::twin(m_.prev(hc)), HalfedgeMesh::twin(m_.next(hc))}) append_word(x, w, ra, rb, comp);
    cotree_word_[static_cast<size_t>(f)] = std::move(w);
  }
  words_made_ = true;
}

CurveTopology::Word CurveTopology::reduced(const std::vector<Index>& walk) const {
  make_words();
  const int comp = component_[static_cast<size_t>(m_.origin(walk[0]))];
  Word w;
  std::vector<std::uint16_t> ra, rb;
  for (Index h : walk) append_word(h, w, ra, rb, comp);
  return w;
}

bool CurveTopology::contractible(const std::vector<Index>& walk) const {
  check_closed_walk(walk);
  const int comp = component_[static_cast<size_t>(m_.origin(walk[0]))];
  if (boundary_[static_cast<size_t>(comp)] == 0 && genus_[static_cast<size_t>(comp)] == 1) {  // Z²: abelian
    for (std::int64_t c : homology(walk))
      if (c != 0) return false;
    return true;
  }
  if (boundary_[static_cast<size_t>(comp)] == 0 && genus_[static_cast<size_t>(comp)] == 0) return true;
  // The word is the loop's conjugate by the tree path to its start: freely
  // homotopic to it, so trivial exactly when the loop is contractible.
  return reduced(walk).empty();
}

}  // namespace systole::topology

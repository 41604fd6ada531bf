// Homology and homotopy of closed edge walks on a surface.
//
// Built once per surface from a tree-cotree decomposition (T, C*, L): the
// loops of T through the leftover edges L are the basis of H1 (over Z, and
// mod 2), and the letters of the fundamental group's words.
//
// Definitions (docs/topology.md): a surface is orientable (a halfedge mesh
// is), possibly with boundary and several components. A closed curve is
// contractible when it is null-homotopic in the surface itself (a curve
// round a hole is not); it is separating when it is null-homologous mod 2
// (for a simple curve: cutting along it disconnects its component).
//   * homology: the coordinates of the walk in the basis of the leftover
//     loops, from the face relations summed over the cotree (O(length ·
//     rank));
//   * contractibility: the walk's word in the leftover letters, reduced in
//     the free group (a component with boundary), compared with zero in H1
//     (a torus, whose group is abelian), or reduced by Dehn's algorithm
//     against the one relator of the cut-open disk (genus ≥ 2: each letter
//     occurs once in it and once inverted, so its pieces are single letters
//     and it is C'(1/6) — Greendlinger: a word of the identity holds more
//     than half a relator).
#pragma once

#include <cstdint>
#include <vector>

#include "systole/topology/tree_cotree.hpp"

namespace systole::topology {

class CurveTopology {
 public:
  explicit CurveTopology(const HalfedgeMesh& m);

  const TreeCotree& tree_cotree() const { return tc_; }
  /// Number of basis loops (the first Betti number: Σ 2g + max(b − 1, 0)).
  std::size_t rank() const { return tc_.leftover.size(); }
  /// Genus and boundary loops of the component of vertex v.
  int genus_at(Index v) const;
  int boundary_loops_at(Index v) const;

  /// Throws InvalidInput naming the step unless `walk` is a closed walk:
  /// tip(walk[i]) == origin(walk[i + 1]), cyclically, non-empty.
  void check_closed_walk(const std::vector<Index>& walk) const;
  /// Its class in H1(S; Z): one coordinate per leftover edge, in the order
  /// of tree_cotree().leftover.
  std::vector<std::int64_t> homology(const std::vector<Index>& walk) const;
  /// Null-homologous mod 2 in the surface with its holes capped (for a
  /// simple closed curve: cutting along it disconnects its component).
  bool separating(const std::vector<Index>& walk) const;
  /// Null-homotopic.
  bool contractible(const std::vector<Index>& walk) const;

  /// For searches that sum classes along trees: every edge's class mod 2
  /// (of its halfedge 2e; the twin's is the same), as words of 64 bits, and
  /// whether a sum of them is null with the holes capped.
  std::size_t mod2_words() const { return (rank() + 63) / 64; }
  std::vector<std::uint64_t> edge_classes_mod2() const;
  bool null_mod2_capped(const std::uint64_t* bits) const;

 private:
  // A word: letters ±(k + 1) for leftover edge k, traversed along (+) or
  // against (−) its halfedge 2e.
  using Word = std::vector<int>;
  void add_class(Index h, std::vector<std::int64_t>& x) const;
  void make_words() const;
  void make_boundary_basis();
  void reduce_into(Word& stack, std::vector<std::uint16_t>& run_r, std::vector<std::uint16_t>& run_inv, int letter, int comp) const;
  void append_word(Index h, Word& w, std::vector<std::uint16_t>& ra, std::vector<std::uint16_t>& rb, int comp) const;
  Word reduced(const std::vector<Index>& walk) const;
  const Word& word_of_cotree(Index h) const;

  const HalfedgeMesh& m_;
  TreeCotree tc_;
  std::vector<int> component_;  // by vertex
  std::vector<int> genus_, boundary_;
  std::vector<int> tin_, tout_;  // by face: the dual forest's Euler tour
  // Dehn's algorithm: for each component's relator, the letter after each
  // letter in the relator and in its inverse (index letter + rank).
  std::vector<int> succ_, succ_inv_;
  std::vector<std::pair<std::size_t, std::vector<std::uint8_t>>> boundary_basis_;
  mutable bool words_made_ = false;
  mutable std::vector<Word> cotree_word_;  // by face: the word of its dual-parent halfedge
};

}  // namespace systole::topology

// Per-element tables of the geodesic engine (internal; engine.hpp).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "../support/huge_pages.hpp"

namespace systole::geodesic::detail {

using support::Table;

// Values by edge or face, either all given or each made on first use: exact
// and ball replays touch few faces, and making every face's exact root up
// front costs more than most solves. Values made on use are kept in a hash
// map: a table with a slot per element would hold a 48-byte ball per face
// for the few thousand elements the replays read. Once the map holds an
// eighth of the elements (replays of every vertex's distance, for its
// digits, read them all), a table takes over: it is then smaller, and its
// lookups cheaper.
template <class U>
class PerElement {
 public:
  void assign(Table<U> v) {
    v_ = std::move(v);
    made_.clear();
    dense_.clear();
    n_ = 0;
  }
  void make_on_use(size_t n, std::function<U(size_t)> make) {
    v_.clear();
    made_.clear();
    dense_.clear();
    n_ = n;
    make_ = std::move(make);
  }
  // The engine reads the given tables on every step: that path is inline,
  // the making out of line.
  [[gnu::always_inline]] const U& operator[](size_t i) const {
    if (n_) [[unlikely]]
      return made(i);
    return v_[i];
  }

 private:
  // References stay valid: the map's nodes never move, the table is made
  // once at its full size, and the map is kept when the table takes over.
  [[gnu::noinline]] const U& made(size_t i) const {
    if (!dense_.empty()) {
      std::optional<U>& slot = dense_[i];
      if (!slot) slot.emplace(make_(i));
      return *slot;
    }
    auto it = made_.find(i);
    if (it == made_.end()) {
      it = made_.emplace(i, make_(i)).first;
      if (made_.size() > n_ / 8) {
        dense_.resize(n_);
        for (const auto& [k, x] : made_) dense_[k].emplace(x);
      }
    }
    return it->second;
  }
  Table<U> v_;
  mutable std::unordered_map<size_t, U> made_;
  mutable std::vector<std::optional<U>> dense_;
  size_t n_ = 0;  // 0: all given
  std::function<U(size_t)> make_;
};

}  // namespace systole::geodesic::detail

// One step of a window across a face, for any number type U (internal;
// engine.hpp): the frames of a face's halfedges, the maps from
// one frame to the next, exact mode's disc of the source image, and the
// values of a window's child on the far edges.
#pragma once

#include <cmath>
#include <type_traits>
#include <vector>

#include "engine_interval.hpp"
#include "per_element.hpp"
#include "systole/mesh/halfedge_mesh.hpp"
#include "window_comparison.hpp"

namespace systole::geodesic::detail {

using mesh::HalfedgeMesh;
using mesh::Index;

template <class U>
U halve(const U& x) {
  return x / U(2);
}
inline double halve(double x) {
  return 0.5 * x;
}
inline Interval halve(const Interval& x) {
  return detail::scale(0.5, x);
}  // exact scaling

// ---- geometry of one step, for any number type U ---------------------------
// Frames: frame(h) puts origin(h) at (0,0) and tip(h) at (|h|², 0), i.e. the
// plane scaled by |h|; face(h) lies above the axis.
template <class U>
struct Geo {
  const HalfedgeMesh& m;
  const PerElement<U>& sq_by_edge;    // squared edge lengths
  const PerElement<U>& root_by_face;  // √h_f = 4·area

  // Apexes by halfedge, when the engine keeps them: replays' exact ones,
  // made on first use (the engine's own are made where wanted).
  const PerElement<U>* apex_x = nullptr;
  const PerElement<U>* apex_y = nullptr;
  // 1/L2 by edge (an enclosure for intervals), when the engine keeps it:
  // exact mode's disc maps multiply by it instead of dividing. (Fast mode's
  // maps by products measured no faster than its quotients.)
  const Table<U>* inv_sq_by_edge = nullptr;

  [[gnu::always_inline]] const U& sq(Index h) const { return sq_by_edge[static_cast<size_t>(HalfedgeMesh::edge(h))]; }
  const U& root(Index f) const { return root_by_face[static_cast<size_t>(f)]; }
  // Apex of face(h) in frame(h).
  void apex_of(Index h, U& cx, U& cy) const {
    cx = apex_x ? (*apex_x)[static_cast<size_t>(h)] : apex_x_of(h);
    cy = apex_y ? (*apex_y)[static_cast<size_t>(h)] : apex_y_of(h);
  }
  U apex_x_of(Index h) const { return halve(sq(h) + sq(m.prev(h)) - sq(m.next(h))); }
  U apex_y_of(Index h) const { return halve(root(m.face(h))); }
  // The vertex opposite g in the face on the right of g, in frame(g).
  void right_apex(Index g, U& x, U& y) const {
    Index t = HalfedgeMesh::twin(g);
    x = halve(sq(g) + sq(m.next(t)) - sq(m.prev(t)));
    y = -halve(root(m.face(t)));
  }
  // frame(h) → frame(twin(prev(h))): z ↦ z·conj(C)/L2
  void map_left(const U& cx, const U& cy, const U& L2, const U& x, const U& y, U& X, U& Y) const {
    X = div_positive(x * cx + y * cy, L2);
    Y = div_positive(y * cx - x * cy, L2);
  }
  // frame(h) → frame(twin(next(h))): z ↦ (z - C)·conj(B - C)/L2
  void map_right(const U& cx, const U& cy, const U& L2, const U& x, const U& y, U& X, U& Y) const {
    U ux = L2 - cx, uy = cy, dx = x - cx, dy = y - cy;
    X = div_positive(dx * ux - dy * uy, L2);
    Y = div_positive(dx * uy + dy * ux, L2);
  }
  // Parameter on an edge of squared length L2c (its x axis) where the ray from
  // S through R crosses it: (sx·ry − sy·rx)/((ry − sy)·L2c), one division.
  U hit(const U& sx, const U& sy, const U& rx, const U& ry, const U& L2c) const { return (sx * ry - sy * rx) / ((ry - sy) * L2c); }
  // orient(S, (px, 0), Q) = cross(P - S, Q - S)
  U orient(const U& sx, const U& sy, const U& px, const U& qx, const U& qy) const { return (px - sx) * (qy - sy) + sy * (qx - sx); }
};

// The disc around a box's centre through its corners. Plain doubles: the
// engine computes with the FPU rounding upward, so each rounded step is an
// upper bound of the exact one and r covers the box.
inline Disc disc_of_box(const Interval& x, const Interval& y) {
  Disc d;
  if (!std::isfinite(x.inf()) || !std::isfinite(x.sup()) || !std::isfinite(y.inf()) || !std::isfinite(y.sup())) return d;
  d.cx = 0.5 * (x.inf() + x.sup());
  d.cy = 0.5 * (y.inf() + y.sup());
  const double hx = (std::max)(x.sup() - d.cx, d.cx - x.inf());
  const double hy = (std::max)(y.sup() - d.cy, d.cy - y.inf());
  d.r = std::sqrt(hx * hx + hy * hy);
  return d;
}
// The image of disc d under z ↦ (z − z0)·M (M given by |M| ≤ mabs and a map
// of points in intervals): the disc around the image of the centre (a small
// box), widened by r·|M| (rounded upward, as above).
template <class MapPoint>
Disc map_disc(const Disc& d, double mabs, MapPoint&& map_point, Interval& X, Interval& Y) {
  Interval bx, by;
  map_point(d.cx, d.cy, bx, by);
  Disc out = disc_of_box(bx, by);
  if (out.r >= 0) out.r = out.r + d.r * mabs;
  if (!std::isfinite(out.r)) out.r = -1;
  const Interval rr(-out.r, out.r);
  X = out.r >= 0 ? Interval(out.cx) + rr : bx;
  Y = out.r >= 0 ? Interval(out.cy) + rr : by;
  return out;
}

// How a child window's interval ends are obtained from its parent's.
enum End : std::uint8_t { kZero, kOne, kRayP0, kRayP1 };
enum Side : std::uint8_t { kRoot, kLeft, kRight };

template <class U>
struct Image {
  U x, y;
};
// A point in frame(h) mapped to the frame of h's left (C–A) or right (C–B) edge.
template <class U>
void map_image(const Geo<U>& geo, Index h, Side side, const U& x, const U& y, U& X, U& Y) {
  U cx, cy;
  geo.apex_of(h, cx, cy);
  if (side == kLeft)
    geo.map_left(cx, cy, geo.sq(h), x, y, X, Y);
  else
    geo.map_right(cx, cy, geo.sq(h), x, y, X, Y);
}

// A point (x, y) given by doubles, in frame(h), mapped to the frame of h's
// left or right edge (Geo::map_left / map_right with the constant part of
// the right map, C·conj(B − C)/L2 = (cx − |CA|², cy), folded in; shift =
// |CA|² − cx, used on the right only). inv_L2 encloses 1/L2: products by it
// instead of quotients by L2 (a division's latency is several products').
inline void map_point(Side side, const Interval& cx, const Interval& cy, const Interval& L2, const Interval& inv_L2, const Interval& shift,
                      double x, double y, Interval& X, Interval& Y) {
  using detail::scale;
  using detail::times_by_positive;
  if (side == kLeft) {
    X = times_by_positive(scale(x, cx) + scale(y, cy), inv_L2);
    Y = times_by_positive(scale(y, cx) - scale(x, cy), inv_L2);
  } else {
    const Interval ux = L2 - cx;
    X = times_by_positive(scale(x, ux) - scale(y, cy), inv_L2) + shift;
    Y = times_by_positive(scale(x, cy) + scale(y, ux), inv_L2) - cy;
  }
}

// a + b·p (b·p by scaling when p is a single double).
template <class U>
U affine(const U& a, const U& b, const U& p) {
  return a + b * p;
}
[[gnu::always_inline]] inline Interval affine(const Interval& a, const Interval& b, const Interval& p) {
  return p.inf() == p.sup() ? a + detail::scale(p.inf(), b) : a + b * p;
}

// The child of window w (on h) on its left (C–A) or right (C–B) edge;
// (cx, cy) is the apex of h's face in frame(h) (Geo::apex_of), which the
// engine makes once for the whole list.
template <class U, class Z, class O>
WindowValues<U> child_values(const Geo<U>& geo, const WindowValues<U>& w, Index h, const U& cx, const U& cy, Side side, End e0, End e1,
                             Z zero, O one) {
  const U& L2 = geo.sq(h);
  // On the right, the axis point p·L2 lands at (p(L2 − cx) + |CA|² − cx, ·)
  // (|C|² = L2·|CA|², frame(h) being the plane scaled by |h|): the shift
  // |CA|² − cx, wanted below twice.
  U shift{};
  if (side == kRight) shift = geo.sq(geo.m.prev(h)) - cx;
  WindowValues<U> c;
  c.sigma = w.sigma;
  auto map = [&](const U& x, const U& y, U& X, U& Y) {
    if (side == kLeft)
      geo.map_left(cx, cy, L2, x, y, X, Y);
    else
      geo.map_right(cx, cy, L2, x, y, X, Y);
  };
  if constexpr (std::is_same_v<U, Interval>) {
    const Disc d = w.disc.r >= 0 ? w.disc : disc_of_box(w.sx, w.sy);
    if (d.r < 0) {
      map(w.sx, w.sy, c.sx, c.sy);
    } else {
      // 1/L2 (L2 > 0; with the rounding upward, the lower end through a
      // negation); |M| = |C|/L2 = √(|CA|²/L2) (left) or |B − C|/L2 =
      // √(|CB|²/L2) (right), rounded upward
      const Interval inv_L2 =
          geo.inv_sq_by_edge ? (*geo.inv_sq_by_edge)[static_cast<size_t>(HalfedgeMesh::edge(h))] : reciprocal_positive(L2);
      const double mabs = std::sqrt(geo.sq(side == kLeft ? geo.m.prev(h) : geo.m.next(h)).sup() * inv_L2.sup());
      auto centre = [&](double x, double y, Interval& X, Interval& Y) { map_point(side, cx, cy, L2, inv_L2, shift, x, y, X, Y); };
      c.disc = map_disc(d, mabs, centre, c.sx, c.sy);
    }
  } else {
    map(w.sx, w.sy, c.sx, c.sy);
  }
  const bool by_ray0 = e0 == kRayP0 || e0 == kRayP1, by_ray1 = e1 == kRayP0 || e1 == kRayP1;
  if (!by_ray0 && !by_ray1) {
    c.p0 = e0 == kZero ? zero() : one();
    c.p1 = e1 == kZero ? zero() : one();
    return c;
  }
  // An end given by a ray: the ray from S through the point p·L2 of h's
  // axis, which lies at R(p) = R0 + p·R1 in the child's frame (left: R0 = 0,
  // R1 = conj(C); right: R0 = (shift, −cy), R1 = (L2 − cx, cy)), crosses
  // the child's axis (squared length L2c) at
  //   t(p) = cross(S, R(p)) / ((R(p).y − S.y)·L2c) = (ka + kb·p) / (kc + kd·p),
  // a Möbius map of p whose four coefficients both ends share.
  const U& L2c = geo.sq(HalfedgeMesh::twin(side == kLeft ? geo.m.prev(h) : geo.m.next(h)));
  U ka, kb, kc, kd;
  // (cy > 0 and L2c > 0: their products take one multiplication per end)
  const U sx_cy = times_pos(c.sx, cy);
  if (side == kLeft) {
    ka = zero();
    kb = -(sx_cy + c.sy * cx);
    kc = -times_pos(c.sy, L2c);
    kd = -times_pos(cy, L2c);
  } else {
    const U r1x = L2 - cx;
    ka = -(sx_cy + c.sy * shift);
    kb = sx_cy - c.sy * r1x;
    kc = -times_pos(cy + c.sy, L2c);
    kd = times_pos(cy, L2c);
  }
  auto end = [&](End e) -> U {
    if (e == kZero) return zero();
    if (e == kOne) return one();
    const U& p = e == kRayP0 ? w.p0 : w.p1;
    if constexpr (std::is_same_v<U, Interval>) {
      // Evaluated on the parent's interval at once, the ray pencil is
      // over-covered by a factor that compounds along a chain of windows
      // (widths grew 1e-16 → 1e-4 over a few hundred steps). The Möbius map
      // is monotone where its denominator keeps one sign — linear in p, so
      // checked at both ends — and then the hull of its values at the two
      // ends encloses it with no compounding.
      const bool point = p.inf() == p.sup();
      const U pl(p.inf()), ph(p.sup());
      const U d0 = affine(kc, kd, pl), d1 = point ? d0 : affine(kc, kd, ph);
      const bool up = d0.inf() > 0 && d1.inf() > 0;
      if (up || (d0.sup() < 0 && d1.sup() < 0)) {
        auto at = [&](const U& q, const U& d) { return up ? div_positive(affine(ka, kb, q), d) : div_positive(-affine(ka, kb, q), -d); };
        const U q0 = at(pl, d0);
        if (point) return q0;
        const U q1 = at(ph, d1);
        return U((std::min)(q0.inf(), q1.inf()), (std::max)(q0.sup(), q1.sup()));
      }
    }
    return affine(ka, kb, p) / affine(kc, kd, p);
  };
  c.p0 = end(e0);
  c.p1 = end(e1);
  return c;
}
template <class U, class Z, class O>
WindowValues<U> child_values(const Geo<U>& geo, const WindowValues<U>& w, Index h, Side side, End e0, End e1, Z zero, O one) {
  U cx, cy;
  geo.apex_of(h, cx, cy);
  return child_values(geo, w, h, cx, cy, side, e0, e1, zero, one);
}

}  // namespace systole::geodesic::detail

// One step of a window across a face (src/geodesic/window_step.hpp): exact
// mode's interval child values must enclose the exact ones. The engine only
// ever checks its intervals against exact replays where they cannot settle a
// sign, so an interval step that loses the true value would go unnoticed
// wherever the sign looks clear: here every step is checked exactly. Random
// triangles with rational corners (squared lengths rational, the apex height
// a square root), random parent windows with rational values, and chains of
// steps that feed each child back as the next parent, so the source disc's
// radius grows as it does along a strip of faces.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

#include "../src/geodesic/window_step.hpp"
#include "systole/exact/expr.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"

namespace {
namespace d = systole::geodesic::detail;
using d::Interval;
using systole::exact::Expr;
using systole::exact::Rational;
using systole::mesh::HalfedgeMesh;
using systole::mesh::Index;

// x ∈ I, decided exactly.
bool encloses(const Interval& I, const Expr& x) {
  if (!(I.inf() <= I.sup())) return false;
  return systole::exact::sign(x - Expr(Rational(I.inf()))) >= 0 && systole::exact::sign(Expr(Rational(I.sup())) - x) >= 0;
}

// A dyadic rational in [lo, hi] (an exact double).
Rational dyadic(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_int_distribution<long> k(0, 1 << 20);
  return Rational(lo) + Rational(hi - lo) * Rational(k(rng), 1 << 20);
}

struct Face {
  // A = (0, 0, 0), B = (bx, 0, 0), C = (cx, cy, cz): one triangle.
  std::array<std::array<Rational, 3>, 3> P;
};

struct Tables {
  HalfedgeMesh m = HalfedgeMesh::from_triangles(3, {{0, 1, 2}});
  d::PerElement<Expr> sqE, rootE;
  d::PerElement<Interval> sqI, rootI;
  explicit Tables(const Face& f) {
    d::Table<Expr> sq(static_cast<size_t>(m.num_edges()));
    d::Table<Interval> sqi(sq.size());
    Rational len2[3];  // squared length opposite each corner
    for (Index e = 0; e < m.num_edges(); ++e) {
      const Index h = HalfedgeMesh::halfedge(e, 0);
      const auto &a = f.P[static_cast<size_t>(m.origin(h))], &b = f.P[static_cast<size_t>(m.tip(h))];
      Rational s = 0;
      for (int c = 0; c < 3; ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
      sq[static_cast<size_t>(e)] = Expr(s);
      sqi[static_cast<size_t>(e)] = Interval(sq[static_cast<size_t>(e)].lo(), sq[static_cast<size_t>(e)].hi());
      len2[e] = s;
    }
    // √h = 4·area, h = 2(ab + bc + ca) − (a² + b² + c²) over the squared lengths
    const Rational &a = len2[0], &b = len2[1], &c = len2[2];
    const Expr root = systole::exact::sqrt(Expr(2 * (a * b + b * c + c * a) - (a * a + b * b + c * c)));
    sqE.assign(sq);
    rootE.assign({root});
    sqI.assign(sqi);
    rootI.assign({Interval(root.lo(), root.hi())});
  }
};

Interval point(const Expr& x) {
  return Interval(x.lo(), x.hi());
}
}  // namespace

TEST(WindowStep, IntervalChildrenEncloseTheExactOnes) {
  std::mt19937_64 rng(11);
  int checked = 0, chained = 0, rays = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Face f;
    f.P[0] = {Rational(0), Rational(0), Rational(0)};
    f.P[1] = {dyadic(rng, 0.5, 2), Rational(0), Rational(0)};
    f.P[2] = {dyadic(rng, -0.5, 2.5), dyadic(rng, 0.2, 2), dyadic(rng, -0.5, 0.5)};
    Tables t(f);
    const Index h = t.m.face_halfedge(0);  // the window's edge, its face above
    d::Geo<Expr> geoE{t.m, t.sqE, t.rootE};
    d::Geo<Interval> geoI{t.m, t.sqI, t.rootI};
    // the parent: source image below the edge, an interval inside [0, 1]
    Expr sx(dyadic(rng, -2, 3)), sy(-dyadic(rng, 0.1, 3)), sigma(dyadic(rng, 0, 5));
    Rational q0 = dyadic(rng, 0, 0.5), q1 = dyadic(rng, 0.5, 1);
    d::WindowValues<Expr> we{sx * geoE.sq(h), sy * geoE.sq(h), Expr(q0), Expr(q1), sigma};
    d::WindowValues<Interval> wi{point(we.sx), point(we.sy), point(we.p0), point(we.p1), point(we.sigma)};
    // a few steps: each child becomes the next parent (its values checked
    // in its own frame; the next step reads them as if on h again)
    for (int step = 0; step < 12; ++step) {
      const d::Side side = (rng() & 1) ? d::kLeft : d::kRight;
      const d::End e0 = (rng() & 1) ? d::kRayP0 : d::kZero, e1 = (rng() & 1) ? d::kRayP1 : d::kOne;
      d::WindowValues<Expr> ce = d::child_values<Expr>(
          geoE, we, h, side, e0, e1, [] { return Expr(0); }, [] { return Expr(1); });
      d::WindowValues<Interval> ci;
      {
        d::RoundUpward up;
        ci = d::child_values<Interval>(
            geoI, wi, h, side, e0, e1, [] { return Interval(0); }, [] { return Interval(1); });
      }
      EXPECT_TRUE(encloses(ci.sx, ce.sx)) << trial << " " << step;
      EXPECT_TRUE(encloses(ci.sy, ce.sy)) << trial << " " << step;
      EXPECT_TRUE(encloses(ci.p0, ce.p0)) << trial << " " << step;
      EXPECT_TRUE(encloses(ci.p1, ce.p1)) << trial << " " << step;
      EXPECT_TRUE(encloses(ci.sigma, ce.sigma)) << trial << " " << step;
      // the disc around the image holds it too: |S − centre| ≤ r, exactly
      ASSERT_GE(ci.disc.r, 0) << trial << " " << step;
      const Expr dx = ce.sx - Expr(Rational(ci.disc.cx)), dy = ce.sy - Expr(Rational(ci.disc.cy));
      const Expr r(Rational(ci.disc.r));
      EXPECT_LE(systole::exact::sign(dx * dx + dy * dy - r * r), 0) << trial << " " << step;
      ++checked;
      rays += (e0 == d::kRayP0) + (e1 == d::kRayP1);
      if (step > 0) ++chained;
      // go on only with a child that is a window again: its image below the
      // axis, a proper interval within [0, 1] (else the next rays' map may
      // divide by zero)
      if (!(ci.sy.sup() < 0 && ci.p0.inf() >= 0 && ci.p1.sup() <= 1 && ci.p1.inf() - ci.p0.sup() > 1e-3)) break;
      we = ce;
      wi = ci;
    }
  }
  EXPECT_GT(checked, 600);
  EXPECT_GT(chained, 200);
  EXPECT_GT(rays, 300);
}

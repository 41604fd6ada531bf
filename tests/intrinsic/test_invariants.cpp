// IntrinsicTriangulation::check_invariants holds on the input and after every
// flip of the Delaunay flipping, on meshes and intrinsic surfaces.
#include <gtest/gtest.h>

#include "systole/builtin/surfaces.hpp"
#include "systole/intrinsic/delaunay.hpp"
#include "systole/io/input.hpp"

using namespace systole;

TEST(IntrinsicInvariants, HoldBeforeAndAfterFlipping) {
  const std::vector<std::pair<std::string, builtin::Params>> cases = {
      {"fibonacci-torus", {{"n", "30"}}},  // long normal coordinates
      {"torus", {{"around", "8"}, {"tube", "4"}}},
      {"grid", {{"nx", "3"}, {"ny", "3"}, {"slope", "2"}}},  // a boundary
      {"torus", {{"R", "3"}, {"r", "1"}, {"around", "6"}, {"tube", "12"}}},
  };
  for (const auto& [kind, params] : cases) {
    const geometry::Surface s = io::to_surface(builtin::make(kind, params).input);
    for (bool per_input : {false, true}) {
      intrinsic::IntrinsicTriangulation t(s, per_input);
      EXPECT_EQ(t.check_invariants(), "") << kind << " (input)";
      const intrinsic::DelaunayStats st = intrinsic::flip_to_delaunay(t);
      EXPECT_GT(st.flips, 0u) << kind;
      EXPECT_EQ(t.check_invariants(), "") << kind << " after " << st.flips << " flips";
    }
  }
}

TEST(IntrinsicInvariants, HoldAfterEachSingleFlip) {
  // Flip every flippable edge of the Fibonacci torus T(12) once, in turn,
  // checking after each: non-Delaunay states too.
  const geometry::Surface s = io::to_surface(builtin::make("fibonacci-torus", {{"n", "12"}}).input);
  intrinsic::IntrinsicTriangulation t(s, true);
  for (int round = 0; round < 4; ++round)
    for (mesh::Index e = 0; e < t.mesh().num_edges(); ++e)
      if (t.flippable(e)) {
        t.flip(e);
        ASSERT_EQ(t.check_invariants(), "") << "after flipping edge " << e << " in round " << round;
      }
  EXPECT_GT(t.flips(), 0u);
}

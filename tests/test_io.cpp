#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/io/info.hpp"
#include "systole/io/input.hpp"
#include "systole/io/writers.hpp"
#include "test_support.hpp"

using namespace systole;
using exact::Rational;
namespace fs = std::filesystem;

namespace {
// Expects InvalidInput whose message contains every fragment.
void expect_error(const std::function<void()>& f, std::initializer_list<const char*> fragments) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const InvalidInput& e) {
    for (const char* frag : fragments) EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Off, ReadsExactCoordinatesCommentsAndColours) {
  auto m = io::read_off("COFF 3 1 0\n0.1 0 0 255 0 0 255\n1 0 0 1 2 3 4\n0 1e-300 0 0 0 0 0\n3 0 1 2 0.5 0.5 0.5\n", "t.off");
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.positions[0][0], Rational(1, 10));
  EXPECT_EQ(m.positions[2][1] * *exact::parse_rational("1e300"), Rational(1));
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygon_lines[0], 5);
}

TEST(Off, BadInputsNameFileAndLine) {
  expect_error([] { io::read_off("", "e.off"); }, {"e.off", "empty"});
  expect_error([] { io::read_off("PLY\n", "e.off"); }, {"not an OFF file"});
  expect_error([] { io::read_off("OFF\n4 1 0\n0 0 0\n1 0 0\n", "t.off"); }, {"t.off:4", "2 of 4 vertices"});
  expect_error([] { io::read_off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "t.off"); }, {"1 of 2 faces"});
  expect_error([] { io::read_off("OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "t.off"); }, {"t.off:4", "\"x\""});
  expect_error([] { io::read_off("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "t.off"); }, {"NaN"});
  expect_error([] { io::read_off("OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "t.off"); }, {"infinity"});
  expect_error([] { io::read_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "t.off"); }, {"t.off:6", "index 7 out of range"});
  expect_error([] { io::read_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "t.off"); }, {"at least 3"});
  expect_error([] { io::read_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", "t.off"); }, {"lists 3 of its 4"});
  expect_error([] { io::read_off("OFF\n-3 1 0\n", "t.off"); }, {"implausible"});
  expect_error([] { io::read_off("OFF\n99999999999 1 0\n", "t.off"); }, {"implausible"});
  expect_error([] { io::read_off("OFF BINARY\n", "t.off"); }, {"binary OFF"});
  // A header that claims 66 million vertices must not allocate for them (found by fuzz_off).
  expect_error([] { io::read_off("OFF\n66666663 0 3 2\n", "t.off"); }, {"0 of 66666663 vertices"});
}

TEST(Obj, NegativeIndicesSlashesPolylinesAndW) {
  auto m = io::read_obj("v 0 0 0\nv 2 0 0 2\nv 0 1 0\nvt 0 0\nf 1/1/1 -2//1 -1\nl 1 2 3\ng x\n", "t.obj");
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0], (std::vector<mesh::Index>{0, 1, 2}));
  EXPECT_EQ(m.positions[1][0], Rational(1));  // w = 2 divides
  ASSERT_EQ(m.polylines.size(), 1u);
  expect_error([] { io::read_obj("v 0 0 0\nf 1 2 3\n", "t.obj"); }, {"t.obj:2", "refers to no vertex"});
  expect_error([] { io::read_obj("v 0 0 0\nf 0 1 1\n", "t.obj"); }, {"index 0"});
  expect_error([] { io::read_obj("# nothing\n", "t.obj"); }, {"empty"});
}

TEST(Ply, AsciiBinaryLittleAndBigEndianAgree) {
  auto dir = test::temp_dir("ply");
  io::MeshOutput out;
  out.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.1}, {0, 0, 1}};
  out.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  out.vertex_scalars = {{"distance", {0, 1, 2, 3}}};
  std::string path = (dir / "t.ply").string();
  io::write_mesh(path, out);
  auto le = io::read_mesh(path);
  EXPECT_EQ(le.positions[2][2], exact::rational_from_double(0.1));
  // Big-endian with float coordinates, a uchar colour and an extra element.
  std::string be =
      "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nelement face 4\nproperty list uchar int vertex_indices\nelement extra 1\nproperty int w\nend_header\n";
  auto put_be = [&](const void* p, size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (size_t i = n; i-- > 0;) be.push_back(static_cast<char>(c[i]));
  };
  for (auto& p : out.positions) {
    for (double d : p) {
      float f = static_cast<float>(d);
      put_be(&f, 4);
    }
    be.push_back(static_cast<char>(200));
  }
  for (auto& t : out.triangles) {
    be.push_back(3);
    for (int i : t) put_be(&i, 4);
  }
  int w = 7;
  put_be(&w, 4);
  auto bm = io::read_ply(be, "be.ply");
  ASSERT_EQ(bm.polygons.size(), 4u);
  EXPECT_EQ(bm.polygons[2], (std::vector<mesh::Index>{1, 2, 3}));
  EXPECT_EQ(bm.positions[2][2], exact::rational_from_double(static_cast<double>(0.1f)));
  std::string ascii =
      "ply\nformat ascii 1.0\ncomment hi\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "property float nx\nelement face 1\nproperty list uchar uint vertex_index\nend_header\n"
      "0 0 0 1\n1 0 0 1\n0 1 0.5 1\n3 0 1 2\n";
  auto am = io::read_ply(ascii, "a.ply");
  EXPECT_EQ(am.positions[2][2], Rational(1, 2));
  expect_error([&] { io::read_ply(ascii.substr(0, ascii.size() - 4), "a.ply"); }, {"a.ply", "ends inside"});
  expect_error([&] { io::read_ply(be.substr(0, be.size() - 20), "be.ply"); }, {"be.ply", "binary data ends"});
  expect_error([] { io::read_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n", "x.ply"); },
               {"lacks x, y or z"});
  expect_error([] { io::read_ply("plx\n", "x.ply"); }, {"magic"});
}

TEST(Stl, AsciiAndBinaryWeldExactly) {
  std::string a = "solid cube\n";
  // Two triangles sharing an edge, written with different decimal spellings.
  a += "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n";
  a += "facet normal 0 0 1\nouter loop\nvertex 0.0 0 0\nvertex 1.00 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid cube\n";
  auto m = io::read_stl(a, "a.stl");
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.polygons.size(), 2u);
  std::string b(80, ' ');
  std::uint32_t n = 2;
  b.append(reinterpret_cast<const char*>(&n), 4);
  float tris[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (auto& t : tris) {
    b.append(reinterpret_cast<const char*>(t), 48);
    b.append(2, '\0');
  }
  auto bm = io::read_stl(b, "b.stl");
  EXPECT_EQ(bm.positions.size(), 4u);
  expect_error([&] { io::read_stl(b.substr(0, 100), "b.stl"); }, {"declares 2 triangles"});
  expect_error([&] { io::read_stl(a.substr(0, a.find("endfacet") + 9), "a.stl"); }, {"endsolid"});
}

TEST(Intrinsic, ParsesLabelsAndExactLengths) {
  auto d = io::parse_intrinsic(R"J({"triangles": [[0, 1, "~2"], [2, -1, "~1"]],
      "lengths": ["1", "sqrt(1/2+1/2)", "sqrt(2)"], "vertex_names": [["o","o","o"],["o","o","o"]]})J",
                               "t.json");
  EXPECT_EQ(d.num_edges, 3);
  EXPECT_EQ(d.triangles[0][2], -3);
  EXPECT_EQ(d.squared_lengths[2].rational(), Rational(2));
  geometry::Surface s = io::to_surface(io::input_from_intrinsic(d));
  EXPECT_EQ(s.mesh().num_vertices(), 1);
  EXPECT_EQ(s.vertex_names[0], "o");
}

TEST(Intrinsic, BadInputsAreNamed) {
  auto bad = [](const std::string& text, std::initializer_list<const char*> frags) {
    expect_error([&] { io::to_surface(io::input_from_intrinsic(io::parse_intrinsic(text, "t.json"))); }, frags);
  };
  bad("{\"triangles\": [[0,1,2]],\n \"lengths\": [1,1,", {"t.json:2", "invalid JSON"});
  bad(R"J({"triangles": [[0,1,2]], "lengths": [1, 1, 3]})J", {"triangle inequality"});
  bad(R"J({"triangles": [[0,1,2]], "lengths": [1, 1, 0.5]})J", {"lengths[2]", "strings"});
  bad(R"J({"triangles": [[0,1,2],[0,"~1","~2"],[0,1,2]], "lengths": [1,1,1]})J", {"more than two"});
  bad(R"J({"triangles": [[0,1,2]], "lengths": [1,1,1,1]})J", {"edge 3", "no triangle uses it"});
  bad(R"J({"triangles": [[0,1,5]], "lengths": [1,1,1]})J", {"edge 5"});
  bad(R"J({"triangles": [[0,1,"x"]], "lengths": [1,1,1]})J", {"triangles[0][2]"});
  bad(R"J({"triangles": [[0,1,2]], "lengths": ["1", "1", "sqrt(-1)"]})J", {"lengths[2]"});
  bad(R"J({"triangles": [[0,1,2]], "lengths": ["1", "1", "0"]})J", {"positive"});
  bad(R"J({"triangles": [[0,1,2]]})J", {"exactly one of"});
  bad(R"J([1,2])J", {"JSON object"});
  bad(R"J({"triangles": [[0,1,2]], "lengths": [1, 1, 1.5e861]})J", {"t.json", "invalid JSON"});  // found by fuzz_intrinsic
  bad(R"J({"triangles": [[0, 1, "~2"], [2, -1, "~1"]], "lengths": [1,1,"sqrt(2)"], "vertex_names": [["a","b","a"],["a","a","a"]]})J",
      {"vertex_names"});
  // Same-sign gluing that cannot be reoriented: refused as nonorientable.
  try {
    io::to_surface(
        io::input_from_intrinsic(io::parse_intrinsic(R"J({"triangles": [[0,1,2],["~2","~0",1]], "lengths": [1,1,1]})J", "k.json")));
    ADD_FAILURE();
  } catch (const UnsupportedSurface& e) {
    EXPECT_NE(std::string(e.what()).find("not orientable"), std::string::npos);
  }
}

TEST(Triangulate, PlanarPolygonsAreEarClippedNonplanarFanned) {
  // An L-shaped hexagon (nonconvex): ear clipping must not produce a triangle
  // outside it. Area 3 exactly.
  auto m = io::read_off("OFF\n6 1 0\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n6 0 1 2 3 4 5\n", "l.off");
  auto in = io::input_from_mesh(m);
  ASSERT_EQ(in.soup.triangles.size(), 4u);
  geometry::Surface s = io::to_surface(in);
  EXPECT_EQ(exact::compare(s.total_area(), exact::Expr(3)), 0);
  // Rotating the start vertex to the reflex corner must still work.
  auto m2 = io::read_off("OFF\n6 1 0\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n6 3 4 5 0 1 2\n", "l.off");
  EXPECT_EQ(exact::compare(io::to_surface(io::input_from_mesh(m2)).total_area(), exact::Expr(3)), 0);
  // A nonplanar quad is fanned, with a warning.
  auto q = io::input_from_mesh(io::read_off("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 1\n0 1 0\n4 0 1 2 3\n", "q.off"));
  EXPECT_EQ(q.soup.triangles.size(), 2u);
  ASSERT_FALSE(q.warnings.empty());
  EXPECT_NE(q.warnings[0].find("nonplanar"), std::string::npos);
  // A planar bow-tie is self-intersecting: refused with its line.
  expect_error([] { io::input_from_mesh(io::read_off("OFF\n4 1 0\n0 0 0\n1 1 0\n1 0 0\n0 1 0\n4 0 1 2 3\n", "b.off")); },
               {"b.off:7", "self-intersecting"});
}

TEST(Info, ExtremeCoordinatesAreExact) {
  for (const char* scale : {"1e300", "1e-300"}) {
    std::string off =
        std::string("OFF\n4 4 6\n0 0 0\n") + scale + " 0 0\n0 " + scale + " 0\n0 0 " + scale + "\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
    auto r = io::info(io::input_from_mesh(io::read_off(off, "x.off")));
    ASSERT_TRUE(r.geometry.has_value()) << r.geometry_skipped;
    EXPECT_EQ(r.components[0].genus, 0);
    EXPECT_TRUE(r.geometry->degenerate_faces.empty());
    // The corner angles are 45, 60 and 90 degrees whatever the scale.
    EXPECT_LE(r.geometry->min_corner_deg[0], 45.0);
    EXPECT_GE(r.geometry->min_corner_deg[1], 45.0 - 1e-12);
    EXPECT_GE(r.geometry->max_corner_deg[1], 90.0);
    EXPECT_LE(r.geometry->max_corner_deg[0], 90.0 + 1e-12);
    // Area (3 + √3)/2 · s²: the printed digits carry the exponent.
    EXPECT_NE(r.geometry->area.find(std::string(scale) == "1e300" ? "e+600" : "e-600"), std::string::npos) << r.geometry->area;
  }
}

TEST(Info, ReportsStructuralProblemsWithoutRefusing) {
  // Degenerate (collinear) face plus a duplicate and an isolated vertex.
  auto r = io::info(io::input_from_mesh(
      io::read_off("OFF\n6 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 0 1\n5 5 5\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n", "p.off")));
  EXPECT_EQ(r.isolated_vertices, (std::vector<mesh::Index>{4, 5}));
  ASSERT_EQ(r.duplicate_vertices.size(), 1u);
  EXPECT_EQ(r.duplicate_vertices[0], (std::vector<mesh::Index>{3, 4}));
  auto z = io::info(io::input_from_mesh(io::read_off("OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n3 0 1 2\n3 0 3 1\n", "z.off")));
  ASSERT_TRUE(z.geometry.has_value());
  EXPECT_EQ(z.geometry->degenerate_faces, (std::vector<mesh::Index>{0}));
  auto bow = io::info(io::input_from_mesh(io::read_off("OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n3 0 1 2\n3 0 3 4\n", "b.off")));
  EXPECT_FALSE(bow.manifold);
  EXPECT_FALSE(bow.geometry.has_value());
  ASSERT_FALSE(bow.problems.empty());
  EXPECT_NE(bow.problems[0].find("nonmanifold vertices: 0"), std::string::npos);
  EXPECT_NE(io::info_json(bow).find("\"manifold\": false"), std::string::npos);
}

TEST(Writers, AtomicAndRoundTrip) {
  auto dir = test::temp_dir("writers");
  io::MeshOutput out;
  out.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  out.triangles = {{0, 1, 2}};
  out.polylines = {{{0, 0, 0}, {1, 1, 1}}};
  for (const char* ext : {"off", "obj", "ply"}) {
    std::string p = (dir / (std::string("t.") + ext)).string();
    io::write_mesh(p, out);
    auto m = io::read_mesh(p);
    EXPECT_EQ(m.positions.size(), std::string(ext) == "obj" ? 5u : 3u);
    EXPECT_EQ(m.polygons.size(), 1u);
    if (std::string(ext) == "obj") {
      EXPECT_EQ(m.polylines.size(), 1u);
    }
  }
  // Writing into a missing folder fails cleanly and leaves nothing behind.
  EXPECT_THROW(io::write_mesh((dir / "no/such/dir/t.off").string(), out), IoError);
  EXPECT_THROW(io::write_mesh((dir / "t.xyz").string(), out), UsageError);
  size_t files = 0;
  for (auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() && e.path().string().find(".tmp-") != std::string::npos;
  EXPECT_EQ(files, 0u);
  // Missing input file: IoError naming it.
  try {
    io::read_input((dir / "absent.off").string());
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.off"), std::string::npos);
  }
  EXPECT_THROW(io::read_input((dir / "x.txt").string()), InvalidInput);
}

TEST(Info, SharedMeshesHaveTheirKnownGenus) {
  const std::pair<const char*, long> cases[] = {{"elephant.off", 3},  {"cheese.off", 133}, {"knot1.off", 1},
                                                {"eight.off", 2},     {"3torus.off", 3},   {"double-torus-example.off", 2},
                                                {"sphere966.off", 0}, {"cube.off", 0}};
  for (auto [name, genus] : cases) {
    SYSTOLE_REQUIRE_SHARED(name);
    auto r = io::info(io::read_input(test::shared_mesh(name)));
    ASSERT_EQ(r.components.size(), 1u) << name;
    EXPECT_TRUE(r.manifold) << name;
    EXPECT_EQ(r.components[0].genus, genus) << name;
    EXPECT_EQ(r.components[0].boundary_loops, 0) << name;
    EXPECT_TRUE(r.geometry.has_value()) << name;
  }
  SYSTOLE_REQUIRE_SHARED("elephant-with-holes.off");
  auto r = io::info(io::read_input(test::shared_mesh("elephant-with-holes.off")));
  EXPECT_GT(r.boundary_loops, 0);
  // cube.off: 8 corners of angle 3π/2, all convex.
  auto c = io::info(io::read_input(test::shared_mesh("cube.off")));
  EXPECT_EQ(c.geometry->convex_vertices, 8);
  EXPECT_EQ(c.geometry->min_cone_over_pi.substr(0, 5), "1.500");
}

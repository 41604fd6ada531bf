// The `systole` command end to end: exit codes, outputs, messages.
#include <gtest/gtest.h>

#include <gmpxx.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {
using systole::test::CliRun;
CliRun run(const std::string& args) {
  return systole::test::run_cli(args);
}
}  // namespace

TEST(Cli, InfoDefaultSurfaceIsGenusTwo) {
  CliRun r = run("info --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out.substr(0, r.out.rfind('}') + 1));
  EXPECT_EQ(j["genus"], 2);
  EXPECT_EQ(j["vertices"], 1);
}

TEST(Cli, InfoOnSharedMeshes) {
  const std::pair<const char*, int> cases[] = {
      {"elephant.off", 3}, {"cheese.off", 133}, {"knot1.off", 1}, {"eight.off", 2}, {"3torus.off", 3}};
  for (auto [name, genus] : cases) {
    SYSTOLE_REQUIRE_SHARED(name);
    CliRun r = run("info --json " + systole::test::shared_mesh(name));
    ASSERT_EQ(r.code, 0) << r.out;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["genus"], genus) << name;
    EXPECT_EQ(j["manifold"], true) << name;
  }
}

TEST(Cli, ExitCodes) {
  auto dir = systole::test::temp_dir("cli");
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("info --bogus x.off").code, 2);
  CliRun missing = run("info " + (dir / "absent.off").string());
  EXPECT_EQ(missing.code, 3);
  EXPECT_NE(missing.out.find("absent.off"), std::string::npos);
  std::ofstream(dir / "bad.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n";
  CliRun bad = run("info " + (dir / "bad.off").string());
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.out.find("bad.off:6"), std::string::npos) << bad.out;
  std::ofstream(dir / "empty.ply") << "";
  EXPECT_EQ(run("info " + (dir / "empty.ply").string()).code, 3);
  // A nonmanifold input is reported, not refused, by info.
  std::ofstream(dir / "bowtie.off") << "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n3 0 1 2\n3 0 3 4\n";
  CliRun bow = run("info " + (dir / "bowtie.off").string());
  EXPECT_EQ(bow.code, 0);
  EXPECT_NE(bow.out.find("PROBLEM: nonmanifold vertices: 0"), std::string::npos) << bow.out;
  EXPECT_EQ(run("--version").code, 0);
}

TEST(Cli, MakeWritesFilesThatInfoReads) {
  auto dir = systole::test::temp_dir("make");
  std::string oct = (dir / "oct.json").string();
  CliRun m = run("make polygon sides=8 -o " + oct + " --json");
  ASSERT_EQ(m.code, 0) << m.out;
  auto j = nlohmann::json::parse(m.out);
  EXPECT_EQ(j["known"]["genus"], "2");
  CliRun i = run("info --json " + oct);
  ASSERT_EQ(i.code, 0) << i.out;
  auto ij = nlohmann::json::parse(i.out);
  EXPECT_EQ(ij["genus"], 2);
  EXPECT_EQ(ij["geometry"]["max_cone_angle_over_pi"]["value"].get<std::string>().substr(0, 5), "6.000");
  std::string mt = (dir / "mt.off").string();
  ASSERT_EQ(run("make multi-torus genus=3 -o " + mt).code, 0);
  auto mj = nlohmann::json::parse(run("info --json " + mt).out);
  EXPECT_EQ(mj["genus"], 3);
  // Bad parameters: exit 3, nothing written.
  std::string none = (dir / "none.json").string();
  EXPECT_EQ(run("make polygon sides=7 -o " + none).code, 3);
  EXPECT_FALSE(fs::exists(none));
  EXPECT_EQ(run("make polygon -o " + (dir / "p.off").string()).code, 2);  // intrinsic needs .json: usage
  EXPECT_EQ(run("make nosuchkind -o " + none).code, 3);
  EXPECT_EQ(run("make polygon sides -o " + none).code, 2);
  EXPECT_EQ(run("make --list").code, 0);
  EXPECT_NE(run("make --list").out.find("fibonacci-torus"), std::string::npos);
}

TEST(Cli, DistanceAndPath) {
  auto dir = systole::test::temp_dir("geo");
  std::string ply = (dir / "d.ply").string();
  CliRun d = run("distance builtin:grid:nx=3,ny=3 --source v:0 -o " + ply + " --json");
  ASSERT_EQ(d.code, 0) << d.out;
  auto j = nlohmann::json::parse(d.out);
  EXPECT_EQ(j["mode"], "exact");
  EXPECT_EQ(j["distance"][15].get<std::string>().substr(0, 10), "4.24264068");  // √18
  EXPECT_TRUE(fs::exists(ply));
  CliRun p = run("path builtin:grid:nx=3,ny=3 --from v:0 --to f:17:1/3,1/3,1/3 --json --digits 30 -o " + (dir / "p.obj").string());
  ASSERT_EQ(p.code, 0) << p.out;
  auto pj = nlohmann::json::parse(p.out);
  EXPECT_EQ(pj["reachable"], true);
  EXPECT_GE(pj["points"].size(), 2u);
  EXPECT_EQ(pj["length"].get<std::string>().size(), 31u);  // 30 digits and the point
  EXPECT_TRUE(fs::exists(dir / "p.obj"));
  // Bad sources: exit 3 with a message naming the problem, nothing written.
  std::string none = (dir / "none.ply").string();
  CliRun bad = run("distance builtin:grid --source f:0:1/2,1/2,1/2 -o " + none);
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.out.find("sum to 1"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(none));
  EXPECT_EQ(run("distance builtin:grid --source f:999:1,0,0").code, 3);
  EXPECT_EQ(run("distance builtin:grid --source x:1").code, 3);
  EXPECT_EQ(run("distance builtin:grid").code, 2);  // --source is required
  std::ofstream(dir / "bowtie.off") << "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n3 0 1 2\n3 0 3 4\n";
  CliRun nm = run("distance " + (dir / "bowtie.off").string() + " --source v:0");
  EXPECT_EQ(nm.code, 3);
  EXPECT_NE(nm.out.find("nonmanifold"), std::string::npos);
  EXPECT_EQ(run("distance builtin:polygon --source v:0 -o " + none).code, 3);  // intrinsic: no PLY positions
  EXPECT_EQ(run("distance builtin:polygon --source v:0 --json").code, 0);
  // statistics: a torus of revolution's inner saddles spawn, into their sectors only
  CliRun t = run("distance builtin:torus --source v:0 --fast --json");
  ASSERT_EQ(t.code, 0) << t.out;
  auto tj = nlohmann::json::parse(t.out);
  EXPECT_GT(tj["stats"]["pseudo_source_spawns"].get<int>(), 0);
  EXPECT_GT(tj["stats"]["spawn_faces_skipped"].get<int>(), 0);
  EXPECT_GT(tj["stats"]["spawn_windows_narrowed"].get<int>(), 0);
  EXPECT_GT(tj["stats"]["windows_created"].get<int>(), 0);
}

TEST(Cli, DistanceWithinARadius) {
  // Only the vertices within the radius: (0,0) 0, (1,0) 1, (2,0) 2, (0,1) 1,
  // (1,1) √2, (0,2) 2; (2,1) at √5 is beyond it (null), as is the rest.
  CliRun r = run("distance builtin:grid:nx=6,ny=6 --source v:0 --radius 2 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["reached_vertices"], 6);
  EXPECT_EQ(j["distance"][8].get<std::string>().substr(0, 8), "1.414213");
  EXPECT_EQ(j["distance"][14].get<std::string>().substr(0, 4), "2.00");
  EXPECT_TRUE(j["distance"][9].is_null());
  EXPECT_TRUE(j["distance"][48].is_null());
  CliRun f = run("distance builtin:grid:nx=6,ny=6 --source v:0 --radius 2 --fast --json");
  ASSERT_EQ(f.code, 0) << f.out;
  EXPECT_EQ(nlohmann::json::parse(f.out)["reached_vertices"], 6);
  CliRun neg = run("distance builtin:grid --source v:0 --radius -1");
  EXPECT_EQ(neg.code, 2);  // every malformed option value is a usage error
  EXPECT_NE(neg.out.find("radius \"-1\""), std::string::npos) << neg.out;
  EXPECT_EQ(run("distance builtin:grid --source v:0 --radius nan").code, 2);
  EXPECT_EQ(run("distance builtin:grid --source v:0 --radius ''").code, 2);
  EXPECT_EQ(run("distance builtin:grid --source v:0 --radius far").code, 2);  // not a number: usage
}

TEST(Cli, FastModeNotesNeedles) {
  // Fast mode names a corner below 0.01° (doubles lose digits there: the
  // Fibonacci torus T(15), 2.6e-5°); exact mode, and fast mode on ordinary
  // triangles, say nothing.
  CliRun f = run("path builtin:fibonacci-torus:n=15 --from f:0:1/3,1/3,1/3 --to v:0 --fast --json");
  ASSERT_EQ(f.code, 0) << f.out;
  EXPECT_NE(f.out.find("systole: note: face 1 has a corner of 2.63e-05 degrees"), std::string::npos) << f.out;
  auto j = nlohmann::json::parse(f.out.substr(0, f.out.rfind("systole: note")));
  ASSERT_EQ(j["warnings"].size(), 1u);  // fast mode is not certified, by choice: no warning for that
  EXPECT_NE(j["warnings"][0].get<std::string>().find("exact mode (the default) is unaffected"), std::string::npos);
  CliRun d = run("distance builtin:fibonacci-torus:n=15 --source v:0 --fast --json");
  ASSERT_EQ(d.code, 0) << d.out;
  EXPECT_NE(d.out.find("systole: note:"), std::string::npos);
  for (const char* quiet :
       {"distance builtin:fibonacci-torus:n=15 --source v:0 --json", "distance builtin:fibonacci-torus:n=8 --source v:0 --fast --json",
        "distance builtin:grid --source v:0 --fast --json"}) {
    CliRun q = run(quiet);
    ASSERT_EQ(q.code, 0) << q.out;
    EXPECT_EQ(q.out.find("note:"), std::string::npos) << quiet;
    EXPECT_TRUE(nlohmann::json::parse(q.out)["warnings"].empty()) << quiet;
  }
}

TEST(Cli, ProgressOnlyOnATerminal) {
  // Long runs report progress on stderr when it is a terminal (here a
  // pseudo-terminal made by script(1), from bsdutils, which Debian always
  // has), and print nothing extra when it is not.
  auto dir = systole::test::temp_dir("progress");
  const std::string args = "distance builtin:icosphere:subdivisions=5 --source v:0 --fast -o " + (dir / "p.ply").string();
  const std::string cmd = "script -qec '" + std::string(SYSTOLE_CLI) + " " + args + "' /dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  EXPECT_EQ(WEXITSTATUS(pclose(p)), 0) << out;
  EXPECT_NE(out.find(" windows, "), std::string::npos) << out;
  EXPECT_NE(out.find("vertices settled"), std::string::npos) << out;
  CliRun quiet = run(args);
  ASSERT_EQ(quiet.code, 0) << quiet.out;
  EXPECT_EQ(quiet.out.find("vertices settled"), std::string::npos) << quiet.out;
  EXPECT_EQ(quiet.out.find('\r'), std::string::npos) << quiet.out;
}

TEST(Cli, Trace) {
  CliRun t = run("trace builtin:flat-torus --from f:0:1/2,1/4,1/4 --direction 1,0 --length 3 --json");
  ASSERT_EQ(t.code, 0) << t.out;
  auto j = nlohmann::json::parse(t.out);
  EXPECT_EQ(j["ended_at"], "length");
  EXPECT_EQ(j["end_face"], 0);
  EXPECT_EQ(j["edges_crossed"].size(), 6u);
  EXPECT_EQ(run("trace builtin:grid --from v:0 --direction 1,0 --length 1").code, 3);
  EXPECT_EQ(run("trace builtin:grid --from f:0:1/3,1/3,1/3 --direction 1 --length 1").code, 2);  // usage
}

TEST(Cli, Delaunay) {
  SYSTOLE_REQUIRE_SHARED("fandisk.off");
  auto dir = systole::test::temp_dir("cli-delaunay");
  std::string ov = (dir / "overlay.obj").string(), sub = (dir / "sub.off").string();
  CliRun r = run("delaunay --json " + systole::test::shared_mesh("fandisk.off") + " -o " + ov + " --subdivision " + sub);
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["delaunay"], true);
  EXPECT_GT(j["flips"].get<int>(), 0);
  EXPECT_GE(j["min_angle_after_degrees"][1].get<double>(), j["min_angle_before_degrees"][0].get<double>());
  // One polyline per intrinsic edge that is not an input edge.
  std::ifstream in(ov);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) lines += line.rfind("l ", 0) == 0;
  EXPECT_EQ(lines, j["edges_not_in_input"].get<int>());
  CliRun info = run("info --json " + sub);
  ASSERT_EQ(info.code, 0) << info.out;
  auto ji = nlohmann::json::parse(info.out);
  EXPECT_EQ(ji["genus"], 0);
  EXPECT_EQ(ji["manifold"], true);
  EXPECT_EQ(ji["faces"], j["subdivision"]["triangles"]);

  // Fibonacci torus T(100): normal coordinates beyond 64 bits, lengths exact.
  r = run("delaunay --json --edges builtin:fibonacci-torus:n=100");
  ASSERT_EQ(r.code, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["largest_normal_coordinate_bits"].get<int>(), 64);
  std::vector<std::string> lens;
  for (auto& e : j["intrinsic_edges"]) {
    lens.push_back(e["squared_length_exact"]);
    // Counts per input edge without enumeration: they add up to the normal coordinate.
    mpz_class sum = 0;
    for (auto& [a, k] : e["crossings_per_input_edge"].items()) sum += mpz_class(k.get<std::string>());
    EXPECT_EQ(sum.get_str(), e["normal_coordinate"].get<std::string>());
  }
  std::sort(lens.begin(), lens.end());
  EXPECT_EQ(lens, (std::vector<std::string>{"1", "1", "2"}));
  // Small T(n): crossings are enumerated, and add up to the normal coordinate.
  r = run("delaunay --json --edges builtin:fibonacci-torus:n=8");
  ASSERT_EQ(r.code, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  for (auto& e : j["intrinsic_edges"]) {
    ASSERT_TRUE(e["input_edges_crossed"].is_array());
    EXPECT_EQ(std::to_string(e["input_edges_crossed"].size()), e["normal_coordinate"].get<std::string>());
  }
  // Nothing to draw for an intrinsic surface; a wrong overlay extension.
  EXPECT_EQ(run("delaunay builtin:fibonacci-torus:n=8 -o " + ov).code, 3);
  EXPECT_EQ(run("delaunay " + systole::test::shared_mesh("fandisk.off") + " -o " + (dir / "x.ply").string()).code, 2);
  EXPECT_FALSE(fs::exists(dir / "x.ply"));
}

TEST(Cli, PathOnTheIntrinsicDelaunayTriangulation) {
  SYSTOLE_REQUIRE_SHARED("fandisk.off");
  std::string f = systole::test::shared_mesh("fandisk.off");
  CliRun a = run("path --json --fast " + f + " --from v:0 --to v:2158");
  CliRun b = run("path --json --fast --intrinsic-delaunay " + f + " --from v:0 --to v:2158");
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["triangulation"], "intrinsic-delaunay");
  EXPECT_EQ(ja["triangulation"], "input");
  EXPECT_EQ(ja["edges_crossed"], jb["edges_crossed"]);
  EXPECT_NEAR(std::stod(ja["length"].get<std::string>()), std::stod(jb["length"].get<std::string>()), 1e-12);
  // Face points are not located on the iDT: a clear error, exit 3.
  CliRun c = run("path --intrinsic-delaunay " + f + " --from v:0 --to f:3:1/3,1/3,1/3");
  EXPECT_EQ(c.code, 3);
  EXPECT_NE(c.out.find("not a vertex"), std::string::npos) << c.out;
}

TEST(Cli, DelaunayBadInputs) {
  auto dir = systole::test::temp_dir("cli-delaunay-bad");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  // Zero-area triangles (lengths 1, 1, 2): refused with the face named.
  std::string flat = write("flat.json", R"J({"triangles": [[0, 1, 2], ["~0", "~2", "~1"]], "lengths": ["1", "1", "2"]})J");
  CliRun r = run("delaunay " + flat);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("zero area"), std::string::npos) << r.out;
  // The geodesic commands refuse it the same way, and write no output.
  r = run("distance " + flat + " --source v:0");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("face 0 has zero area"), std::string::npos) << r.out;
  // An intrinsic surface has no positions for a PLY: refused before any work.
  r = run("distance " + flat + " --source v:0 -o " + (dir / "d.ply").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("no vertex positions"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "d.ply"));
  EXPECT_EQ(run("path " + flat + " --from v:0 --to v:1").code, 3);
  // Lengths violating the triangle inequality: the reader names it.
  std::string bad = write("bad.json", R"J({"triangles": [[0, 1, 2], ["~0", "~2", "~1"]], "lengths": ["1", "1", "3"]})J");
  r = run("delaunay " + bad);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("triangle inequality"), std::string::npos) << r.out;
  EXPECT_EQ(run("delaunay " + (dir / "missing.off").string()).code, 3);
  // A needle of aspect ratio 4e121 (found by fuzz_geodesic: exact mode ran
  // for ever on infinite intervals): refused with the edge named, exit 3.
  std::string needle = write("needle.json", R"J({"triangles": [[0, 2, "~2"], [1, "~0", "~1"]], "lengths": ["1", "4e121", "sqrt(2)"]})J");
  r = run("distance " + needle + " --source v:0");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("edge 1 has squared length"), std::string::npos) << r.out;
  // The window limit: exit 4, no output.
  r = run("distance builtin:icosphere:subdivisions=2 --source v:0 --max-windows 50 -o " + (dir / "w.ply").string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("window budget of 50 windows"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "w.ply"));
  EXPECT_EQ(run("distance builtin:icosphere:subdivisions=2 --source v:0 --max-windows 1000000").code, 0);
}

TEST(Cli, Pictures) {
  SYSTOLE_REQUIRE_SHARED("fandisk.off");
  auto dir = systole::test::temp_dir("cli-png");
  std::string f = systole::test::shared_mesh("fandisk.off");
  auto is_png = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    char sig[8] = {};
    in.read(sig, 8);
    return in && std::string(sig + 1, 3) == "PNG" && fs::file_size(p) > 1000;
  };
  CliRun r = run("delaunay " + f + " --png " + (dir / "idt.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(is_png(dir / "idt.png"));
  r = run("distance " + f + " --fast --source v:0 --png " + (dir / "d.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(is_png(dir / "d.png"));
  r = run("path " + f + " --fast --from v:0 --to v:2158 --png " + (dir / "p.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(is_png(dir / "p.png"));
  EXPECT_EQ(run("distance " + f + " --fast --source v:0 --png " + (dir / "d.jpg").string()).code, 2);
  EXPECT_EQ(run("delaunay builtin:fibonacci-torus:n=5 --png " + (dir / "t.png").string()).code, 3);
  EXPECT_FALSE(fs::exists(dir / "d.jpg"));
  EXPECT_FALSE(fs::exists(dir / "t.png"));
}

// What the command promises beyond its outputs: certification reported,
// certified angles, consistent reports, bounded work, clear messages and
// exit codes (docs/cli.md, "Exit codes").
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using systole::test::CliRun;
using systole::test::run_cli;

namespace {
nlohmann::json json_of(const CliRun& r) {
  return nlohmann::json::parse(r.out.substr(0, r.out.rfind('}') + 1));
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}
}  // namespace

TEST(CliReliability, EveryGeodesicCommandReportsItsCertification) {
  for (const char* args : {"distance builtin:torus --source v:0 --json", "path builtin:torus --from v:0 --to v:40 --json",
                           "trace builtin:flat-torus --from f:0:1/2,1/4,1/4 --direction 1,0 --length 3 --json",
                           "delaunay builtin:fibonacci-torus:n=20 --json"}) {
    CliRun r = run_cli(args);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.out;
    const auto j = json_of(r);
    ASSERT_TRUE(j.contains("certification")) << args;
    EXPECT_EQ(j["certification"]["certified"], true) << args;
    EXPECT_EQ(j["certification"]["undecided"], 0) << args;
    EXPECT_EQ(j["certification"]["probabilistic"], 0) << args;
    EXPECT_TRUE(j["warnings"].empty()) << args;
  }
  CliRun t = run_cli("distance builtin:torus --source v:0");
  EXPECT_NE(t.out.find("certified: every decision was proven"), std::string::npos) << t.out;
  // Fast mode certifies nothing, and says so; --require-certified needs exact mode.
  CliRun f = run_cli("distance builtin:torus --source v:0 --fast --json");
  ASSERT_EQ(f.code, 0) << f.out;
  EXPECT_EQ(json_of(f)["certification"]["certified"], false);
  EXPECT_EQ(run_cli("distance builtin:torus --source v:0 --fast --require-certified").code, 2);
  EXPECT_EQ(run_cli("distance builtin:torus --source v:0 --require-certified").code, 0);
  EXPECT_EQ(run_cli("delaunay builtin:torus --require-certified").code, 0);
}

TEST(CliReliability, DelaunayMinimumAnglesAreCertifiedAtEveryMagnitude) {
  const fs::path dir = systole::test::temp_dir("angles");
  // T(20): 2.1385861e-7 degrees before, the square torus (45) after.
  CliRun r = run_cli("delaunay builtin:fibonacci-torus:n=20");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("minimum angle 2.13859e-07 -> 45 degrees"), std::string::npos) << r.out;
  r = run_cli("delaunay builtin:fibonacci-torus:n=30 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = json_of(r);
  EXPECT_LT(j["min_angle_after_degrees"][0].get<double>(), 45.0);
  EXPECT_GT(j["min_angle_after_degrees"][1].get<double>(), 45.0);
  EXPECT_GT(j["min_angle_before_degrees"][0].get<double>(), 0.0);
  // Squares scaled to 1e300 and 1e-300: 45 degrees; a 1e100 x 1e-100
  // rectangle: atan(1e-200) = 5.72958e-199 degrees.
  const std::string square = "4 2 0\n0 0 0\nS 0 0\nS S 0\n0 S 0\n3 0 1 2\n3 0 2 3\n";
  for (const char* scale : {"1e300", "1e-300"}) {
    std::string text = "OFF\n" + square;
    for (size_t at; (at = text.find('S')) != std::string::npos;) text.replace(at, 1, scale);
    r = run_cli("delaunay " + write(dir, std::string("square") + scale + ".off", text).string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("minimum angle 45 -> 45 degrees"), std::string::npos) << scale << "\n" << r.out;
  }
  r = run_cli("delaunay " +
              write(dir, "rect.off", "OFF\n4 2 0\n0 0 0\n1e100 0 0\n1e100 1e-100 0\n0 1e-100 0\n3 0 1 2\n3 0 2 3\n").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("minimum angle 5.72958e-199 -> 5.72958e-199 degrees"), std::string::npos) << r.out;
}

TEST(CliReliability, InfoAgreesWithItself) {
  const fs::path dir = systole::test::temp_dir("info-consistent");
  // A zero-area face: its corners are 0, 0 and 180 degrees, and it is a
  // problem in JSON as in the text.
  const fs::path flat = write(dir, "flat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");
  CliRun r = run_cli("info --json " + flat.string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = json_of(r);
  EXPECT_EQ(j["geometry"]["max_corner_angle_degrees"][1].get<double>(), 180.0);
  EXPECT_EQ(j["geometry"]["min_corner_angle_degrees"][0].get<double>(), 0.0);
  ASSERT_EQ(j["problems"].size(), 1u) << r.out;
  EXPECT_NE(j["problems"][0].get<std::string>().find("zero-area faces: 0"), std::string::npos);
  EXPECT_NE(run_cli("info " + flat.string()).out.find("PROBLEM: zero-area faces: 0"), std::string::npos);
  // A Möbius strip (three squares, the last glued with a half twist) is a
  // manifold with boundary, not orientable.
  const fs::path mobius = write(dir, "mobius.off",
                                "OFF\n6 6 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 1\n"
                                "3 0 1 4\n3 0 4 3\n3 1 2 5\n3 1 5 4\n3 2 3 0\n3 2 0 5\n");
  r = run_cli("info --json " + mobius.string());
  ASSERT_EQ(r.code, 0) << r.out;
  j = json_of(r);
  EXPECT_EQ(j["manifold"], true) << r.out;
  EXPECT_EQ(j["orientable"], false) << r.out;
  EXPECT_EQ(j["boundary_loops"], 1) << r.out;
  // A bowtie (two triangles sharing one vertex) is one nonmanifold component.
  const fs::path bowtie = write(dir, "bowtie.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n3 0 1 2\n3 0 3 4\n");
  j = json_of(run_cli("info --json " + bowtie.string()));
  ASSERT_EQ(j["components"].size(), 1u);
  EXPECT_EQ(j["components"][0]["vertices"], 5);
  EXPECT_EQ(j["components"][0]["edges"], 6);
  EXPECT_EQ(j["components"][0]["faces"], 2);
  EXPECT_EQ(j["components"][0]["manifold"], false);
  EXPECT_TRUE(j["genus"].is_null());
  // Two tori: the genus of the whole is the sum over the components.
  const fs::path one = dir / "one.off";
  ASSERT_EQ(run_cli("make torus -o " + one.string()).code, 0);
  std::ifstream in(one);
  std::string head;
  long V = 0, F = 0, zero = 0;
  in >> head >> V >> F >> zero;
  std::vector<std::string> verts(static_cast<size_t>(V));
  std::string line;
  std::getline(in, line);
  for (auto& v : verts) std::getline(in, v);
  std::vector<std::array<long, 3>> faces(static_cast<size_t>(F));
  for (auto& f : faces) in >> zero >> f[0] >> f[1] >> f[2];
  std::ostringstream two;
  two << "OFF\n" << 2 * V << " " << 2 * F << " 0\n";
  for (int copy = 0; copy < 2; ++copy)
    for (auto& v : verts) {
      std::istringstream xyz(v);
      double x, y, z;
      xyz >> x >> y >> z;
      two << x + 10 * copy << " " << y << " " << z << "\n";
    }
  for (int copy = 0; copy < 2; ++copy)
    for (auto& f : faces) two << "3 " << f[0] + copy * V << " " << f[1] + copy * V << " " << f[2] + copy * V << "\n";
  j = json_of(run_cli("info --json " + write(dir, "two.off", two.str()).string()));
  ASSERT_EQ(j["components"].size(), 2u);
  EXPECT_EQ(j["genus"], 2);
  // Isolated vertices are listed as such, with their count.
  const fs::path iso = write(dir, "iso.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n5 5 5\n3 0 1 2\n");
  EXPECT_NE(run_cli("info " + iso.string()).out.find("1 isolated vertex: 3"), std::string::npos);
  // info on a bad mesh does not tell the user to run info.
  EXPECT_EQ(run_cli("info " + bowtie.string()).out.find("run `systole info`"), std::string::npos);
}

TEST(CliReliability, WorkIsBounded) {
  // A trace that would cross edges for ever stops at a stated limit: exit 4.
  CliRun r = run_cli("trace builtin:flat-torus --from f:0:1/3,1/3,1/3 --direction '1,sqrt(2)' --length 1000000000 --max-crossings 2000");
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("2000 edges crossed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--max-crossings"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli("trace builtin:flat-torus --from f:0:1/3,1/3,1/3 --direction 1,0 --length 1 --max-crossings 0").code, 2);
  // A needle cone (an icosahedron with a vertex moved to z = 5e7): no window
  // turns round its apex, so every mode finishes at once
  // (tests/geodesic/test_winding_windows.cpp), and a window budget stops a
  // run with a message saying what to do.
  {
    const fs::path dir = systole::test::temp_dir("needle-cone");
    const fs::path ico = dir / "ico.off";
    ASSERT_EQ(run_cli("make icosphere subdivisions=0 -o " + ico.string()).code, 0);
    std::ifstream in(ico);
    std::string text, line;
    for (int n = 0; std::getline(in, line); ++n) {
      if (n == 2) line = line.substr(0, line.rfind(' ')) + " 5e7";  // the first vertex's z
      text += line + "\n";
    }
    const fs::path cone = write(dir, "cone.off", text);
    for (const char* mode : {"--fast", "--require-certified", "--require-certified --intrinsic-delaunay"}) {
      r = run_cli("distance " + cone.string() + " --source v:1 " + mode);
      EXPECT_EQ(r.code, 0) << mode << "\n" << r.out;
    }
    r = run_cli("distance " + cone.string() + " --source v:1 --max-windows 30");
    EXPECT_EQ(r.code, 4) << r.out;
    EXPECT_NE(r.out.find("window budget of 30 windows"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--max-windows"), std::string::npos) << r.out;
  }
  // Built-in sizes beyond the face budget are refused up front.
  for (const char* spec : {"builtin:grid:nx=100000,ny=100000", "builtin:torus:around=100000,tube=100000"}) {
    r = run_cli(std::string("info ") + spec);
    EXPECT_EQ(r.code, 3) << spec << "\n" << r.out;
    EXPECT_NE(r.out.find("budget"), std::string::npos) << r.out;
  }
  // The hexagonal torus: its iDT has an edge of squared length 1, which the
  // range check must read as 1, not as the loose interval the expression carries.
  const fs::path dir = systole::test::temp_dir("hex");
  const fs::path hex = write(dir, "hex.json", R"({"triangles":[["0","1","~2"],["2","~0","~1"]],"squared_lengths":["129","337","883"]})");
  r = run_cli("distance " + hex.string() + " --source v:0 --intrinsic-delaunay --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json_of(r)["certification"]["certified"], true);
}

#ifndef __SANITIZE_ADDRESS__  // (ASan reserves terabytes of address space: no ulimit -v under it)
TEST(CliReliability, OutOfMemoryInsideGmpIsExitFour) {
  // A length of 40 factors 10^99999 (a 13M-bit integer, with its square and
  // enclosures) needs more than a 40 MB address space holds; GMP's own
  // allocator would abort (exit 134).
  const fs::path dir = systole::test::temp_dir("oom");
  std::string product = "1e99999";
  for (int i = 1; i < 40; ++i) product += "*1e99999";
  const fs::path f = write(dir, "huge.json", R"({"triangles":[[0,1,"~2"],[2,"~0","~1"]],"lengths":[")" + product + R"(","1","1"]})");
  const std::string err = (dir / "err.txt").string();
  const std::string cmd = "bash -c 'ulimit -v 40000; exec " + std::string(SYSTOLE_CLI) + " info " + f.string() + "' >/dev/null 2>" + err;
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  std::ifstream in(err);
  const std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(WEXITSTATUS(status), 4) << message;
  EXPECT_NE(message.find("out of memory"), std::string::npos) << message;
}
#endif

TEST(CliReliability, MessagesAndExitCodes) {
  CliRun r = run_cli("bogus");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown command \"bogus\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("distance"), std::string::npos) << r.out;
  r = run_cli("help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Subcommands:"), std::string::npos) << r.out;
  r = run_cli("help path");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--from"), std::string::npos) << r.out;
  // Usage errors are exit 2 everywhere.
  for (const char* args : {"distance builtin:torus --source v:0 --exact --fast", "distance builtin:torus --source v:0 --radius nan",
                           "distance builtin:torus --source v:0 --radius ''", "distance builtin:torus --source v:0 --radius abc",
                           "distance builtin:torus --source v:0 --max-windows -1",
                           "distance builtin:torus --source v:0 --intrinsic-delaunay --no-intrinsic-delaunay"})
    EXPECT_EQ(run_cli(args).code, 2) << args;
  // A long argument is quoted in part.
  r = run_cli("distance builtin:torus --source v:" + std::string(100000, '7'));
  EXPECT_EQ(r.code, 3) << r.out.substr(0, 200);
  EXPECT_LT(r.out.size(), 400u) << r.out.substr(0, 400);
  // ... as are a million-digit JSON integer and a 100 KB length expression.
  {
    const fs::path d = systole::test::temp_dir("long-inputs");
    const fs::path big =
        write(d, "bigint.json", R"({"triangles":[[0,1,"~2"],[2,"~0","~1"]],"lengths":[)" + std::string(1000000, '7') + R"(,"1","1"]})");
    r = run_cli("info " + big.string());
    EXPECT_EQ(r.code, 3);
    EXPECT_LT(r.out.size(), 400u) << r.out.substr(0, 400);
    const fs::path str =
        write(d, "bigstr.json", R"({"triangles":[[0,1,"~2"],[2,"~0","~1"]],"lengths":[")" + std::string(100000, '7') + R"(x","1","1"]})");
    r = run_cli("info " + str.string());
    EXPECT_EQ(r.code, 3);
    EXPECT_LT(r.out.size(), 400u) << r.out.substr(0, 400);
  }
  // An unreachable end: said in words, exit 3, no file.
  const fs::path dir = systole::test::temp_dir("messages");
  const fs::path two = write(dir, "two.off", "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 0 0\n6 0 0\n5 1 0\n3 0 1 2\n3 3 4 5\n");
  r = run_cli("path " + two.string() + " --from v:0 --to v:4 -o " + (dir / "p.obj").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("cannot be reached"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "p.obj"));
  r = run_cli("path " + two.string() + " --from v:0 --to v:4 --json");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(json_of(r)["length"], "unreachable");
  // Wording: times as people read them, counts agreeing with their nouns.
  r = run_cli("distance builtin:flat-torus --source v:0");
  EXPECT_EQ(r.out.find("e-0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 source on"), std::string::npos) << r.out;
  r = run_cli("delaunay builtin:grid:nx=3,ny=3,slope=1");  // 9 flips, largest normal coordinate 1
  EXPECT_NE(r.out.find("largest normal coordinate 1 (1 bit)"), std::string::npos) << r.out;
  // Files without an extension: what is accepted, and how to name the format.
  const fs::path bare = write(dir, "mesh", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  r = run_cli("info " + bare.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("has no extension"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("off:"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli("info off:" + bare.string()).code, 0);
  // A UTF-8 byte order mark before the OFF header is accepted.
  const fs::path bom = write(dir, "bom.off", "\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(run_cli("info " + bom.string()).code, 0);
  // A truncated PLY names the line where the file ends.
  const fs::path ply = write(dir, "truncated.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n");
  r = run_cli("info " + ply.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("truncated.ply:11:"), std::string::npos) << r.out;
}

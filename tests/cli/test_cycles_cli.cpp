// systole cycles and systole check-cycle: answers, files, and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"
#include "support/files.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using systole::test::run_cli;
using systole::test::slurp;

namespace {
void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}
}  // namespace

TEST(CliCycles, TheDefaultSurfaceGivesTheOctagonSide) {
  const auto r = run_cli("cycles");
  ASSERT_EQ(r.code, 0) << r.out;
  // a side of the regular octagon of circumradius 1: √(2 − √2)
  EXPECT_NE(r.out.find("noncontractible: length 0.76536686473017954"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nonseparating: length 0.76536686473017954"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("certified"), std::string::npos) << r.out;
}

// The README's first command: the built-in octagon's exact systole, as a closed geodesic.
TEST(CliCycles, TheReadmeCommandPrintsTheOctagonsSystole) {
  const auto r = run_cli("cycles --geodesic --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(0, r.out.rfind('}') + 1));
  ASSERT_EQ(j["cycles"].size(), 2u);
  for (const auto& c : j["cycles"]) {
    EXPECT_EQ(c["length"], "0.76536686473017954") << r.out;
    EXPECT_TRUE(c["homotopic_walk"].is_array());
  }
  EXPECT_TRUE(j["certification"]["certified"].get<bool>()) << r.out;
}

TEST(CliCycles, NoneOnASphere) {
  const auto r = run_cli("cycles builtin:icosphere --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const auto& c : j["cycles"]) EXPECT_FALSE(c["found"].get<bool>()) << r.out;
}

TEST(CliCycles, TheFileItWritesChecksAndTheThreadsChangeNothing) {
  const fs::path dir = systole::test::temp_dir("cycles-files");
  const std::string one = (dir / "one.json").string(), two = (dir / "two.json").string();
  ASSERT_EQ(run_cli("cycles builtin:multi-torus:genus=3 --threads 1 -o " + one).code, 0);
  ASSERT_EQ(run_cli("cycles builtin:multi-torus:genus=3 --threads 2 -o " + two).code, 0);
  auto a = nlohmann::json::parse(slurp(one)), b = nlohmann::json::parse(slurp(two));
  for (auto* d : {&a, &b})
    for (auto& c : (*d)["cycles"]) c.erase("stats");
  EXPECT_EQ(a, b);
  const auto check = run_cli("check-cycle builtin:multi-torus:genus=3 " + one + " --json");
  ASSERT_EQ(check.code, 0) << check.out;
  const auto j = nlohmann::json::parse(check.out);
  EXPECT_TRUE(j["valid"].get<bool>());
  for (const auto& c : j["cycles"]) EXPECT_FALSE(c["contractible"].get<bool>());
  const std::string obj = (dir / "cycles.obj").string();
  ASSERT_EQ(run_cli("cycles builtin:multi-torus:genus=3 --kind nonseparating -o " + obj).code, 0);
  EXPECT_NE(slurp(obj).find("\nl "), std::string::npos);
}

TEST(CliCycles, CheckCycleRefusesWhatIsNotACycleOfItsKind) {
  const fs::path dir = systole::test::temp_dir("check-cycle");
  const std::string surface = "builtin:torus:around=8,tube=5";
  struct Case {
    const char* what;
    std::string json;
    const char* reason;
  };
  const Case cases[] = {
      {"not JSON", "{vertices: [", "not JSON"},
      {"no walk", "{\"kind\": \"noncontractible\"}", "no \"vertices\""},
      {"a vertex out of range", "{\"vertices\": [0, 1, 99999]}", "not a vertex"},
      {"not along edges", "{\"vertices\": [0, 17, 33]}", "not joined by an edge"},
      {"a face boundary called noncontractible", "{\"kind\": \"noncontractible\", \"vertices\": [0, 1, 6]}", "contractible"},
      {"an open walk", "{\"halfedges\": [0, 2]}", "not closed"},
  };
  for (const Case& c : cases) {
    const std::string f = (dir / "c.json").string();
    write(f, c.json);
    const auto r = run_cli("check-cycle " + surface + " " + f);
    EXPECT_EQ(r.code, 3) << c.what << ": " << r.out;
    EXPECT_NE(r.out.find(c.reason), std::string::npos) << c.what << ": " << r.out;
  }
  EXPECT_EQ(run_cli("check-cycle " + surface + " " + (dir / "absent.json").string()).code, 3);
}

TEST(CliCycles, NonmanifoldSurfacesAreRefusedAndIsolatedVerticesIgnored) {
  const fs::path dir = systole::test::temp_dir("cycles-bad-surfaces");
  const fs::path nm = dir / "nonmanifold.off", iso = dir / "isolated.off";
  write(nm, "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  write(iso, "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n5 5 5\n3 0 1 2\n");
  const auto r = run_cli("cycles " + nm.string() + " -o " + (dir / "c.json").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("nonmanifold"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "c.json"));
  const auto i = run_cli("cycles " + iso.string());
  EXPECT_EQ(i.code, 0) << i.out;
  EXPECT_NE(i.out.find("noncontractible: none"), std::string::npos) << i.out;
}

TEST(CliCycles, ClosedGeodesicsOfASkewedFlatTorus) {
  const fs::path dir = systole::test::temp_dir("cycles-geodesic");
  const std::string out = (dir / "g.json").string(), torus = "\"builtin:flat-torus:basis=1,0;7/10,2/5\"";
  const auto r = run_cli("cycles " + torus + " --geodesic -o " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  // the shortest lattice vector (3/10, -2/5): 1/2, shorter than any edge
  EXPECT_NE(r.out.find("noncontractible: length 0.50000000000000000 = 1/2"), std::string::npos) << r.out;
  const auto check = run_cli("check-cycle " + torus + " " + out);
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_NE(check.out.find("noncontractible, nonseparating"), std::string::npos) << check.out;
  // an intrinsic surface has no positions for a polyline: refused before any work
  EXPECT_EQ(run_cli("cycles " + torus + " --geodesic -o " + (dir / "g.obj").string()).code, 3);
  EXPECT_FALSE(fs::exists(dir / "g.obj"));
}

TEST(CliCycles, BadArgumentsAreUsageErrors) {
  const fs::path dir = systole::test::temp_dir("cycles-usage");
  EXPECT_EQ(run_cli("cycles builtin:torus --kind shortest").code, 2);
  EXPECT_EQ(run_cli("cycles builtin:torus -o " + (dir / "x.txt").string()).code, 2);
  EXPECT_EQ(run_cli("cycles builtin:torus --threads -1").code, 2);
  // an intrinsic surface has no positions for a polyline: refused before any work
  const auto r = run_cli("cycles builtin:flat-torus -o " + (dir / "x.obj").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_FALSE(fs::exists(dir / "x.obj"));
}

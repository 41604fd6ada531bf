// No command may destroy what a user has: outputs are checked before any
// work, never resolve to an input or to each other, and appear together.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli_run.hpp"
#include "support/files.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using systole::test::run_cli;

namespace {
using systole::test::any_temporary;
using systole::test::slurp;

// A small torus mesh written by `systole make`, in the given format.
fs::path make_torus(const fs::path& dir, const std::string& name) {
  const fs::path p = dir / name;
  EXPECT_EQ(run_cli("make torus -o " + p.string()).code, 0);
  return p;
}
}  // namespace

TEST(CliOutputs, AnOutputThatIsTheInputIsRefusedAndTheInputKept) {
  const fs::path dir = systole::test::temp_dir("outputs-same");
  const fs::path obj = make_torus(dir, "g.obj"), ply = make_torus(dir, "g.ply"), off = make_torus(dir, "f.off");
  const std::string before_obj = slurp(obj), before_ply = slurp(ply), before_off = slurp(off);
  const std::pair<std::string, fs::path> cases[] = {
      {"path " + obj.string() + " --from v:0 --to v:5 -o " + obj.string(), obj},
      {"distance " + ply.string() + " --source v:0 -o " + ply.string(), ply},
      {"delaunay " + off.string() + " --subdivision " + off.string(), off},
      // spelled differently: ./dir/../dir/name
      {"distance " + ply.string() + " --source v:0 -o " + (dir / ".." / dir.filename() / "g.ply").string(), ply},
  };
  for (const auto& [args, file] : cases) {
    systole::test::CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("refusing to overwrite"), std::string::npos) << r.out;
  }
  EXPECT_EQ(slurp(obj), before_obj);
  EXPECT_EQ(slurp(ply), before_ply);
  EXPECT_EQ(slurp(off), before_off);
  EXPECT_FALSE(any_temporary(dir));
}

TEST(CliOutputs, SymlinksAndHardLinksAreComparedByTheFileTheyName) {
  const fs::path dir = systole::test::temp_dir("outputs-links");
  const fs::path mesh = make_torus(dir, "m.obj");
  const std::string before = slurp(mesh);
  fs::create_symlink(mesh, dir / "link.obj");
  fs::create_hard_link(mesh, dir / "hard.obj");
  // Input through a link, output the real file, and the other way round.
  EXPECT_EQ(run_cli("path " + (dir / "link.obj").string() + " --from v:0 --to v:5 -o " + mesh.string()).code, 2);
  EXPECT_EQ(run_cli("path " + mesh.string() + " --from v:0 --to v:5 -o " + (dir / "link.obj").string()).code, 2);
  EXPECT_EQ(run_cli("path " + mesh.string() + " --from v:0 --to v:5 -o " + (dir / "hard.obj").string()).code, 2);
  EXPECT_EQ(slurp(mesh), before);
  // Writing through a symlink replaces its target; the link stays a link.
  std::ofstream(dir / "old.obj") << "# old\n";
  fs::create_symlink(dir / "old.obj", dir / "out.obj");
  ASSERT_EQ(run_cli("path " + mesh.string() + " --from v:0 --to v:5 -o " + (dir / "out.obj").string()).code, 0);
  EXPECT_TRUE(fs::is_symlink(dir / "out.obj"));
  EXPECT_NE(slurp(dir / "old.obj"), "# old\n");
  EXPECT_NE(slurp(dir / "old.obj").find("\nl "), std::string::npos);  // the polyline
}

TEST(CliOutputs, TwoOutputsOfOneCommandMayNotBeTheSameFile) {
  const fs::path dir = systole::test::temp_dir("outputs-twice");
  const std::string a = (dir / "a.obj").string();
  systole::test::CliRun r = run_cli("delaunay builtin:torus -o " + a + " --subdivision " + a);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("same file as the output"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(a));
}

TEST(CliOutputs, OutputsAreCheckedBeforeAnyWork) {
  const fs::path dir = systole::test::temp_dir("outputs-early");
  // With a window budget of 1 the computation would end in exit 4; the
  // output checks come first and end it in exit 3 (folder) or 2 (extension).
  systole::test::CliRun r = run_cli("distance builtin:torus --source v:0 --max-windows 1 -o /nonexistent-folder/x.ply");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("/nonexistent-folder does not exist"), std::string::npos) << r.out;
  r = run_cli("distance builtin:torus --source v:0 --max-windows 1 -o " + (dir / "x.vtk").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("-o writes .ply files"), std::string::npos) << r.out;
  r = run_cli("distance builtin:torus --source v:0 --max-windows 1 --png " + (dir / "noext").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("has no extension"), std::string::npos) << r.out;
  fs::create_directory(dir / "ro");
  fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  if (::access((dir / "ro").c_str(), W_OK) != 0) {  // (root may write anywhere)
    r = run_cli("distance builtin:torus --source v:0 --max-windows 1 -o " + (dir / "ro" / "x.ply").string());
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("not writable"), std::string::npos) << r.out;
  }
  fs::permissions(dir / "ro", fs::perms::owner_all);
  // An intrinsic surface has no positions to write: known once read, before the solve.
  r = run_cli("distance builtin:flat-torus --source v:0 --max-windows 1 -o " + (dir / "t.ply").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_FALSE(fs::exists(dir / "t.ply"));
}

TEST(CliOutputs, AllOutputsAppearTogether) {
  const fs::path dir = systole::test::temp_dir("outputs-together");
  const std::string ply = (dir / "d.ply").string(), png = (dir / "d.png").string();
  systole::test::CliRun r = run_cli("distance builtin:torus --source v:0 -o " + ply + " --png " + png);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(ply));
  EXPECT_TRUE(fs::exists(png));
  EXPECT_NE(r.out.find("wrote " + ply), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrote " + png), std::string::npos) << r.out;  // --png says so too
  EXPECT_FALSE(any_temporary(dir));
}

TEST(CliOutputs, InterruptedDuringTheSolveLeavesNothing) {
  // A solve of several seconds, interrupted after a fraction of one.
  const fs::path dir = systole::test::temp_dir("outputs-sigint");
  const std::string ply = (dir / "d.ply").string(), png = (dir / "d.png").string();
  // (set -m: a background job of a shell without job control ignores SIGINT)
  const std::string cmd = "bash -c 'set -m; " + std::string(SYSTOLE_CLI) + " distance builtin:torus:around=100,tube=50 --source v:0 -o " +
                          ply + " --png " + png + " >/dev/null 2>&1 & pid=$!; sleep 0.5; kill -INT $pid; wait $pid; echo $?'";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[64] = {0};
  ASSERT_NE(fgets(buf, sizeof buf, p), nullptr);
  pclose(p);
  EXPECT_EQ(std::atoi(buf), 128 + SIGINT) << "the solve ended before the signal; make it longer";
  EXPECT_FALSE(fs::exists(ply));
  EXPECT_FALSE(fs::exists(png));
  EXPECT_FALSE(any_temporary(dir));
}

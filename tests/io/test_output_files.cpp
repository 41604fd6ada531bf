// io::OutputFiles: the outputs of one command as a transaction.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "support/files.hpp"
#include "systole/errors.hpp"
#include "systole/io/output_files.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using systole::io::OutputFiles;

using systole::test::any_temporary;

TEST(OutputFiles, NothingIsVisibleBeforeCommit) {
  const fs::path dir = systole::test::temp_dir("output-files");
  const std::string a = (dir / "a.obj").string(), b = (dir / "b.ply").string();
  {
    OutputFiles outs;
    outs.declare(a, "-o", {"obj"});
    outs.declare(b, "--other", {"ply"});
    outs.stage(a, "A");
    outs.stage(b, "B");
    EXPECT_FALSE(fs::exists(a));
    EXPECT_FALSE(fs::exists(b));
    outs.commit();
  }
  EXPECT_EQ(fs::file_size(a), 1u);
  EXPECT_EQ(fs::file_size(b), 1u);
  {  // not committed: the temporaries go, the old files stay
    OutputFiles outs;
    outs.declare(a, "-o", {"obj"});
    outs.stage(a, "AAAA");
  }
  EXPECT_EQ(fs::file_size(a), 1u);
  EXPECT_FALSE(any_temporary(dir));
}

TEST(OutputFiles, RefusesInputsAndRepeatedOutputs) {
  const fs::path dir = systole::test::temp_dir("output-files-refuse");
  const std::string in = (dir / "in.off").string();
  std::ofstream(in) << "OFF\n";
  OutputFiles outs;
  outs.protect_input(in);
  EXPECT_THROW(outs.declare(in, "-o", {"off"}), systole::UsageError);
  EXPECT_THROW(outs.declare((dir / "." / "in.off").string(), "-o", {"off"}), systole::UsageError);
  outs.declare((dir / "new.off").string(), "-o", {"off"});
  EXPECT_THROW(outs.declare((dir / "new.off").string(), "--subdivision", {"off"}), systole::UsageError);
  EXPECT_THROW(outs.declare((dir / "x.off").string(), "--png", {"png"}), systole::UsageError);
  EXPECT_THROW(outs.declare((dir / "none" / "x.off").string(), "-o", {"off"}), systole::IoError);
  EXPECT_THROW(outs.declare(dir.string() + "/", "-o", {""}), systole::IoError);  // a directory
}

TEST(OutputFiles, SigintWhileStagedRemovesTheTemporaries) {
  const fs::path dir = systole::test::temp_dir("output-files-signal");
  const std::string a = (dir / "a.obj").string(), b = (dir / "b.obj").string();
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    OutputFiles outs;
    outs.declare(a, "-o", {"obj"});
    outs.declare(b, "--png", {"obj"});
    outs.stage(a, "A");
    outs.stage(b, "B");
    ::raise(SIGINT);
    _exit(0);  // not reached: the handler re-raises with the default action
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_FALSE(fs::exists(a));
  EXPECT_FALSE(fs::exists(b));
  EXPECT_FALSE(any_temporary(dir));
}

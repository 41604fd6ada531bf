// Helpers shared by the tests.
#pragma once
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace systole::test {

/// Path of a mesh in ../shared/meshes. If the folder is absent the test
/// fails with a clear message (set SYSTOLE_ALLOW_MISSING_SHARED=1 to skip
/// such tests instead, e.g. outside the project's checkout layout).
inline std::string shared_mesh(const std::string& name) {
  return std::string(SYSTOLE_SHARED_MESHES) + "/" + name;
}

#define SYSTOLE_REQUIRE_SHARED(name)                                                                  \
  do {                                                                                                \
    if (!std::filesystem::exists(::systole::test::shared_mesh(name))) {                               \
      if (std::getenv("SYSTOLE_ALLOW_MISSING_SHARED"))                                                \
        GTEST_SKIP() << "shared mesh " << ::systole::test::shared_mesh(name) << " is absent";        \
      FAIL() << "shared mesh " << ::systole::test::shared_mesh(name)                                  \
             << " is absent: the tests read real meshes from ../shared/meshes (configure with "       \
                "-DSYSTOLE_SHARED_MESHES=DIR, or set SYSTOLE_ALLOW_MISSING_SHARED=1 to skip)";       \
    }                                                                                                 \
  } while (0)

/// A fresh temporary directory for one test.
inline std::filesystem::path temp_dir(const std::string& tag) {
  auto d = std::filesystem::temp_directory_path() / ("systole-test-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace systole::test

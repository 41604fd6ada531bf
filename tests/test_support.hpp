// Helpers shared by the tests.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "systole/geometry/surface.hpp"

namespace systole::test {

/// Path of a mesh in ../shared/meshes. If the folder is absent the test
/// fails with a clear message (set SYSTOLE_ALLOW_MISSING_SHARED=1 to skip
/// such tests instead, e.g. outside the project's checkout layout).
inline std::string shared_mesh(const std::string& name) {
  return std::string(SYSTOLE_SHARED_MESHES) + "/" + name;
}

#define SYSTOLE_REQUIRE_SHARED(name)                                                            \
  do {                                                                                          \
    if (!std::filesystem::exists(::systole::test::shared_mesh(name))) {                         \
      if (std::getenv("SYSTOLE_ALLOW_MISSING_SHARED"))                                          \
        GTEST_SKIP() << "shared mesh " << ::systole::test::shared_mesh(name) << " is absent";   \
      FAIL() << "shared mesh " << ::systole::test::shared_mesh(name)                            \
             << " is absent: the tests read real meshes from ../shared/meshes (configure with " \
                "-DSYSTOLE_SHARED_MESHES=DIR, or set SYSTOLE_ALLOW_MISSING_SHARED=1 to skip)";  \
    }                                                                                           \
  } while (0)

/// A fresh temporary directory for one test.
inline std::filesystem::path temp_dir(const std::string& tag) {
  auto d = std::filesystem::temp_directory_path() / ("systole-test-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// Midpoint (1-to-4) subdivision of a triangle mesh given by points and
/// triangles: the new vertices are edge midpoints (flat, on straight creases).
inline void midpoint_subdivide(std::vector<geometry::Point3>& X, std::vector<std::array<mesh::Index, 3>>& T) {
  std::map<std::pair<mesh::Index, mesh::Index>, mesh::Index> mid;
  auto midpoint = [&](mesh::Index a, mesh::Index b) {
    auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    geometry::Point3 p;
    for (size_t c = 0; c < 3; ++c) p[c] = (X[static_cast<size_t>(a)][c] + X[static_cast<size_t>(b)][c]) / 2;
    X.push_back(p);
    return mid[key] = static_cast<mesh::Index>(X.size() - 1);
  };
  std::vector<std::array<mesh::Index, 3>> F;
  for (auto [a, b, c] : T) {
    mesh::Index ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    F.push_back({a, ab, ca});
    F.push_back({ab, b, bc});
    F.push_back({ca, bc, c});
    F.push_back({ab, bc, ca});
  }
  T = std::move(F);
}

}  // namespace systole::test

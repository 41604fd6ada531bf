// Small file helpers for tests that check what a command wrote.
#pragma once
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace systole::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Whether a staged temporary (`*.tmp-XXXXXX`) is left in `dir`.
inline bool any_temporary(const std::filesystem::path& dir) {
  for (auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

}  // namespace systole::test

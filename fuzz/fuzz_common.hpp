// Shared body of the parser fuzz targets: parse, and when the input parses,
// run everything downstream that a user's `systole info` would run. Only
// systole::Error may escape a parser; anything else (or a crash, a leak, UB)
// is a finding.
#pragma once
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "systole/errors.hpp"
#include "systole/io/info.hpp"
#include "systole/io/input.hpp"

namespace systole::fuzz {

/// A file's bytes ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
template <class F>
int run(const uint8_t* data, size_t size, F parse) {
  if (size > 4096) return 0;  // keep each case fast; structure, not volume, is what breaks parsers
  std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    io::Input in = parse(bytes);
    if (in.soup.triangles.size() + in.intrinsic.triangles.size() <= 200) (void)io::info(in);
  } catch (const systole::Error&) {
  }
  return 0;
}

// Intrinsic JSON of at most `max_faces` triangles as a surface, handed to
// `check` (which aborts on a failed oracle); systole::Error is an answer.
template <class F>
int run_intrinsic(const uint8_t* data, size_t size, size_t max_faces, F check) {
  if (size > 4096) return 0;
  std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    io::Input in = io::input_from_intrinsic(io::parse_intrinsic(bytes, "fuzz.json"));
    if (in.intrinsic.triangles.size() > max_faces) return 0;
    check(io::to_surface(in), in.intrinsic.triangles.size());
  } catch (const systole::Error&) {
  }
  return 0;
}
}  // namespace systole::fuzz

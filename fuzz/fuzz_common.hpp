// Shared body of the parser fuzz targets: parse, and when the input parses,
// run everything downstream that a user's `systole info` would run. Only
// systole::Error may escape a parser; anything else (or a crash, a leak, UB)
// is a finding.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "systole/errors.hpp"
#include "systole/io/info.hpp"

namespace systole::fuzz {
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
}  // namespace systole::fuzz

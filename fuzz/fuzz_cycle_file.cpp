// Cycle files as systole check-cycle reads them: fuzzed JSON written to a
// scratch file and checked against a genus-2 surface through cli::run.
// Oracles: the exit code is 0 (a valid cycle of its claimed kind) or 3 (the
// reason printed), never a crash, a hang or another code (1 would be an
// internal error, e.g. a JSON type the reader did not check); a file the
// check accepts is JSON.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../src/cli/commands.hpp"

namespace {
const char kSurface[] = "builtin:multi-torus:genus=2";
std::string scratch() {
  static std::string path;
  if (path.empty()) {
    std::string pattern = "/tmp/systole-fuzz-cycle-" + std::string(6, 'X');
    const std::string dir = ::mkdtemp(pattern.data());
    path = dir + "/cycle.json";
  }
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4000) return 0;
  const std::string path = scratch();
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  std::string a0 = "systole", a1 = "check-cycle", a2 = kSurface, a3 = path;
  char* argv[] = {a0.data(), a1.data(), a2.data(), a3.data(), nullptr};
  const int code = systole::cli::run(4, argv);
  if (code != 0 && code != 3) std::abort();
  if (code == 0) {  // accepted: it must at least be JSON
    const auto doc = nlohmann::json::parse(std::string(reinterpret_cast<const char*>(data), size), nullptr, false);
    if (doc.is_discarded()) std::abort();
  }
  return 0;
}

// The output-path checks of every command (io::OutputFiles) and the FILE
// format prefixes, on fuzzed names inside a scratch folder that holds one
// input file, a symlink to it and a hard link to it. Whatever the names, the
// input must keep its bytes, and nothing may be left behind but committed
// outputs.
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_common.hpp"

#include "systole/errors.hpp"
#include "systole/io/input.hpp"
#include "systole/io/output_files.hpp"

namespace {
using systole::fuzz::slurp;

const std::string& scratch() {
  static const std::string dir = [] {
    std::string pattern = "/tmp/systole-fuzz-paths-" + std::string(6, 'X');  // mkdtemp fills in the X
    char* tmpl = pattern.data();
    std::string d = ::mkdtemp(tmpl);
    std::ofstream(d + "/in.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    (void)!::symlink((d + "/in.off").c_str(), (d + "/link.off").c_str());
    (void)!::link((d + "/in.off").c_str(), (d + "/hard.off").c_str());
    ::mkdir((d + "/sub").c_str(), 0755);
    return d;
  }();
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 512) return 0;
  const std::string& dir = scratch();
  const std::string original = slurp(dir + "/in.off");
  std::vector<std::string> names;
  std::string cur;
  for (size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n')
      names.push_back(cur), cur.clear();
    else if (c != '\0')
      cur += c;
  }
  names.push_back(cur);
  if (names.size() > 6) return 0;
  std::vector<std::string> committed;
  try {
    systole::io::OutputFiles outs;
    // The first name is the command's FILE (format prefix allowed).
    const auto [format, input] = systole::io::split_format(dir + "/" + names[0]);
    (void)format;
    outs.protect_input(input);
    outs.protect_input(dir + "/in.off");
    for (size_t i = 1; i < names.size(); ++i) outs.declare(dir + "/" + names[i], "-o", {"off", "obj", "ply", "png", "json"});
    for (size_t i = 1; i < names.size(); ++i) outs.stage(dir + "/" + names[i], "x");
    outs.commit();
    for (size_t i = 1; i < names.size(); ++i) committed.push_back(dir + "/" + names[i]);
  } catch (const systole::Error&) {
  }
  if (slurp(dir + "/in.off") != original) __builtin_trap();  // an input was overwritten
  for (const auto& p : committed) {
    if (systole::io::resolve_symlinks(p) == dir + "/in.off") __builtin_trap();
    std::remove(p.c_str());
  }
  return 0;
}

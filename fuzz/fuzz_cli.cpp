// The command line end to end: fuzzed argument vectors (one argument per
// line) run through cli::run in a scratch folder that holds an input mesh, a
// symlink to it and a hard link to it. Oracles: the exit code is one of the
// documented ones, the inputs keep their bytes, and no staged temporary is
// left behind. Arguments with long digit runs are skipped, so that sizes
// stay small and each run is quick. Run it with -close_fd_mask=3: the
// commands' reports and messages are not wanted (libFuzzer keeps its own).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <dirent.h>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_common.hpp"

#include "../src/cli/commands.hpp"

namespace {
using systole::fuzz::slurp;

const char kMesh[] = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

void setup_once() {
  static bool done = false;
  if (done) return;
  done = true;
  std::string pattern = "/tmp/systole-fuzz-cli-" + std::string(6, 'X');  // mkdtemp fills in the X
  char* tmpl = pattern.data();
  const std::string dir = ::mkdtemp(tmpl);
  (void)!::chdir(dir.c_str());
  std::ofstream("in.off") << kMesh;
  (void)!::symlink("in.off", "link.off");
  (void)!::link("in.off", "hard.off");
  ::mkdir("sub", 0755);
}

bool temporaries_left() {
  bool found = false;
  for (const char* d : {".", "sub"}) {
    DIR* dir = ::opendir(d);
    if (!dir) continue;
    while (dirent* e = ::readdir(dir)) found = found || std::string(e->d_name).find(".tmp-") != std::string::npos;
    ::closedir(dir);
  }
  return found;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 400) return 0;
  setup_once();
  std::vector<std::string> args{"systole"};
  std::string cur;
  int digits = 0;
  for (size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0') return 0;
    if (c == '\n') {
      args.push_back(cur), cur.clear(), digits = 0;
      continue;
    }
    digits = std::isdigit(static_cast<unsigned char>(c)) ? digits + 1 : 0;
    if (digits > 2) return 0;  // sizes, counts and ids stay small
    cur += c;
  }
  args.push_back(cur);
  if (args.size() > 12) return 0;
  for (const auto& a : args) {  // no file outside the scratch folder; small icospheres
    if (a.find("..") != std::string::npos || a.find('/') == 0 || a.find("=/") != std::string::npos) return 0;
    const auto sub = a.find("subdivisions=");
    if (sub != std::string::npos && sub + 13 < a.size() && a[sub + 13] > '3') return 0;
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int code = systole::cli::run(static_cast<int>(args.size()), argv.data());
  if (code != 0 && code != 1 && code != 2 && code != 3 && code != 4) __builtin_trap();
  if (slurp("in.off") != kMesh) __builtin_trap();  // an input was overwritten
  if (temporaries_left()) __builtin_trap();
  // Outputs of this run are removed, so every run starts from the same folder.
  DIR* dir = ::opendir(".");
  while (dirent* e = ::readdir(dir)) {
    const std::string n = e->d_name;
    if (n != "." && n != ".." && n != "in.off" && n != "link.off" && n != "hard.off" && n != "sub") ::unlink(n.c_str());
  }
  ::closedir(dir);
  return 0;
}

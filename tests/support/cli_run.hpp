// Runs the `systole` command for CLI tests: exit code, and stdout followed
// by stderr.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace systole::test {

struct CliRun {
  int code;
  std::string out;
};

inline CliRun run_cli(const std::string& args) {
  namespace fs = std::filesystem;
  static int serial = 0;
  const std::string err =
      (fs::temp_directory_path() / ("systole-cli-err-" + std::to_string(::getpid()) + "-" + std::to_string(serial++))).string();
  const std::string cmd = std::string(SYSTOLE_CLI) + " " + args + " 2>" + err;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  std::ifstream e(err);
  std::string errs((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
  fs::remove(err);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out + errs};
}

}  // namespace systole::test

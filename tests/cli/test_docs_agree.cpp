// docs/cli.md describes every option that `systole help COMMAND` lists, in
// that command's section, and names no option the command does not have.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "../support/cli_run.hpp"

using systole::test::run_cli;

namespace {
std::set<std::string> options_in(const std::string& text) {
  std::set<std::string> out;
  const std::regex option("--[a-z][a-z-]*[a-z]");
  for (std::sregex_iterator it(text.begin(), text.end(), option), end; it != end; ++it) out.insert(it->str());
  out.erase("--help");
  return out;
}
}  // namespace

TEST(CliDocs, EveryOptionIsDocumentedWithItsCommand) {
  std::ifstream in(std::string(SYSTOLE_SOURCE_DIR) + "/docs/cli.md");
  ASSERT_TRUE(in) << "docs/cli.md is missing";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // every command `systole help` lists
  const systole::test::CliRun top = run_cli("help");
  ASSERT_EQ(top.code, 0) << top.out;
  std::vector<std::string> commands;
  const size_t list = top.out.find("Subcommands:");
  ASSERT_NE(list, std::string::npos) << top.out;
  const std::regex line("\n  ([a-z][a-z-]*) ");
  const std::string rest = top.out.substr(list);
  for (std::sregex_iterator it(rest.begin(), rest.end(), line), end; it != end; ++it) commands.push_back((*it)[1]);
  EXPECT_GE(commands.size(), 8u) << top.out;
  for (const std::string& command : commands) {
    const std::string heading = "\n## `systole " + command + "`";
    const size_t at = doc.find(heading);
    ASSERT_NE(at, std::string::npos) << "docs/cli.md has no section " << heading.substr(1);
    const size_t end = doc.find("\n## ", at + heading.size());
    const std::string section = doc.substr(at, end == std::string::npos ? std::string::npos : end - at);
    const systole::test::CliRun help = run_cli("help " + command);
    ASSERT_EQ(help.code, 0) << help.out;
    const std::set<std::string> listed = options_in(help.out), documented = options_in(section);
    for (const std::string& o : listed) EXPECT_TRUE(documented.count(o)) << command << " " << o << " is not in docs/cli.md";
    for (const std::string& o : documented)
      EXPECT_TRUE(listed.count(o)) << "docs/cli.md names " << command << " " << o << ", which the command does not have";
  }
}

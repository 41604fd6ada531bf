// systole: exact geodesics and shortest nontrivial cycles on PL surfaces.
// Exit codes (README): 0 ok, 2 usage, 3 invalid input (or unreadable input /
// unwritable output), 4 numeric or resource limit, 1 internal error.
#include <iostream>
#include <new>

#include "commands.hpp"
#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"

namespace systole::cli {

io::Input read_any(const std::string& spec) {
  if (builtin::is_builtin_spec(spec)) return builtin::make_from_spec(spec).input;
  return io::read_input(spec);
}

}  // namespace systole::cli

int main(int argc, char** argv) {
  using namespace systole;
  CLI::App app{"systole: exact geodesics and shortest nontrivial cycles on piecewise-linear surfaces"};
  app.set_version_flag("--version", "systole 0.1.0");
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, cli::Runner>> cmds;
  auto reg = [&](cli::Runner (*add)(CLI::App&)) {
    size_t before = app.get_subcommands({}).size();
    cli::Runner r = add(app);
    cmds.push_back({app.get_subcommands({})[before], r});
  };
  reg(cli::add_info);
  reg(cli::add_make);
  reg(cli::add_distance);
  reg(cli::add_path);
  reg(cli::add_trace);
  reg(cli::add_delaunay);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, run] : cmds)
      if (sub->parsed()) return run();
    return 2;
  } catch (const NumericLimit& e) {
    std::cerr << "systole: numeric limit: " << e.what() << "\n";
    return 4;
  } catch (const std::bad_alloc&) {
    std::cerr << "systole: out of memory\n";
    return 4;
  } catch (const Error& e) {
    std::cerr << "systole: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "systole: internal error: " << e.what() << "\n";
    return 1;
  }
}

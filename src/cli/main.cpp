// systole: exact geodesics and shortest nontrivial cycles on PL surfaces.
// Exit codes (README): 0 ok, 2 usage (nothing computed or written), 3 invalid
// input (or unreadable input / unwritable output; an unreachable path end),
// 4 numeric or resource limit (or an uncertified answer with
// --require-certified), 1 internal error.
#include <iostream>
#include <new>

#include "cli_support.hpp"
#include "commands.hpp"
#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"

namespace systole::cli {

io::Input read_any(const std::string& spec) {
  if (builtin::is_builtin_spec(spec)) return builtin::make_from_spec(spec).input;
  return io::read_input(spec);
}

}  // namespace systole::cli

int systole::cli::run(int argc, char** argv) {
  using namespace systole;
  CLI::App app{"systole: exact geodesics and shortest nontrivial cycles on piecewise-linear surfaces", "systole"};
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
  reg(cli::add_cycles);
  reg(cli::add_check_cycle);
  // `systole help [COMMAND]`, and a named unknown command, before CLI11
  // (which would only say that a subcommand is required).
  std::string names;
  for (auto& [sub, run] : cmds) names += (names.empty() ? "" : ", ") + sub->get_name();
  if (argc >= 2 && argv[1][0] != '-') {
    const std::string first = argv[1];
    if (first == "help") {
      if (argc >= 3)
        for (auto& [sub, run] : cmds)
          if (sub->get_name() == argv[2]) {
            std::cout << sub->help();
            return 0;
          }
      if (argc >= 3) {
        std::cerr << "systole: unknown command " << quote_input(argv[2]) << "; the commands are " << names << "\n";
        return 2;
      }
      std::cout << app.help();
      return 0;
    }
    bool known = false;
    for (auto& [sub, run] : cmds) known = known || sub->get_name() == first;
    if (!known) {
      std::cerr << "systole: unknown command " << quote_input(first) << "; the commands are " << names
                << " (systole help COMMAND tells more)\n";
      return 2;
    }
  }
  if (argc < 2) {
    std::cerr << app.help() << "\nsystole: a command is required: " << names << "\n";
    return 2;
  }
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
  } catch (const UsageError& e) {
    std::cerr << "systole: " << e.what() << "\n";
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

#ifndef SYSTOLE_NO_MAIN  // (the CLI fuzz target has libFuzzer's main)
int main(int argc, char** argv) {
  systole::cli::install_out_of_memory_handlers();
  return systole::cli::run(argc, argv);
}
#endif

// herd: the one executable; subcommands live in tools/cmd_*.cpp.
#include <algorithm>
#include <cstdio>
#include <exception>

#include "tools/command.h"

namespace tools {

std::vector<Command>& commands() {
  static std::vector<Command> registry;
  return registry;
}

bool register_command(std::string name, std::string help, std::function<void(CLI::App&)> setup) {
  commands().push_back({std::move(name), std::move(help), std::move(setup)});
  return true;
}

}  // namespace tools

int main(int argc, char** argv) {
  CLI::App app{"herd: batched ANYmal D simulation, PPO and LP-ACRL on CPU cores"};
  app.require_subcommand(1);
  auto& cmds = tools::commands();
  std::sort(cmds.begin(), cmds.end(), [](auto& a, auto& b) { return a.name < b.name; });
  for (auto& c : cmds) c.setup(*app.add_subcommand(c.name, c.help));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "herd: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

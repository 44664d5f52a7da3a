// The herd CLI's subcommand registry: each tools/cmd_*.cpp registers one subcommand at start-up.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace tools {

// setup adds the subcommand's options and its callback to `sub`
struct Command {
  std::string name;
  std::string help;
  std::function<void(CLI::App& sub)> setup;
};

std::vector<Command>& commands();

// call from a namespace-scope static in the command's own file
bool register_command(std::string name, std::string help, std::function<void(CLI::App&)> setup);

}  // namespace tools

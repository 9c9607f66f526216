// curvetrace diff (work in progress).
#include "cli/commands.h"

#include <CLI/CLI.hpp>

#include <iostream>

namespace ct::cli {

void registerDiffCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("diff", "diff (not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&action] {
    action = [] {
      std::cerr << "curvetrace: diff is not implemented yet\n";
      return 2;
    };
  });
}

}  // namespace ct::cli

// curvetrace sample (work in progress).
#include "cli/commands.h"

#include <CLI/CLI.hpp>

#include <iostream>

namespace ct::cli {

void registerSampleCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("sample", "sample (not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&action] {
    action = [] {
      std::cerr << "curvetrace: sample is not implemented yet\n";
      return 2;
    };
  });
}

}  // namespace ct::cli

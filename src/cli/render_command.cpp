// curvetrace render (work in progress).
#include "cli/commands.h"

#include <CLI/CLI.hpp>

#include <iostream>

namespace ct::cli {

void registerRenderCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("render", "render (not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&action] {
    action = [] {
      std::cerr << "curvetrace: render is not implemented yet\n";
      return 2;
    };
  });
}

}  // namespace ct::cli

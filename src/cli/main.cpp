// curvetrace: ray-traced curves. Subcommands: sample, render, diff, sheet, plot-basis, batch, import.

#include "cli/commands.h"
#include "cli/huge_pages.h"
#include "curves/check.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>

#ifndef CT_VERSION
#define CT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  ct::cli::setCommandLine(argc, argv);
  CLI::App app{"curvetrace: ray-traced curves (Lagrange, Bezier, Hermite, splines, B-splines, ...)"};
  app.set_version_flag("--version", std::string("curvetrace ") + CT_VERSION);
  app.require_subcommand(1);

  ct::cli::Action action;
  ct::cli::registerSampleCommand(app, action);
  ct::cli::registerRenderCommand(app, action);
  ct::cli::registerDiffCommand(app, action);
  ct::cli::registerSheetCommand(app, action);
  ct::cli::registerPlotBasisCommand(app, action);
  ct::cli::registerBatchCommand(app, action);
  ct::cli::registerImportCommand(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return action ? action() : 0;
  } catch (const ct::CurveError& e) {
    std::cerr << "curvetrace: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "curvetrace: error: " << e.what() << "\n";
    return 1;
  }
}

// `ddp`: the command-line front end of ompl_ddp. Each subcommand parses its flags and calls
// one library function; see `ddp --help` and docs/ (the README links each page).
#include <cstdio>
#include <exception>
#include <string>

#include "cli.h"

int main(int argc, char** argv) {
  CLI::App app{"ompl_ddp: a Denoising Diffusion Planner for OMPL"};
  app.require_subcommand(1);
  ompl_ddp::cli::addGenerateCommand(app);
  ompl_ddp::cli::addOctomapCommand(app);
#ifdef OMPL_DDP_HAVE_TORCH
  std::string command_line = "ddp";
  for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];
  ompl_ddp::cli::addModelCommands(app, command_line);
  ompl_ddp::cli::addSamplingCommands(app);
  // Every subcommand that runs the network says so when it would run on the slow BLAS.
  const std::string sub = argc > 1 ? argv[1] : "";
  for (const char* heavy : {"train", "plan", "eval", "bench", "report", "run", "experiment"}) {
    if (sub == heavy) ompl_ddp::cli::warnIfSlowBlas();
  }
  ompl_ddp::cli::addPlannerCommands(app);
  ompl_ddp::cli::addStudyCommands(app);
#endif
#ifdef OMPL_DDP_HAVE_RUN
  ompl_ddp::cli::addRunCommands(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints what was wrong (or the help); a bad flag exits with status 1 like every
    // other user error.
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ddp: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

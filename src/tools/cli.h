// Shared pieces of the `ddp` front end: each subcommand registers itself on the CLI11 app and
// calls one library function; errors leave through exceptions caught in main().
#pragma once

#include <string>
#include <utility>

#include <CLI/CLI.hpp>

#include "ompl_ddp/geometry/pose.h"
#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::cli {

/// A user error with the message to print (exit code 1).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void addGenerateCommand(CLI::App& app);
/// `ddp octomap`: a scene's obstacles as an octomap file.
void addOctomapCommand(CLI::App& app);
#ifdef OMPL_DDP_HAVE_TORCH
void addModelCommands(CLI::App& app, const std::string& command_line);  // train, info
void addSamplingCommands(CLI::App& app);  // plan, eval
/// Prints a warning on stderr when libtorch runs on the reference BLAS (model/compute.h).
void warnIfSlowBlas();
void addPlannerCommands(CLI::App& app);  // bench (src/tools/cmd_bench.cpp)
void addStudyCommands(CLI::App& app);  // report (src/tools/cmd_report.cpp)
#endif
#ifdef OMPL_DDP_HAVE_RUN
void addRunCommands(CLI::App& app);  // run, experiment (src/tools/cmd_run.cpp)
#endif

/// CLI11 validators for numeric flags, in the project's words: "--time: must be > 0, got 0".
CLI::Validator positiveNumber();
CLI::Validator nonNegativeNumber();
/// A number in [lo, hi]: "--queries: must be in [1, 100000], got 0".
CLI::Validator numberIn(double lo, double hi);

/// --start, --goal and --query on a command, --query excluding the other two (resolveQuery).
struct QueryFlags {
  std::string start, goal, query;
  void add(CLI::App& cmd, const std::string& start_help, const std::string& goal_help);
};

/// Parses a --start/--goal pose with the scene's default orientation; checks it lies in the
/// workspace and outside every obstacle. `flag` names the option in errors.
geometry::Pose parseQueryPose(const scene::Scene& scene, const std::string& text, const std::string& flag);

/// The command as parsed, for results documents: "build/ddp <name>" and every option given,
/// one canonical spelling each, flags without a value.
std::string commandLine(const CLI::App& cmd);

/// Start and goal of a command: the scene's query named --query, or --start/--goal parsed with
/// parseQueryPose (CLI11 refuses both). Throws UsageError.
std::pair<geometry::Pose, geometry::Pose> resolveQuery(const scene::Scene& scene, const QueryFlags& flags);

/// Scenes from a comma-separated list of scene files and random:N (N random scenes drawn with
/// `seed`, scene/random_scenes.h). Throws UsageError naming `flag`, or the scene file's error.
std::vector<scene::Scene> sceneList(const std::string& list, std::uint64_t seed, const std::string& flag);

}  // namespace ompl_ddp::cli

// The experiment's tables and files: the markdown tables per scene, one CSV row per run, the
// JSON of everything (read by scripts/plot_runs.py), and the section "closed_loop" of
// RESULTS.md with its figures.
#pragma once

#include <string>
#include <vector>

#include "ompl_ddp/run/experiment.h"

namespace ompl_ddp::run {

/// The markdown tables, one per scene, one row per planner, aggregated over pairs and seeds:
/// goal reached, runs with arm contact and contact time, runs with end-effector collision,
/// minimum clearance, time to goal, executed path length, replans, plan time, valid plans.
std::string experimentTable(const ExperimentResult& result);
/// One row per run (no paths), for spreadsheets.
std::string experimentRunsCsv(const ExperimentResult& result);
/// Everything: options, scenes (workspace, obstacles, pairs), models, every run as
/// toJson(ClosedLoopRun) with its executed path. Read by scripts/plot_runs.py.
std::string experimentToJson(const ExperimentResult& result);

struct ExperimentFiles {
  std::string json;
  std::string csv;
  std::vector<std::string> figures;  ///< PNGs written (frames and, with a plot command, paths)
  std::vector<std::string> pages;    ///< 3-D pages <out>/figures/view_<scene>.html (view/viewer.h)
  std::string section;               ///< the markdown added to RESULTS.md
};

/// Writes <out>/data/closed_loop_runs.json and .csv, <out>/figures/frames_<scene>_<planner>.png,
/// runs `<plot_command> --data JSON --out <out>/figures` (which draws runs_<scene>.png; empty
/// = no path figures) and adds the section "closed_loop" to <out>/RESULTS.md through
/// util::addReportSection. Every file is written atomically. Throws std::runtime_error
/// naming the command when plotting fails.
ExperimentFiles writeExperiment(const ExperimentResult& result, const std::string& out_dir,
                                const std::string& plot_command);

/// File name part for a planner: '+' becomes '_' ("cfg-dense+cg" -> "cfg-dense_cg").
std::string plannerFileName(const std::string& planner);

}  // namespace ompl_ddp::run

// `ddp report`: runs the studies for each scene, writes their data files, calls the plot
// command and writes the results document from scratch, in one go.
#pragma once

#include <string>
#include <vector>

#include "ompl_ddp/bench/studies.h"
#include "ompl_ddp/bench/verdicts.h"
#include "ompl_ddp/view/viewer.h"

namespace ompl_ddp::bench {

struct ReportOptions {
  std::string scene_dir{"config/scenes"};
  std::string models_dir{"models"};  ///< holds <scene>/dense.ckpt and <scene>/sparse.ckpt
  std::string out_dir{"docs"};
  /// Scene names (files <scene_dir>/<name>.yaml); empty = every scene with a model directory.
  std::vector<std::string> scenes;
  StudyRunOptions run;
  HorizonReturnStudy horizon_return;
  SparseHorizonStudy sparse_horizon;
  GoalRepeatStudy goal_repeat;
  VerdictRules rules;
  std::string device{"cpu"};
  /// Command that turns <out>/data/<scene>_studies.json into figures: it is run as
  /// `<plot_command> --data FILE --out <out>/figures --dense-return C` (C = the rules' dense
  /// reference return, shown in the 3-D view), e.g. "/usr/bin/python3 scripts/plot_studies.py".
  /// Empty = no figures.
  std::string plot_command;
  /// Skip the sampling and rebuild the document and figures from the data files of an
  /// earlier run in <out>/data.
  bool reuse_data{false};
  /// Folder of three.js for the 3-D page of each scene's study cells,
  /// <out>/figures/view_<scene>_studies.html (view/viewer.h). Empty, or a folder without
  /// three.js, = no page.
  std::string three_dir{view::kThreeDir};
  std::string command;  ///< the command line, quoted in the document
};

struct ReportSummary {
  std::string document;  ///< path of RESULTS.md
  std::vector<std::string> scenes;
  std::vector<std::string> figures;  ///< PNG files found after plotting
  std::vector<std::string> pages;    ///< 3-D pages written (none when three.js is missing)
  double seconds{0};
};

/// Runs the studies for each scene, writes <out>/data/<scene>_studies.json and _cells.csv,
/// calls the plot command, writes the 3-D page of each scene and writes <out>/RESULTS.md from scratch (plus the sections other
/// tools left in <out>/sections/). Every file is written atomically.
ReportSummary writeReport(const ReportOptions& options);

}  // namespace ompl_ddp::bench

// The paper's open-loop studies, rerun on our models: horizon x return condition (dense model),
// the horizon sweep of the sparse model, and repeated goal inpainting. Each study is a list of
// cells; a cell is 30 individual samples (not best-of-n) of one query with one sampler setting,
// summarised by the fraction of valid paths, the minimum clearance, the goal gap and the length.
// Verdicts on the paper's observations: bench/verdicts.h; files: bench/study_io.h; the results
// document: bench/results_document.h and bench/report.h.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "ompl_ddp/model/model_description.h"
#include "ompl_ddp/sampling/option_table.h"
#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::bench {

/// One sampler setting of a study.
struct CellSpec {
  sampling::Strategy strategy{sampling::Strategy::CfgDense};
  int horizon{128};
  double return_condition{-0.01};  ///< scaled return c (scene/reward.h)
  int goal_repeats{5};
};

/// Summary of the paths of one cell. Means and spreads are over all its paths unless named
/// otherwise; spreads are sample standard deviations (0 for fewer than two paths).
struct CellStats {
  int paths{0};
  int valid{0};               ///< PathMetrics::valid: in the workspace, collision-free, at the goal
  double valid_fraction{0};
  double mean_min_clearance{0};
  double std_min_clearance{0};
  /// Over the valid paths only: how close collision-free paths pass. NaN without a valid path.
  double mean_min_clearance_valid{std::numeric_limits<double>::quiet_NaN()};
  double mean_goal_gap{0};
  double std_goal_gap{0};
  double mean_length{0};
  double mean_dense_return{0};
};

CellStats summarize(const std::vector<sampling::PathMetrics>& metrics);

struct CellResult {
  std::string query;  ///< a query name of the scene, or "all" for cells pooled over queries
  CellSpec spec;
  std::vector<geometry::Path> paths;
  std::vector<sampling::PathMetrics> metrics;  ///< one per path (pooled cells: of every query)
  CellStats stats;
  double seconds{0};  ///< wall time of the sampling (not part of any deterministic output)
};

/// The sampler of the paper's open-loop studies: the preset "paper" (sampling/option_table.h).
inline sampling::SamplerOptions paperSampler() { return sampling::samplerPreset("paper").options; }

/// What every cell shares.
struct StudyRunOptions {
  /// Steps, eta, guidance scale, start repeats, cost weights and the seed; each cell sets the
  /// strategy, horizon, return condition, goal repeats and samples (= the batch size).
  sampling::SamplerOptions sampler{paperSampler()};
  int paths_per_cell{30};
  int batch{10};  ///< paths per sampler call; the last batch of a cell may be smaller
  std::vector<std::string> queries;  ///< names of the scene's queries; empty = all of them
  bool progress{false};
};

/// Throws std::invalid_argument naming the option (paths, batch, sampler options, unknown
/// query) for anything a study cannot run with.
void validate(const StudyRunOptions& options, const scene::Scene& scene);

/// Seed of batch `batch` of every cell of `query`: cells of one query share their noise
/// (common random numbers), so differences between cells come from the setting, not the draw.
std::uint64_t batchSeed(std::uint64_t base_seed, const std::string& query, int batch);

/// Samples options.paths_per_cell paths of one query in batches of options.batch and keeps
/// every path with its metrics. Seeded and deterministic.
CellResult runCell(const sampling::DiffusionSampler& sampler, const scene::Query& query, const CellSpec& spec,
                   const StudyRunOptions& options);

/// Study 1: dense model, horizons x return conditions.
struct HorizonReturnStudy {
  std::vector<int> horizons{32, 64, 128, 256};
  std::vector<double> return_conditions{-0.1, -0.01, -0.001};
  int goal_repeats{5};
};

/// Study 2: sparse model, horizons at one return condition.
struct SparseHorizonStudy {
  std::vector<int> horizons{32, 64, 128, 256};
  double return_condition{0.0};
  int goal_repeats{5};
};

/// Study 3: dense model, one horizon and condition, several numbers of goal states pinned.
struct GoalRepeatStudy {
  int horizon{256};
  double return_condition{-0.001};
  std::vector<int> goal_repeats{1, 2, 5, 10};
};

constexpr const char* kHorizonReturnId = "horizon_return";
constexpr const char* kSparseHorizonId = "sparse_horizon";
constexpr const char* kGoalRepeatsId = "goal_repeats";

/// "Study 1: horizon x return condition (dense model)" and so on; "?" for an unknown id.
const char* studyTitle(const std::string& id);

struct StudyResult {
  std::string id;  ///< one of the k...Id names above
  std::vector<CellResult> cells;  ///< query by query, each query's cells in the study's order
};

/// The cells of each study, in order (validated: throws std::invalid_argument for an empty or
/// out-of-range list, naming the study and the value).
std::vector<CellSpec> studyCells(const HorizonReturnStudy& study);
std::vector<CellSpec> studyCells(const SparseHorizonStudy& study);
std::vector<CellSpec> studyCells(const GoalRepeatStudy& study);

/// Runs the study's cells for every selected query. Throws std::invalid_argument before any
/// sampling for bad lists or options, model::CheckpointError when the model is missing.
StudyResult runStudy(const sampling::DiffusionSampler& sampler, const std::string& id, const std::vector<CellSpec>& specs,
                     const StudyRunOptions& options);
StudyResult runHorizonReturnStudy(const sampling::DiffusionSampler& sampler, const HorizonReturnStudy& study,
                                  const StudyRunOptions& options);
StudyResult runSparseHorizonStudy(const sampling::DiffusionSampler& sampler, const SparseHorizonStudy& study,
                                  const StudyRunOptions& options);
StudyResult runGoalRepeatStudy(const sampling::DiffusionSampler& sampler, const GoalRepeatStudy& study,
                               const StudyRunOptions& options);

/// One cell per distinct spec, query "all", its metrics those of every query (paths left out).
std::vector<CellResult> poolQueries(const StudyResult& study);
/// The cells of one query.
std::vector<CellResult> cellsOfQuery(const StudyResult& study, const std::string& query);


/// The studies of one scene with everything needed to read them back and plot them.
struct SceneStudies {
  scene::Scene scene;
  std::vector<scene::Query> queries;  ///< the queries studied, in order
  StudyRunOptions run;
  HorizonReturnStudy horizon_return;
  SparseHorizonStudy sparse_horizon;
  GoalRepeatStudy goal_repeat;
  std::vector<model::ModelDescription> models;  ///< dense first, then sparse (those present)
  std::vector<StudyResult> studies;      ///< the studies that ran (a missing model skips its study)
  std::vector<std::string> notes;        ///< e.g. which study was skipped and why
  double seconds{0};
  std::string command;

  /// The study of that id, nullptr when it did not run.
  const StudyResult* study(const std::string& id) const;
};

/// Runs the three studies on one scene's models (a study whose model is missing is skipped
/// with a note). The sampler's world must be the scene's.
SceneStudies runSceneStudies(const sampling::DiffusionSampler& sampler, const StudyRunOptions& run,
                             const HorizonReturnStudy& horizon_return, const SparseHorizonStudy& sparse_horizon,
                             const GoalRepeatStudy& goal_repeat);

}  // namespace ompl_ddp::bench

// The paper's open-loop studies, rerun on our models: horizon x return condition (dense model),
// the horizon sweep of the sparse model, and repeated goal inpainting. Each study is a list of
// cells; a cell is 30 individual samples (not best-of-n) of one query with one sampler setting,
// summarised by the fraction of valid paths, the minimum clearance, the goal gap and the length.
// The verdict rules turn those tables into "reproduced / not reproduced" for each of the paper's
// observations, and writeReport() makes docs/RESULTS.md, its data files and figures in one go.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::bench {

// ------------------------------------------------------------------------------------- cells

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

/// The sampler of the paper's open-loop studies: its guidance weight w = 1.2 and the model's
/// own timing (no re-timing), so the studies measure the model as the paper did.
inline sampling::SamplerOptions paperSampler() {
  sampling::SamplerOptions o;
  o.guidance_scale = 1.2;
  o.retime = false;
  return o;
}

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

// ----------------------------------------------------------------------------------- studies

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

// ---------------------------------------------------------------------------------- verdicts

enum class Verdict { Reproduced, NotReproduced, NotMeasured };
const char* toString(Verdict v);

/// Thresholds of the verdict rules (each rule is spelt out in Observation::rule).
struct VerdictRules {
  double valid_fraction{0.9};  ///< "collision-free" = at least this fraction of a cell's paths valid
  int min_horizon{64};         ///< horizons from here on should be collision-free
  /// The dense cells that observations 1 and 2 compare with the sparse model: the paper's
  /// open-loop return target.
  double dense_reference_return{-0.001};
  /// "Over-conservative": at the highest condition the mean path is at least this much longer
  /// than at the next lower one.
  double conservative_length_ratio{1.05};
  /// "Does not improve further": the goal gap at the largest repeat count is not below this
  /// fraction of the gap at the one before.
  double no_improvement_ratio{0.9};
};

struct Observation {
  std::string id;
  std::string claim;     ///< the paper's observation
  std::string rule;      ///< how the verdict is computed, with the thresholds
  Verdict verdict{Verdict::NotMeasured};
  std::string evidence;  ///< the numbers the verdict rests on
};

/// Observation 1: horizons >= min_horizon give collision-free paths for both rewards.
Observation judgeHorizons(const std::vector<CellResult>& dense, const std::vector<CellResult>& sparse,
                          const VerdictRules& rules);
/// Observation 2: sparse-reward paths pass closer to the obstacle than dense-reward paths.
Observation judgeSparseCloser(const std::vector<CellResult>& dense, const std::vector<CellResult>& sparse,
                              const VerdictRules& rules);
/// Observation 3: a higher dense return condition gives larger clearance and, too high,
/// over-conservative paths.
Observation judgeReturnClearance(const std::vector<CellResult>& dense, const VerdictRules& rules);
/// Observation 4: the goal gap shrinks from 1 to 2 to 5 goal repeats, not further at 10.
Observation judgeGoalRepeats(const std::vector<CellResult>& goal, const VerdictRules& rules);

/// The four observations on the given cells (empty lists give NotMeasured).
std::vector<Observation> judgeAll(const std::vector<CellResult>& dense, const std::vector<CellResult>& sparse,
                                  const std::vector<CellResult>& goal, const VerdictRules& rules);

// ------------------------------------------------------------------------- a scene's results

/// What a checkpoint was: enough to name it in the report and to tell two apart.
struct ModelDescription {
  std::string path;
  std::uint64_t file_hash{0};  ///< FNV-1a of the file's bytes
  std::int64_t parameters{0};
  std::int64_t train_steps{0};
  int diffusion_steps{0};  ///< K
  int base_dim{0};
};
ModelDescription describeModel(const model::DiffusionModel& model);

/// The studies of one scene with everything needed to read them back and plot them.
struct SceneStudies {
  scene::Scene scene;
  std::vector<scene::Query> queries;  ///< the queries studied, in order
  StudyRunOptions run;
  HorizonReturnStudy horizon_return;
  SparseHorizonStudy sparse_horizon;
  GoalRepeatStudy goal_repeat;
  std::vector<ModelDescription> models;  ///< dense first, then sparse (those present)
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

/// Every setting, every cell's statistics, every path (positions, rounded to 1e-5 m) and its
/// metrics. Read back by studiesFromJson and by scripts/plot_studies.py.
std::string studiesToJson(const SceneStudies& studies);
/// Throws std::runtime_error naming `origin` and the field for malformed input.
SceneStudies studiesFromJson(const std::string& text, const std::string& origin);
/// One row per cell and query plus the pooled rows (query "all"); no timings, so the same
/// command gives the same bytes.
std::string cellTableCsv(const SceneStudies& studies);

// ------------------------------------------------------------------------------------ report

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
  std::string command;  ///< the command line, quoted in the document
};

struct ReportSummary {
  std::string document;  ///< path of RESULTS.md
  std::vector<std::string> scenes;
  std::vector<std::string> figures;  ///< PNG files found after plotting
  double seconds{0};
};

/// Runs the studies for each scene, writes <out>/data/<scene>_studies.json and _cells.csv,
/// calls the plot command and writes <out>/RESULTS.md from scratch (plus the sections other
/// tools left in <out>/sections/). Every file is written atomically.
ReportSummary writeReport(const ReportOptions& options);

/// The Markdown document of the studies. `figures_dir` is relative to the document; figures
/// are referenced only when `with_figures`. `sections` are (id, markdown) pairs placed at the
/// sections marker.
std::string formatResultsDocument(const std::vector<SceneStudies>& scenes, const VerdictRules& rules,
                                  const std::string& command, double seconds, bool with_figures,
                                  const std::vector<std::pair<std::string, std::string>>& sections);

// ------------------------------------------------------------ sections from other commands

/// Where sections of other tools go in RESULTS.md; each one sits between
/// `<!-- ompl_ddp:section ID -->` and `<!-- ompl_ddp:end ID -->`.
constexpr const char* kSectionsMarker = "<!-- ompl_ddp:more-sections -->";

/// Replaces section `id` of the document, or inserts it before the sections marker. Throws
/// std::invalid_argument for an id that is not [A-Za-z0-9_-]+ or a document without the marker.
std::string spliceSection(const std::string& document, const std::string& id, const std::string& markdown);

/// For other commands (benchmarks, closed-loop runs): stores `markdown` as
/// <out_dir>/sections/<id>.md, which every later `ddp report` includes, and splices it into
/// <out_dir>/RESULTS.md right away when that exists.
void addReportSection(const std::string& out_dir, const std::string& id, const std::string& markdown);

}  // namespace ompl_ddp::bench

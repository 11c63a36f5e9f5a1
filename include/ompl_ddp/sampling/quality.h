// Measuring a model's planning quality: random start/goal pairs that a straight line cannot
// join, and the table of how often each strategy's chosen path is valid, with its clearance,
// the gaps next to the pinned start and goal, its length against the shortest collision-free
// path, and how it turns the hand. Used by `ddp eval` and the results report.
#pragma once

#include <string>
#include <vector>

#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::sampling {

/// `count` queries whose start and goal are free and whose straight segment collides. When
/// the scene's first obstacle leaves free space on both of its sides along an axis (y, then
/// x, then z), the start lies on the low side and the goal on the high side of it; otherwise
/// both are drawn anywhere in the workspace. Positions are uniform; orientations are the
/// scene's default, except that every second query (odd index) gets uniform random start and
/// goal orientations when `vary_orientation` is set (drawn from a stream of their own, so the
/// positions do not depend on it). Seeded. Throws std::runtime_error when no such pair is found.
std::vector<scene::Query> crossingQueries(const scene::CollisionWorld& world, int count, std::uint64_t seed,
                                          bool vary_orientation = false);

/// How far a path turns the hand: the largest angle of any state from the start orientation,
/// and the sum of the angles between consecutive states (radians).
struct RotationFigures {
  double max_from_start{0};
  double total{0};
};
RotationFigures rotationFigures(const geometry::Path& path);

/// One query of an EvalRow: the chosen path's figures.
struct EvalQuery {
  int query{0};              ///< index into the queries
  bool valid{false};         ///< the chosen path
  int valid_samples{0};      ///< of the n drawn
  double min_clearance{0};
  double model_goal_gap{0};
  double model_start_gap{0};
  double length{0};
  double shortest{0};        ///< reference length (NaN where unknown)
  double time_ms{0};
};

struct EvalRow {
  Strategy strategy{Strategy::Cg};
  int queries{0};
  int valid{0};
  double valid_fraction{0};
  double mean_min_clearance{0};
  double mean_goal_gap{0};
  double max_goal_gap{0};
  double mean_model_goal_gap{0};   ///< PathMetrics::model_goal_gap: the gap before re-timing
  double mean_model_start_gap{0};  ///< PathMetrics::model_start_gap
  double mean_length{0};
  /// Mean over the queries with a reference of path length / shortest collision-free length.
  double mean_length_ratio{0};
  /// Queries whose start and goal orientations are equal: mean of the largest angle from them.
  double mean_max_rotation_equal{0};
  int equal_orientation_queries{0};
  /// Other queries: mean of (total rotation - geodesic angle between start and goal).
  double mean_extra_rotation{0};
  int varied_orientation_queries{0};
  double median_time_ms{0};
  double mean_any_valid{0};  ///< fraction of queries where at least one of the n samples was valid
  std::vector<EvalQuery> per_query;  ///< every query, in order
};

/// Plans every query with every strategy (seed = base seed + query index) and tabulates the
/// chosen paths. `reference_lengths` (one per query, NaN where unknown, or empty) are the
/// shortest collision-free lengths the length ratio divides by.
std::vector<EvalRow> evaluateStrategies(const DiffusionSampler& sampler, const std::vector<scene::Query>& queries,
                                        const std::vector<Strategy>& strategies, SamplerOptions options, bool progress,
                                        const std::vector<double>& reference_lengths = {});

/// The rows of several evaluations (one a scene, each with the same strategies in the same
/// order) as one: every count summed, every mean weighted by the queries it is over, the
/// largest gap the largest, the median time of all queries; the queries in order, their index
/// running on from one evaluation to the next. Throws std::invalid_argument for evaluations of
/// other strategies.
std::vector<EvalRow> mergeEvalRows(const std::vector<std::vector<EvalRow>>& evaluations);

/// One scene's evaluation: its queries, their shortest lengths and the rows; `skipped` says why
/// a scene was not evaluated (no crossing query found), empty otherwise.
struct SceneEvaluation {
  std::string scene;
  std::vector<scene::Query> queries;
  std::vector<double> reference_lengths;
  std::vector<EvalRow> rows;
  std::string skipped;
};

/// evaluateStrategies in every scene with the models of `model_dir` (loaded for each scene, so
/// that a model that cannot plan there is refused by name), `count` crossing queries each drawn
/// with `query_seed`.
std::vector<SceneEvaluation> evaluateScenes(const std::vector<scene::Scene>& scenes, const std::string& model_dir,
                                            const std::vector<Strategy>& strategies, const SamplerOptions& options, int count,
                                            std::uint64_t query_seed, bool vary_orientation, bool progress,
                                            const std::string& device = "cpu");

/// scene::shortestPathLength of every query (NaN where none exists).
std::vector<double> referenceLengths(const scene::CollisionWorld& world, const std::vector<scene::Query>& queries);

/// Markdown table of the rows.
std::string formatEvalTable(const std::vector<EvalRow>& rows);

/// CSV of every query of every row, with its start and goal: strategy, query, start_x..z,
/// goal_x..z, valid, valid_samples, min_clearance_m, model_goal_gap_m, model_start_gap_m,
/// length_m, shortest_m, time_ms.
std::string formatEvalQueriesCsv(const std::vector<EvalRow>& rows, const std::vector<scene::Query>& queries);

}  // namespace ompl_ddp::sampling

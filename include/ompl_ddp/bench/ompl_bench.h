// The OMPL benchmark behind `ddp bench`: the planners of planner/planner_factory.h (DDP with
// its five strategies, RRT, RRT*, PRM, RRTConnect and the diffusion-seeded RRT* and PRM) on the
// queries of a scene or on random crossing queries, every planner's validity checker requiring
// one clearance margin, every solution path recorded as the planner returned it and after
// OMPL's PathSimplifier. Run by ompl::tools::Benchmark, so that the log loads into Planner
// Arena through OMPL's ompl_benchmark_statistics, and summarised in a markdown table.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/planner/objectives.h"
#include "ompl_ddp/planner/planner_factory.h"
#include "ompl_ddp/planner/scene_validity.h"
#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::bench {

struct OmplBenchOptions {
  std::string scene_file;
  std::string model_dir;             ///< needed by DDP and the seeded planners
  std::vector<std::string> planners;  ///< canonical names (planner::parsePlannerList)
  /// Names of the scene's queries; empty = every query of the scene (or the crossing queries).
  std::vector<std::string> queries;
  /// > 0: that many crossing queries instead of the scene's own, drawn as `ddp eval` draws
  /// them (sampling::crossingQueries with query_seed and vary_orientation), in the world of the
  /// margin: start and goal keep the margin, and their straight segment does not. At most 10000.
  int crossing_queries{0};
  std::uint64_t query_seed{1};
  bool vary_orientation{true};  ///< every second crossing query with random orientations, as ddp eval
  double time{2.0};              ///< seconds per run
  int runs{5};                   ///< runs per planner and query
  /// The clearance (m, >= 0) every planner's validity checker and motion validator require
  /// (planner::useScene); it also replaces sampler.margin, so the DDP planners' own best of n
  /// asks for it too.
  double margin{planner::kDefaultMargin};
  /// How every solution path is simplified after its run (planner::simplifyPath), the time
  /// counted in the simplified path's.
  planner::Simplifier simplifier{planner::kDefaultSimplifier};
  /// The log: one ompl::tools::Benchmark experiment for the scene, named after it, with every
  /// query's runs (the run property "query" is the query's index in OmplBenchResult::queries).
  std::string out;
  /// The DDP planners' sampler options (their strategy comes from the planner name), also
  /// used for the seeded planners' batch with `seed_strategy`.
  sampling::SamplerOptions sampler;
  sampling::Strategy seed_strategy{sampling::Strategy::Cg};
  planner::DiffusionSamplingMix mix;  ///< of the seeded planners' samplers
  /// RRT* variants optimise path length for the whole budget (time to first solution from
  /// the intermediate-solution callback); false gives them an infinite cost threshold so
  /// that they stop at their first solution.
  bool anytime{true};
  /// Every planner's optimisation objective (planner::makeObjective): path length, or path
  /// length with the clearance term. Costs, the anytime planners' optimisation and the time to
  /// within 5 % of the best cost are of this objective.
  planner::Objective objective{planner::Objective::Length};
  planner::ClearanceTerm clearance;
  bool position_only{false};  ///< plan in RealVectorStateSpace(3) instead of SE(3)
  bool progress{true};        ///< a line per planner on stderr
  std::string device{"cpu"};
};

/// What one path of a run measures.
struct PathFigures {
  double length{std::numeric_limits<double>::quiet_NaN()};         ///< translational, metres
  double min_clearance{std::numeric_limits<double>::quiet_NaN()};  ///< along the path (every 5 mm), metres
  double smoothness{std::numeric_limits<double>::quiet_NaN()};     ///< geometry::smoothness
  double cost{std::numeric_limits<double>::quiet_NaN()};           ///< the problem's objective (path length)
  bool valid{false};                                               ///< PathGeometric::check() under the margin
  geometry::Path path;                                             ///< poses
};

/// One run of one planner, as the summary needs it.
struct RunRecord {
  std::string query;
  int query_index{0};
  std::string planner;
  bool solved{false};  ///< exact solution
  double time{0};      ///< seconds the run took
  double first_solution{std::numeric_limits<double>::quiet_NaN()};  ///< seconds to the first exact solution
  std::vector<std::pair<double, double>> cost_trace;                ///< (seconds, cost) of each improvement
  int diffusion_paths{0};        ///< diffusion paths sampled (DDP and the seeded planners)
  int valid_diffusion_paths{0};  ///< of those, valid paths to the goal
  double shortest{std::numeric_limits<double>::quiet_NaN()};  ///< the query's shortest collision-free path (m, no margin)
  PathFigures raw;         ///< the path as the planner returned it (when solved)
  PathFigures simplified;  ///< after OmplBenchOptions::simplifier (when solved)
  double simplify_time{std::numeric_limits<double>::quiet_NaN()};  ///< seconds the simplification took
};

struct OmplBenchResult {
  std::string scene;
  std::vector<std::string> planners;
  std::vector<std::string> queries;
  std::vector<double> shortest;  ///< per query: its shortest collision-free path (m, no margin), NaN if none
  std::vector<RunRecord> runs;
  std::string log;               ///< the file written
  double time{0};
  int runs_per_planner{0};
  bool position_only{false};
  double margin{0};
  planner::Simplifier simplifier{planner::kDefaultSimplifier};
  int crossing_queries{0};       ///< > 0: the queries were drawn (query_seed, vary_orientation)
  std::uint64_t query_seed{0};
  bool vary_orientation{false};
  std::string objective{"path length"};  ///< the objective's description (OptimizationObjective::getDescription)
};

/// Runs the benchmark and writes the log. Each solved run also records in the log: "query
/// INTEGER", "first solution time REAL", "translational length REAL", "min clearance REAL"
/// (the validity checker's clearance along the path, every 5 mm), "path smoothness REAL",
/// "final cost REAL", "shortest path length REAL", "length ratio REAL", and the same of the
/// simplified path: OMPL's own "simplification time REAL", "simplified solution length REAL",
/// "simplified solution smoothness REAL", "simplified solution clearance REAL", "simplified
/// solution segments INTEGER", "simplified correct solution BOOLEAN", and "simplified
/// translational length REAL", "simplified min clearance REAL", "simplified path smoothness
/// REAL", "simplified length ratio REAL", "time with simplification REAL".
/// Throws std::invalid_argument for unusable options.
OmplBenchResult runOmplBenchmark(const OmplBenchOptions& options);

/// The markdown summary: per planner a row of its raw paths and a row of its simplified ones
/// (planner::simplifiedName), over all queries and runs.
std::string formatBenchTable(const OmplBenchResult& result);
/// The solution paths of a benchmark as JSON (`ddp bench --paths`, read by `ddp view --bench`):
/// {"scene", "runs": [{"query", "planner", "run", "solved", "length", "path": [[x, y, z, qx, qy, qz, qw], ...]}]},
/// the simplified paths as runs of the planner "<planner>-simplified".
nlohmann::json benchPathsJson(const OmplBenchResult& result);

}  // namespace ompl_ddp::bench

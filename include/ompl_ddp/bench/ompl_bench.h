// The OMPL benchmark behind `ddp bench`: the planners of planner/planner_factory.h (DDP with
// its five strategies, RRT, RRT*, PRM, RRTConnect and the diffusion-seeded RRT* and PRM) on the
// queries of a scene, run by ompl::tools::Benchmark so that the logs load into Planner Arena
// through OMPL's ompl_benchmark_statistics, and summarised in a markdown table per scene.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/planner/planner_factory.h"
#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::bench {

struct OmplBenchOptions {
  std::string scene_file;
  std::string model_dir;             ///< needed by DDP and the seeded planners
  std::vector<std::string> planners;  ///< canonical names (planner::parsePlannerList)
  std::vector<std::string> queries;   ///< names; empty = every query of the scene
  double time{2.0};                   ///< seconds per run
  int runs{5};                        ///< runs per planner and query
  /// Log file. With one query it is written as given; with several, FILE.log becomes
  /// FILE.<query>.log, one per query (ompl_benchmark_statistics takes them all at once).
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
  bool position_only{false};  ///< plan in RealVectorStateSpace(3) instead of SE(3)
  bool progress{true};        ///< a line per planner and query on stderr
  std::string device{"cpu"};
};

/// One run of one planner, as the summary needs it.
struct RunRecord {
  std::string query;
  std::string planner;
  bool solved{false};  ///< exact solution
  double time{0};      ///< seconds the run took
  double first_solution{std::numeric_limits<double>::quiet_NaN()};  ///< seconds to the first exact solution
  double length{std::numeric_limits<double>::quiet_NaN()};          ///< translational, metres
  double min_clearance{std::numeric_limits<double>::quiet_NaN()};   ///< along the path, metres
  double smoothness{std::numeric_limits<double>::quiet_NaN()};      ///< geometry::smoothness
  double final_cost{std::numeric_limits<double>::quiet_NaN()};      ///< objective cost of the reported path
  std::vector<std::pair<double, double>> cost_trace;                ///< (seconds, cost) of each improvement
  int diffusion_paths{0};        ///< diffusion paths sampled (DDP and the seeded planners)
  int valid_diffusion_paths{0};  ///< of those, valid paths to the goal
  geometry::Path path;           ///< the solution path (poses) when solved
};


struct OmplBenchResult {
  std::string scene;
  std::vector<std::string> planners;
  std::vector<std::string> queries;
  std::vector<RunRecord> runs;
  std::vector<std::string> logs;  ///< files written
  double time{0};
  int runs_per_planner{0};
  bool position_only{false};
};

/// Runs the benchmark and writes the logs. Each run also records in the log: "first solution
/// time REAL", "translational length REAL", "min clearance REAL" (the validity checker's
/// clearance along the path, every 5 mm), "path smoothness REAL" and "final cost REAL".
/// Throws std::invalid_argument for unusable options.
OmplBenchResult runOmplBenchmark(const OmplBenchOptions& options);

/// The markdown summary: one row per planner over all queries and runs.
std::string formatBenchTable(const OmplBenchResult& result);
/// The solution paths of a benchmark as JSON (`ddp bench --paths`, read by `ddp view --bench`):
/// {"scene", "runs": [{"query", "planner", "run", "solved", "length", "path": [[x, y, z, qx, qy, qz, qw], ...]}]}.
nlohmann::json benchPathsJson(const OmplBenchResult& result);

}  // namespace ompl_ddp::bench

#include "ompl_ddp/sampling/quality.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "ompl_ddp/geometry/random.h"
#include "ompl_ddp/scene/shortest_path.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/progress.h"

namespace ompl_ddp::sampling {

namespace {

// Extent of an obstacle along one axis.
std::pair<double, double> extentAlong(const scene::Obstacle& o, int axis) {
  const scene::Box b = scene::bounds(o);
  return {b.min[axis], b.max[axis]};
}

}  // namespace

std::vector<scene::Query> crossingQueries(const scene::CollisionWorld& world, int count, std::uint64_t seed,
                                          bool vary_orientation) {
  const scene::Scene& s = world.scene();
  if (s.obstacles.empty()) throw std::invalid_argument("scene '" + s.name + "' has no obstacle to cross");
  // The axis along which the first obstacle splits the workspace into two free sides, if any.
  int axis = -1;
  double lo = 0, hi = 0;
  for (int a : {1, 0, 2}) {
    const auto [l, h] = extentAlong(s.obstacles[0], a);
    if (l > s.workspace_min[a] && h < s.workspace_max[a]) {
      axis = a;
      lo = l;
      hi = h;
      break;
    }
  }
  geometry::Random rng(seed);
  geometry::Random orientations(seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<scene::Query> out;
  int tries = 0;
  while (static_cast<int>(out.size()) < count) {
    if (++tries > 1000000) throw std::runtime_error("could not draw crossing queries in scene '" + s.name + "'");
    Eigen::Vector3d a_lo = s.workspace_min, a_hi = s.workspace_max, b_lo = s.workspace_min, b_hi = s.workspace_max;
    if (axis >= 0) {
      a_hi[axis] = lo;
      b_lo[axis] = hi;
    }
    const Eigen::Vector3d a(rng.uniform(a_lo.x(), a_hi.x()), rng.uniform(a_lo.y(), a_hi.y()), rng.uniform(a_lo.z(), a_hi.z()));
    const Eigen::Vector3d b(rng.uniform(b_lo.x(), b_hi.x()), rng.uniform(b_lo.y(), b_hi.y()), rng.uniform(b_lo.z(), b_hi.z()));
    if (!world.isValid(a) || !world.isValid(b) || world.segmentFree(a, b)) continue;
    scene::Query q;
    q.name = "crossing" + std::to_string(out.size());
    const bool varied = vary_orientation && out.size() % 2 == 1;
    q.start = geometry::Pose(a, varied ? orientations.rotation() : s.default_orientation);
    q.goal = geometry::Pose(b, varied ? orientations.rotation() : s.default_orientation);
    out.push_back(q);
  }
  return out;
}

RotationFigures rotationFigures(const geometry::Path& path) {
  RotationFigures f;
  for (std::size_t t = 0; t < path.size(); ++t) {
    f.max_from_start = std::max(f.max_from_start, geometry::rotationAngle(path[t].orientation, path.front().orientation));
    if (t > 0) f.total += geometry::rotationAngle(path[t].orientation, path[t - 1].orientation);
  }
  return f;
}

std::vector<double> referenceLengths(const scene::CollisionWorld& world, const std::vector<scene::Query>& queries) {
  std::vector<double> out;
  for (const auto& q : queries) {
    const auto len = scene::shortestPathLength(world, q.start.position, q.goal.position);
    out.push_back(len ? *len : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

std::vector<EvalRow> evaluateStrategies(const DiffusionSampler& sampler, const std::vector<scene::Query>& queries,
                                        const std::vector<Strategy>& strategies, SamplerOptions options, bool progress,
                                        const std::vector<double>& reference_lengths) {
  if (!reference_lengths.empty() && reference_lengths.size() != queries.size()) {
    throw std::invalid_argument("evaluateStrategies: one reference length per query expected");
  }
  std::vector<EvalRow> rows;
  const std::uint64_t base_seed = options.seed;
  util::ProgressBar bar("eval", static_cast<std::int64_t>(queries.size() * strategies.size()), "plans", progress);
  std::int64_t done = 0;
  for (Strategy s : strategies) {
    EvalRow row;
    row.strategy = s;
    options.strategy = s;
    std::vector<double> times;
    int any = 0, with_reference = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      options.seed = base_seed + i;
      const SampleResult r = sampler.sample(queries[i].start, queries[i].goal, options);
      const PathMetrics& m = r.metrics[static_cast<std::size_t>(r.best)];
      ++row.queries;
      row.valid += m.valid ? 1 : 0;
      row.mean_min_clearance += m.min_clearance;
      row.mean_goal_gap += m.goal_gap;
      row.max_goal_gap = std::max(row.max_goal_gap, m.goal_gap);
      row.mean_model_goal_gap += m.model_goal_gap;
      row.mean_model_start_gap += m.model_start_gap;
      row.mean_length += m.length;
      if (!reference_lengths.empty() && std::isfinite(reference_lengths[i]) && reference_lengths[i] > 0) {
        row.mean_length_ratio += m.length / reference_lengths[i];
        ++with_reference;
      }
      const RotationFigures rot = rotationFigures(r.paths[static_cast<std::size_t>(r.best)]);
      const double geodesic = geometry::rotationAngle(queries[i].start.orientation, queries[i].goal.orientation);
      if (geodesic < 1e-9) {
        row.mean_max_rotation_equal += rot.max_from_start;
        ++row.equal_orientation_queries;
      } else {
        row.mean_extra_rotation += rot.total - geodesic;
        ++row.varied_orientation_queries;
      }
      times.push_back(r.total_ms);
      const int valid_samples =
          static_cast<int>(std::count_if(r.metrics.begin(), r.metrics.end(), [](const PathMetrics& pm) { return pm.valid; }));
      any += valid_samples > 0 ? 1 : 0;
      row.per_query.push_back({static_cast<int>(i), m.valid, valid_samples, m.min_clearance, m.model_goal_gap, m.model_start_gap,
                               m.length, reference_lengths.empty() ? std::nan("") : reference_lengths[i], r.total_ms});
      bar.update(++done, toString(s));
    }
    const double q = std::max(1, row.queries);
    row.valid_fraction = row.valid / q;
    row.mean_min_clearance /= q;
    row.mean_goal_gap /= q;
    row.mean_model_goal_gap /= q;
    row.mean_model_start_gap /= q;
    row.mean_length /= q;
    row.mean_length_ratio = with_reference > 0 ? row.mean_length_ratio / with_reference : std::nan("");
    row.mean_max_rotation_equal =
        row.equal_orientation_queries > 0 ? row.mean_max_rotation_equal / row.equal_orientation_queries : std::nan("");
    row.mean_extra_rotation = row.varied_orientation_queries > 0 ? row.mean_extra_rotation / row.varied_orientation_queries : std::nan("");
    row.mean_any_valid = any / q;
    std::sort(times.begin(), times.end());
    row.median_time_ms = times.empty() ? 0 : times[times.size() / 2];
    rows.push_back(row);
  }
  bar.finish();
  return rows;
}

namespace {

// Queries of a row with a reference length (those its length ratio is a mean over).
int referenced(const EvalRow& row) {
  int n = 0;
  for (const auto& q : row.per_query) n += std::isfinite(q.shortest) && q.shortest > 0 ? 1 : 0;
  return n;
}

// A mean over `count` items as a sum (0 for none: the mean is NaN then).
double sumOf(double mean, int count) { return count > 0 ? mean * count : 0.0; }
double meanOf(double sum, int count) { return count > 0 ? sum / count : std::nan(""); }

}  // namespace

std::vector<EvalRow> mergeEvalRows(const std::vector<std::vector<EvalRow>>& evaluations) {
  if (evaluations.empty()) return {};
  const std::size_t strategies = evaluations.front().size();
  std::vector<EvalRow> out(strategies);
  for (std::size_t r = 0; r < strategies; ++r) {
    EvalRow& row = out[r];
    row.strategy = evaluations.front()[r].strategy;
    double clearance = 0, goal_gap = 0, model_goal = 0, model_start = 0, length = 0, any = 0, ratio = 0, equal = 0, extra = 0;
    int ratio_n = 0;
    std::vector<double> times;
    for (const auto& rows : evaluations) {
      if (rows.size() != strategies || rows[r].strategy != row.strategy) {
        throw std::invalid_argument("mergeEvalRows: evaluations of other strategies");
      }
      const EvalRow& add = rows[r];
      for (EvalQuery q : add.per_query) {
        q.query += row.queries;
        times.push_back(q.time_ms);
        row.per_query.push_back(q);
      }
      row.queries += add.queries;
      row.valid += add.valid;
      clearance += sumOf(add.mean_min_clearance, add.queries);
      goal_gap += sumOf(add.mean_goal_gap, add.queries);
      row.max_goal_gap = std::max(row.max_goal_gap, add.max_goal_gap);
      model_goal += sumOf(add.mean_model_goal_gap, add.queries);
      model_start += sumOf(add.mean_model_start_gap, add.queries);
      length += sumOf(add.mean_length, add.queries);
      any += sumOf(add.mean_any_valid, add.queries);
      const int refs = referenced(add);
      ratio += sumOf(add.mean_length_ratio, refs);
      ratio_n += refs;
      equal += sumOf(add.mean_max_rotation_equal, add.equal_orientation_queries);
      row.equal_orientation_queries += add.equal_orientation_queries;
      extra += sumOf(add.mean_extra_rotation, add.varied_orientation_queries);
      row.varied_orientation_queries += add.varied_orientation_queries;
    }
    const int q = std::max(1, row.queries);
    row.valid_fraction = static_cast<double>(row.valid) / q;
    row.mean_min_clearance = clearance / q;
    row.mean_goal_gap = goal_gap / q;
    row.mean_model_goal_gap = model_goal / q;
    row.mean_model_start_gap = model_start / q;
    row.mean_length = length / q;
    row.mean_any_valid = any / q;
    row.mean_length_ratio = meanOf(ratio, ratio_n);
    row.mean_max_rotation_equal = meanOf(equal, row.equal_orientation_queries);
    row.mean_extra_rotation = meanOf(extra, row.varied_orientation_queries);
    std::sort(times.begin(), times.end());
    row.median_time_ms = times.empty() ? 0 : times[times.size() / 2];
  }
  return out;
}

std::vector<SceneEvaluation> evaluateScenes(const std::vector<scene::Scene>& scenes, const std::string& model_dir,
                                            const std::vector<Strategy>& strategies, const SamplerOptions& options, int count,
                                            std::uint64_t query_seed, bool vary_orientation, bool progress, const std::string& device) {
  std::vector<SceneEvaluation> out;
  util::ProgressBar bar("eval", static_cast<std::int64_t>(scenes.size()), "scenes", progress && scenes.size() > 1);
  for (const auto& s : scenes) {
    bar.update(static_cast<std::int64_t>(out.size()), s.name);
    SceneEvaluation e;
    e.scene = s.name;
    const auto world = std::make_shared<const scene::CollisionWorld>(s);
    const DiffusionSampler sampler(world, ModelSet::loadDirectory(model_dir, s, device));
    try {
      e.queries = crossingQueries(*world, count, query_seed, vary_orientation);
    } catch (const std::invalid_argument& error) {  // no obstacle
      e.skipped = error.what();
    } catch (const std::runtime_error& error) {  // no pair found
      e.skipped = error.what();
    }
    if (e.skipped.empty()) {
      e.reference_lengths = referenceLengths(*world, e.queries);
      e.rows = evaluateStrategies(sampler, e.queries, strategies, options, progress && scenes.size() == 1, e.reference_lengths);
    }
    out.push_back(std::move(e));
  }
  bar.finish();
  return out;
}

std::string formatEvalTable(const std::vector<EvalRow>& rows) {
  std::string out =
      "| strategy | valid | any of n valid | mean min clearance (m) | mean goal gap (m) | max goal gap (m) | model goal gap (m) "
      "| model start gap (m) | mean length (m) | length / shortest | max turn, equal orientations (rad) "
      "| extra turn, other orientations (rad) | median time (ms) |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  const auto num = [](double v, const char* fmt) {
    if (std::isnan(v)) return std::string("–");
    char b[32];
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  for (const auto& r : rows) {
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %d/%d (%.0f %%) | %.0f %% | %.4f | %.4f | %.4f | %.4f | %.4f | %.3f | %s | %s | %s | %.0f |\n",
                  toString(r.strategy), r.valid, r.queries, 100 * r.valid_fraction, 100 * r.mean_any_valid, r.mean_min_clearance,
                  r.mean_goal_gap, r.max_goal_gap, r.mean_model_goal_gap, r.mean_model_start_gap, r.mean_length,
                  num(r.mean_length_ratio, "%.2f").c_str(), num(r.mean_max_rotation_equal, "%.3f").c_str(),
                  num(r.mean_extra_rotation, "%.3f").c_str(), r.median_time_ms);
    out += line;
  }
  return out;
}

std::string formatEvalQueriesCsv(const std::vector<EvalRow>& rows, const std::vector<scene::Query>& queries) {
  std::string out =
      "strategy,query,start_x,start_y,start_z,goal_x,goal_y,goal_z,valid,valid_samples,min_clearance_m,model_goal_gap_m,"
      "model_start_gap_m,length_m,shortest_m,time_ms\n";
  for (const auto& r : rows) {
    for (const auto& q : r.per_query) {
      const auto& a = queries.at(static_cast<std::size_t>(q.query)).start.position;
      const auto& b = queries.at(static_cast<std::size_t>(q.query)).goal.position;
      out += util::format("%s,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%.5f,%.5f,%.5f,%.4f,%s,%.1f\n", toString(r.strategy), q.query,
                          a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), q.valid ? 1 : 0, q.valid_samples, q.min_clearance,
                          q.model_goal_gap, q.model_start_gap, q.length,
                          std::isfinite(q.shortest) ? util::format("%.4f", q.shortest).c_str() : "", q.time_ms);
    }
  }
  return out;
}

}  // namespace ompl_ddp::sampling

#include "ompl_ddp/bench/studies.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>

#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/hash.h"
#include "ompl_ddp/util/progress.h"
#include "study_text.h"

namespace ompl_ddp::bench {

using detail::formatReturn;
using detail::sameReturn;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

bool sameSpec(const CellSpec& a, const CellSpec& b) {
  return a.strategy == b.strategy && a.horizon == b.horizon && sameReturn(a.return_condition, b.return_condition) &&
         a.goal_repeats == b.goal_repeats;
}

sampling::SamplerOptions cellOptions(const sampling::SamplerOptions& base, const CellSpec& spec, int samples) {
  sampling::SamplerOptions o = base;
  o.strategy = spec.strategy;
  o.horizon = spec.horizon;
  o.return_condition = spec.return_condition;
  o.goal_repeats = spec.goal_repeats;
  o.samples = samples;
  return o;
}

std::string describeSpec(const CellSpec& s) {
  return util::format("%s, horizon %d, c = %s, %d goal repeats", sampling::toString(s.strategy), s.horizon,
                formatReturn(s.return_condition).c_str(), s.goal_repeats);
}

std::vector<scene::Query> selectedQueries(const StudyRunOptions& options, const scene::Scene& scene) {
  if (options.queries.empty()) return scene.queries;
  std::vector<scene::Query> out;
  for (const auto& name : options.queries) out.push_back(scene.query(name));
  return out;
}

void checkSpecs(const std::string& id, const std::vector<CellSpec>& specs, const StudyRunOptions& options) {
  if (specs.empty()) throw std::invalid_argument(std::string(studyTitle(id)) + ": no cells");
  for (const auto& s : specs) {
    try {
      sampling::validate(cellOptions(options.sampler, s, std::min(options.batch, options.paths_per_cell)));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(studyTitle(id)) + ": cell " + describeSpec(s) + ": " + e.what());
    }
  }
}

template <typename T>
void checkList(const std::vector<T>& values, const std::string& what) {
  if (values.empty()) throw std::invalid_argument(what + " is empty");
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (values[i] == values[j]) {
        throw std::invalid_argument(what + " lists " + util::format("%g", static_cast<double>(values[i])) + " twice");
      }
    }
  }
}

CellResult runCellImpl(const sampling::DiffusionSampler& sampler, const scene::Query& query, const CellSpec& spec,
                       const StudyRunOptions& options, const std::function<void(int)>& on_paths) {
  const auto t0 = std::chrono::steady_clock::now();
  CellResult cell;
  cell.query = query.name;
  cell.spec = spec;
  int done = 0;
  for (int b = 0; done < options.paths_per_cell; ++b) {
    const int n = std::min(options.batch, options.paths_per_cell - done);
    sampling::SamplerOptions o = cellOptions(options.sampler, spec, n);
    o.seed = batchSeed(options.sampler.seed, query.name, b);
    sampling::SampleResult r = sampler.sample(query.start, query.goal, o);
    for (std::size_t i = 0; i < r.paths.size(); ++i) {
      cell.paths.push_back(std::move(r.paths[i]));
      cell.metrics.push_back(r.metrics[i]);
    }
    done += n;
    if (on_paths) on_paths(n);
  }
  cell.stats = summarize(cell.metrics);
  cell.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return cell;
}

}  // namespace

const char* studyTitle(const std::string& id) {
  if (id == kHorizonReturnId) return "Study 1: horizon x return condition (dense model)";
  if (id == kSparseHorizonId) return "Study 2: horizon sweep of the sparse model";
  if (id == kGoalRepeatsId) return "Study 3: repeated goal inpainting (dense model)";
  return "?";
}

CellStats summarize(const std::vector<sampling::PathMetrics>& metrics) {
  CellStats s;
  s.paths = static_cast<int>(metrics.size());
  if (metrics.empty()) {
    s.mean_min_clearance = s.std_min_clearance = s.mean_goal_gap = s.std_goal_gap = s.mean_length = s.mean_dense_return = kNaN;
    return s;
  }
  const double n = static_cast<double>(metrics.size());
  double clearance_valid = 0;
  for (const auto& m : metrics) {
    s.valid += m.valid ? 1 : 0;
    s.mean_min_clearance += m.min_clearance;
    s.mean_goal_gap += m.goal_gap;
    s.mean_length += m.length;
    s.mean_dense_return += m.dense_return;
    if (m.valid) clearance_valid += m.min_clearance;
  }
  s.valid_fraction = s.valid / n;
  s.mean_min_clearance /= n;
  s.mean_goal_gap /= n;
  s.mean_length /= n;
  s.mean_dense_return /= n;
  s.mean_min_clearance_valid = s.valid > 0 ? clearance_valid / s.valid : kNaN;
  if (metrics.size() > 1) {
    double vc = 0, vg = 0;
    for (const auto& m : metrics) {
      vc += (m.min_clearance - s.mean_min_clearance) * (m.min_clearance - s.mean_min_clearance);
      vg += (m.goal_gap - s.mean_goal_gap) * (m.goal_gap - s.mean_goal_gap);
    }
    s.std_min_clearance = std::sqrt(vc / (n - 1));
    s.std_goal_gap = std::sqrt(vg / (n - 1));
  }
  return s;
}

void validate(const StudyRunOptions& options, const scene::Scene& scene) {
  if (options.paths_per_cell < 1 || options.paths_per_cell > 100000) {
    throw std::invalid_argument("paths per cell must be in [1, 100000], got " + std::to_string(options.paths_per_cell));
  }
  if (options.batch < 1 || options.batch > 1024) {
    throw std::invalid_argument("batch must be in [1, 1024], got " + std::to_string(options.batch));
  }
  sampling::validate(options.sampler);
  if (options.queries.empty() && scene.queries.empty()) {
    throw std::invalid_argument("scene '" + scene.name + "' (" + scene.source + ") has no queries to study; add some under `queries:`");
  }
  std::set<std::string> seen;
  for (const auto& name : options.queries) {
    if (!seen.insert(name).second) throw std::invalid_argument("query \"" + name + "\" is listed twice");
    try {
      scene.query(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("query: ") + e.what());
    }
  }
}

std::uint64_t batchSeed(std::uint64_t base_seed, const std::string& query, int batch) {
  return splitmix64(splitmix64(base_seed ^ util::fnv1a(query)) + static_cast<std::uint64_t>(batch));
}

CellResult runCell(const sampling::DiffusionSampler& sampler, const scene::Query& query, const CellSpec& spec,
                   const StudyRunOptions& options) {
  if (options.paths_per_cell < 1 || options.batch < 1) {
    throw std::invalid_argument(util::format("paths per cell (%d) and batch (%d) must be >= 1", options.paths_per_cell, options.batch));
  }
  return runCellImpl(sampler, query, spec, options, {});
}

std::vector<CellSpec> studyCells(const HorizonReturnStudy& study) {
  checkList(study.horizons, std::string(studyTitle(kHorizonReturnId)) + ": the horizon list");
  checkList(study.return_conditions, std::string(studyTitle(kHorizonReturnId)) + ": the return-condition list");
  std::vector<CellSpec> out;
  for (double c : study.return_conditions) {
    for (int h : study.horizons) out.push_back({sampling::Strategy::CfgDense, h, c, study.goal_repeats});
  }
  return out;
}

std::vector<CellSpec> studyCells(const SparseHorizonStudy& study) {
  checkList(study.horizons, std::string(studyTitle(kSparseHorizonId)) + ": the horizon list");
  std::vector<CellSpec> out;
  for (int h : study.horizons) out.push_back({sampling::Strategy::CfgSparse, h, study.return_condition, study.goal_repeats});
  return out;
}

std::vector<CellSpec> studyCells(const GoalRepeatStudy& study) {
  checkList(study.goal_repeats, std::string(studyTitle(kGoalRepeatsId)) + ": the goal-repeat list");
  std::vector<CellSpec> out;
  for (int g : study.goal_repeats) out.push_back({sampling::Strategy::CfgDense, study.horizon, study.return_condition, g});
  return out;
}

StudyResult runStudy(const sampling::DiffusionSampler& sampler, const std::string& id, const std::vector<CellSpec>& specs,
                     const StudyRunOptions& options) {
  const scene::Scene& scene = sampler.world().scene();
  validate(options, scene);
  checkSpecs(id, specs, options);
  for (const auto& s : specs) sampler.models().forStrategy(s.strategy);  // a missing model fails before sampling
  const std::vector<scene::Query> queries = selectedQueries(options, scene);
  StudyResult result;
  result.id = id;
  // Progress in states sampled, which the time is proportional to (a path of horizon 256 costs
  // eight of horizon 32).
  std::int64_t total = 0;
  for (const auto& s : specs) total += static_cast<std::int64_t>(queries.size()) * options.paths_per_cell * (s.horizon + 1);
  util::ProgressBar bar(scene.name + " " + id, total, "states", options.progress);
  std::int64_t done = 0;
  for (const auto& q : queries) {
    for (const auto& s : specs) {
      const std::string label = q.name + util::format(" h=%d c=%s g=%d", s.horizon, formatReturn(s.return_condition).c_str(), s.goal_repeats);
      result.cells.push_back(runCellImpl(sampler, q, s, options, [&](int n) {
        done += static_cast<std::int64_t>(n) * (s.horizon + 1);
        bar.update(done, label);
      }));
    }
  }
  bar.finish();
  return result;
}

StudyResult runHorizonReturnStudy(const sampling::DiffusionSampler& sampler, const HorizonReturnStudy& study,
                                  const StudyRunOptions& options) {
  return runStudy(sampler, kHorizonReturnId, studyCells(study), options);
}

StudyResult runSparseHorizonStudy(const sampling::DiffusionSampler& sampler, const SparseHorizonStudy& study,
                                  const StudyRunOptions& options) {
  return runStudy(sampler, kSparseHorizonId, studyCells(study), options);
}

StudyResult runGoalRepeatStudy(const sampling::DiffusionSampler& sampler, const GoalRepeatStudy& study,
                               const StudyRunOptions& options) {
  return runStudy(sampler, kGoalRepeatsId, studyCells(study), options);
}

std::vector<CellResult> poolQueries(const StudyResult& study) {
  std::vector<CellResult> out;
  for (const auto& c : study.cells) {
    auto it = std::find_if(out.begin(), out.end(), [&](const CellResult& p) { return sameSpec(p.spec, c.spec); });
    if (it == out.end()) {
      CellResult p;
      p.query = "all";
      p.spec = c.spec;
      out.push_back(p);
      it = out.end() - 1;
    }
    it->metrics.insert(it->metrics.end(), c.metrics.begin(), c.metrics.end());
    it->seconds += c.seconds;
  }
  for (auto& p : out) p.stats = summarize(p.metrics);
  return out;
}

std::vector<CellResult> cellsOfQuery(const StudyResult& study, const std::string& query) {
  std::vector<CellResult> out;
  for (const auto& c : study.cells) {
    if (c.query == query) out.push_back(c);
  }
  return out;
}

const StudyResult* SceneStudies::study(const std::string& id) const {
  for (const auto& s : studies) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

SceneStudies runSceneStudies(const sampling::DiffusionSampler& sampler, const StudyRunOptions& run,
                             const HorizonReturnStudy& horizon_return, const SparseHorizonStudy& sparse_horizon,
                             const GoalRepeatStudy& goal_repeat) {
  const auto t0 = std::chrono::steady_clock::now();
  SceneStudies out;
  out.scene = sampler.world().scene();
  validate(run, out.scene);
  out.queries = selectedQueries(run, out.scene);
  out.run = run;
  out.horizon_return = horizon_return;
  out.sparse_horizon = sparse_horizon;
  out.goal_repeat = goal_repeat;
  const auto& models = sampler.models();
  // Check every study before the first sample: a bad list should not cost minutes of sampling.
  const std::vector<std::pair<std::string, std::vector<CellSpec>>> plan = {
      {kHorizonReturnId, studyCells(horizon_return)}, {kSparseHorizonId, studyCells(sparse_horizon)}, {kGoalRepeatsId, studyCells(goal_repeat)}};
  for (const auto& [id, specs] : plan) checkSpecs(id, specs, run);
  if (models.dense) out.models.push_back(model::describeModel(*models.dense));
  if (models.sparse) out.models.push_back(model::describeModel(*models.sparse));
  for (const auto& [id, specs] : plan) {
    const bool sparse = sampling::modelFor(specs.front().strategy) == scene::RewardType::Sparse;
    if (!(sparse ? models.sparse : models.dense)) {
      out.notes.push_back(std::string(studyTitle(id)) + ": skipped, the model directory holds no " + (sparse ? "sparse" : "dense") + ".ckpt");
      continue;
    }
    out.studies.push_back(runStudy(sampler, id, specs, run));
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ompl_ddp::bench

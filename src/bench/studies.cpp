#include "ompl_ddp/bench/studies.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/util/progress.h"

namespace ompl_ddp::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

bool sameReturn(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a)); }

bool sameSpec(const CellSpec& a, const CellSpec& b) {
  return a.strategy == b.strategy && a.horizon == b.horizon && sameReturn(a.return_condition, b.return_condition) &&
         a.goal_repeats == b.goal_repeats;
}

std::string formatReturn(double c) { return format("%g", c); }
std::string cm(double metres) { return std::isnan(metres) ? std::string("n/a") : format("%.2f", 100 * metres); }
std::string percent(double fraction) { return format("%.0f %%", 100 * fraction); }

const char* studyTitle(const std::string& id) {
  if (id == kHorizonReturnId) return "Study 1: horizon x return condition (dense model)";
  if (id == kSparseHorizonId) return "Study 2: horizon sweep of the sparse model";
  if (id == kGoalRepeatsId) return "Study 3: repeated goal inpainting (dense model)";
  return "?";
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
  return format("%s, horizon %d, c = %s, %d goal repeats", sampling::toString(s.strategy), s.horizon,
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
        throw std::invalid_argument(what + " lists " + format("%g", static_cast<double>(values[i])) + " twice");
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

// ------------------------------------------------------------------------------------- cells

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
  return splitmix64(splitmix64(base_seed ^ fnv1a(query)) + static_cast<std::uint64_t>(batch));
}

CellResult runCell(const sampling::DiffusionSampler& sampler, const scene::Query& query, const CellSpec& spec,
                   const StudyRunOptions& options) {
  if (options.paths_per_cell < 1 || options.batch < 1) {
    throw std::invalid_argument(format("paths per cell (%d) and batch (%d) must be >= 1", options.paths_per_cell, options.batch));
  }
  return runCellImpl(sampler, query, spec, options, {});
}

// ----------------------------------------------------------------------------------- studies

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
      const std::string label = q.name + format(" h=%d c=%s g=%d", s.horizon, formatReturn(s.return_condition).c_str(), s.goal_repeats);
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

// ---------------------------------------------------------------------------------- verdicts

const char* toString(Verdict v) {
  switch (v) {
    case Verdict::Reproduced: return "reproduced";
    case Verdict::NotReproduced: return "not reproduced";
    case Verdict::NotMeasured: return "not measured";
  }
  return "?";
}

namespace {

std::vector<CellResult> sortedByHorizon(std::vector<CellResult> cells) {
  std::stable_sort(cells.begin(), cells.end(), [](const CellResult& a, const CellResult& b) { return a.spec.horizon < b.spec.horizon; });
  return cells;
}

std::vector<CellResult> atReturn(const std::vector<CellResult>& cells, double c) {
  std::vector<CellResult> out;
  for (const auto& cell : cells) {
    if (sameReturn(cell.spec.return_condition, c)) out.push_back(cell);
  }
  return sortedByHorizon(out);
}

const CellResult* atHorizon(const std::vector<CellResult>& cells, int h) {
  for (const auto& c : cells) {
    if (c.spec.horizon == h) return &c;
  }
  return nullptr;
}

std::string validList(const std::vector<CellResult>& cells) {
  std::string out;
  for (const auto& c : cells) {
    out += (out.empty() ? "" : ", ") + format("h %d: %s", c.spec.horizon, percent(c.stats.valid_fraction).c_str());
  }
  return out;
}

}  // namespace

Observation judgeHorizons(const std::vector<CellResult>& dense, const std::vector<CellResult>& sparse, const VerdictRules& rules) {
  Observation o;
  o.id = "horizons";
  o.claim = format("Horizons >= %d give collision-free paths for both rewards.", rules.min_horizon);
  o.rule = format("Every cell with horizon >= %d has at least %s valid paths, for the dense model at c = %s and for the "
                  "sparse model.",
                  rules.min_horizon, percent(rules.valid_fraction).c_str(), formatReturn(rules.dense_reference_return).c_str());
  const auto d = atReturn(dense, rules.dense_reference_return);
  const auto s = sortedByHorizon(sparse);
  std::vector<std::string> parts;
  if (!d.empty()) parts.push_back("dense (c = " + formatReturn(rules.dense_reference_return) + ") " + validList(d));
  if (!s.empty()) parts.push_back("sparse (c = " + formatReturn(s.front().spec.return_condition) + ") " + validList(s));
  for (const auto& p : parts) o.evidence += (o.evidence.empty() ? "" : "; ") + p;
  const auto worst = [&](const std::vector<CellResult>& cells, int& count) {
    double w = 1.0;
    count = 0;
    for (const auto& c : cells) {
      if (c.spec.horizon < rules.min_horizon) continue;
      w = std::min(w, c.stats.valid_fraction);
      ++count;
    }
    return w;
  };
  int nd = 0, ns = 0;
  const double wd = worst(d, nd), ws = worst(s, ns);
  if (nd == 0 || ns == 0) {
    o.verdict = Verdict::NotMeasured;
    o.evidence += (o.evidence.empty() ? "" : "; ") + std::string(nd == 0 ? "no dense" : "no sparse") +
                  format(" cell with horizon >= %d", rules.min_horizon) +
                  (nd == 0 ? " at c = " + formatReturn(rules.dense_reference_return) : std::string());
    return o;
  }
  o.verdict = (wd >= rules.valid_fraction && ws >= rules.valid_fraction) ? Verdict::Reproduced : Verdict::NotReproduced;
  o.evidence += format("; lowest at horizon >= %d: dense %s, sparse %s", rules.min_horizon, percent(wd).c_str(), percent(ws).c_str());
  return o;
}

Observation judgeSparseCloser(const std::vector<CellResult>& dense, const std::vector<CellResult>& sparse, const VerdictRules& rules) {
  Observation o;
  o.id = "sparse_closer";
  o.claim = "Sparse-reward paths pass closer to the obstacle than dense-reward paths.";
  o.rule = format("At every horizon >= %d that both studies ran, the mean minimum clearance of the valid sparse paths is "
                  "below that of the valid dense paths at c = %s (a horizon without valid paths on either side fails).",
                  rules.min_horizon, formatReturn(rules.dense_reference_return).c_str());
  const auto d = atReturn(dense, rules.dense_reference_return);
  int compared = 0, held = 0;
  for (const auto& sc : sortedByHorizon(sparse)) {
    if (sc.spec.horizon < rules.min_horizon) continue;
    const CellResult* dc = atHorizon(d, sc.spec.horizon);
    if (dc == nullptr) continue;
    ++compared;
    const double a = sc.stats.mean_min_clearance_valid, b = dc->stats.mean_min_clearance_valid;
    const bool ok = !std::isnan(a) && !std::isnan(b) && a < b;
    held += ok ? 1 : 0;
    o.evidence += (o.evidence.empty() ? "" : "; ") +
                  format("h %d: sparse %s cm vs dense %s cm", sc.spec.horizon, cm(a).c_str(), cm(b).c_str());
  }
  if (compared == 0) {
    o.verdict = Verdict::NotMeasured;
    o.evidence = format("no horizon >= %d with both a sparse cell and a dense cell at c = %s", rules.min_horizon,
                        formatReturn(rules.dense_reference_return).c_str());
    return o;
  }
  o.verdict = held == compared ? Verdict::Reproduced : Verdict::NotReproduced;
  o.evidence += format(" (holds at %d of %d horizons)", held, compared);
  return o;
}

Observation judgeReturnClearance(const std::vector<CellResult>& dense, const VerdictRules& rules) {
  Observation o;
  o.id = "return_clearance";
  o.claim = "A higher dense return condition gives larger clearance and, too high, over-conservative paths.";
  o.rule = format("At every horizon >= %d: the mean minimum clearance (all paths) rises strictly with c, and at the "
                  "highest c the mean path is at least %.0f %% longer than at the next lower c.",
                  rules.min_horizon, 100 * (rules.conservative_length_ratio - 1));
  std::map<int, std::vector<CellResult>> by_h;
  for (const auto& c : dense) {
    if (c.spec.horizon >= rules.min_horizon) by_h[c.spec.horizon].push_back(c);
  }
  int compared = 0, rising = 0, conservative = 0;
  for (auto& [h, cells] : by_h) {
    if (cells.size() < 2) continue;
    std::sort(cells.begin(), cells.end(),
              [](const CellResult& a, const CellResult& b) { return a.spec.return_condition < b.spec.return_condition; });
    ++compared;
    bool up = true;
    std::string clr;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i > 0 && !(cells[i].stats.mean_min_clearance > cells[i - 1].stats.mean_min_clearance)) up = false;
      clr += (i > 0 ? " / " : "") + cm(cells[i].stats.mean_min_clearance);
    }
    const auto& hi = cells.back();
    const auto& lo = cells[cells.size() - 2];
    const double ratio = hi.stats.mean_length / lo.stats.mean_length;
    const bool cons = ratio >= rules.conservative_length_ratio;
    rising += up ? 1 : 0;
    conservative += cons ? 1 : 0;
    o.evidence += (o.evidence.empty() ? "" : "; ") +
                  format("h %d: clearance %s cm for c = %s..%s, length x%.2f from c = %s to %s", h, clr.c_str(),
                         formatReturn(cells.front().spec.return_condition).c_str(),
                         formatReturn(hi.spec.return_condition).c_str(), ratio, formatReturn(lo.spec.return_condition).c_str(),
                         formatReturn(hi.spec.return_condition).c_str());
  }
  if (compared == 0) {
    o.verdict = Verdict::NotMeasured;
    o.evidence = format("no horizon >= %d with two or more return conditions", rules.min_horizon);
    return o;
  }
  o.verdict = (rising == compared && conservative == compared) ? Verdict::Reproduced : Verdict::NotReproduced;
  o.evidence += format(" (clearance rises at %d of %d horizons, longer at the highest c at %d of %d)", rising, compared,
                       conservative, compared);
  return o;
}

Observation judgeGoalRepeats(const std::vector<CellResult>& goal, const VerdictRules& rules) {
  Observation o;
  o.id = "goal_repeats";
  o.claim = "The goal gap shrinks from 1 to 2 to 5 goal repeats and does not improve further at 10.";
  o.rule = format("With the repeat counts in increasing order, the mean goal gap falls strictly up to the second-largest "
                  "count, and at the largest count it stays at or above %.0f %% of the gap at the one before.",
                  100 * rules.no_improvement_ratio);
  std::vector<CellResult> cells = goal;
  std::sort(cells.begin(), cells.end(), [](const CellResult& a, const CellResult& b) { return a.spec.goal_repeats < b.spec.goal_repeats; });
  for (const auto& c : cells) {
    o.evidence += (o.evidence.empty() ? "" : ", ") + format("%d: %s cm", c.spec.goal_repeats, cm(c.stats.mean_goal_gap).c_str());
  }
  if (cells.size() < 3) {
    o.verdict = Verdict::NotMeasured;
    o.evidence += (o.evidence.empty() ? "" : "; ") + std::string("needs at least three goal-repeat counts");
    return o;
  }
  bool shrinks = true;
  for (std::size_t i = 1; i + 1 < cells.size(); ++i) {
    if (!(cells[i].stats.mean_goal_gap < cells[i - 1].stats.mean_goal_gap)) shrinks = false;
  }
  const double last = cells.back().stats.mean_goal_gap;
  const double before = cells[cells.size() - 2].stats.mean_goal_gap;
  const bool flat = last >= rules.no_improvement_ratio * before;
  o.verdict = (shrinks && flat) ? Verdict::Reproduced : Verdict::NotReproduced;
  o.evidence = "goal gap by repeats " + o.evidence +
               format("; shrinks up to %d: %s; at %d: %.0f %% of the gap at %d", cells[cells.size() - 2].spec.goal_repeats,
                      shrinks ? "yes" : "no", cells.back().spec.goal_repeats, 100 * last / before,
                      cells[cells.size() - 2].spec.goal_repeats);
  return o;
}

std::vector<Observation> judgeAll(const std::vector<CellResult>& dense, const std::vector<CellResult>& sparse,
                                  const std::vector<CellResult>& goal, const VerdictRules& rules) {
  return {judgeHorizons(dense, sparse, rules), judgeSparseCloser(dense, sparse, rules), judgeReturnClearance(dense, rules),
          judgeGoalRepeats(goal, rules)};
}

// ------------------------------------------------------------------------- a scene's results

ModelDescription describeModel(const model::DiffusionModel& m) {
  ModelDescription d;
  d.path = m.path();
  d.file_hash = fnv1a(util::readFile(m.path()));
  d.parameters = m.info().parameters;
  d.train_steps = m.info().steps;
  d.diffusion_steps = m.schedule().steps();
  d.base_dim = m.info().network.base_dim;
  return d;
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
  if (models.dense) out.models.push_back(describeModel(*models.dense));
  if (models.sparse) out.models.push_back(describeModel(*models.sparse));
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

// ---------------------------------------------------------------------------- JSON and CSV

namespace {

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
Eigen::Vector3d vec3(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

json poseJson(const geometry::Pose& p) {
  const auto v = geometry::toVector(p);
  return json::array({v[0], v[1], v[2], v[3], v[4], v[5], v[6]});
}
geometry::Pose poseFrom(const json& j) {
  geometry::Vector7 v;
  for (int i = 0; i < 7; ++i) v[i] = j.at(static_cast<std::size_t>(i)).get<double>();
  return geometry::fromVector(v);
}

// NaN is stored as null.
json number(double v) { return std::isnan(v) ? json(nullptr) : json(v); }
double number(const json& j) { return j.is_null() ? kNaN : j.get<double>(); }

double round5(double v) { return std::round(v * 1e5) / 1e5; }

json statsJson(const CellStats& s) {
  return {{"paths", s.paths},
          {"valid", s.valid},
          {"valid_fraction", number(s.valid_fraction)},
          {"mean_min_clearance", number(s.mean_min_clearance)},
          {"std_min_clearance", number(s.std_min_clearance)},
          {"mean_min_clearance_valid", number(s.mean_min_clearance_valid)},
          {"mean_goal_gap", number(s.mean_goal_gap)},
          {"std_goal_gap", number(s.std_goal_gap)},
          {"mean_length", number(s.mean_length)},
          {"mean_dense_return", number(s.mean_dense_return)}};
}
CellStats statsFrom(const json& j) {
  CellStats s;
  s.paths = j.at("paths").get<int>();
  s.valid = j.at("valid").get<int>();
  s.valid_fraction = number(j.at("valid_fraction"));
  s.mean_min_clearance = number(j.at("mean_min_clearance"));
  s.std_min_clearance = number(j.at("std_min_clearance"));
  s.mean_min_clearance_valid = number(j.at("mean_min_clearance_valid"));
  s.mean_goal_gap = number(j.at("mean_goal_gap"));
  s.std_goal_gap = number(j.at("std_goal_gap"));
  s.mean_length = number(j.at("mean_length"));
  s.mean_dense_return = number(j.at("mean_dense_return"));
  return s;
}

json metricsJson(const sampling::PathMetrics& m) {
  return {{"valid", m.valid},
          {"states_free", m.states_free},
          {"min_clearance", m.min_clearance},
          {"dense_return", m.dense_return},
          {"goal_gap", m.goal_gap},
          {"start_gap", m.start_gap},
          {"length", m.length},
          {"smoothness", m.smoothness},
          {"first_collision", m.first_collision}};
}
sampling::PathMetrics metricsFrom(const json& j) {
  sampling::PathMetrics m;
  m.valid = j.at("valid").get<bool>();
  m.states_free = j.at("states_free").get<bool>();
  m.min_clearance = j.at("min_clearance").get<double>();
  m.dense_return = j.at("dense_return").get<double>();
  m.goal_gap = j.at("goal_gap").get<double>();
  m.start_gap = j.at("start_gap").get<double>();
  m.length = j.at("length").get<double>();
  m.smoothness = j.at("smoothness").get<double>();
  m.first_collision = j.at("first_collision").get<int>();
  return m;
}

json specJson(const CellSpec& s) {
  return {{"strategy", sampling::toString(s.strategy)}, {"horizon", s.horizon}, {"return_condition", s.return_condition},
          {"goal_repeats", s.goal_repeats}};
}
CellSpec specFrom(const json& j) {
  CellSpec s;
  s.strategy = sampling::strategyFromString(j.at("strategy").get<std::string>());
  s.horizon = j.at("horizon").get<int>();
  s.return_condition = j.at("return_condition").get<double>();
  s.goal_repeats = j.at("goal_repeats").get<int>();
  return s;
}

json samplerJson(const sampling::SamplerOptions& o) {
  return {{"steps", o.steps},
          {"eta", o.eta},
          {"guidance_scale", o.guidance_scale},
          {"start_repeats", o.start_repeats},
          {"cost_weight_ee", o.cost_weight_ee},
          {"cost_weight_collision", o.cost_weight_collision},
          {"collision_margin", o.collision_margin},
          {"retime", o.retime},
          {"seed", o.seed}};
}
sampling::SamplerOptions samplerFrom(const json& j) {
  sampling::SamplerOptions o = paperSampler();
  o.retime = j.value("retime", false);  // files written before the option sampled without re-timing
  o.steps = j.at("steps").get<int>();
  o.eta = j.at("eta").get<double>();
  o.guidance_scale = j.at("guidance_scale").get<double>();
  o.start_repeats = j.at("start_repeats").get<int>();
  o.cost_weight_ee = j.at("cost_weight_ee").get<double>();
  o.cost_weight_collision = j.at("cost_weight_collision").get<double>();
  o.collision_margin = j.at("collision_margin").get<double>();
  o.seed = j.at("seed").get<std::uint64_t>();
  return o;
}

json sceneJson(const scene::Scene& s) {
  json obstacles = json::array();
  for (const auto& ob : s.obstacles) {
    if (const auto* b = std::get_if<scene::Box>(&ob)) {
      obstacles.push_back({{"type", "box"}, {"min", vec3(b->min)}, {"max", vec3(b->max)}});
    } else {
      const auto& sp = std::get<scene::Sphere>(ob);
      obstacles.push_back({{"type", "sphere"}, {"center", vec3(sp.center)}, {"radius", sp.radius}});
    }
  }
  const auto& q = s.default_orientation;
  return {{"name", s.name},
          {"source", s.source},
          {"geometry_hash", scene::formatHash(s.geometryHash())},
          {"workspace", {{"min", vec3(s.workspace_min)}, {"max", vec3(s.workspace_max)}}},
          {"end_effector_radius", s.end_effector_radius},
          {"default_orientation", json::array({q.x(), q.y(), q.z(), q.w()})},
          {"obstacles", obstacles}};
}
scene::Scene sceneFrom(const json& j) {
  scene::Scene s;
  s.name = j.at("name").get<std::string>();
  s.source = j.at("source").get<std::string>();
  s.workspace_min = vec3(j.at("workspace").at("min"));
  s.workspace_max = vec3(j.at("workspace").at("max"));
  s.end_effector_radius = j.at("end_effector_radius").get<double>();
  const auto& q = j.at("default_orientation");
  s.default_orientation = Eigen::Quaterniond(q.at(3).get<double>(), q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>());
  for (const auto& ob : j.at("obstacles")) {
    const std::string type = ob.at("type").get<std::string>();
    if (type == "box") {
      s.obstacles.emplace_back(scene::Box{vec3(ob.at("min")), vec3(ob.at("max"))});
    } else if (type == "sphere") {
      s.obstacles.emplace_back(scene::Sphere{vec3(ob.at("center")), ob.at("radius").get<double>()});
    } else {
      throw std::runtime_error("obstacle type \"" + type + "\" is neither box nor sphere");
    }
  }
  return s;
}

}  // namespace

std::string studiesToJson(const SceneStudies& st) {
  json j;
  j["format"] = "ompl_ddp.studies";
  j["version"] = 1;
  j["command"] = st.command;
  j["seconds"] = st.seconds;
  j["scene"] = sceneJson(st.scene);
  json queries = json::array();
  for (const auto& q : st.queries) queries.push_back({{"name", q.name}, {"start", poseJson(q.start)}, {"goal", poseJson(q.goal)}});
  j["queries"] = queries;
  json models = json::array();
  for (const auto& m : st.models) {
    models.push_back({{"path", m.path}, {"file_hash", scene::formatHash(m.file_hash)}, {"parameters", m.parameters},
                      {"train_steps", m.train_steps}, {"diffusion_steps", m.diffusion_steps}, {"base_dim", m.base_dim}});
  }
  j["models"] = models;
  j["settings"] = {{"sampler", samplerJson(st.run.sampler)},
                   {"paths_per_cell", st.run.paths_per_cell},
                   {"batch", st.run.batch},
                   {"horizon_return", {{"horizons", st.horizon_return.horizons},
                                       {"return_conditions", st.horizon_return.return_conditions},
                                       {"goal_repeats", st.horizon_return.goal_repeats}}},
                   {"sparse_horizon", {{"horizons", st.sparse_horizon.horizons},
                                       {"return_condition", st.sparse_horizon.return_condition},
                                       {"goal_repeats", st.sparse_horizon.goal_repeats}}},
                   {"goal_repeat", {{"horizon", st.goal_repeat.horizon},
                                    {"return_condition", st.goal_repeat.return_condition},
                                    {"goal_repeats", st.goal_repeat.goal_repeats}}}};
  j["notes"] = st.notes;
  json studies = json::array();
  for (const auto& s : st.studies) {
    json cells = json::array();
    for (const auto& c : s.cells) {
      json paths = json::array();
      for (std::size_t i = 0; i < c.paths.size(); ++i) {
        json pos = json::array();
        for (const auto& pose : c.paths[i]) {
          pos.push_back({round5(pose.position.x()), round5(pose.position.y()), round5(pose.position.z())});
        }
        json p = metricsJson(c.metrics[i]);
        p["positions"] = pos;
        paths.push_back(p);
      }
      cells.push_back({{"query", c.query}, {"spec", specJson(c.spec)}, {"seconds", c.seconds}, {"stats", statsJson(c.stats)},
                       {"paths", paths}});
    }
    studies.push_back({{"id", s.id}, {"title", studyTitle(s.id)}, {"cells", cells}});
  }
  j["studies"] = studies;
  return j.dump() + "\n";
}

SceneStudies studiesFromJson(const std::string& text, const std::string& origin) {
  try {
    const json j = json::parse(text);
    if (j.at("format").get<std::string>() != "ompl_ddp.studies") throw std::runtime_error("not an ompl_ddp.studies file");
    if (j.at("version").get<int>() != 1) throw std::runtime_error("unsupported version " + j.at("version").dump());
    SceneStudies st;
    st.command = j.at("command").get<std::string>();
    st.seconds = j.at("seconds").get<double>();
    st.scene = sceneFrom(j.at("scene"));
    for (const auto& q : j.at("queries")) st.queries.push_back({q.at("name").get<std::string>(), poseFrom(q.at("start")), poseFrom(q.at("goal"))});
    st.scene.queries = st.queries;
    for (const auto& m : j.at("models")) {
      ModelDescription d;
      d.path = m.at("path").get<std::string>();
      d.file_hash = std::stoull(m.at("file_hash").get<std::string>(), nullptr, 16);
      d.parameters = m.at("parameters").get<std::int64_t>();
      d.train_steps = m.at("train_steps").get<std::int64_t>();
      d.diffusion_steps = m.at("diffusion_steps").get<int>();
      d.base_dim = m.at("base_dim").get<int>();
      st.models.push_back(d);
    }
    const json& set = j.at("settings");
    st.run.sampler = samplerFrom(set.at("sampler"));
    st.run.paths_per_cell = set.at("paths_per_cell").get<int>();
    st.run.batch = set.at("batch").get<int>();
    for (const auto& q : st.queries) st.run.queries.push_back(q.name);
    st.horizon_return.horizons = set.at("horizon_return").at("horizons").get<std::vector<int>>();
    st.horizon_return.return_conditions = set.at("horizon_return").at("return_conditions").get<std::vector<double>>();
    st.horizon_return.goal_repeats = set.at("horizon_return").at("goal_repeats").get<int>();
    st.sparse_horizon.horizons = set.at("sparse_horizon").at("horizons").get<std::vector<int>>();
    st.sparse_horizon.return_condition = set.at("sparse_horizon").at("return_condition").get<double>();
    st.sparse_horizon.goal_repeats = set.at("sparse_horizon").at("goal_repeats").get<int>();
    st.goal_repeat.horizon = set.at("goal_repeat").at("horizon").get<int>();
    st.goal_repeat.return_condition = set.at("goal_repeat").at("return_condition").get<double>();
    st.goal_repeat.goal_repeats = set.at("goal_repeat").at("goal_repeats").get<std::vector<int>>();
    st.notes = j.at("notes").get<std::vector<std::string>>();
    for (const auto& s : j.at("studies")) {
      StudyResult r;
      r.id = s.at("id").get<std::string>();
      if (r.id != kHorizonReturnId && r.id != kSparseHorizonId && r.id != kGoalRepeatsId) throw std::runtime_error("unknown study id \"" + r.id + "\"");
      for (const auto& c : s.at("cells")) {
        CellResult cell;
        cell.query = c.at("query").get<std::string>();
        cell.spec = specFrom(c.at("spec"));
        cell.seconds = c.at("seconds").get<double>();
        cell.stats = statsFrom(c.at("stats"));
        for (const auto& p : c.at("paths")) {
          cell.metrics.push_back(metricsFrom(p));
          geometry::Path path;
          for (const auto& pos : p.at("positions")) path.emplace_back(vec3(pos), st.scene.default_orientation);
          cell.paths.push_back(std::move(path));
        }
        r.cells.push_back(std::move(cell));
      }
      st.studies.push_back(std::move(r));
    }
    return st;
  } catch (const json::exception& e) {
    throw std::runtime_error(origin + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(origin + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(origin + ": " + e.what());
  }
}

std::string cellTableCsv(const SceneStudies& st) {
  std::string out =
      "scene,study,query,strategy,horizon,return_condition,goal_repeats,paths,valid,valid_fraction,mean_min_clearance,"
      "std_min_clearance,mean_min_clearance_valid,mean_goal_gap,std_goal_gap,mean_length,mean_dense_return\n";
  const auto row = [&](const std::string& study, const CellResult& c) {
    const CellStats& s = c.stats;
    out += format("%s,%s,%s,%s,%d,%.10g,%d,%d,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", st.scene.name.c_str(),
                  study.c_str(), c.query.c_str(), sampling::toString(c.spec.strategy), c.spec.horizon, c.spec.return_condition,
                  c.spec.goal_repeats, s.paths, s.valid, s.valid_fraction, s.mean_min_clearance, s.std_min_clearance,
                  s.mean_min_clearance_valid, s.mean_goal_gap, s.std_goal_gap, s.mean_length, s.mean_dense_return);
  };
  for (const auto& study : st.studies) {
    for (const auto& c : study.cells) row(study.id, c);
    for (const auto& c : poolQueries(study)) row(study.id, c);
  }
  return out;
}

// ---------------------------------------------------------------------------------- document

namespace {

std::vector<CellResult> pooledOf(const SceneStudies& st, const char* id) {
  const StudyResult* s = st.study(id);
  return s ? poolQueries(*s) : std::vector<CellResult>{};
}

std::vector<CellResult> queryCellsOf(const SceneStudies& st, const char* id, const std::string& query) {
  const StudyResult* s = st.study(id);
  return s ? cellsOfQuery(*s, query) : std::vector<CellResult>{};
}

std::vector<Observation> sceneVerdicts(const SceneStudies& st, const VerdictRules& rules) {
  return judgeAll(pooledOf(st, kHorizonReturnId), pooledOf(st, kSparseHorizonId), pooledOf(st, kGoalRepeatsId), rules);
}

std::vector<Observation> queryVerdicts(const SceneStudies& st, const std::string& q, const VerdictRules& rules) {
  return judgeAll(queryCellsOf(st, kHorizonReturnId, q), queryCellsOf(st, kSparseHorizonId, q), queryCellsOf(st, kGoalRepeatsId, q), rules);
}

std::string escapePipes(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\";
    out += c;
  }
  return out;
}

std::string cellTable(const std::vector<CellResult>& cells, bool show_return, bool show_repeats) {
  std::string out = "|";
  if (show_return) out += " c |";
  out += " horizon |";
  if (show_repeats) out += " goal repeats |";
  out += " valid paths | min clearance, mean ± std (cm) | min clearance of valid paths (cm) | goal gap, mean ± std (cm) | "
         "length (m) | dense return |\n|";
  const int cols = 7 + (show_return ? 1 : 0) + (show_repeats ? 1 : 0);
  for (int i = 0; i < cols; ++i) out += " --- |";
  out += "\n";
  for (const auto& c : cells) {
    const CellStats& s = c.stats;
    out += "|";
    if (show_return) out += " " + formatReturn(c.spec.return_condition) + " |";
    out += format(" %d |", c.spec.horizon);
    if (show_repeats) out += format(" %d |", c.spec.goal_repeats);
    out += format(" %d/%d (%s) | %s ± %s | %s | %s ± %s | %.3f | %.4f |\n", s.valid, s.paths, percent(s.valid_fraction).c_str(),
                  cm(s.mean_min_clearance).c_str(), cm(s.std_min_clearance).c_str(), cm(s.mean_min_clearance_valid).c_str(),
                  cm(s.mean_goal_gap).c_str(), cm(s.std_goal_gap).c_str(), s.mean_length, s.mean_dense_return);
  }
  return out;
}

// Valid fraction as a matrix: return conditions down, horizons across.
std::string validMatrix(const std::vector<CellResult>& cells, const HorizonReturnStudy& study) {
  std::string out = "| valid paths | ";
  for (int h : study.horizons) out += format("h = %d | ", h);
  out += "\n| --- |";
  for (std::size_t i = 0; i < study.horizons.size(); ++i) out += " --- |";
  out += "\n";
  for (double c : study.return_conditions) {
    out += "| c = " + formatReturn(c) + " |";
    for (int h : study.horizons) {
      const auto it = std::find_if(cells.begin(), cells.end(),
                                   [&](const CellResult& x) { return x.spec.horizon == h && sameReturn(x.spec.return_condition, c); });
      out += it == cells.end() ? std::string(" – |") : " " + percent(it->stats.valid_fraction) + " |";
    }
    out += "\n";
  }
  return out;
}

std::string figure(const std::string& scene, const std::string& what, const std::string& query, const std::string& alt) {
  return "![" + alt + "](figures/" + scene + "_" + what + "_" + query + ".png)\n";
}

std::string figureLinks(const SceneStudies& st, const std::string& what) {
  if (st.queries.size() < 2) return "";
  std::string out = "Other queries: ";
  for (std::size_t i = 1; i < st.queries.size(); ++i) {
    out += (i > 1 ? ", " : "") + std::string("[") + st.queries[i].name + "](figures/" + st.scene.name + "_" + what + "_" +
           st.queries[i].name + ".png)";
  }
  return out + ".\n";
}

std::string perQueryTables(const SceneStudies& st, const char* id, bool show_return, bool show_repeats) {
  if (st.queries.size() < 2) return "";
  std::string out = "<details><summary>Per query</summary>\n\n";
  for (const auto& q : st.queries) {
    out += "Query `" + q.name + "`:\n\n" + cellTable(queryCellsOf(st, id, q.name), show_return, show_repeats) + "\n";
  }
  return out + "</details>\n\n";
}

std::string modelName(const ModelDescription& m) { return fs::path(m.path).filename().string(); }

std::string sceneSection(const SceneStudies& st, const VerdictRules& rules, bool with_figures) {
  const std::string& name = st.scene.name;
  const std::string main_query = st.queries.empty() ? std::string() : st.queries.front().name;
  std::string out = "## Scene " + name + "\n\n";
  out += "Sampling took " + util::formatDuration(st.seconds) + ". Models:\n\n| model | file | FNV-1a of the file | parameters | "
         "base dim | training steps | K |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& m : st.models) {
    out += format("| %s | `%s` | %s | %lld | %d | %lld | %d |\n", modelName(m).c_str(), m.path.c_str(), scene::formatHash(m.file_hash).c_str(),
                  static_cast<long long>(m.parameters), m.base_dim, static_cast<long long>(m.train_steps), m.diffusion_steps);
  }
  out += "\n";
  for (const auto& n : st.notes) out += "- " + n + "\n";
  if (!st.notes.empty()) out += "\n";

  out += "### Verdicts (" + name + ")\n\n| observation | verdict | evidence (all queries pooled) | queries where the rule holds |\n"
         "| --- | --- | --- | --- |\n";
  const auto pooled = sceneVerdicts(st, rules);
  std::vector<std::vector<Observation>> per_query;
  for (const auto& q : st.queries) per_query.push_back(queryVerdicts(st, q.name, rules));
  for (std::size_t i = 0; i < pooled.size(); ++i) {
    std::string holds;
    int yes = 0, measured = 0;
    for (std::size_t q = 0; q < per_query.size(); ++q) {
      const Verdict v = per_query[q][i].verdict;
      if (v == Verdict::NotMeasured) continue;
      ++measured;
      if (v == Verdict::Reproduced) {
        ++yes;
        holds += (holds.empty() ? "" : ", ") + st.queries[q].name;
      }
    }
    const std::string count = measured == 0 ? std::string("–") : format("%d of %d", yes, measured) + (holds.empty() ? "" : " (" + holds + ")");
    out += "| " + escapePipes(pooled[i].claim) + " | **" + toString(pooled[i].verdict) + "** | " + escapePipes(pooled[i].evidence) +
           " | " + count + " |\n";
  }
  out += "\n";

  if (st.study(kHorizonReturnId)) {
    const auto cells = pooledOf(st, kHorizonReturnId);
    out += "### " + std::string(studyTitle(kHorizonReturnId)) + "\n\n";
    out += format("Strategy cfg-dense, %d goal states pinned, %d paths per cell and query; all queries pooled.\n\n",
                  st.horizon_return.goal_repeats, st.run.paths_per_cell);
    out += validMatrix(cells, st.horizon_return) + "\n" + cellTable(cells, true, false) + "\n";
    out += perQueryTables(st, kHorizonReturnId, true, false);
    if (with_figures && !main_query.empty()) {
      out += figure(name, kHorizonReturnId, main_query, name + " horizon x return, query " + main_query) + "\n" +
             "Query `" + main_query + "`, y–z projection: rows are return conditions, columns horizons; thin lines are the " +
             "paths (blue valid, red invalid), the bold line their state-by-state mean, o the start, * the goal. " +
             figureLinks(st, kHorizonReturnId) + "\n";
    }
  }
  if (st.study(kSparseHorizonId)) {
    const auto cells = pooledOf(st, kSparseHorizonId);
    out += "### " + std::string(studyTitle(kSparseHorizonId)) + "\n\n";
    out += format("Strategy cfg-sparse, c = %s, %d goal states pinned; all queries pooled.\n\n",
                  formatReturn(st.sparse_horizon.return_condition).c_str(), st.sparse_horizon.goal_repeats);
    out += cellTable(cells, false, false) + "\n" + perQueryTables(st, kSparseHorizonId, false, false);
    if (with_figures && !main_query.empty()) {
      out += figure(name, kSparseHorizonId, main_query, name + " sparse horizon sweep, query " + main_query) + "\n" +
             figureLinks(st, kSparseHorizonId) + "\n";
    }
  }
  if (st.study(kGoalRepeatsId)) {
    const auto cells = pooledOf(st, kGoalRepeatsId);
    out += "### " + std::string(studyTitle(kGoalRepeatsId)) + "\n\n";
    out += format("Strategy cfg-dense, horizon %d, c = %s; the goal gap is the distance from the last free (not pinned) "
                  "state to the goal. All queries pooled.\n\n",
                  st.goal_repeat.horizon, formatReturn(st.goal_repeat.return_condition).c_str());
    out += cellTable(cells, false, true) + "\n" + perQueryTables(st, kGoalRepeatsId, false, true);
    if (with_figures && !main_query.empty()) {
      out += figure(name, kGoalRepeatsId, main_query, name + " goal repeats, query " + main_query) + "\n" +
             figureLinks(st, kGoalRepeatsId) + "\n";
    }
  }
  if (with_figures && !main_query.empty() && st.study(kHorizonReturnId) && st.study(kSparseHorizonId)) {
    out += "### 3-D view\n\nDense (c = " + formatReturn(rules.dense_reference_return) + ", top) and sparse (bottom) paths by horizon, query `" +
           main_query + "`.\n\n" + figure(name, "3d", main_query, name + " dense and sparse paths in 3-D") + "\n" + figureLinks(st, "3d") + "\n";
  }
  out += "Data: [`data/" + name + "_cells.csv`](data/" + name + "_cells.csv) (every cell and query), [`data/" + name +
         "_studies.json`](data/" + name + "_studies.json) (settings, every path and its metrics).\n\n";
  return out;
}

}  // namespace

std::string formatResultsDocument(const std::vector<SceneStudies>& scenes, const VerdictRules& rules, const std::string& command,
                                  double seconds, bool with_figures,
                                  const std::vector<std::pair<std::string, std::string>>& sections) {
  std::string out = "# Results: the paper's open-loop studies on our models\n\n";
  out += "<!-- Generated by `ddp report` (src/bench/studies.cpp); edit the generator, not this file. -->\n\n";
  out += "This document, its tables, data files and figures are produced from scratch by one command, run from the "
         "repository root:\n\n```sh\n" + command + "\n```\n\n";
  double sampling_seconds = 0;
  for (const auto& st : scenes) sampling_seconds += st.seconds;
  out += "It took " + util::formatDuration(seconds) + " on the machine that made it (sampling " +
         util::formatDuration(sampling_seconds) +
         ", the rest figures and this document). The run is seeded: the same command with the same models gives the same "
         "numbers (only the timings change; the batch size is part of the seeding, the thread count is not).\n\n";
  out += "Models used:";
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    out += std::string(i ? ";" : "") + " " + scenes[i].scene.name + ":";
    for (std::size_t m = 0; m < scenes[i].models.size(); ++m) {
      const auto& md = scenes[i].models[m];
      out += format("%s `%s` (%lld training steps, %s)", m ? "," : "", md.path.c_str(), static_cast<long long>(md.train_steps),
                    scene::formatHash(md.file_hash).c_str());
    }
    if (!scenes[i].study(kSparseHorizonId)) out += " (no sparse model: study 2 not run)";
    if (!scenes[i].study(kHorizonReturnId)) out += " (no dense model: studies 1 and 3 not run)";
  }
  out += ".\n\n";

  // Summary over scenes.
  std::vector<std::vector<Observation>> verdicts;
  for (const auto& st : scenes) verdicts.push_back(sceneVerdicts(st, rules));
  out += "## Summary\n\n| observation (paper) |";
  for (const auto& st : scenes) out += " " + st.scene.name + " |";
  out += "\n| --- |";
  for (std::size_t i = 0; i < scenes.size(); ++i) out += " --- |";
  out += "\n";
  if (!verdicts.empty()) {
    for (std::size_t i = 0; i < verdicts.front().size(); ++i) {
      out += "| " + escapePipes(verdicts.front()[i].claim) + " |";
      for (const auto& v : verdicts) out += std::string(" ") + toString(v[i].verdict) + " |";
      out += "\n";
    }
  }
  out += "\n";

  // Setup.
  out += "## Setup\n\n";
  if (!scenes.empty()) {
    const SceneStudies& st = scenes.front();
    const auto& o = st.run.sampler;
    int K = 0;
    for (const auto& m : st.models) K = std::max(K, m.diffusion_steps);
    out += format("- Every cell is %d individual samples (not best-of-n) of one query, drawn in batches of %d; the "
                  "batch seeds derive from seed %llu and the query name only, so the cells of one query share their "
                  "noise (common random numbers) and differ by their setting alone.\n",
                  st.run.paths_per_cell, st.run.batch, static_cast<unsigned long long>(o.seed));
    out += format("- Reverse process: %d denoising steps strided over the model's K = %d (eta = %g), classifier-free "
                  "guidance w = %g, %d start state(s) pinned, no cost guidance (strategies cfg-dense and cfg-sparse, as in "
                  "the paper's open-loop studies). The paper samples all K = 200 steps; %d steps keep the whole report "
                  "within a few minutes on a 2-core CPU.\n",
                  o.steps, K, o.eta, o.guidance_scale, o.start_repeats, o.steps);
  }
  out += "- Metrics per path (`sampling::evaluatePath`): *valid* = every state in the workspace and collision-free, every "
         "segment collision-free, ending at the goal; *min clearance* = smallest signed distance of a state to the "
         "obstacles (negative inside); *goal gap* = distance from the last free (not pinned) state to the goal; *length* = "
         "translational length; *dense return* = the scaled discounted dense return of the path.\n";
  out += "- Tables pool the queries (each cell then holds paths of every query); the per-query tables are folded under "
         "each study and every number is in the CSV files.\n\n";
  for (const auto& st : scenes) {
    out += "Queries of " + st.scene.name + " (`" + st.scene.source + "`):\n\n| query | start | goal |\n| --- | --- | --- |\n";
    for (const auto& q : st.queries) {
      out += format("| %s | (%.3g, %.3g, %.3g) | (%.3g, %.3g, %.3g) |\n", q.name.c_str(), q.start.position.x(), q.start.position.y(),
                    q.start.position.z(), q.goal.position.x(), q.goal.position.y(), q.goal.position.z());
    }
    out += "\n";
  }

  // Rules.
  out += "## How the verdicts are computed\n\nFrom the pooled tables below, by `bench::judgeAll` (src/bench/studies.cpp); "
         "the per-query column applies the same rule to each query's cells alone.\n\n";
  for (const auto& o : judgeAll({}, {}, {}, rules)) out += "- *" + o.claim + "* " + o.rule + "\n";
  out += "\n";

  for (const auto& st : scenes) out += sceneSection(st, rules, with_figures);

  out += "## Further results\n\nSections added by other commands (`bench::addReportSection`, stored in `sections/`):\n\n";
  out += std::string(kSectionsMarker) + "\n";
  for (const auto& [id, md] : sections) out = spliceSection(out, id, md);
  return out;
}

// ------------------------------------------------------------ sections from other commands

namespace {

void checkSectionId(const std::string& id) {
  const bool ok = !id.empty() && std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!ok) throw std::invalid_argument("section id \"" + id + "\" must be letters, digits, '_' or '-'");
}

}  // namespace

std::string spliceSection(const std::string& document, const std::string& id, const std::string& markdown) {
  checkSectionId(id);
  const std::string begin = "<!-- ompl_ddp:section " + id + " -->";
  const std::string end = "<!-- ompl_ddp:end " + id + " -->";
  std::string body = markdown;
  if (!body.empty() && body.back() != '\n') body += '\n';
  const std::string block = begin + "\n" + body + end + "\n";
  const auto b = document.find(begin);
  if (b != std::string::npos) {
    const auto e = document.find(end, b);
    if (e == std::string::npos) throw std::invalid_argument("section " + id + " has a begin marker but no end marker");
    std::size_t stop = e + end.size();
    if (stop < document.size() && document[stop] == '\n') ++stop;
    return document.substr(0, b) + block + document.substr(stop);
  }
  const auto m = document.find(kSectionsMarker);
  if (m == std::string::npos) throw std::invalid_argument(std::string("the document has no ") + kSectionsMarker + " marker");
  return document.substr(0, m) + block + "\n" + document.substr(m);
}

void addReportSection(const std::string& out_dir, const std::string& id, const std::string& markdown) {
  checkSectionId(id);
  fs::create_directories(fs::path(out_dir) / "sections");
  util::writeFileAtomically((fs::path(out_dir) / "sections" / (id + ".md")).string(), markdown);
  const std::string doc = (fs::path(out_dir) / "RESULTS.md").string();
  if (fs::exists(doc)) util::writeFileAtomically(doc, spliceSection(util::readFile(doc), id, markdown));
}

// ------------------------------------------------------------------------------------ report

namespace {

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::vector<std::string> availableScenes(const std::string& scene_dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(scene_dir)) throw std::invalid_argument("scene directory " + scene_dir + " does not exist");
  for (const auto& e : fs::directory_iterator(scene_dir)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool hasModels(const fs::path& dir) { return fs::exists(dir / "dense.ckpt") || fs::exists(dir / "sparse.ckpt"); }

}  // namespace

ReportSummary writeReport(const ReportOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ReportSummary summary;
  const std::vector<std::string> available = availableScenes(options.scene_dir);
  std::vector<std::string> scenes = options.scenes;
  std::vector<std::string> skipped;
  if (scenes.empty()) {
    for (const auto& s : available) {
      if (options.reuse_data ? fs::exists(fs::path(options.out_dir) / "data" / (s + "_studies.json"))
                             : hasModels(fs::path(options.models_dir) / s)) {
        scenes.push_back(s);
      }
    }
    if (scenes.empty()) {
      throw std::invalid_argument("no scene of " + options.scene_dir + " has " +
                                  (options.reuse_data ? "a data file in " + options.out_dir + "/data"
                                                      : "models under " + options.models_dir + " (expected " + options.models_dir +
                                                            "/<scene>/dense.ckpt and sparse.ckpt)"));
    }
  } else {
    for (const auto& s : scenes) {
      if (std::find(available.begin(), available.end(), s) == available.end()) {
        std::string known;
        for (const auto& a : available) known += (known.empty() ? "" : ", ") + a;
        throw std::invalid_argument("scene \"" + s + "\" has no file " + options.scene_dir + "/" + s + ".yaml (known: " + known + ")");
      }
    }
  }
  // Fail on bad study lists before loading anything.
  studyCells(options.horizon_return);
  studyCells(options.sparse_horizon);
  studyCells(options.goal_repeat);

  std::vector<scene::Scene> loaded;
  for (const auto& name : scenes) {
    loaded.push_back(scene::loadScene((fs::path(options.scene_dir) / (name + ".yaml")).string()));
    if (!options.reuse_data) validate(options.run, loaded.back());
  }

  const fs::path out(options.out_dir);
  fs::create_directories(out / "data");
  fs::create_directories(out / "figures");
  std::vector<SceneStudies> results;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const std::string& name = scenes[i];
    const scene::Scene& scene = loaded[i];
    const std::string data_json = (out / "data" / (name + "_studies.json")).string();
    if (options.reuse_data) {
      results.push_back(studiesFromJson(util::readFile(data_json), data_json));
    } else {
      const StudyRunOptions& run = options.run;
      const auto world = std::make_shared<const scene::CollisionWorld>(scene);
      const sampling::DiffusionSampler sampler(
          world, sampling::ModelSet::loadDirectory((fs::path(options.models_dir) / name).string(), scene, options.device));
      SceneStudies st = runSceneStudies(sampler, run, options.horizon_return, options.sparse_horizon, options.goal_repeat);
      st.command = options.command;
      util::writeFileAtomically(data_json, studiesToJson(st));
      util::writeFileAtomically((out / "data" / (name + "_cells.csv")).string(), cellTableCsv(st));
      results.push_back(std::move(st));
    }
    summary.scenes.push_back(name);
  }

  const bool figures = !options.plot_command.empty();
  if (figures) {
    for (const auto& name : scenes) {
      // The scene's figures are made anew: none left from a run with other queries or studies.
      for (const auto& e : fs::directory_iterator(out / "figures")) {
        const std::string f = e.path().filename().string();
        if (e.path().extension() == ".png" && f.rfind(name + "_", 0) == 0) fs::remove(e.path());
      }
      const std::string cmd = options.plot_command + " --data " + shellQuote((out / "data" / (name + "_studies.json")).string()) +
                              " --out " + shellQuote((out / "figures").string()) +
                              format(" --dense-return %.17g", options.rules.dense_reference_return);
      const int rc = std::system(cmd.c_str());
      if (rc != 0) throw std::runtime_error("plotting failed (exit status " + std::to_string(rc) + "): " + cmd);
    }
    for (const auto& e : fs::directory_iterator(out / "figures")) {
      if (e.path().extension() == ".png") summary.figures.push_back(e.path().string());
    }
    std::sort(summary.figures.begin(), summary.figures.end());
  }

  std::vector<std::pair<std::string, std::string>> sections;
  if (fs::is_directory(out / "sections")) {
    for (const auto& e : fs::directory_iterator(out / "sections")) {
      if (e.path().extension() == ".md") sections.emplace_back(e.path().stem().string(), util::readFile(e.path().string()));
    }
    std::sort(sections.begin(), sections.end());
  }
  const std::string command = options.reuse_data && !results.empty() ? results.front().command : options.command;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double seconds = summary.seconds;
  if (options.reuse_data) {
    for (const auto& r : results) seconds += r.seconds;  // the sampling happened in the earlier run
  }
  summary.document = (out / "RESULTS.md").string();
  util::writeFileAtomically(summary.document, formatResultsDocument(results, options.rules, command, seconds, figures, sections));
  return summary;
}

}  // namespace ompl_ddp::bench

// ddp plan / eval: sampling paths with the shipped (or any) models.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "ompl_ddp/bench/eval_json.h"
#include "ompl_ddp/bench/path_metrics_json.h"
#include "ompl_ddp/bench/snapshot_selection.h"
#include "ompl_ddp/geometry/pose_json.h"
#include "ompl_ddp/model/compute.h"
#include "ompl_ddp/sampling/quality.h"
#include "ompl_ddp/util/atomic_file.h"
#include "sampler_flags.h"

namespace ompl_ddp::cli {

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

void SamplerFlags::add(CLI::App& cmd, bool with_strategy, const std::vector<std::string>& only) {
  using Options = sampling::SamplerOptions;
  std::string presets;
  for (const auto& p : sampling::samplerPresets()) presets += std::string(presets.empty() ? "" : "; ") + p.name + ": " + p.description;
  preset_option_ = cmd.add_option("--preset", preset_, "Start from these sampler options; the command's own defaults stay where the preset keeps the library's (" + presets + ")");
  for (const sampling::SamplerParameter& p : sampling::samplerParameters()) {
    if (!only.empty() && std::find(only.begin(), only.end(), p.name) == only.end()) continue;
    if (!with_strategy && std::holds_alternative<sampling::Strategy Options::*>(p.field)) continue;
    auto flag = std::make_unique<Flag>();
    flag->parameter = &p;
    const std::string name = sampling::flagName(p);
    const std::string help = p.description;
    std::visit(Overloaded{[&](sampling::Strategy Options::*f) {
                            flag->value = std::string(sampling::toString(options.*f));
                            flag->option = cmd.add_option(name, std::get<std::string>(flag->value), help)->capture_default_str();
                          },
                          [&](int Options::*f) {
                            flag->value = options.*f;
                            flag->option = cmd.add_option(name, std::get<int>(flag->value), help)->capture_default_str();
                          },
                          [&](double Options::*f) {
                            flag->value = options.*f;
                            flag->option = cmd.add_option(name, std::get<double>(flag->value), help)->capture_default_str();
                          },
                          [&](std::optional<double> Options::*) {
                            flag->value = std::nan("");
                            flag->option = cmd.add_option(name, std::get<double>(flag->value), help);
                          },
                          [&](bool Options::*f) {
                            // Two flags, so that the help shows each one's meaning and the default.
                            flag->value = true;
                            flag->option = cmd.add_flag(name)->description(help + ((options.*f) ? " (the default)" : ""));
                            flag->negation = cmd.add_flag("--no-" + name.substr(2))
                                                 ->description("the opposite of " + name + ((options.*f) ? "" : " (the default)"));
                            flag->option->excludes(flag->negation);
                          },
                          [&](std::uint64_t Options::*f) {
                            flag->value = options.*f;
                            flag->option = cmd.add_option(name, std::get<std::uint64_t>(flag->value), help)->capture_default_str();
                          }},
               p.field);
    flags_.push_back(std::move(flag));
  }
  cmd.add_option("--device", device, "torch device")->capture_default_str();
  cmd.add_option("--threads", threads, "torch threads (1 was fastest here, docs/SPEED.md; 0 = libtorch's default)")
      ->check(nonNegativeNumber())
      ->capture_default_str();
}

sampling::SamplerOptions SamplerFlags::resolve() {
  using Options = sampling::SamplerOptions;
  Options o = options;
  if (preset_option_ != nullptr && preset_option_->count() > 0) {
    try {
      o = sampling::samplerPreset(preset_).options;
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--preset: ") + e.what());
    }
    // The command's own defaults (ddp bench's margin) stay where the preset leaves the library's.
    const Options library;
    for (const sampling::SamplerParameter& p : sampling::samplerParameters()) {
      std::visit([&](auto Options::*f) {
        if (o.*f == library.*f) o.*f = options.*f;
      }, p.field);
    }
  }
  for (const auto& flag : flags_) {
    if (flag->negation != nullptr && flag->negation->count() > 0) flag->value = false;
    if (flag->option->count() == 0 && (flag->negation == nullptr || flag->negation->count() == 0)) continue;
    std::visit(Overloaded{[&](sampling::Strategy Options::*f) {
                            try {
                              o.*f = sampling::strategyFromString(std::get<std::string>(flag->value));
                            } catch (const std::invalid_argument& e) {
                              throw UsageError(sampling::flagName(*flag->parameter) + ": " + e.what());
                            }
                          },
                          [&](int Options::*f) { o.*f = std::get<int>(flag->value); },
                          [&](double Options::*f) { o.*f = std::get<double>(flag->value); },
                          [&](std::optional<double> Options::*f) { o.*f = std::get<double>(flag->value); },
                          [&](bool Options::*f) { o.*f = std::get<bool>(flag->value); },
                          [&](std::uint64_t Options::*f) { o.*f = std::get<std::uint64_t>(flag->value); }},
               flag->parameter->field);
  }
  try {
    sampling::validate(o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (threads > 0) model::setComputeThreads(threads);
  return o;
}

namespace {

void printProfile(const sampling::SampleProfile& p, double total_ms) {
  std::printf("profile: %d network passes (%lld paths through the network), %.1f ms in all\n", p.network_passes,
              static_cast<long long>(p.network_paths), total_ms);
  const std::pair<const char*, double> parts[] = {
      {"network passes", p.network_ms},  {"update, noise, inpainting", p.update_ms}, {"cost guidance (FCL)", p.cost_guidance_ms},
      {"particle resampling (FCL)", p.steering_ms}, {"scene features", p.scene_features_ms}, {"setup", p.setup_ms},
      {"decoding", p.decode_ms},          {"scoring, best of n (FCL)", p.scoring_ms}};
  double known = 0;
  for (const auto& [name, ms] : parts) {
    std::printf("  %-28s %7.2f ms  %5.1f %%\n", name, ms, total_ms > 0 ? 100 * ms / total_ms : 0.0);
    known += ms;
  }
  std::printf("  %-28s %7.2f ms  %5.1f %%\n", "other", total_ms - known, total_ms > 0 ? 100 * (total_ms - known) / total_ms : 0.0);
}

void addPlan(CLI::App& app) {
  struct Options {
    std::string scene, models;
    QueryFlags query;
    bool json = false;
    bool profile = false;
    SamplerFlags flags;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("plan", "Plan one path with the diffusion planner");
  cmd->add_option("--scene", opt->scene, "Scene file (YAML)")->required();
  cmd->add_option("--models", opt->models, "Directory with dense.ckpt and sparse.ckpt for the scene")->required();
  opt->query.add(*cmd, "Start pose: \"x y z\" or \"x y z qx qy qz qw\"", "Goal pose, same forms");
  cmd->add_flag("--json", opt->json, "Print one JSON object (with the query's profile)");
  cmd->add_flag("--profile", opt->profile, "Also print where the query's time went");
  opt->flags.add(*cmd);
  cmd->callback([opt]() {
    const scene::Scene scene = scene::loadScene(opt->scene);
    const auto [start, goal] = resolveQuery(scene, opt->query);
    const sampling::SamplerOptions so = opt->flags.resolve();
    const auto world = std::make_shared<const scene::CollisionWorld>(scene);
    const sampling::DiffusionSampler sampler(world, sampling::ModelSet::loadDirectory(opt->models, scene, opt->flags.device));
    const sampling::SampleResult r = sampler.sample(start, goal, so);
    const auto& m = r.metrics[static_cast<std::size_t>(r.best)];
    int valid = 0;
    for (const auto& mm : r.metrics) valid += mm.valid ? 1 : 0;
    if (opt->json) {
      // The chosen path's metrics (every field of PathMetrics), then the batch's figures.
      nlohmann::json j = m;
      j["strategy"] = sampling::toString(so.strategy);
      j["path"] = r.paths[static_cast<std::size_t>(r.best)];
      j["time_ms"] = r.total_ms;
      j["denoise_ms"] = r.denoise_ms;
      j["samples"] = so.samples;
      j["valid_samples"] = valid;
      j["steps"] = r.steps_done;
      j["horizon"] = so.horizon;
      j["seed"] = so.seed;
      j["profile"] = r.profile;
      nlohmann::json all = nlohmann::json::array();
      for (std::size_t i = 0; i < r.paths.size(); ++i) {
        nlohmann::json sample = r.metrics[i];
        sample["path"] = r.paths[i];
        all.push_back(sample);
      }
      j["all_samples"] = all;
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%s: %s path of %zu states, length %.3f m, min clearance %.4f m, goal gap %.4f m, %d/%d samples valid, %.0f ms\n",
                  sampling::toString(so.strategy), m.valid ? "valid" : "INVALID", r.paths[0].size(), m.length,
                  m.min_clearance, m.goal_gap, valid, so.samples, r.total_ms);
      if (opt->profile) printProfile(r.profile, r.total_ms);
    }
  });
}

std::vector<sampling::Strategy> parseStrategies(const std::string& list) {
  if (list == "all") return sampling::allStrategies();
  std::vector<sampling::Strategy> strategies;
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    try {
      strategies.push_back(sampling::strategyFromString(name));
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--strategies: ") + e.what());
    }
  }
  return strategies;
}

struct EvalFlags {
  std::string scene, scenes, models, strategies = "all";
  std::uint64_t scene_seed = 1;
  int queries = 50;
  std::uint64_t query_seed = 1;
  bool quiet = false;
  bool same_orientation = false;
  bool json = false;
  std::string per_query;
  SamplerFlags flags;
};

// The evaluation's options and its merged rows (with every scene's own when there are several).
void printEval(const EvalFlags& opt, const sampling::SamplerOptions& so, const std::vector<sampling::SceneEvaluation>& scenes,
               const std::vector<sampling::EvalRow>& rows) {
  double reference_sum = 0;
  int reference_count = 0, evaluated = 0;
  for (const auto& e : scenes) {
    evaluated += e.skipped.empty() ? 1 : 0;
    for (double r : e.reference_lengths) {
      if (std::isfinite(r)) {
        reference_sum += r;
        ++reference_count;
      }
    }
  }
  const double reference_mean = reference_count > 0 ? reference_sum / reference_count : 0.0;
  const std::string name = scenes.size() == 1 ? scenes.front().scene : std::to_string(evaluated) + " scenes";
  if (opt.json) {
    nlohmann::json j = {{"scene", name},
                        {"queries", opt.queries},
                        {"query_seed", opt.query_seed},
                        {"vary_orientation", !opt.same_orientation},
                        {"sampler", so},
                        {"shortest_mean", reference_mean},
                        {"shortest_count", reference_count},
                        {"rows", rows}};
    if (scenes.size() > 1) {
      nlohmann::json per_scene = nlohmann::json::array();
      for (const auto& e : scenes) per_scene.push_back({{"scene", e.scene}, {"skipped", e.skipped}, {"rows", e.rows}});
      j["scenes"] = per_scene;
    }
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("scene %s, %d crossing queries%s (seed %llu%s), horizon %d, n = %d (%s), %d denoising steps, eta %g, %s, seed %llu, "
              "re-timing %s\nshortest collision-free length (grid search + shortcutting): mean %.3f m over %d queries\n\n%s",
              name.c_str(), opt.queries, scenes.size() == 1 ? "" : " a scene", static_cast<unsigned long long>(opt.query_seed),
              opt.same_orientation ? "" : ", every second with random orientations", so.horizon, so.samples,
              so.prefer_short ? "the shortest valid" : "the valid of highest return", so.steps, so.eta,
              sampling::guidanceText(so).c_str(), static_cast<unsigned long long>(so.seed), so.retime ? "on" : "off", reference_mean,
              reference_count, sampling::formatEvalTable(rows).c_str());
  if (scenes.size() == 1) return;
  std::printf("\nvalid queries by scene:\n");
  for (const auto& e : scenes) {
    std::printf("  %s:", e.scene.c_str());
    if (!e.skipped.empty()) std::printf(" skipped (%s)", e.skipped.c_str());
    for (const auto& r : e.rows) std::printf(" %s %d/%d", sampling::toString(r.strategy), r.valid, r.queries);
    std::printf("\n");
  }
}

void addEval(CLI::App& app) {
  auto opt = std::make_shared<EvalFlags>();
  auto* cmd = app.add_subcommand("eval", "Measure planning quality on random crossing queries");
  auto* one = cmd->add_option("--scene", opt->scene, "Scene file (YAML)");
  auto* many = cmd->add_option("--scenes", opt->scenes,
                               "Several scenes, comma-separated: YAML files and random:N (N random scenes of --scene-seed); "
                               "the table is over all of them");
  one->excludes(many);
  cmd->add_option("--scene-seed", opt->scene_seed, "Seed of the random scenes of --scenes")->capture_default_str();
  cmd->add_option("--models", opt->models, "Model directory")->required();
  cmd->add_option("--strategies", opt->strategies, "Comma-separated strategies, or all")->capture_default_str();
  cmd->add_option("--queries", opt->queries, "Number of random start/goal pairs across the obstacle (a scene)")
      ->check(numberIn(1, 100000))
      ->capture_default_str();
  cmd->add_option("--query-seed", opt->query_seed, "Seed of the query draw")->capture_default_str();
  cmd->add_flag("--same-orientation", opt->same_orientation,
                "Every query at the scene's default orientation (default: every second query with random start and goal orientations)");
  cmd->add_flag("--quiet", opt->quiet, "No progress bar");
  cmd->add_option("--per-query", opt->per_query, "Also write every query's result (CSV: start, goal, valid, samples valid, ...) to this file");
  cmd->add_flag("--json", opt->json, "Print one JSON object (the options and every row with its queries) instead of the table");
  opt->flags.add(*cmd, false);
  cmd->callback([opt]() {
    if (opt->scene.empty() && opt->scenes.empty()) throw UsageError("eval: give --scene FILE or --scenes LIST");
    const std::vector<scene::Scene> scenes =
        opt->scene.empty() ? sceneList(opt->scenes, opt->scene_seed, "--scenes") : std::vector<scene::Scene>{scene::loadScene(opt->scene)};
    const std::vector<sampling::Strategy> strategies = parseStrategies(opt->strategies);
    const sampling::SamplerOptions so = opt->flags.resolve();
    const auto evaluations = sampling::evaluateScenes(scenes, opt->models, strategies, so, opt->queries, opt->query_seed,
                                                      !opt->same_orientation, !opt->quiet, opt->flags.device);
    std::vector<std::vector<sampling::EvalRow>> rows;
    std::vector<scene::Query> queries;
    for (const auto& e : evaluations) {
      if (!e.skipped.empty()) continue;
      rows.push_back(e.rows);
      queries.insert(queries.end(), e.queries.begin(), e.queries.end());
    }
    if (rows.empty()) throw UsageError("eval: no scene has a crossing query");
    const auto merged = rows.size() == 1 ? rows.front() : sampling::mergeEvalRows(rows);
    if (!opt->per_query.empty()) util::writeFileAtomically(opt->per_query, sampling::formatEvalQueriesCsv(merged, queries));
    printEval(*opt, so, evaluations, merged);
  });
}

void addSelect(CLI::App& app) {
  struct Options {
    bench::SnapshotSelectionOptions selection;
    bool quiet = false;
    SamplerFlags flags;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("select", "Choose a model's snapshot by validation on crossing queries (models/README.md)");
  cmd->add_option("snapshots", opt->selection.snapshots, "Model checkpoints of one training (OUT.stepNNNNNN), in training order")
      ->required();
  cmd->add_option("--scene", opt->selection.scene_file, "Scene file (YAML) the snapshots were trained for")->required();
  cmd->add_option("--queries", opt->selection.queries, "Validation queries a snapshot")->check(numberIn(1, 100000))->capture_default_str();
  cmd->add_option("--query-seed", opt->selection.query_seed, "Seed of the validation queries (reports use 1)")->capture_default_str();
  cmd->add_option("--tolerance", opt->selection.tolerance,
                  "Fraction of the queries below the most valid snapshot that still competes on its gaps")
      ->check(numberIn(0, 1))
      ->capture_default_str();
  cmd->add_option("--out", opt->selection.out, "Copy the chosen snapshot here (default: only print the choice)");
  cmd->add_flag("--quiet", opt->quiet, "No progress bar");
  opt->flags.add(*cmd);
  cmd->callback([opt]() {
    opt->selection.sampler = opt->flags.resolve();
    opt->selection.device = opt->flags.device;
    opt->selection.progress = !opt->quiet;
    const bench::SnapshotSelection s = bench::selectSnapshot(opt->selection);
    const auto name = [](const std::string& path) { return std::filesystem::path(path).filename().string(); };
    for (const auto& score : s.scores) {
      std::printf("%s: %d/%d valid, goal + start gap %.4f m%s\n", name(score.snapshot).c_str(), score.valid, score.queries,
                  score.gap_sum, score.reused ? " (kept result)" : "");
    }
    const auto& chosen = s.scores[s.chosen];
    std::printf("chosen: %s%s (the smallest gaps of those with at least %.1f of %d valid)\n", name(chosen.snapshot).c_str(),
                opt->selection.out.empty() ? "" : (" -> " + opt->selection.out).c_str(), s.floor, chosen.queries);
  });
}

}  // namespace

void addSamplingCommands(CLI::App& app) {
  addPlan(app);
  addEval(app);
  addSelect(app);
}

}  // namespace ompl_ddp::cli

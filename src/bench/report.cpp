#include "ompl_ddp/bench/report.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "ompl_ddp/bench/results_document.h"
#include "ompl_ddp/bench/study_io.h"
#include "study_text.h"
#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/shell.h"

namespace ompl_ddp::bench {

namespace fs = std::filesystem;

namespace {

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

// The cells of the 3-D figure, for every query: the dense model at the reference return and the
// sparse model, each horizon. Drawn when the page opens: the first query's cells at the horizon
// nearest 128 (the paper's).
std::vector<view::PathSet> studySets(const SceneStudies& st, double reference_return) {
  std::vector<view::PathSet> sets;
  for (const auto& q : st.queries) {
    for (const char* id : {kHorizonReturnId, kSparseHorizonId}) {
      const StudyResult* study = st.study(id);
      if (study == nullptr) continue;
      const bool dense = std::string(id) == kHorizonReturnId;
      std::vector<CellResult> cells;
      for (CellResult& c : cellsOfQuery(*study, q.name)) {
        if (!dense || detail::sameReturn(c.spec.return_condition, reference_return)) cells.push_back(std::move(c));
      }
      int shown_horizon = -1;
      for (const auto& c : cells) {
        if (shown_horizon < 0 || std::abs(c.spec.horizon - 128) < std::abs(shown_horizon - 128)) shown_horizon = c.spec.horizon;
      }
      for (CellResult& c : cells) {
        view::PathSet set;
        set.label = q.name + ": " + (dense ? "dense c = " + detail::formatReturn(c.spec.return_condition) : std::string("sparse")) +
                    ", horizon " + std::to_string(c.spec.horizon);
        set.paths = std::move(c.paths);
        for (const auto& m : c.metrics) set.valid.push_back(m.valid);
        set.shown = &q == &st.queries.front() && c.spec.horizon == shown_horizon;
        sets.push_back(std::move(set));
      }
    }
  }
  return sets;
}

// The scenes to report on: those asked for, each with a scene file, or else every scene with
// models (with reuse_data: with a data file of an earlier run).
std::vector<std::string> reportScenes(const ReportOptions& options) {
  const std::vector<std::string> available = availableScenes(options.scene_dir);
  std::vector<std::string> scenes = options.scenes;
  if (!scenes.empty()) {
    for (const auto& s : scenes) {
      if (std::find(available.begin(), available.end(), s) == available.end()) {
        std::string known;
        for (const auto& a : available) known += (known.empty() ? "" : ", ") + a;
        throw std::invalid_argument("scene \"" + s + "\" has no file " + options.scene_dir + "/" + s + ".yaml (known: " + known + ")");
      }
    }
    return scenes;
  }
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
  return scenes;
}

// The studies of one scene: sampled now and written to OUT/data, or read back from there.
SceneStudies sceneStudies(const ReportOptions& options, const std::string& name, const scene::Scene& scene) {
  const fs::path data = fs::path(options.out_dir) / "data";
  const std::string data_json = (data / (name + "_studies.json")).string();
  if (options.reuse_data) return studiesFromJson(util::readFile(data_json), data_json);
  const auto world = std::make_shared<const scene::CollisionWorld>(scene);
  const sampling::DiffusionSampler sampler(
      world, sampling::ModelSet::loadDirectory((fs::path(options.models_dir) / name).string(), scene, options.device));
  SceneStudies st = runSceneStudies(sampler, options.run, options.horizon_return, options.sparse_horizon, options.goal_repeat);
  st.command = options.command;
  util::writeFileAtomically(data_json, studiesToJson(st));
  util::writeFileAtomically((data / (name + "_cells.csv")).string(), cellTableCsv(st));
  return st;
}

// Runs the plotting command on each scene's data; returns every figure in OUT/figures, sorted.
std::vector<std::string> plotFigures(const ReportOptions& options, const std::vector<std::string>& scenes) {
  const fs::path out(options.out_dir);
  for (const auto& name : scenes) {
    // The scene's figures are made anew: none left from a run with other queries or studies.
    for (const auto& e : fs::directory_iterator(out / "figures")) {
      const std::string f = e.path().filename().string();
      if (e.path().extension() == ".png" && f.rfind(name + "_", 0) == 0) fs::remove(e.path());
    }
    const std::string cmd = options.plot_command + " --data " + util::shellQuote((out / "data" / (name + "_studies.json")).string()) +
                            " --out " + util::shellQuote((out / "figures").string()) +
                            util::format(" --dense-return %.17g", options.rules.dense_reference_return);
    const int rc = std::system(cmd.c_str());
    if (rc != 0) throw std::runtime_error("plotting failed (exit status " + std::to_string(rc) + "): " + cmd);
  }
  std::vector<std::string> figures;
  for (const auto& e : fs::directory_iterator(out / "figures")) {
    if (e.path().extension() == ".png") figures.push_back(e.path().string());
  }
  std::sort(figures.begin(), figures.end());
  return figures;
}

// The sections other commands stored in OUT/sections, by name.
std::vector<std::pair<std::string, std::string>> storedSections(const fs::path& out) {
  std::vector<std::pair<std::string, std::string>> sections;
  if (fs::is_directory(out / "sections")) {
    for (const auto& e : fs::directory_iterator(out / "sections")) {
      if (e.path().extension() == ".md") sections.emplace_back(e.path().stem().string(), util::readFile(e.path().string()));
    }
    std::sort(sections.begin(), sections.end());
  }
  return sections;
}

}  // namespace

ReportSummary writeReport(const ReportOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ReportSummary summary;
  const std::vector<std::string> scenes = reportScenes(options);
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
    results.push_back(sceneStudies(options, scenes[i], loaded[i]));
    summary.scenes.push_back(scenes[i]);
  }

  const bool figures = !options.plot_command.empty();
  if (figures) summary.figures = plotFigures(options, scenes);

  const bool pages = !options.three_dir.empty() && view::haveThree(options.three_dir);
  for (std::size_t i = 0; pages && i < results.size(); ++i) {
    view::ViewerContent content;
    content.scene = loaded[i];
    content.sets = studySets(results[i], options.rules.dense_reference_return);
    const std::string page = (out / "figures" / ("view_" + scenes[i] + "_studies.html")).string();
    view::writeViewer(page, view::viewerData(content), options.three_dir);
    summary.pages.push_back(page);
  }

  const std::vector<std::pair<std::string, std::string>> sections = storedSections(out);
  const std::string command = options.reuse_data && !results.empty() ? results.front().command : options.command;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double seconds = summary.seconds;
  if (options.reuse_data) {
    for (const auto& r : results) seconds += r.seconds;  // the sampling happened in the earlier run
  }
  summary.document = (out / "RESULTS.md").string();
  util::writeFileAtomically(summary.document, formatResultsDocument(results, options.rules, command, seconds, figures, pages, sections));
  return summary;
}

}  // namespace ompl_ddp::bench

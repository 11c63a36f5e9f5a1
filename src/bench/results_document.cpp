#include "ompl_ddp/bench/results_document.h"

#include <algorithm>
#include <filesystem>

#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/progress.h"
#include "ompl_ddp/util/report_sections.h"
#include "study_text.h"

namespace ompl_ddp::bench {

namespace fs = std::filesystem;
using detail::cm;
using detail::formatReturn;
using detail::percent;
using detail::sameReturn;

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
    out += util::format(" %d |", c.spec.horizon);
    if (show_repeats) out += util::format(" %d |", c.spec.goal_repeats);
    out += util::format(" %d/%d (%s) | %s ± %s | %s | %s ± %s | %.3f | %.4f |\n", s.valid, s.paths, percent(s.valid_fraction).c_str(),
                  cm(s.mean_min_clearance).c_str(), cm(s.std_min_clearance).c_str(), cm(s.mean_min_clearance_valid).c_str(),
                  cm(s.mean_goal_gap).c_str(), cm(s.std_goal_gap).c_str(), s.mean_length, s.mean_dense_return);
  }
  return out;
}

// Valid fraction as a matrix: return conditions down, horizons across.
std::string validMatrix(const std::vector<CellResult>& cells, const HorizonReturnStudy& study) {
  std::string out = "| valid paths | ";
  for (int h : study.horizons) out += util::format("h = %d | ", h);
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

std::string modelName(const model::ModelDescription& m) { return fs::path(m.path).filename().string(); }

std::string modelTable(const SceneStudies& st) {
  std::string out = "Sampling took " + util::formatDuration(st.seconds) + ". Models:\n\n| model | file | FNV-1a of the file | parameters | "
                    "base dim | training steps | K |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& m : st.models) {
    out += util::format("| %s | `%s` | %s | %lld | %d | %lld | %d |\n", modelName(m).c_str(), m.path.c_str(), scene::formatHash(m.file_hash).c_str(),
                  static_cast<long long>(m.parameters), m.base_dim, static_cast<long long>(m.train_steps), m.diffusion_steps);
  }
  out += "\n";
  for (const auto& n : st.notes) out += "- " + n + "\n";
  if (!st.notes.empty()) out += "\n";
  return out;
}

// The verdicts on the pooled queries, each with the queries where its rule holds alone.
std::string verdictTable(const SceneStudies& st, const VerdictRules& rules) {
  std::string out = "### Verdicts (" + st.scene.name +
                    ")\n\n| observation | verdict | evidence (all queries pooled) | queries where the rule holds |\n"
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
    const std::string count = measured == 0 ? std::string("–") : util::format("%d of %d", yes, measured) + (holds.empty() ? "" : " (" + holds + ")");
    out += "| " + escapePipes(pooled[i].claim) + " | **" + toString(pooled[i].verdict) + "** | " + escapePipes(pooled[i].evidence) +
           " | " + count + " |\n";
  }
  return out + "\n";
}

// The tables (and figures) of each study that was run.
std::string studySections(const SceneStudies& st, bool with_figures, const std::string& main_query) {
  const std::string& name = st.scene.name;
  std::string out;
  if (st.study(kHorizonReturnId)) {
    const auto cells = pooledOf(st, kHorizonReturnId);
    out += "### " + std::string(studyTitle(kHorizonReturnId)) + "\n\n";
    out += util::format("Strategy cfg-dense, %d goal states pinned, %d paths per cell and query; all queries pooled.\n\n",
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
    out += util::format("Strategy cfg-sparse, c = %s, %d goal states pinned; all queries pooled.\n\n",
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
    out += util::format("Strategy cfg-dense, horizon %d, c = %s; the goal gap is the distance from the last free (not pinned) "
                  "state to the goal. All queries pooled.\n\n",
                  st.goal_repeat.horizon, formatReturn(st.goal_repeat.return_condition).c_str());
    out += cellTable(cells, false, true) + "\n" + perQueryTables(st, kGoalRepeatsId, false, true);
    if (with_figures && !main_query.empty()) {
      out += figure(name, kGoalRepeatsId, main_query, name + " goal repeats, query " + main_query) + "\n" +
             figureLinks(st, kGoalRepeatsId) + "\n";
    }
  }
  return out;
}

std::string sceneSection(const SceneStudies& st, const VerdictRules& rules, bool with_figures, bool with_pages) {
  const std::string& name = st.scene.name;
  const std::string main_query = st.queries.empty() ? std::string() : st.queries.front().name;
  std::string out = "## Scene " + name + "\n\n";
  out += modelTable(st);
  out += verdictTable(st, rules);
  out += studySections(st, with_figures, main_query);
  if (with_figures && !main_query.empty() && st.study(kHorizonReturnId) && st.study(kSparseHorizonId)) {
    out += "### 3-D view\n\nDense (c = " + formatReturn(rules.dense_reference_return) + ", top) and sparse (bottom) paths by horizon, query `" +
           main_query + "`.\n\n" + figure(name, "3d", main_query, name + " dense and sparse paths in 3-D") + "\n" + figureLinks(st, "3d") + "\n";
  }
  if (with_pages) {
    out += "Interactive 3-D view of the same cells for every query, each cell's paths a toggle (one HTML file; open it from "
           "disk in a browser; `ddp view`): [figures/view_" + name + "_studies.html](figures/view_" + name + "_studies.html)\n\n";
  }
  out += "Data: [`data/" + name + "_cells.csv`](data/" + name + "_cells.csv) (every cell and query), [`data/" + name +
         "_studies.json`](data/" + name + "_studies.json) (settings, every path and its metrics).\n\n";
  return out;
}

// The command, its run time and the models of every scene.
std::string documentHead(const std::vector<SceneStudies>& scenes, const std::string& command, double seconds) {
  std::string out = "# Results: the paper's open-loop studies on our models\n\n";
  out += "<!-- Generated by `ddp report` (src/bench/results_document.cpp); edit the generator, not this file. -->\n\n";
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
      out += util::format("%s `%s` (%lld training steps, %s)", m ? "," : "", md.path.c_str(), static_cast<long long>(md.train_steps),
                    scene::formatHash(md.file_hash).c_str());
    }
    if (!scenes[i].study(kSparseHorizonId)) out += " (no sparse model: study 2 not run)";
    if (!scenes[i].study(kHorizonReturnId)) out += " (no dense model: studies 1 and 3 not run)";
  }
  return out + ".\n\n";
}

// The verdicts of every scene side by side.
std::string summaryTable(const std::vector<SceneStudies>& scenes, const VerdictRules& rules) {
  std::vector<std::vector<Observation>> verdicts;
  for (const auto& st : scenes) verdicts.push_back(sceneVerdicts(st, rules));
  std::string out = "## Summary\n\n| observation (paper) |";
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
  return out + "\n";
}

// How the cells were sampled (from the first scene's settings), the metrics and the queries.
std::string setupSection(const std::vector<SceneStudies>& scenes) {
  std::string out = "## Setup\n\n";
  if (!scenes.empty()) {
    const SceneStudies& st = scenes.front();
    const auto& o = st.run.sampler;
    int K = 0;
    for (const auto& m : st.models) K = std::max(K, m.diffusion_steps);
    out += util::format("- Every cell is %d individual samples (not best-of-n) of one query, drawn in batches of %d; the "
                  "batch seeds derive from seed %llu and the query name only, so the cells of one query share their "
                  "noise (common random numbers) and differ by their setting alone.\n",
                  st.run.paths_per_cell, st.run.batch, static_cast<unsigned long long>(o.seed));
    out += util::format("- Reverse process: %d denoising steps strided over the model's K = %d (eta = %g), each followed "
                  "by %d harmonizing pass(es) (noised back and denoised again), classifier-free guidance w = %g, %d start "
                  "state(s) pinned, no cost guidance (strategies cfg-dense and cfg-sparse, as in the paper's open-loop "
                  "studies), no re-timing, no particle resampling. The paper samples all K = 200 steps; %d steps keep the "
                  "whole report within a few minutes on a 2-core CPU.\n",
                  o.steps, K, o.eta, o.harmonize, o.guidance_scale, o.start_repeats, o.steps);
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
      out += util::format("| %s | (%.3g, %.3g, %.3g) | (%.3g, %.3g, %.3g) |\n", q.name.c_str(), q.start.position.x(), q.start.position.y(),
                    q.start.position.z(), q.goal.position.x(), q.goal.position.y(), q.goal.position.z());
    }
    out += "\n";
  }
  return out;
}

std::string rulesSection(const VerdictRules& rules) {
  std::string out = "## How the verdicts are computed\n\nFrom the pooled tables below, by `bench::judgeAll` (src/bench/verdicts.cpp); "
                    "the per-query column applies the same rule to each query's cells alone.\n\n";
  for (const auto& o : judgeAll({}, {}, {}, rules)) out += "- *" + o.claim + "* " + o.rule + "\n";
  return out + "\n";
}

}  // namespace

std::string formatResultsDocument(const std::vector<SceneStudies>& scenes, const VerdictRules& rules, const std::string& command,
                                  double seconds, bool with_figures, bool with_pages,
                                  const std::vector<std::pair<std::string, std::string>>& sections) {
  std::string out = documentHead(scenes, command, seconds);
  out += summaryTable(scenes, rules);
  out += setupSection(scenes);
  out += rulesSection(rules);
  for (const auto& st : scenes) out += sceneSection(st, rules, with_figures, with_pages);
  out += "## Further results\n\nSections added by other commands (`util::addReportSection`, stored in `sections/`):\n\n";
  out += std::string(util::kSectionsMarker) + "\n";
  for (const auto& [id, md] : sections) out = util::spliceSection(out, id, md);
  return out;
}

}  // namespace ompl_ddp::bench

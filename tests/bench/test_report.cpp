// The results report end to end on the tiny models: data files, figures (when Debian's
// matplotlib is there), the document with its verdicts and sections marker, the same bytes on a
// second run, sections of other commands, and `ddp report`'s handling of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "../support/browser.h"
#include "../support/run.h"
#include "../support/tiny_model.h"
#include "ompl_ddp/bench/report.h"
#include "ompl_ddp/bench/results_document.h"
#include "ompl_ddp/bench/study_io.h"
#include "ompl_ddp/util/report_sections.h"
#include "ompl_ddp/util/atomic_file.h"

using namespace ompl_ddp;
using namespace ompl_ddp::testing;
namespace fs = std::filesystem;

namespace {

const char* kPython = "/usr/bin/python3";

bool haveMatplotlib() {
  static const bool ok = runCommand(std::string(kPython) + " -c 'import matplotlib, numpy'").exit_code == 0;
  return ok;
}

// models/scn1/{dense,sparse}.ckpt pointing at the tiny models.
void linkTinyModels(const fs::path& models) {
  fs::create_directories(models / "scn1");
  for (const char* f : {"dense.ckpt", "sparse.ckpt"}) fs::create_symlink(fs::path(tinyModels().dir) / f, models / "scn1" / f);
}

bench::ReportOptions tinyReport(const TempDir& dir) {
  bench::ReportOptions o;
  o.scene_dir = sourcePath("config/scenes");
  o.models_dir = dir.file("models");
  o.out_dir = dir.file("docs");
  o.run.sampler.steps = 3;
  o.run.paths_per_cell = 3;
  o.run.batch = 3;
  o.run.queries = {"across", "across_diagonal"};
  o.horizon_return = {{16, 24}, {-0.1, -0.001}, 2};
  o.sparse_horizon = {{16, 24}, 0.0, 2};
  o.goal_repeat = {24, -0.001, {1, 2, 4}};
  o.command = "ddp report --tiny";
  return o;
}

// The document without the line that states how long it took.
std::string withoutTimes(const std::string& doc) {
  return std::regex_replace(doc, std::regex("(It took|Sampling took) [^ ]+"), "$1 T");
}

}  // namespace

TEST(ReportSections, SpliceInsertsAtTheMarkerAndReplacesInPlace) {
  const std::string doc = std::string("# R\n\n") + util::kSectionsMarker + "\n";
  std::string d = util::spliceSection(doc, "bench", "| a |\n");
  EXPECT_NE(d.find("<!-- ompl_ddp:section bench -->\n| a |\n<!-- ompl_ddp:end bench -->"), std::string::npos) << d;
  EXPECT_LT(d.find("| a |"), d.find(util::kSectionsMarker));
  d = util::spliceSection(d, "closed-loop", "text");
  d = util::spliceSection(d, "bench", "| b |");
  EXPECT_EQ(d.find("| a |"), std::string::npos) << d;
  EXPECT_LT(d.find("| b |"), d.find("text"));  // replaced where it was
  EXPECT_NE(d.find(util::kSectionsMarker), std::string::npos);
  EXPECT_THROW(util::spliceSection(d, "no spaces", "x"), std::invalid_argument);
  EXPECT_THROW(util::spliceSection("# no marker\n", "bench", "x"), std::invalid_argument);
}

TEST(Report, WritesDataFiguresAndDocumentAndTheSameNumbersTwice) {
  TempDir dir("bench_report");
  linkTinyModels(dir.file("models"));
  auto o = tinyReport(dir);
  if (haveMatplotlib()) o.plot_command = std::string(kPython) + " " + sourcePath("scripts/plot_studies.py");
  const auto s = bench::writeReport(o);
  ASSERT_EQ(s.scenes, std::vector<std::string>{"scn1"});  // scn2 has no models here
  const fs::path docs = dir.file("docs");
  const std::string doc = util::readFile((docs / "RESULTS.md").string());
  const std::string csv = util::readFile((docs / "data" / "scn1_cells.csv").string());
  EXPECT_NE(doc.find("ddp report --tiny"), std::string::npos);
  EXPECT_NE(doc.find(util::kSectionsMarker), std::string::npos);
  EXPECT_NE(doc.find("### Verdicts (scn1)"), std::string::npos);
  EXPECT_NE(doc.find("| Horizons >= 64 give collision-free paths for both rewards. |"), std::string::npos);
  EXPECT_NE(doc.find("3 denoising steps strided over the model's K = 50"), std::string::npos) << doc;
  EXPECT_NE(doc.find("| c = -0.1 |"), std::string::npos);  // the valid-fraction matrix
  // The verdicts in the document are the ones the rules give on the pooled data.
  const auto st = bench::studiesFromJson(util::readFile((docs / "data" / "scn1_studies.json").string()), "json");
  const auto pooled = [&](const char* id) { return bench::poolQueries(*st.study(id)); };
  const auto verdicts = bench::judgeAll(pooled(bench::kHorizonReturnId), pooled(bench::kSparseHorizonId),
                                        pooled(bench::kGoalRepeatsId), o.rules);
  for (const auto& v : verdicts) {
    EXPECT_NE(doc.find(v.claim + " | **" + bench::toString(v.verdict) + "** | " + v.evidence), std::string::npos) << v.id;
  }
  if (haveMatplotlib()) {
    for (const char* f : {"scn1_horizon_return_across.png", "scn1_sparse_horizon_across.png", "scn1_goal_repeats_across.png",
                          "scn1_3d_across.png", "scn1_3d_across_diagonal.png"}) {
      EXPECT_TRUE(fs::exists(docs / "figures" / f)) << f;
      EXPECT_NE(doc.find(std::string("figures/") + f), std::string::npos) << f;
    }
    EXPECT_EQ(s.figures.size(), 8u);
  } else {
    GTEST_LOG_(INFO) << "no matplotlib in " << kPython << ": figures not checked";
  }

  // The 3-D page of the cells: what it says it drew is every path of the figure's cells (the
  // dense model at the reference return and the sparse one, every horizon and query).
  if (view::haveThree()) {
    const fs::path page = docs / "figures" / "view_scn1_studies.html";
    ASSERT_EQ(s.pages, std::vector<std::string>{page.string()});
    EXPECT_NE(doc.find("(figures/view_scn1_studies.html)"), std::string::npos);
    std::size_t drawn = 0;
    for (const auto& c : st.study(bench::kHorizonReturnId)->cells) drawn += c.spec.return_condition == o.rules.dense_reference_return ? c.paths.size() : 0;
    for (const auto& c : st.study(bench::kSparseHorizonId)->cells) drawn += c.paths.size();
    EXPECT_EQ(drawn, 2u * 2u * 2u * 3u);  // 2 queries, 2 horizons, dense and sparse, 3 paths a cell
    const Opened opened = openPage(dir, page.string());
    ASSERT_TRUE(opened.ready.is_object()) << "the page never said it had drawn; console:\n" << opened.console;
    EXPECT_EQ(opened.ready["obstacles"], 1);
    EXPECT_EQ(opened.ready["paths"], drawn);
    EXPECT_EQ(opened.errors, "") << opened.console;
    EXPECT_EQ(opened.console.find("Uncaught"), std::string::npos) << opened.console;
  } else {
    GTEST_LOG_(INFO) << "no three.js in " << view::kThreeDir << ": 3-D page not checked";
  }
  {  // Without three.js: no page, no link.
    auto none = o;
    none.out_dir = dir.file("docs_no_three");
    none.plot_command.clear();
    none.three_dir = dir.file("absent");
    const auto r = bench::writeReport(none);
    EXPECT_TRUE(r.pages.empty());
    EXPECT_EQ(util::readFile(r.document).find("view_scn1_studies.html"), std::string::npos);
  }

  // Same command, same numbers, same document.
  o.plot_command.clear();
  bench::writeReport(o);
  EXPECT_EQ(util::readFile((docs / "data" / "scn1_cells.csv").string()), csv);
  const std::string again = util::readFile((docs / "RESULTS.md").string());
  EXPECT_EQ(withoutTimes(again).find("![scn1"), std::string::npos);  // no figures referenced without plotting
  EXPECT_NE(withoutTimes(again).find("| across |"), std::string::npos);

  // Another command's section lands in the document now and after the next report.
  util::addReportSection(docs.string(), "planners", "### Planners\n\n| planner | solved |\n| --- | --- |\n| ddp | 10/10 |\n");
  EXPECT_NE(util::readFile((docs / "RESULTS.md").string()).find("| ddp | 10/10 |"), std::string::npos);
  o.reuse_data = true;
  bench::writeReport(o);
  const std::string reused = util::readFile((docs / "RESULTS.md").string());
  EXPECT_NE(reused.find("<!-- ompl_ddp:section planners -->\n### Planners"), std::string::npos);
  EXPECT_EQ(util::readFile((docs / "data" / "scn1_cells.csv").string()), csv);
}

TEST(Report, BadScenesAndListsAreRefusedBeforeSampling) {
  TempDir dir("bench_report_bad");
  auto o = tinyReport(dir);
  EXPECT_THROW(bench::writeReport(o), std::invalid_argument);  // no model directory at all
  linkTinyModels(dir.file("models"));
  o.scenes = {"scn9"};
  try {
    bench::writeReport(o);
    ADD_FAILURE() << "scn9 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scn9"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("scn1, scn2"), std::string::npos) << e.what();
  }
  o.scenes = {};
  o.goal_repeat.goal_repeats = {};
  EXPECT_THROW(bench::writeReport(o), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.file("docs")));
}

TEST(ReportCli, UnknownQueryAndEmptyHorizonListExitWithAMessage) {
  TempDir dir("bench_report_cli");
  linkTinyModels(dir.file("models"));
  const std::string base = std::string(DDP_EXE) + " report --quiet --no-figures --scene-dir " + sourcePath("config/scenes") +
                           " --models " + dir.file("models") + " --out " + dir.file("docs");
  auto r = runCommand(base + " --queries across,nowhere");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("has no query \"nowhere\" (known: across, across_diagonal, across_low_high)"), std::string::npos) << r.output;
  r = runCommand(base + " --horizons ''");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the horizon list is empty"), std::string::npos) << r.output;
  r = runCommand(base + " --horizons 32,x");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--horizons: \"x\" in \"32,x\" is not a number"), std::string::npos) << r.output;
  r = runCommand(base + " --paths 0");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("paths per cell must be in [1, 100000], got 0"), std::string::npos) << r.output;
  r = runCommand(base + " --steps 0");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("steps must be in [1, 100000], got 0"), std::string::npos) << r.output;
}

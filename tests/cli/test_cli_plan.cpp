// `ddp plan`, `ddp eval`, `ddp info` (and `info --system`) end to end with the tiny models: the JSON fields, and bad
// input refused with its name and exit code 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/tiny_model.h"
#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/planner/sampler_parameters.h"
#include "ompl_ddp/sampling/option_table.h"
#include "ompl_ddp/util/atomic_file.h"

using namespace ompl_ddp::testing;

namespace {

std::string ddp(const std::string& args) { return std::string(DDP_EXE) + " " + args; }

std::string plan(const std::string& extra) {
  return ddp("plan --scene " + sourcePath("config/scenes/scn1.yaml") + " --models " + tinyModels().dir +
             " --horizon 32 --samples 3 --steps 10 " + extra);
}

}  // namespace

TEST(CliPlan, JsonHasTheDocumentedFields) {
  const auto r = runCommand(plan("--start \"0.4 -0.2 0.55\" --goal \"0.4 0.2 0.55 0 0 0 1\" --strategy cfg-dense+cg --seed 2 --json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* key : {"strategy", "valid", "path", "length", "min_clearance", "goal_gap", "time_ms", "samples",
                          "valid_samples", "all_samples"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["strategy"], "cfg-dense+cg");
  ASSERT_EQ(j["path"].size(), 33u);
  EXPECT_EQ(j["path"][0], (std::vector<double>{0.4, -0.2, 0.55, 0, 0, 0, 1}));
  EXPECT_EQ(j["path"][32], (std::vector<double>{0.4, 0.2, 0.55, 0, 0, 0, 1}));
  EXPECT_EQ(j["all_samples"].size(), 3u);
  EXPECT_GT(j["length"].get<double>(), 0.39);
}

TEST(CliPlan, DefaultsAreCfgDenseWithTheModelsOwnTiming) {
  const auto r = runCommand(plan("--start \"0.4 -0.2 0.55\" --goal \"0.4 0.2 0.55\" --seed 2 --json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["strategy"], "cfg-dense");
  EXPECT_FALSE(j["retimed"].get<bool>());
  EXPECT_EQ(j["goal_gap"], j["model_goal_gap"]);
}

TEST(CliPlan, NoRetimeKeepsTheModelsTiming) {
  const std::string query = "--start \"0.4 -0.2 0.55\" --goal \"0.4 0.2 0.55\" --strategy cfg-dense --seed 2 --json";
  const auto timed = runCommand(plan(query + " --retime"));
  const auto raw = runCommand(plan(query + " --no-retime"));
  ASSERT_EQ(timed.exit_code, 0) << timed.output;
  ASSERT_EQ(raw.exit_code, 0) << raw.output;
  const auto t = nlohmann::json::parse(timed.output);
  const auto r = nlohmann::json::parse(raw.output);
  EXPECT_FALSE(r["retimed"].get<bool>());
  EXPECT_EQ(r["goal_gap"], r["model_goal_gap"]);
  // The same samples either way; re-timed, each one's gap is the model's before re-timing.
  ASSERT_EQ(t["all_samples"].size(), r["all_samples"].size());
  for (std::size_t i = 0; i < r["all_samples"].size(); ++i) {
    EXPECT_EQ(t["all_samples"][i]["model_goal_gap"], r["all_samples"][i]["goal_gap"]) << i;
  }
  if (t["retimed"].get<bool>()) {
    EXPECT_NE(t["path"][10], r["path"][10]);
  }
}

TEST(CliPlan, NamedQueryAndTextOutput) {
  const auto r = runCommand(plan("--query across --strategy cg"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("cg: "), std::string::npos);
  EXPECT_NE(r.output.find("samples valid"), std::string::npos);
}

TEST(CliPlan, StartOrGoalOutsideTheWorkspaceOrInAnObstacleIsRefused) {
  auto r = runCommand(plan("--start \"0.4 0 0.35\" --goal \"0.4 0.2 0.35\""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--start (0.4, 0, 0.35) is inside obstacle 0 of scene 'scn1'"), std::string::npos) << r.output;
  r = runCommand(plan("--start \"0.4 -0.2 0.35\" --goal \"0.9 0.2 0.35\""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--goal (0.9, 0.2, 0.35) is outside the workspace"), std::string::npos) << r.output;
  r = runCommand(plan("--start \"0.4 -0.2\" --goal \"0.4 0.2 0.35\""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--start: pose \"0.4 -0.2\": expected 3 numbers"), std::string::npos) << r.output;
  r = runCommand(plan("--start \"0.4 -0.2 nan\" --goal \"0.4 0.2 0.35\""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("not finite"), std::string::npos) << r.output;
}

TEST(CliPlan, ImpossibleOptionsAndMissingOrForeignModelsAreRefused) {
  auto r = runCommand(plan("--query across --strategy rrt"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--strategy: unknown strategy \"rrt\""), std::string::npos) << r.output;
  r = runCommand(plan("--query across --goal-repeats 40"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("leaves no free state"), std::string::npos) << r.output;
  r = runCommand(ddp("plan --scene " + sourcePath("config/scenes/scn1.yaml") + " --models " + tinyModels().dir +
                     " --query across --samples 1000 --horizon 4000"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("exceeds the limit"), std::string::npos) << r.output;
  r = runCommand(ddp("plan --scene " + sourcePath("config/scenes/scn1.yaml") + " --models /nonexistent --query across"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent: model directory does not exist"), std::string::npos) << r.output;
  r = runCommand(ddp("plan --scene " + sourcePath("config/scenes/scn2.yaml") + " --models " + tinyModels().dir + " --query across"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("trained for scene 'scn1'"), std::string::npos) << r.output;
}

// The docs' parameter table and the example parameter file's entry are what the option table
// makes: `ddp info --parameters` (and `--yaml`) print them, and these tests fail when a hand
// edit, or a new parameter, leaves the two apart.
namespace {

std::string between(const std::string& text, const std::string& from, const std::string& to) {
  const auto a = text.find(from);
  if (a == std::string::npos) return "(no \"" + from + "\")";
  const auto start = text.find('\n', a) + 1;
  const auto end = text.find(to, start);
  if (end == std::string::npos) return "(no \"" + to + "\")";
  return text.substr(start, end - start);
}

}  // namespace

TEST(Parameters, DocsTableIsTheGeneratedOne) {
  const auto r = runCommand(ddp("info --parameters"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string docs = ompl_ddp::util::readFile(sourcePath("docs/SAMPLING.md"));
  EXPECT_EQ(between(docs, "<!-- parameters:begin", "<!-- parameters:end -->"), r.output)
      << "docs/SAMPLING.md: replace the table between the markers with the output of build/ddp info --parameters";
  for (const char* name : {"`steer`", "`late_guidance_scale`", "`max_batches`", "`--no-prefer-short`"}) {
    EXPECT_NE(r.output.find(name), std::string::npos) << name;
  }
}

TEST(Parameters, ExampleFileEntryIsTheGeneratedOne) {
  const auto r = runCommand(ddp("info --parameters --yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string file = ompl_ddp::util::readFile(sourcePath("config/ompl_planning.yaml"));
  const auto at = file.find("  DDP:\n");
  ASSERT_NE(at, std::string::npos);
  const auto end = file.find("\n  DDPSparse:", at);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ("planner_configs:\n" + file.substr(at, end + 1 - at), r.output)
      << "config/ompl_planning.yaml: replace the entry DDP with the output of build/ddp info --parameters --yaml";
  EXPECT_EQ(runCommand(ddp("info --yaml")).exit_code, 1);
}

TEST(CliInfo, PrintsTheCheckpointAndRefusesOtherFiles) {
  auto r = runCommand(ddp("info " + tinyModels().dir + "/dense.ckpt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("scene 'scn1'"), std::string::npos);
  EXPECT_NE(r.output.find("command: "), std::string::npos);
  r = runCommand(ddp("info " + sourcePath("config/scenes/scn1.yaml")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("not an .npz"), std::string::npos) << r.output;
}

TEST(CliInfo, SystemNamesTheBlasLibtorchLoadsAndItsThreads) {
  auto r = runCommand(ddp("info --system --no-measure"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("BLAS: OpenBLAS (OpenMP"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("intra-op threads"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("oneDNN yes"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  r = runCommand(ddp("info --system --threads 1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("GFLOP/s on 1 thread"), std::string::npos) << r.output;
  r = runCommand(ddp("info"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("give a checkpoint, --system, --parameters, or both"), std::string::npos) << r.output;
}

TEST(CliEval, PrintsATableRowPerStrategyAndWritesEveryQuery) {
  TempDir dir("cli_eval");
  const std::string csv = dir.file("queries.csv");
  const auto r = runCommand(ddp("eval --quiet --scene " + sourcePath("config/scenes/scn1.yaml") + " --models " +
                                tinyModels().dir + " --queries 3 --strategies cfg-dense,cg --horizon 32 --samples 2 --steps 5" +
                                " --per-query " + csv));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| cfg-dense | "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| cg | "), std::string::npos);
  EXPECT_NE(r.output.find("/3 ("), std::string::npos);
  // One line per strategy and query; the valid ones add up to the table's count.
  std::ifstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.rfind("strategy,query,start_x,start_y,start_z,goal_x,goal_y,goal_z,valid,valid_samples,", 0), 0u) << line;
  std::map<std::string, int> rows, valid;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 15u) << line;
    ++rows[f[0]];
    valid[f[0]] += std::stoi(f[8]);
    EXPECT_LE(std::stoi(f[8]), std::stoi(f[9])) << "a valid chosen path is one of the valid samples: " << line;
    EXPECT_LT(std::stod(f[4]), 1.0);  // a position, not a shifted column
  }
  EXPECT_EQ(rows["cfg-dense"], 3);
  EXPECT_EQ(rows["cg"], 3);
  EXPECT_NE(r.output.find("| cg | " + std::to_string(valid["cg"]) + "/3 ("), std::string::npos) << r.output;

  // --json: the same rows, with the options and every query.
  const auto j = runCommand(ddp("eval --quiet --json --scene " + sourcePath("config/scenes/scn1.yaml") + " --models " +
                                tinyModels().dir + " --queries 3 --strategies cfg-dense,cg --horizon 32 --samples 2 --steps 5"));
  ASSERT_EQ(j.exit_code, 0) << j.output;
  const nlohmann::json doc = nlohmann::json::parse(j.output);
  EXPECT_EQ(doc.at("scene"), "scn1");
  EXPECT_EQ(doc.at("sampler").at("horizon"), 32);
  ASSERT_EQ(doc.at("rows").size(), 2u);
  EXPECT_EQ(doc["rows"][1].at("strategy"), "cg");
  EXPECT_EQ(doc["rows"][1].at("valid"), valid["cg"]);
  EXPECT_EQ(doc["rows"][1].at("per_query").size(), 3u);
  EXPECT_EQ(doc["rows"][0].at("valid"), valid["cfg-dense"]);
}

// ddp select: each snapshot validated, the choice printed and copied; a snapshot of another
// scene is refused by name.
TEST(CliSelect, ValidatesEverySnapshotAndCopiesTheChosenOne) {
  TempDir dir("cli_select");
  const std::string a = dir.file("m.ckpt.step000001"), b = dir.file("m.ckpt.step000002");
  std::filesystem::copy_file(tinyModels().dir + "/dense.ckpt", a);
  std::filesystem::copy_file(tinyModels().dir + "/dense.ckpt", b);
  const std::string select = "select --quiet --scene " + sourcePath("config/scenes/scn1.yaml") +
                             " --strategy cfg-dense --queries 2 --horizon 32 --samples 2 --steps 4 --harmonize 0 ";
  auto r = runCommand(ddp(select + "--out " + dir.file("chosen.ckpt") + " " + a + " " + b));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("m.ckpt.step000001: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/2 valid, goal + start gap "), std::string::npos) << r.output;
  // Two copies of one model plan alike: the earlier one wins.
  EXPECT_NE(r.output.find("chosen: m.ckpt.step000001 -> " + dir.file("chosen.ckpt")), std::string::npos) << r.output;
  EXPECT_EQ(ompl_ddp::util::readFile(dir.file("chosen.ckpt")), ompl_ddp::util::readFile(a));
  EXPECT_TRUE(std::filesystem::exists(a + ".val2"));
  r = runCommand(ddp("select --quiet --scene " + sourcePath("config/scenes/scn2.yaml") + " --strategy cfg-dense --queries 2 " + a));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("trained for scene 'scn1'"), std::string::npos) << r.output;
}

// scripts/train_models.sh with tiny settings: a data set, both models, every snapshot validated,
// the chosen one copied out, the distilled model of the chosen dense one; run again, it resumes
// instead of training anew and keeps the distilled model of the same teacher.
TEST(TrainModelsScript, MakesBothModelsOfASceneChosenByValidationAndResumes) {
  TempDir dir("train_models");
  const std::string out = dir.file("out");
  const std::string command = "STEPS=200 SPARSE_STEPS=8 PATHS=300 VALIDATION=2 DISTILL_QUERIES=4 DISTILL_STEPS=2 DDP=" + std::string(DDP_EXE) + " bash " +
                              sourcePath("scripts/train_models.sh") + " " + sourcePath("config/scenes/scn1.yaml") + " " + out;
  auto r = runCommand(command);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("validation of the snapshots (2 queries each)"), std::string::npos) << r.output;
  for (const char* snapshot : {"dense.ckpt.step000040: ", "dense.ckpt.step000200: ", "sparse.ckpt.step000002: ", "sparse.ckpt.step000008: "}) {
    EXPECT_NE(r.output.find(snapshot), std::string::npos) << snapshot << "\n" << r.output;
  }
  EXPECT_EQ(r.output.find("dense.ckpt.step000240"), std::string::npos) << "five dense snapshots, the last at STEPS";
  for (const std::string reward : {"dense", "sparse"}) {
    // The chosen snapshot, byte for byte.
    const std::string chosen = "chosen: " + reward + ".ckpt.";
    const auto at = r.output.find(chosen);
    ASSERT_NE(at, std::string::npos) << r.output;
    const std::string snap = r.output.substr(at + chosen.size(), 10);
    std::ifstream a(out + "/work/" + reward + ".ckpt." + snap, std::ios::binary), b(out + "/" + reward + ".ckpt", std::ios::binary);
    ASSERT_TRUE(a && b) << snap;
    EXPECT_TRUE(std::equal(std::istreambuf_iterator<char>(a), {}, std::istreambuf_iterator<char>(b), {})) << reward;
    const auto info = runCommand(ddp("info " + out + "/" + reward + ".ckpt"));
    ASSERT_EQ(info.exit_code, 0) << info.output;
    EXPECT_NE(info.output.find("reward " + reward), std::string::npos) << info.output;
    EXPECT_NE(info.output.find("network: eqnet, dim 64, 4 blocks, kernel 5"), std::string::npos) << info.output;
    // The script passes ddp train only what differs between the two models.
    EXPECT_NE(info.output.find(reward == "dense" ? "recipe: the shipped recipe (the defaults of ddp train)"
                                                 : "recipe: the shipped recipe except sparse_margin 0.04 (recipe: 0.0)"),
              std::string::npos)
        << info.output;
  }
  // The distilled model: a student with end input of the chosen dense model's paths.
  EXPECT_NE(r.output.find("of 4 teacher queries sampled in"), std::string::npos) << r.output;
  const auto fast = runCommand(ddp("info " + out + "/fast.ckpt"));
  ASSERT_EQ(fast.exit_code, 0) << fast.output;
  EXPECT_NE(fast.output.find("end_input true"), std::string::npos) << fast.output;
  EXPECT_NE(fast.output.find("known_ends 5"), std::string::npos) << fast.output;
  EXPECT_NE(fast.output.find("--keep-within 0.01"), std::string::npos) << fast.output;
  EXPECT_NE(fast.output.find("--retime"), std::string::npos) << fast.output;  // the teacher's paths re-timed

  r = runCommand(command);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("kept: " + out + "/fast.ckpt (of the same teacher)"), std::string::npos) << r.output;
  std::ifstream log(out + "/work/dense.log");
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  EXPECT_NE(text.find("steps 200 -> 200"), std::string::npos) << text;
  // The validation results were kept: the rerun planned nothing.
  for (const char* snapshot : {"dense.ckpt.step000040", "sparse.ckpt.step000002"}) {
    const std::string line = std::string(snapshot) + ": ";
    const auto at = r.output.find(line);
    ASSERT_NE(at, std::string::npos) << r.output;
    EXPECT_NE(r.output.substr(at, r.output.find('\n', at) - at).find("(kept result)"), std::string::npos) << r.output;
  }
}

// The choice through the script, from validation results kept beside the snapshots (ddp select
// reads them instead of planning while they are newer than the snapshot and the program and
// were made with the same options): within 2 % of the most valid, the smallest gaps.
TEST(TrainModelsScript, ChoosesTheSmallestGapsWithinTwoPercentOfTheMostValid) {
  TempDir dir("train_models_choice");
  const std::string out = dir.file("out");
  const std::string script = "STEPS=10 SPARSE_STEPS=8 PATHS=300 DISTILL_QUERIES=0 DDP=" + std::string(DDP_EXE) + " bash " +
                             sourcePath("scripts/train_models.sh") + " " + sourcePath("config/scenes/scn1.yaml") + " " + out;
  ASSERT_EQ(runCommand("VALIDATION=1 " + script).exit_code, 0);
  const std::map<std::string, std::pair<int, double>> results = {
      {"dense.ckpt.step000002", {100, 0.0569}}, {"dense.ckpt.step000004", {100, 0.0263}},
      {"dense.ckpt.step000006", {99, 0.0178}},  {"dense.ckpt.step000008", {97, 0.0100}},  // 97 < 100 - 2: out
      {"dense.ckpt.step000010", {98, 0.0145}},                                             // 98: in, smallest gaps
      {"sparse.ckpt.step000002", {100, 0.05}},  {"sparse.ckpt.step000004", {99, 0.04}},
      {"sparse.ckpt.step000006", {95, 0.01}},   {"sparse.ckpt.step000008", {97, 0.03}}};
  // Results of 100 queries, made from the kept result of one query: the same options, the
  // counts and gaps above.
  for (const auto& [snapshot, figures] : results) {
    std::ifstream in(out + "/work/" + snapshot + ".val1");
    ASSERT_TRUE(in) << snapshot;
    nlohmann::json kept = nlohmann::json::parse(in);
    kept["key"]["queries"] = 100;
    kept["row"]["queries"] = 100;
    kept["row"]["valid"] = figures.first;
    kept["row"]["mean_model_goal_gap"] = figures.second;
    kept["row"]["mean_model_start_gap"] = 0.0;
    const std::string file = out + "/work/" + snapshot + ".val100";
    std::ofstream(file) << kept.dump();
    // Newer than the snapshot the resumed training rewrites at its last step, so it is read too.
    std::filesystem::last_write_time(file, std::filesystem::file_time_type::clock::now() + std::chrono::hours(1));
  }
  const auto r = runCommand("VALIDATION=100 " + script);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dense.ckpt.step000008: 97/100 valid, goal + start gap 0.0100 m (kept result)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("chosen: dense.ckpt.step000010 -> "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("chosen: sparse.ckpt.step000004 -> "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at least 98.0 of 100 valid"), std::string::npos) << r.output;

  // Results older than the program (a changed sampler) are planned again.
  const auto binary_time = std::filesystem::last_write_time(DDP_EXE);
  for (const auto& [snapshot, figures] : results) {
    std::filesystem::last_write_time(out + "/work/" + snapshot + ".val1", binary_time - std::chrono::hours(1));
  }
  const auto again = runCommand("VALIDATION=1 " + script);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(again.output.find("(kept result)"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("== no distilled model (DISTILL_QUERIES=0)"), std::string::npos) << again.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/fast.ckpt"));
}

TEST(TrainModelsScript, RefusesBadInputByName) {
  const std::string script = "bash " + sourcePath("scripts/train_models.sh") + " ";
  auto r = runCommand("DDP=" + std::string(DDP_EXE) + " VALIDATION=0 " + script + sourcePath("config/scenes/scn1.yaml") + " /tmp/x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("VALIDATION=0: expected a number of queries >= 1"), std::string::npos) << r.output;
  r = runCommand("DDP=" + std::string(DDP_EXE) + " DISTILL_QUERIES=1 " + script + sourcePath("config/scenes/scn1.yaml") + " /tmp/x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("DISTILL_QUERIES=1: expected 0 (none) or a number of queries >= 2"), std::string::npos) << r.output;
  r = runCommand("DDP=" + std::string(DDP_EXE) + " DISTILL_STEPS=many " + script + sourcePath("config/scenes/scn1.yaml") + " /tmp/x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("DISTILL_STEPS=many: expected a number of steps >= 1"), std::string::npos) << r.output;
  r = runCommand("DDP=" + std::string(DDP_EXE) + " " + script + "/nonexistent/scene.yaml /tmp/x");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/scene.yaml: no such scene file"), std::string::npos) << r.output;
  r = runCommand(script + "only-one-argument");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("usage:"), std::string::npos) << r.output;
}

// ddp distill end to end with the tiny dense model as the teacher: its valid paths kept beside the
// student, the student trained from the teacher's weights with the pinned ends known, a second
// run keeps the paths, and the student plans through --distilled from a directory that holds it;
// then a student with end input, of the shortest path of each batch.
TEST(CliDistill, TheStudentLearnsTheTeachersPathsAndPlansAsFastCkpt) {
  TempDir dir("cli_distill");
  const std::string scene = sourcePath("config/scenes/scn1.yaml");
  const std::string out = dir.file("fast.ckpt");
  const std::string run = ddp("distill --quiet --scene " + scene + " --teacher " + tinyModels().dir + "/dense.ckpt --out " + out +
                              " --queries 4 --train-steps 4 --checkpoint-every 2 --horizon 32 --samples 3 --steps 4 --harmonize 0");
  auto r = runCommand(run);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("of 4 teacher queries sampled in"), std::string::npos) << r.output;
  ASSERT_TRUE(std::filesystem::exists(out));
  ASSERT_TRUE(std::filesystem::exists(out + ".paths.npz"));
  r = runCommand(ddp("info " + out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("known_ends 5"), std::string::npos) << r.output;  // the sampler's 5 pinned states
  EXPECT_NE(r.output.find("data: fast.ckpt.paths.npz"), std::string::npos) << r.output;

  // The sampler's flags are the teacher's: with --retime the kept paths have their free states
  // spread evenly along each path, where the model's own timing varies from step to step.
  const std::string even = dir.file("even.ckpt");
  r = runCommand(ddp("distill --quiet --scene " + scene + " --teacher " + tinyModels().dir + "/dense.ckpt --out " + even +
                     " --queries 4 --train-steps 2 --checkpoint-every 2 --horizon 32 --samples 3 --steps 4 --harmonize 0 --retime"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto largestStepOverMean = [](const std::string& file) {
    const ompl_ddp::data::Dataset d = ompl_ddp::data::readDataset(file);
    double largest = 0;
    for (std::int64_t p = 0; p < d.paths; ++p) {
      double sum = 0, top = 0;
      for (int t = 4; t < d.states() - 5; ++t) {  // the free states between the 5 pinned at each end
        const double step = (d.pose(p, t + 1).position - d.pose(p, t).position).norm();
        sum += step;
        top = std::max(top, step);
      }
      largest = std::max(largest, top / (sum / (d.states() - 9)));
    }
    return largest;
  };
  EXPECT_GT(largestStepOverMean(out + ".paths.npz"), 2.0);  // 4.06 here
  EXPECT_LT(largestStepOverMean(even + ".paths.npz"), 1.5);  // 1.21: shorter only where a step cuts a corner

  r = runCommand(run + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(kept)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("steps 4 -> 4"), std::string::npos) << r.output;

  const std::string models = dir.file("models");
  std::filesystem::create_directories(models);
  std::filesystem::copy_file(tinyModels().dir + "/dense.ckpt", models + "/dense.ckpt");
  r = runCommand(ddp("plan --scene " + scene + " --models " + models + " --query across --horizon 32 --samples 3 --steps 4 --distilled --json"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("fast.ckpt"), std::string::npos) << r.output;
  std::filesystem::copy_file(out, models + "/fast.ckpt");
  r = runCommand(ddp("plan --scene " + scene + " --models " + models + " --query across --horizon 32 --samples 3 --steps 4 --distilled --json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["path"].size(), 33u);

  // The student with end input, from each batch only its shortest valid path (--keep-within 0):
  // at most one path a query (the sampler always pins both ends, which it reads).
  const std::string ends = dir.file("ends.ckpt");
  r = runCommand(ddp("distill --quiet --scene " + scene + " --teacher " + tinyModels().dir + "/dense.ckpt --out " + ends +
                     " --queries 4 --train-steps 2 --checkpoint-every 2 --horizon 32 --samples 3 --steps 4 --harmonize 0"
                     " --end-input --keep-within 0"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const int kept = std::stoi(r.output.substr(r.output.find(": ") + 2));
  EXPECT_GE(kept, 1) << r.output;
  EXPECT_LE(kept, 4) << r.output;
  r = runCommand(ddp("info " + ends));
  EXPECT_NE(r.output.find("end_input true"), std::string::npos) << r.output;
  std::filesystem::copy_file(ends, models + "/fast.ckpt", std::filesystem::copy_options::overwrite_existing);
  const std::string plan_ends = "plan --scene " + scene + " --models " + models + " --query across --horizon 32 --samples 3 --steps 4 --distilled --json";
  r = runCommand(ddp(plan_ends));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["path"].size(), 33u);
  // The preset distilled: 4 steps with 1 harmonizing pass each but the last, n paths a pass.
  r = runCommand(ddp("plan --scene " + scene + " --models " + models + " --query across --preset distilled --horizon 32 --samples 3 --json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["profile"]["network_passes"], 7);
  EXPECT_EQ(nlohmann::json::parse(r.output)["profile"]["network_paths"], 21);
  r = runCommand(ddp("distill --quiet --scene " + scene + " --teacher " + tinyModels().dir + "/dense.ckpt --out " + dir.file("x.ckpt") +
                     " --keep-within -1"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--keep-within must be >= 0"), std::string::npos) << r.output;

  r = runCommand(ddp("distill --quiet --scene " + scene + " --teacher " + tinyModels().dir + "/dense.ckpt --out " + dir.file("x.ckpt") +
                     " --queries 1"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--queries"), std::string::npos) << r.output;
  r = runCommand(ddp("distill --quiet --scene " + scene + " --teacher " + tinyModels().dir + "/dense.ckpt --out " + dir.file("x.ckpt") +
                     " --train-steps 0"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--train-steps"), std::string::npos) << r.output;
  // Random scenes instead of a scene file (the general model's student, test GeneralModel.*):
  // one or the other, by name.
  r = runCommand(ddp("distill --quiet --scenes boxes:3 --teacher " + tinyModels().dir + "/dense.ckpt --out " + dir.file("x.ckpt")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--scenes \"boxes:3\": expected random:N"), std::string::npos) << r.output;
  r = runCommand(ddp("distill --quiet --teacher " + tinyModels().dir + "/dense.ckpt --out " + dir.file("x.ckpt")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("give a scene file or random scenes (--scene or --scenes)"), std::string::npos) << r.output;
  r = runCommand(ddp("distill --quiet --scene " + scene + " --scenes random:2 --teacher " + tinyModels().dir + "/dense.ckpt --out " +
                     dir.file("x.ckpt")));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("excludes"), std::string::npos) << r.output;
}

// The presets beside the option table: each is the defaults with its named changes, --preset
// starts a command from one (the fast one runs 11 passes of n paths: w = 1 is one pass; the
// distilled one needs fast.ckpt), and an unknown name is refused with the known ones listed.
TEST(Presets, EachChangesOnlyItsOptionsAndFastRunsElevenSinglePasses) {
  namespace s = ompl_ddp::sampling;
  const s::SamplerOptions d;
  EXPECT_EQ(nlohmann::json(s::samplerPreset("default").options).dump(), nlohmann::json(d).dump());
  const s::SamplerOptions& fast = s::samplerPreset("fast").options;
  EXPECT_EQ(fast.steps, 6);
  EXPECT_EQ(fast.harmonize, 1);
  EXPECT_EQ(fast.guidance_scale, 1.0);
  EXPECT_EQ(fast.late_guidance_scale, 1.0);
  EXPECT_EQ(fast.horizon, d.horizon);
  const s::SamplerOptions& general = s::samplerPreset("general").options;
  EXPECT_EQ(general.cost_weight_collision.value_or(-1), 0.003);
  EXPECT_EQ(general.collision_margin, 0.02);
  EXPECT_EQ(general.start_noise, 0.3);
  EXPECT_TRUE(general.route_start);
  EXPECT_NO_THROW(s::validate(general));
  // general-fast: the preset general in 7 single passes.
  const s::SamplerOptions& general_fast = s::samplerPreset("general-fast").options;
  EXPECT_EQ(general_fast.steps, 4);
  EXPECT_EQ(general_fast.harmonize, 1);
  EXPECT_EQ(general_fast.guidance_scale, 1.0);
  EXPECT_EQ(general_fast.late_guidance_scale, 1.0);
  EXPECT_TRUE(general_fast.route_start);
  EXPECT_EQ(general_fast.start_noise, general.start_noise);
  EXPECT_EQ(general_fast.cost_weight_collision, general.cost_weight_collision);
  EXPECT_EQ(general_fast.collision_margin, general.collision_margin);
  EXPECT_EQ(general.steps, d.steps);
  EXPECT_FALSE(s::samplerPreset("loop").options.prefer_short);
  EXPECT_EQ(s::samplerPreset("paper").options.guidance_scale, 1.2);

  auto r = runCommand(ddp("plan --scene " + sourcePath("config/scenes/scn1.yaml") + " --models " + tinyModels().dir +
                          " --query across --preset fast --horizon 32 --samples 3 --json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["steps"], 6);
  EXPECT_EQ(j["profile"]["network_passes"], 11);  // 6 steps, 1 harmonizing pass each but the last
  EXPECT_EQ(j["profile"]["network_paths"], 33);   // n = 3 a pass: no second, unconditioned half
  r = runCommand(ddp("plan --scene " + sourcePath("config/scenes/scn1.yaml") + " --models " + tinyModels().dir +
                     " --query across --preset quick"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("known: default, paper, loop, general, general-fast, fast, distilled"), std::string::npos) << r.output;
  const s::SamplerOptions& distilled = s::samplerPreset("distilled").options;
  EXPECT_TRUE(distilled.distilled);
  EXPECT_EQ(distilled.steps, 4);
  EXPECT_EQ(distilled.harmonize, 1);
  EXPECT_EQ(distilled.guidance_scale, 1.0);
  EXPECT_EQ(distilled.late_guidance_scale, 1.0);
  r = runCommand(ddp("plan --scene " + sourcePath("config/scenes/scn1.yaml") + " --models " + tinyModels().dir +
                     " --query across --preset distilled --horizon 32 --samples 3"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("with distilled needs fast.ckpt"), std::string::npos) << r.output;
}

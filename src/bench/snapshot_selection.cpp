#include "ompl_ddp/bench/snapshot_selection.h"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ompl_ddp/bench/eval_json.h"
#include "ompl_ddp/util/atomic_file.h"

namespace ompl_ddp::bench {

namespace fs = std::filesystem;

double validFloor(const std::vector<SnapshotScore>& scores, double tolerance) {
  if (scores.empty()) throw std::invalid_argument("chooseSnapshot: no snapshots");
  int most = 0;
  for (const auto& s : scores) {
    if (s.queries != scores.front().queries) throw std::invalid_argument("chooseSnapshot: snapshots validated on different query counts");
    most = std::max(most, s.valid);
  }
  return most - tolerance * scores.front().queries;
}

std::size_t chooseSnapshot(const std::vector<SnapshotScore>& scores, double tolerance) {
  const double floor = validFloor(scores, tolerance);
  std::size_t pick = scores.size();
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (scores[i].valid >= floor && (pick == scores.size() || scores[i].gap_sum < scores[pick].gap_sum)) pick = i;
  }
  return pick;
}

namespace {

// The newest of the files whose code makes a result: the program and the library that samples.
// A result older than either may come from another sampler.
fs::file_time_type codeTime() {
  std::error_code ec;
  fs::file_time_type newest = fs::last_write_time(fs::read_symlink("/proc/self/exe", ec), ec);
  if (ec) newest = fs::file_time_type::min();
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&sampling::evaluateStrategies), &info) != 0 && info.dli_fname != nullptr) {
    const auto library = fs::last_write_time(info.dli_fname, ec);
    if (!ec) newest = std::max(newest, library);
  }
  return newest;
}

// What a kept result must have been made with to be reused.
nlohmann::json resultKey(const SnapshotSelectionOptions& o) {
  return {{"sampler", o.sampler}, {"queries", o.queries}, {"query_seed", o.query_seed}, {"scene", fs::path(o.scene_file).filename()}};
}

std::string resultFile(const std::string& snapshot, int queries) { return snapshot + ".val" + std::to_string(queries); }

// The kept row of a snapshot, when it is newer than the snapshot and the code and has the key.
bool readKeptRow(const std::string& snapshot, const SnapshotSelectionOptions& o, fs::file_time_type code, sampling::EvalRow& row) {
  const std::string file = resultFile(snapshot, o.queries);
  std::error_code ec;
  const auto kept = fs::last_write_time(file, ec);
  if (ec || kept < fs::last_write_time(snapshot) || kept < code) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(util::readFile(file));
    if (j.at("key") != resultKey(o)) return false;
    row = j.at("row").get<sampling::EvalRow>();
    return true;
  } catch (const std::exception&) {
    return false;  // unreadable or from an older layout: plan again
  }
}

sampling::EvalRow planSnapshot(const std::string& snapshot, const SnapshotSelectionOptions& o, const scene::Scene& scene,
                               const std::shared_ptr<const scene::CollisionWorld>& world,
                               const std::vector<scene::Query>& queries, const std::vector<double>& reference) {
  const auto model = model::DiffusionModel::load(snapshot, o.device);
  model->checkScene(scene);
  sampling::ModelSet models;
  (sampling::modelFor(o.sampler.strategy) == scene::RewardType::Dense ? models.dense : models.sparse) = model;
  const sampling::DiffusionSampler sampler(world, models);
  const auto rows = sampling::evaluateStrategies(sampler, queries, {o.sampler.strategy}, o.sampler, o.progress, reference);
  const nlohmann::json kept = {{"key", resultKey(o)}, {"row", rows.front()}};
  util::writeFileAtomically(resultFile(snapshot, o.queries), kept.dump(1) + "\n");
  return rows.front();
}

}  // namespace

SnapshotSelection selectSnapshot(const SnapshotSelectionOptions& o) {
  if (o.snapshots.empty()) throw std::invalid_argument("select: no snapshots given");
  if (o.queries < 1) throw std::invalid_argument("select: queries must be >= 1, got " + std::to_string(o.queries));
  if (!(o.tolerance >= 0) || o.tolerance > 1) throw std::invalid_argument("select: tolerance must be in [0, 1]");
  const scene::Scene scene = scene::loadScene(o.scene_file);
  const auto world = std::make_shared<const scene::CollisionWorld>(scene);
  std::vector<scene::Query> queries;
  std::vector<double> reference;
  const fs::file_time_type code = codeTime();
  SnapshotSelection selection;
  for (const std::string& snapshot : o.snapshots) {
    SnapshotScore score;
    score.snapshot = snapshot;
    sampling::EvalRow row;
    score.reused = readKeptRow(snapshot, o, code, row);
    if (!score.reused) {
      if (queries.empty()) {  // drawn once, and only when some snapshot is planned
        queries = sampling::crossingQueries(*world, o.queries, o.query_seed, true);
        reference = sampling::referenceLengths(*world, queries);
      }
      row = planSnapshot(snapshot, o, scene, world, queries, reference);
    }
    score.queries = row.queries;
    score.valid = row.valid;
    score.gap_sum = row.mean_model_goal_gap + row.mean_model_start_gap;
    selection.scores.push_back(score);
  }
  selection.chosen = chooseSnapshot(selection.scores, o.tolerance);
  selection.floor = validFloor(selection.scores, o.tolerance);
  if (!o.out.empty()) util::writeFileAtomically(o.out, util::readFile(selection.scores[selection.chosen].snapshot));
  return selection;
}

}  // namespace ompl_ddp::bench

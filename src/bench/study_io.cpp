#include "ompl_ddp/bench/study_io.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ompl_ddp/bench/path_metrics_json.h"
#include "ompl_ddp/geometry/pose_json.h"
#include "ompl_ddp/planner/sampler_parameters.h"
#include "ompl_ddp/scene/scene_json.h"
#include "ompl_ddp/util/format.h"

namespace ompl_ddp::bench {

using nlohmann::json;

namespace {

double round5(double v) { return std::round(v * 1e5) / 1e5; }

json modelJson(const model::ModelDescription& m) {
  return {{"path", m.path},         {"file_hash", scene::formatHash(m.file_hash)}, {"parameters", m.parameters},
          {"train_steps", m.train_steps}, {"diffusion_steps", m.diffusion_steps}, {"base_dim", m.base_dim}};
}

model::ModelDescription modelFrom(const json& m) {
  model::ModelDescription d;
  d.path = m.at("path").get<std::string>();
  d.file_hash = std::stoull(m.at("file_hash").get<std::string>(), nullptr, 16);
  d.parameters = m.at("parameters").get<std::int64_t>();
  d.train_steps = m.at("train_steps").get<std::int64_t>();
  d.diffusion_steps = m.at("diffusion_steps").get<int>();
  d.base_dim = m.at("base_dim").get<int>();
  return d;
}

}  // namespace

std::string studiesToJson(const SceneStudies& st) {
  json j;
  j["format"] = "ompl_ddp.studies";
  j["version"] = 1;
  j["command"] = st.command;
  j["seconds"] = st.seconds;
  j["scene"] = scene::sceneJson(st.scene);
  json queries = json::array();
  for (const auto& q : st.queries) queries.push_back({{"name", q.name}, {"start", q.start}, {"goal", q.goal}});
  j["queries"] = queries;
  json models = json::array();
  for (const auto& m : st.models) models.push_back(modelJson(m));
  j["models"] = models;
  j["settings"] = {{"sampler", st.run.sampler},
                   {"paths_per_cell", st.run.paths_per_cell},
                   {"batch", st.run.batch},
                   {"horizon_return", st.horizon_return},
                   {"sparse_horizon", st.sparse_horizon},
                   {"goal_repeat", st.goal_repeat}};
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
        json p = c.metrics[i];
        p["positions"] = pos;
        paths.push_back(p);
      }
      cells.push_back({{"query", c.query}, {"spec", c.spec}, {"seconds", c.seconds}, {"stats", c.stats}, {"paths", paths}});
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
    st.scene = scene::sceneFromJson(j.at("scene"));
    for (const auto& q : j.at("queries")) {
      st.queries.push_back({q.at("name").get<std::string>(), q.at("start").get<geometry::Pose>(), q.at("goal").get<geometry::Pose>()});
    }
    st.scene.queries = st.queries;
    for (const auto& m : j.at("models")) st.models.push_back(modelFrom(m));
    const json& set = j.at("settings");
    // Fields missing in older files take the paper's sampler (no re-timing before the option).
    st.run.sampler = paperSampler();
    set.at("sampler").get_to(st.run.sampler);
    st.run.paths_per_cell = set.at("paths_per_cell").get<int>();
    st.run.batch = set.at("batch").get<int>();
    for (const auto& q : st.queries) st.run.queries.push_back(q.name);
    set.at("horizon_return").get_to(st.horizon_return);
    set.at("sparse_horizon").get_to(st.sparse_horizon);
    set.at("goal_repeat").get_to(st.goal_repeat);
    st.notes = j.at("notes").get<std::vector<std::string>>();
    for (const auto& s : j.at("studies")) {
      StudyResult r;
      r.id = s.at("id").get<std::string>();
      if (r.id != kHorizonReturnId && r.id != kSparseHorizonId && r.id != kGoalRepeatsId) throw std::runtime_error("unknown study id \"" + r.id + "\"");
      for (const auto& c : s.at("cells")) {
        CellResult cell;
        cell.query = c.at("query").get<std::string>();
        c.at("spec").get_to(cell.spec);
        cell.seconds = c.at("seconds").get<double>();
        c.at("stats").get_to(cell.stats);
        for (const auto& p : c.at("paths")) {
          cell.metrics.push_back(p.get<sampling::PathMetrics>());
          geometry::Path path;
          for (const auto& pos : p.at("positions")) path.emplace_back(pos.get<Eigen::Vector3d>(), st.scene.default_orientation);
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
    out += util::format("%s,%s,%s,%s,%d,%.10g,%d,%d,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", st.scene.name.c_str(),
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

}  // namespace ompl_ddp::bench

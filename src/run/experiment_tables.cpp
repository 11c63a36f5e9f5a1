#include "ompl_ddp/run/experiment_tables.h"
#include "ompl_ddp/view/viewer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/scene/scene_json.h"
#include "ompl_ddp/sim/render.h"
#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/progress.h"
#include "ompl_ddp/util/report_sections.h"
#include "ompl_ddp/util/shell.h"
#include "ompl_ddp/util/statistics.h"

namespace ompl_ddp::run {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// geometry::smoothness of the executed TCP path (positions every path_decimation control steps,
// resampled every 1 cm): about the sum of the squared turning angles of the hand's path.
double executedSmoothness(const sim::ExecutionResult& x) {
  geometry::Path path;
  for (const Eigen::Vector3d& p : x.executed_path) path.emplace_back(p);
  return path.size() < 3 ? 0.0 : geometry::smoothness(path);
}

struct Aggregate {
  int runs{0}, reached{0}, arm_runs{0}, ee_runs{0}, errors{0};
  std::vector<double> arm_seconds, clearance, time_to_goal, length_reached, smoothness_reached, replans, plan_ms;
  int plans{0}, valid_plans{0}, failed_plans{0};
  double sim_s{0}, wall_s{0};
  double max_turn{0};
};

Aggregate aggregate(const ExperimentResult& r, const std::string& scene, const std::string& planner) {
  Aggregate a;
  for (const auto& run : r.runs) {
    if (run.scene != scene || run.planner != planner) continue;
    ++a.runs;
    if (!run.error.empty()) {
      ++a.errors;
      continue;
    }
    const sim::ExecutionResult& x = run.result;
    if (x.reached) {
      ++a.reached;
      a.time_to_goal.push_back(x.time_to_goal_s);
      a.length_reached.push_back(x.path_length_m);
      a.smoothness_reached.push_back(executedSmoothness(x));
    }
    if (x.arm_collisions > 0) ++a.arm_runs;
    if (x.ee_collisions > 0) ++a.ee_runs;
    a.arm_seconds.push_back(x.arm_collisions * r.options.model.timestep);
    a.clearance.push_back(x.ee_min_clearance);
    a.max_turn = std::max(a.max_turn, x.max_turn_rad);
    a.replans.push_back(x.replans);
    a.plan_ms.insert(a.plan_ms.end(), x.plan_time_ms.begin(), x.plan_time_ms.end());
    a.plans += run.planner_stats.plans;
    a.valid_plans += run.planner_stats.valid_plans;
    a.failed_plans += run.planner_stats.failed_plans;
    a.sim_s += x.sim_time_s;
    a.wall_s += x.wall_time_s;
  }
  return a;
}

std::string orDash(double v, const char* fmt) { return std::isfinite(v) ? util::format(fmt, v) : std::string("–"); }

std::string range(const std::vector<double>& v, const char* fmt) {
  if (v.empty()) return "–";
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return util::format(fmt, util::median(v)) + " (" + util::format(fmt, *lo) + "–" + util::format(fmt, *hi) + ")";
}

std::string formatPosition(const Eigen::Vector3d& p) { return util::format("(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z()); }

}  // namespace

std::string experimentTable(const ExperimentResult& r) {
  std::string out;
  for (const ExperimentScene& es : r.scenes) {
    const std::string& scene = es.scene.name;
    out += "**" + scene + "**: " + std::to_string(es.pairs.size()) + " start/goal pairs × " + std::to_string(r.options.seeds) +
           " seeds per planner\n\n";
    out += "| planner | goal reached | runs with arm contact | arm contact time (s), mean | runs with EE collision "
           "| EE min clearance (m): min / mean | time to goal (s): median (min–max) | executed path (m), reached runs: median (min–max) "
           "| executed smoothness, reached runs: median (min–max) | hand turn (rad): max | replans: mean (max) "
           "| plan time (ms): median | valid plans |\n";
    out += "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    std::vector<std::string> planners;
    for (const auto& run : r.runs) {
      if (run.scene == scene && std::find(planners.begin(), planners.end(), run.planner) == planners.end())
        planners.push_back(run.planner);
    }
    for (const auto& planner : planners) {
      const Aggregate a = aggregate(r, scene, planner);
      const int ok = a.runs - a.errors;
      const auto frac = [](int k, int n) { return std::to_string(k) + "/" + std::to_string(n); };
      std::string row = "| " + planner + " | " + frac(a.reached, a.runs) + " | " + frac(a.arm_runs, ok) + " | " +
                        orDash(util::mean(a.arm_seconds), "%.2f") + " | " + frac(a.ee_runs, ok) + " | ";
      if (a.clearance.empty()) {
        row += "– | ";
      } else {
        row += orDash(*std::min_element(a.clearance.begin(), a.clearance.end()), "%.3f") + " / " +
               orDash(util::mean(a.clearance), "%.3f") + " | ";
      }
      row += range(a.time_to_goal, "%.1f") + " | " + range(a.length_reached, "%.2f") + " | " +
             range(a.smoothness_reached, "%.2f") + " | ";
      row += (ok > 0 ? util::format("%.2f", a.max_turn) : std::string("–")) + " | ";
      if (a.replans.empty()) {
        row += "– | ";
      } else {
        row += util::format("%.1f", util::mean(a.replans)) + " (" + util::format("%.0f", *std::max_element(a.replans.begin(), a.replans.end())) + ") | ";
      }
      row += orDash(util::median(a.plan_ms), "%.0f") + " | " + frac(a.valid_plans, a.plans) + " |";
      if (a.errors > 0) row += " " + std::to_string(a.errors) + " runs failed to start";
      out += row + "\n";
    }
    out += "\n";
  }
  return out;
}

std::string experimentRunsCsv(const ExperimentResult& r) {
  std::string out =
      "scene,planner,query,seed,start_x,start_y,start_z,goal_x,goal_y,goal_z,reached,stop_reason,arm_collision_steps,"
      "ee_collision_steps,ee_min_clearance_m,time_to_goal_s,path_length_m,executed_smoothness,final_goal_distance_m,max_tracking_error_m,"
      "max_orientation_error_rad,max_turn_rad,replans,plans,valid_plans,failed_plans,projected_starts,median_plan_time_ms,sim_time_s,wall_time_s,sim_wall_ratio,"
      "error\n";
  const auto num = [](double v) { return std::isfinite(v) ? util::format(",%.6g", v) : std::string(","); };
  for (const auto& run : r.runs) {
    const sim::ExecutionResult& x = run.result;
    std::string row = run.scene + "," + run.planner + "," + run.query + "," + std::to_string(run.seed);
    for (int i = 0; i < 3; ++i) row += num(run.start.position[i]);
    for (int i = 0; i < 3; ++i) row += num(run.goal.position[i]);
    row += std::string(",") + (x.reached ? "1" : "0") + "," + sim::toString(x.stop_reason) + "," + std::to_string(x.arm_collisions) + "," +
           std::to_string(x.ee_collisions);
    row += num(x.ee_min_clearance) + num(x.time_to_goal_s) + num(x.path_length_m) + num(executedSmoothness(x)) +
           num(x.final_goal_distance_m) + num(x.max_tracking_error_m) + num(x.max_orientation_error_rad) + num(x.max_turn_rad);
    row += "," + std::to_string(x.replans) + "," + std::to_string(run.planner_stats.plans) + "," +
           std::to_string(run.planner_stats.valid_plans) + "," + std::to_string(run.planner_stats.failed_plans) + "," +
           std::to_string(run.planner_stats.projected_starts);
    row += num(util::median(x.plan_time_ms)) + num(x.sim_time_s) + num(x.wall_time_s) + num(x.realTimeFactor());
    std::string error = run.error;
    std::replace(error.begin(), error.end(), '"', '\'');
    row += ",\"" + error + "\"\n";
    out += row;
  }
  return out;
}

std::string experimentToJson(const ExperimentResult& r) {
  const ExperimentOptions& o = r.options;
  json j;
  j["command"] = o.command;
  j["seconds"] = r.seconds;
  j["options"] = o;
  json scenes = json::array();
  for (const ExperimentScene& es : r.scenes) {
    json s = scene::sceneJson(es.scene);
    json pairs = json::array();
    for (const auto& q : es.pairs) pairs.push_back({{"name", q.name}, {"start", q.start.position}, {"goal", q.goal.position}});
    s["pairs"] = std::move(pairs);
    s["models"] = es.models;
    s["notes"] = es.notes;
    scenes.push_back(std::move(s));
  }
  j["scenes"] = std::move(scenes);
  json runs = json::array();
  for (const auto& run : r.runs) runs.push_back(run);
  j["runs"] = std::move(runs);
  json frames = json::array();
  for (const auto& f : r.frames) {
    frames.push_back({{"scene", f.scene},
                      {"planner", f.planner},
                      {"query", f.query},
                      {"seed", f.seed},
                      {"file", "frames_" + f.scene + "_" + plannerFileName(f.planner) + ".png"},
                      {"times", f.times},
                      {"in_collision", f.in_collision}});
  }
  j["frames"] = std::move(frames);
  return j.dump(1);
}

std::string plannerFileName(const std::string& planner) {
  std::string s = planner;
  std::replace(s.begin(), s.end(), '+', '_');
  return s;
}

namespace {

std::string sectionMarkdown(const ExperimentResult& r, const std::vector<std::string>& path_figures) {
  const ExperimentOptions& o = r.options;
  const sampling::SamplerOptions& so = o.planner.sampler;
  double sim_s = 0, wall_s = 0, sim_only_s = 0;
  for (const auto& run : r.runs) {
    sim_s += run.result.sim_time_s;
    wall_s += run.result.wall_time_s;
    sim_only_s += run.result.sim_wall_time_s;
  }
  std::string md = "## Closed loop on the simulated Panda\n\n";
  md += "The paper's real-world experiment, in simulation (issue 5; the robot, controller and loop are described in "
        "[SIM.md](SIM.md)): the MuJoCo Panda starts at rest at the start pose (reached from the ready pose), each plan's "
        "first m states are streamed to the Cartesian impedance controller as equilibrium poses, and it replans from the "
        "measured end-effector pose until it is within " +
        util::format("%.0f", 100 * o.executor.goal_tolerance_m) + " cm of the goal or " + util::format("%.0f", o.executor.time_limit_s) +
        " s of simulated time pass.\n\n";
  md += "Command (" + util::formatDuration(r.seconds) + " on this 2-core machine):\n\n```\n" + o.command + "\n```\n\n";
  md += "Settings: diffusion planners h = " + std::to_string(so.horizon) + ", n = " + std::to_string(so.samples) +
        " (best of n), " + std::to_string(so.steps) + " denoising steps with " + std::to_string(so.harmonize) +
        " harmonizing pass(es) each, " + sampling::guidanceText(so) +
        (so.prefer_short ? ", the shortest valid of n" : ", the valid of highest return of n") + (so.retime ? ", re-timed" : ", no re-timing") +
        (o.planner.min_horizon > 0 ? ", horizon shrinking with the distance left down to " + std::to_string(o.planner.min_horizon) : "") +
        "; classic planners (OMPL, position space, FCL validity checker) " + util::format("%g", o.planner.classic_time_s) +
        " s per plan (RRT* optimises path length for all of it, the others stop at their first solution" +
        (o.planner.keep_prm_roadmap ? "; PRM keeps its roadmap between plans" : "") +
        "; the -simplified ones' paths through OMPL's PathSimplifier (" + planner::toString(o.planner.simplifier) +
        "), the others' as planned), their paths resampled at " + util::format("%g", o.executor.speed_mps) + " m/s; every planner keeps " +
        util::format("%g", 100 * o.planner.margin_m) +
        " cm of clearance around the end-effector point (the classic planners' validity checker, DDP's best of n), and the "
        "crossing pairs' start and goal " +
        util::format("%g", 100 * (o.pair_clearance_m >= 0 ? o.pair_clearance_m : o.planner.margin_m)) + " cm; m = " +
        std::to_string(o.executor.track_states) + " states tracked per plan; the hand " +
        (o.executor.track_orientation ? "follows the planned orientation" : "holds a fixed orientation") + "; obstacles " +
        (o.model.solid_obstacles ? "solid (the robot is stopped by them)" : "ghosts (contacts counted, no forces)") +
        ". Simulated time / wall time over all runs: " + util::format("%.1f", wall_s > 0 ? sim_s / wall_s : 0.0) +
        " with planning, " + util::format("%.0f", sim_only_s > 0 ? sim_s / sim_only_s : 0.0) + " for simulation and control alone.\n\n";
  for (const ExperimentScene& es : r.scenes) {
    md += "- " + es.scene.name + " models: " + (es.models.empty() ? std::string("none") : "") ;
    for (std::size_t i = 0; i < es.models.size(); ++i) md += (i ? "; " : "") + es.models[i];
    md += "\n";
    for (const auto& n : es.notes) md += "  - " + n + "\n";
    md += "  - pairs:";
    for (std::size_t i = 0; i < es.pairs.size(); ++i)
      md += std::string(i ? ";" : "") + " " + es.pairs[i].name + " " + formatPosition(es.pairs[i].start.position) + " → " +
            formatPosition(es.pairs[i].goal.position);
    md += "\n";
  }
  md += "\n" + experimentTable(r);
  md += "Columns: *arm contact* = control steps (1 ms) in which any robot geom touches an obstacle; *EE collision* = the "
        "end-effector point (sphere) inside an obstacle; *EE min clearance* = its smallest signed distance to the "
        "obstacles over the run; times are simulated; *executed smoothness* = geometry::smoothness of the executed TCP path "
        "(sum of squared second differences of the path resampled every 1 cm over the squared step, about the sum of "
        "the squared turning angles; 0 for a straight line); *valid plans* = plans whose path the planner's own "
        "collision check (point end effector, with the margin) finds valid. Every run: `data/closed_loop_runs.csv`, with executed paths "
        "`data/closed_loop_runs.json`.\n\n";
  for (const auto& f : path_figures) {
    const std::string name = fs::path(f).filename().string();
    md += "![executed end-effector paths](figures/" + name + ")\n\n";
  }
  if (!path_figures.empty())
    md += "Executed end-effector paths, one panel per planner (side view y–z above, top view x–y below; green reached, "
          "red not reached, dots where the arm touched an obstacle).\n\n";
  for (const auto& f : r.frames) {
    const std::string file = "frames_" + f.scene + "_" + plannerFileName(f.planner) + ".png";
    int marked = 0;
    for (bool c : f.in_collision) marked += c ? 1 : 0;
    std::string times;
    for (std::size_t i = 0; i < f.times.size(); ++i) times += (i ? ", " : "") + util::format("%.1f", f.times[i]);
    md += "![" + f.planner + " in " + f.scene + "](figures/" + file + ")\n\n";
    md += "Recorded frames of " + f.planner + " in " + f.scene + " (pair " + f.query + ", seed " + std::to_string(f.seed) +
          ") at t = " + times + " s; " + std::to_string(marked) + " of " + std::to_string(f.times.size()) +
          " frames in collision (red border, touching geoms red).\n\n";
  }
  return md;
}

}  // namespace

ExperimentFiles writeExperiment(const ExperimentResult& r, const std::string& out_dir, const std::string& plot_command) {
  const fs::path out(out_dir);
  fs::create_directories(out / "data");
  fs::create_directories(out / "figures");
  // The figures of these scenes are made anew: none left from a run with other planners.
  for (const ExperimentScene& es : r.scenes) {
    for (const auto& e : fs::directory_iterator(out / "figures")) {
      const std::string f = e.path().filename().string();
      if (e.path().extension() != ".png") continue;
      if (f.rfind("frames_" + es.scene.name + "_", 0) == 0 || f == "runs_" + es.scene.name + ".png") fs::remove(e.path());
    }
  }
  ExperimentFiles files;
  files.json = (out / "data" / "closed_loop_runs.json").string();
  files.csv = (out / "data" / "closed_loop_runs.csv").string();
  util::writeFileAtomically(files.json, experimentToJson(r));
  util::writeFileAtomically(files.csv, experimentRunsCsv(r));
  for (const auto& f : r.frames) {
    const std::string path = (out / "figures" / ("frames_" + f.scene + "_" + plannerFileName(f.planner) + ".png")).string();
    writePng(path, f.image);
    files.figures.push_back(path);
  }
  std::vector<std::string> path_figures;
  if (!plot_command.empty()) {
    const std::string cmd = plot_command + " --data " + util::shellQuote(files.json) + " --out " + util::shellQuote((out / "figures").string());
    const int rc = std::system(cmd.c_str());
    if (rc != 0) throw std::runtime_error("plotting failed (exit status " + std::to_string(rc) + "): " + cmd);
    for (const ExperimentScene& es : r.scenes) {
      const fs::path f = out / "figures" / ("runs_" + es.scene.name + ".png");
      if (!fs::exists(f)) throw std::runtime_error("plotting did not write " + f.string() + ": " + cmd);
      path_figures.push_back(f.string());
      files.figures.push_back(f.string());
    }
  }
  // A 3-D page of each scene's runs (executed paths and contact points; the logs are not kept).
  std::vector<std::string> pages;
  const bool three = view::haveThree();
  for (const ExperimentScene& es : r.scenes) {
    if (!three) break;
    view::ViewerContent content;
    content.scene = es.scene;
    for (const ClosedLoopRun& run : r.runs) {
      if (run.scene != es.scene.name || !run.error.empty() || run.result.executed_path.empty()) continue;
      content.runs.push_back({run.planner + " " + run.query + " seed " + std::to_string(run.seed), nlohmann::json::parse(toJson(run)), nullptr});
    }
    const std::string page = (out / "figures" / ("view_" + es.scene.name + ".html")).string();
    view::writeViewer(page, view::viewerData(content));
    files.pages.push_back(page);
    pages.push_back(page);
  }
  files.section = sectionMarkdown(r, path_figures);
  for (const auto& page : pages) {
    const std::string name = fs::path(page).filename().string();
    files.section += "3-D view of these runs (open from disk in a browser; `ddp view`): [figures/" + name + "](figures/" + name + ")\n\n";
  }
  if (!three) files.section += "No 3-D view: three.js is missing (install Debian's libjs-three).\n\n";
  util::addReportSection(out_dir, "closed_loop", files.section);
  return files;
}

}  // namespace ompl_ddp::run

#include "ompl_ddp/view/viewer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "ompl_ddp/scene/scene_json.h"
#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/util/json.h"
#include "page.h"

namespace ompl_ddp::view {

namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

// Obstacles as the page draws them: boxes, spheres, mesh triangles (flat vertex and index
// lists), octomap cells (boxes).
json obstacles(const scene::Scene& s) {
  json out = json::array();
  for (const auto& o : s.obstacles) {
    if (const auto* b = std::get_if<scene::Box>(&o)) {
      out.push_back({{"type", "box"}, {"min", b->min}, {"max", b->max}});
    } else if (const auto* sp = std::get_if<scene::Sphere>(&o)) {
      out.push_back({{"type", "sphere"}, {"center", sp->center}, {"radius", sp->radius}});
    } else if (const auto* m = std::get_if<scene::Mesh>(&o)) {
      std::vector<float> v;
      std::vector<int> f;
      for (const auto& p : m->geometry->vertices) v.insert(v.end(), {float(p.x()), float(p.y()), float(p.z())});
      for (const auto& t : m->geometry->triangles) f.insert(f.end(), {t[0], t[1], t[2]});
      out.push_back({{"type", "mesh"}, {"file", m->file}, {"vertices", v}, {"triangles", f}});
    } else {
      const auto& map = *std::get<scene::Octomap>(o).map;
      std::vector<float> cells;
      for (const auto& c : map.cells) {
        cells.insert(cells.end(), {float(c.min.x()), float(c.min.y()), float(c.min.z()), float(c.max.x()),
                                   float(c.max.y()), float(c.max.z())});
      }
      out.push_back({{"type", "cells"}, {"file", std::get<scene::Octomap>(o).file}, {"cells", cells}});
    }
  }
  return out;
}

// A path of poses [x y z qx qy qz qw] or positions [x y z].
json path(const json& p, const std::string& where) {
  if (!p.is_array() || p.empty()) bad(where + ": expected a non-empty list of poses");
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p[i].is_array() || (p[i].size() != 3 && p[i].size() != 7)) {
      bad(where + "[" + std::to_string(i) + "]: expected [x, y, z] or [x, y, z, qx, qy, qz, qw]");
    }
    for (const auto& v : p[i]) {
      if (!v.is_number() || !std::isfinite(v.get<double>())) bad(where + "[" + std::to_string(i) + "]: not a finite number");
    }
  }
  return p;
}

json plan(const std::string& label, const json& j) {
  if (!j.is_object() || !j.contains("path")) bad(label + ": not a `ddp plan --json` result (no \"path\")");
  json samples = json::array();
  if (j.contains("all_samples")) {
    for (std::size_t i = 0; i < j["all_samples"].size(); ++i) {
      const json& s = j["all_samples"][i];
      const std::string where = label + ": all_samples[" + std::to_string(i) + "]";
      if (!s.is_object() || !s.contains("path")) bad(where + ": no \"path\"");
      samples.push_back({{"valid", s.value("valid", false)}, {"path", path(s["path"], where + ".path")}});
    }
  }
  return {{"label", label},
          {"strategy", j.value("strategy", "")},
          {"valid", j.value("valid", false)},
          {"path", path(j["path"], label + ": path")},
          {"samples", samples}};
}

// The solved runs of a `ddp bench --paths` file, grouped by planner and query.
json benchEntry(const std::string& label, const json& j) {
  if (!j.is_object() || !j.contains("runs") || !j["runs"].is_array()) bad(label + ": not a `ddp bench --paths` file (no \"runs\")");
  std::map<std::string, json> groups;
  for (std::size_t i = 0; i < j["runs"].size(); ++i) {
    const json& r = j["runs"][i];
    const std::string where = label + ": runs[" + std::to_string(i) + "]";
    if (!r.is_object() || !r.contains("planner") || !r.contains("query")) bad(where + ": no \"planner\" or \"query\"");
    if (!r.value("solved", false) || !r.contains("path") || r["path"].empty()) continue;
    const std::string key = r["planner"].get<std::string>() + " (" + r["query"].get<std::string>() + ")";
    groups[key].push_back(path(r["path"], where + ".path"));
  }
  json out = json::array();
  for (auto& [name, paths] : groups) out.push_back({{"label", label + ": " + name}, {"paths", paths}});
  return out;
}

// Every k-th pose and the last, k = ceil(n / kMaxExecutedPoints), rounded to 0.1 mm (and 1e-4 in
// the quaternion): the simulator records the executed path every few milliseconds.
json thinned(const json& p) {
  const std::size_t n = p.size(), k = (n + kMaxExecutedPoints - 1) / kMaxExecutedPoints;
  json out = json::array();
  for (std::size_t i = 0;; i += k) {
    const std::size_t at = std::min(i, n - 1);
    json pose = json::array();
    for (const auto& v : p[at]) pose.push_back(std::round(v.get<double>() * 1e4) / 1e4);
    out.push_back(pose);
    if (at == n - 1) return out;
  }
}

json runEntry(const ViewerRun& r) {
  const json& j = r.result;
  if (!j.is_object() || !j.contains("executed_path")) bad(r.label + ": not a `ddp run --json` result (no \"executed_path\")");
  json e = {{"label", r.label},
            {"planner", j.value("planner", "")},
            {"reached", j.value("reached", false)},
            {"executed", thinned(path(j["executed_path"], r.label + ": executed_path"))},
            {"contacts", j.contains("contact_points") ? j["contact_points"] : json::array()}};
  if (!r.frames.is_null()) e["frames"] = r.frames;
  return e;
}

json setEntry(const PathSet& s) {
  if (s.valid.size() != s.paths.size()) bad(s.label + ": " + std::to_string(s.paths.size()) + " paths, " + std::to_string(s.valid.size()) + " validity flags");
  const auto tenth_mm = [](double x) { return std::round(x * 1e4) / 1e4; };
  json paths = json::array();
  for (std::size_t i = 0; i < s.paths.size(); ++i) {
    json points = json::array();
    for (const auto& pose : s.paths[i]) {
      points.push_back({tenth_mm(pose.position.x()), tenth_mm(pose.position.y()), tenth_mm(pose.position.z())});
    }
    paths.push_back({{"valid", static_cast<bool>(s.valid[i])}, {"path", path(points, s.label + ": path " + std::to_string(i))}});
  }
  return {{"label", s.label}, {"shown", s.shown}, {"paths", paths}};
}

}  // namespace

json viewerData(const ViewerContent& c) {
  json plans = json::array(), runs = json::array(), sets = json::array();
  for (const auto& [label, j] : c.plans) plans.push_back(plan(label, j));
  for (const auto& r : c.runs) runs.push_back(runEntry(r));
  for (const auto& s : c.sets) sets.push_back(setEntry(s));
  json benches = json::array();
  for (const auto& [label, j] : c.benches) {
    for (auto& g : benchEntry(label, j)) benches.push_back(g);
  }
  return {{"scene", {{"name", c.scene.name},
                     {"workspace", {{"min", c.scene.workspace_min}, {"max", c.scene.workspace_max}}},
                     {"obstacles", obstacles(c.scene)}}},
          {"plans", plans},
          {"bench", benches},
          {"sets", sets},
          {"runs", runs}};
}

ViewerCounts viewerCounts(const json& data) {
  ViewerCounts n;
  n.obstacles = static_cast<int>(data.at("scene").at("obstacles").size());
  for (const auto& p : data.at("plans")) n.paths += 1 + static_cast<int>(p.at("samples").size());
  for (const auto& b : data.at("bench")) n.paths += static_cast<int>(b.at("paths").size());
  for (const auto& s : data.at("sets")) n.paths += static_cast<int>(s.at("paths").size());
  n.runs = static_cast<int>(data.at("runs").size());
  n.paths += n.runs;
  return n;
}

bool haveThree(const std::string& three_dir) {
  const std::filesystem::path dir(three_dir);
  return std::filesystem::exists(dir / "three.min.js") && std::filesystem::exists(dir / "examples/js/controls/OrbitControls.js");
}

void writeViewer(const std::string& file, const json& data, const std::string& three_dir) {
  const auto script = [&](const std::string& relative) {
    const std::string p = (std::filesystem::path(three_dir) / relative).string();
    if (!std::filesystem::exists(p)) bad(p + ": three.js not found (install Debian's libjs-three)");
    return util::readFile(p);
  };
  // "</" inside the inlined JSON would end the script element early.
  std::string text = data.dump();
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 2)) text.replace(at, 2, "<\\/");
  std::string page = page::kPage;
  const auto put = [&page](const std::string& mark, const std::string& value) {
    const std::size_t at = page.find(mark);
    if (at == std::string::npos) bad("viewer page template lacks " + mark);
    page.replace(at, mark.size(), value);
  };
  put("@@THREE@@", script("three.min.js"));
  put("@@ORBIT@@", script("examples/js/controls/OrbitControls.js"));
  put("@@DATA@@", text);
  put("@@TITLE@@", "ompl_ddp: " + data.at("scene").at("name").get<std::string>());
  util::writeFileAtomically(file, page);
}

}  // namespace ompl_ddp::view

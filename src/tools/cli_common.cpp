#include "cli.h"

#include <sstream>

#include "ompl_ddp/scene/random_scenes.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/parse.h"
#include "ompl_ddp/util/shell.h"

namespace ompl_ddp::cli {

geometry::Pose parseQueryPose(const scene::Scene& scene, const std::string& text, const std::string& flag) {
  geometry::Pose pose;
  try {
    pose = geometry::parsePose(text, scene.default_orientation);
  } catch (const std::invalid_argument& e) {
    throw UsageError(flag + ": " + e.what());
  }
  const std::string where = util::format("(%.4g, %.4g, %.4g)", pose.position.x(), pose.position.y(), pose.position.z());
  if (!scene.inWorkspace(pose.position)) {
    const std::string box = util::format("[%.4g, %.4g] x [%.4g, %.4g] x [%.4g, %.4g]", scene.workspace_min.x(),
                                         scene.workspace_max.x(), scene.workspace_min.y(), scene.workspace_max.y(),
                                         scene.workspace_min.z(), scene.workspace_max.z());
    throw UsageError(flag + " " + where + " is outside the workspace of scene '" + scene.name + "' " + box);
  }
  const scene::CollisionWorld world(scene);
  const auto d = world.clearance(pose.position);
  if (d.distance <= 0) {
    throw UsageError(flag + " " + where + " is inside obstacle " + std::to_string(d.obstacle) + " of scene '" + scene.name +
                     "' (clearance " + std::to_string(d.distance) + " m)");
  }
  return pose;
}

namespace {

CLI::Validator numberWhere(bool (*ok)(double, double, double), double lo, double hi, const std::string& rule) {
  return CLI::Validator(
      [ok, lo, hi, rule](std::string& text) -> std::string {
        const std::optional<double> v = util::parseReal(text);
        return v && ok(*v, lo, hi) ? std::string() : "must be " + rule + ", got " + text;
      },
      rule);
}

}  // namespace

CLI::Validator positiveNumber() {
  return numberWhere([](double v, double, double) { return v > 0; }, 0, 0, "> 0");
}

CLI::Validator nonNegativeNumber() {
  return numberWhere([](double v, double, double) { return v >= 0; }, 0, 0, ">= 0");
}

CLI::Validator numberIn(double lo, double hi) {
  return numberWhere([](double v, double a, double b) { return v >= a && v <= b; }, lo, hi,
                     util::format("in [%g, %g]", lo, hi));
}

void QueryFlags::add(CLI::App& cmd, const std::string& start_help, const std::string& goal_help) {
  CLI::Option* s = cmd.add_option("--start", start, start_help);
  CLI::Option* g = cmd.add_option("--goal", goal, goal_help);
  cmd.add_option("--query", query, "Use the scene's named query instead of --start/--goal")->excludes(s)->excludes(g);
}

std::string commandLine(const CLI::App& cmd) {
  std::string out = "build/ddp " + cmd.get_name();
  for (const CLI::Option* o : cmd.get_options()) {
    if (o->count() == 0 || o->get_name() == "--help") continue;
    out += " " + o->get_name();
    if (o->get_expected_max() == 0) continue;  // a flag: no value
    std::string value;
    for (const auto& r : o->results()) value += (value.empty() ? "" : ",") + r;
    out += (value.rfind('-', 0) == 0 ? "=" : " ") + util::quoteIfNeeded(value);  // "--x=-0.1": not read as a flag
  }
  return out;
}

std::pair<geometry::Pose, geometry::Pose> resolveQuery(const scene::Scene& scene, const QueryFlags& flags) {
  if (flags.query.empty()) {
    if (flags.start.empty() || flags.goal.empty()) throw UsageError("--start and --goal are required (or --query NAME)");
    return {parseQueryPose(scene, flags.start, "--start"), parseQueryPose(scene, flags.goal, "--goal")};
  }
  try {
    const scene::Query& q = scene.query(flags.query);
    return {q.start, q.goal};
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--query: ") + e.what());
  }
}

std::vector<scene::Scene> sceneList(const std::string& list, std::uint64_t seed, const std::string& flag) {
  std::vector<scene::Scene> scenes;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int count = 0;
    try {
      count = scene::randomSceneCount(item);
    } catch (const std::invalid_argument& e) {
      throw UsageError(flag + ": " + e.what());
    }
    if (count > 0) {
      for (auto& s : scene::randomScenes(count, seed)) scenes.push_back(std::move(s));
    } else if (!item.empty()) {
      scenes.push_back(scene::loadScene(item));
    }
  }
  if (scenes.empty()) throw UsageError(flag + ": no scene in \"" + list + "\"");
  return scenes;
}

}  // namespace ompl_ddp::cli

#include "ompl_ddp/scene/scene_json.h"

#include <stdexcept>

#include "ompl_ddp/util/json.h"

namespace ompl_ddp::scene {

using nlohmann::json;

json obstacleJson(const Obstacle& obstacle) {
  if (const auto* b = std::get_if<Box>(&obstacle)) return {{"type", "box"}, {"min", b->min}, {"max", b->max}};
  if (const auto* sp = std::get_if<Sphere>(&obstacle)) return {{"type", "sphere"}, {"center", sp->center}, {"radius", sp->radius}};
  // Files are referenced, not copied; "bounds" lets a figure draw them without reading the file.
  const Box b = bounds(obstacle);
  const json box = {{"min", b.min}, {"max", b.max}};
  if (const auto* m = std::get_if<Mesh>(&obstacle)) {
    return {{"type", "mesh"},     {"file", m->path},         {"position", m->position},
            {"orientation", m->orientation}, {"scale", m->scale}, {"triangles", m->geometry->triangles.size()},
            {"closed", m->geometry->closed}, {"bounds", box}};
  }
  const auto& o = std::get<Octomap>(obstacle);
  return {{"type", "octomap"}, {"file", o.path}, {"position", o.position}, {"resolution", o.map->resolution},
          {"cells", o.map->cells.size()}, {"bounds", box}};
}

json sceneJson(const Scene& s) {
  json obstacles = json::array();
  for (const auto& ob : s.obstacles) obstacles.push_back(obstacleJson(ob));
  return {{"name", s.name},
          {"source", s.source},
          {"geometry_hash", formatHash(s.geometryHash())},
          {"workspace", {{"min", s.workspace_min}, {"max", s.workspace_max}}},
          {"end_effector_radius", s.end_effector_radius},
          {"default_orientation", s.default_orientation},
          {"obstacles", obstacles}};
}

Scene sceneFromJson(const json& j) {
  Scene s;
  s.name = j.at("name").get<std::string>();
  s.source = j.at("source").get<std::string>();
  j.at("workspace").at("min").get_to(s.workspace_min);
  j.at("workspace").at("max").get_to(s.workspace_max);
  s.end_effector_radius = j.at("end_effector_radius").get<double>();
  j.at("default_orientation").get_to(s.default_orientation);
  for (const auto& ob : j.at("obstacles")) {
    const std::string type = ob.at("type").get<std::string>();
    if (type == "box") {
      s.obstacles.emplace_back(Box{ob.at("min").get<Eigen::Vector3d>(), ob.at("max").get<Eigen::Vector3d>()});
    } else if (type == "sphere") {
      s.obstacles.emplace_back(Sphere{ob.at("center").get<Eigen::Vector3d>(), ob.at("radius").get<double>()});
    } else if (type == "mesh") {
      Mesh m;
      m.file = m.path = ob.at("file").get<std::string>();
      ob.at("position").get_to(m.position);
      ob.at("orientation").get_to(m.orientation);
      ob.at("scale").get_to(m.scale);
      m.geometry = readMeshFile(m.path, m.position, m.orientation, m.scale);
      s.obstacles.emplace_back(m);
    } else if (type == "octomap") {
      Octomap o;
      o.file = o.path = ob.at("file").get<std::string>();
      ob.at("position").get_to(o.position);
      o.map = readOctomapFile(o.path, o.position);
      s.obstacles.emplace_back(o);
    } else {
      throw std::runtime_error("obstacle type \"" + type + "\" is not box, sphere, mesh or octomap");
    }
  }
  return s;
}

void to_json(nlohmann::json& j, RewardType type) { j = toString(type); }

void from_json(const nlohmann::json& j, RewardType& type) { type = rewardTypeFromString(j.get<std::string>()); }

}  // namespace ompl_ddp::scene

// A scene as JSON, for the data files of the reports: its name, source file, geometry hash,
// workspace, end-effector radius, default orientation and obstacles (positions in metres,
// quaternions [x, y, z, w]). The YAML scene file (scene.h) stays the one way to write scenes.
#pragma once

#include <nlohmann/json.hpp>

#include "ompl_ddp/scene/reward.h"
#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::scene {

/// {"type": "box", "min", "max"}, {"type": "sphere", "center", "radius"}, {"type": "mesh",
/// "file", "position", "orientation", "scale", "triangles", "closed", "bounds"} or {"type":
/// "octomap", "file", "position", "resolution", "cells", "bounds"} (files by the path opened).
nlohmann::json obstacleJson(const Obstacle& obstacle);

/// Everything but the queries (which each report writes in its own form).
nlohmann::json sceneJson(const Scene& scene);
/// The scene of sceneJson (no queries). Throws nlohmann::json::exception for a missing field,
/// std::runtime_error for an unknown obstacle type, SceneError for an unreadable mesh or octomap
/// file (read again from its path); the scene is not validated.
Scene sceneFromJson(const nlohmann::json& j);

/// "dense" or "sparse"; reading another name throws std::invalid_argument.
void to_json(nlohmann::json& j, RewardType type);
void from_json(const nlohmann::json& j, RewardType& type);

}  // namespace ompl_ddp::scene

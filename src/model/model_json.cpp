#include "ompl_ddp/model/model_json.h"

#include <string>

#include "ompl_ddp/model/trainer.h"
#include "ompl_ddp/scene/scene_json.h"

namespace ompl_ddp::model {

void to_json(nlohmann::json& j, Architecture value) { j = toString(value); }
void from_json(const nlohmann::json& j, Architecture& value) { value = architectureFromString(j.get<std::string>()); }
void to_json(nlohmann::json& j, Prediction value) { j = toString(value); }
void from_json(const nlohmann::json& j, Prediction& value) { value = predictionFromString(j.get<std::string>()); }
void to_json(nlohmann::json& j, LossWeighting value) { j = toString(value); }
void from_json(const nlohmann::json& j, LossWeighting& value) { value = lossWeightingFromString(j.get<std::string>()); }
void to_json(nlohmann::json& j, OrientationMode value) { j = toString(value); }
void from_json(const nlohmann::json& j, OrientationMode& value) { value = orientationModeFromString(j.get<std::string>()); }

void to_json(nlohmann::json& j, SceneInput value) { j = toString(value); }
void from_json(const nlohmann::json& j, SceneInput& value) { value = sceneInputFromString(j.get<std::string>()); }

void to_json(nlohmann::json& j, const TrainedScene& value) {
  j = {{"name", value.name}, {"geometry_hash", scene::formatHash(value.geometry_hash)}, {"scope", toString(value.scope)}};
}

void from_json(const nlohmann::json& j, TrainedScene& value) {
  value.name = j.at("name").get<std::string>();
  const std::string hash = j.at("geometry_hash").get<std::string>();
  std::size_t used = 0;
  value.geometry_hash = std::stoull(hash, &used, 16);
  if (used != hash.size()) throw std::invalid_argument("geometry_hash \"" + hash + "\" is not a hexadecimal number");
  value.scope = modelScopeFromString(j.value("scope", "scene"));  // absent before the key: one scene
}

std::vector<std::string> differencesFromRecipe(const ModelInfo& info) {
  NetworkConfig recipe_network;
  recipe_network.state_dim = info.network.state_dim;  // follows from the orientation mode
  const nlohmann::json model = {{"network", info.network}, {"train", info.train}, {"orientation", info.orientation}};
  const nlohmann::json recipe = {{"network", recipe_network}, {"train", TrainConfig{}}, {"orientation", TrainOptions{}.orientation}};
  std::vector<std::string> out;
  const auto differ = [&](const std::string& key, const nlohmann::json& have, const nlohmann::json& want) {
    if (have != want) out.push_back(key + " " + have.dump() + " (recipe: " + want.dump() + ")");
  };
  differ("orientation", model["orientation"], recipe["orientation"]);
  for (const char* part : {"network", "train"}) {
    for (const auto& [key, want] : recipe[part].items()) differ(key, model[part][key], want);
  }
  return out;
}

}  // namespace ompl_ddp::model

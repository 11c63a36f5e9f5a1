// What a checkpoint says about itself, as JSON: one field list per value type (util/json.h),
// the layout of every checkpoint's meta.json "info". Enums are written by name. A key that a
// nested config lacks takes today's default; every checkpoint in models/ has every key whose
// default is not "off", so none of them is read with another value than it was trained with.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ompl_ddp/model/model.h"
#include "ompl_ddp/scene/scene_json.h"
#include "ompl_ddp/util/json.h"

namespace ompl_ddp::model {

/// Names as toString; reading an unknown name throws std::invalid_argument listing the known.
void to_json(nlohmann::json& j, Architecture value);
void from_json(const nlohmann::json& j, Architecture& value);
void to_json(nlohmann::json& j, Prediction value);
void from_json(const nlohmann::json& j, Prediction& value);
void to_json(nlohmann::json& j, LossWeighting value);
void from_json(const nlohmann::json& j, LossWeighting& value);
void to_json(nlohmann::json& j, OrientationMode value);
void from_json(const nlohmann::json& j, OrientationMode& value);
/// {"name", "geometry_hash"}, the hash as scene::formatHash writes it ("0x" and 16 hex digits).
void to_json(nlohmann::json& j, const TrainedScene& value);
void from_json(const nlohmann::json& j, TrainedScene& value);

void to_json(nlohmann::json& j, SceneInput value);
void from_json(const nlohmann::json& j, SceneInput& value);

OMPL_DDP_JSON_FIELDS(NetworkConfig, architecture, state_dim, base_dim, dim_mults, blocks, kernel, groups, mask_channel, scene_input,
                     scene_resolution, scene_distance_scale, end_input)
OMPL_DDP_JSON_FIELDS(TrainConfig, diffusion_steps, batch, learning_rate, cosine_lr, ema_decay, cond_dropout, prediction,
                     loss_weighting, min_snr_gamma, inpaint_prob, max_inpaint, pause_both, max_free_pause,
                     max_free_pause_start, part_prob, min_part, sparse_margin, known_ends, end_weight, seed)
OMPL_DDP_JSON_REQUIRED_FIELDS(Normalizer, offset, scale)
OMPL_DDP_JSON_REQUIRED_FIELDS(ModelInfo, network, train, normalizer, reward, return_scale, train_length, orientation, scene,
                              steps, train_seconds, loss, parameters, data_file, command)

/// How a model's network, training and orientation mode differ from the code's defaults (the
/// shipped recipe): one "key value (recipe: value)" a difference, by key; empty when
/// the model was trained with the recipe. The seed counts; the run's length does not.
std::vector<std::string> differencesFromRecipe(const ModelInfo& info);

}  // namespace ompl_ddp::model

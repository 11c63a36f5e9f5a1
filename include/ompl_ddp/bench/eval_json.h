// The rows of `ddp eval` and the profile of a query as JSON, every field under its own name
// (util/json.h): their field lists, kept by the stage that writes them (`ddp eval --json`, the
// snapshot validations, `ddp plan --json`).
#pragma once

#include "ompl_ddp/planner/sampler_parameters.h"
#include "ompl_ddp/sampling/quality.h"
#include "ompl_ddp/util/json.h"

namespace ompl_ddp::sampling {

OMPL_DDP_JSON_FIELDS(EvalQuery, query, valid, valid_samples, min_clearance, model_goal_gap, model_start_gap, length, shortest,
                     time_ms)
OMPL_DDP_JSON_FIELDS(EvalRow, strategy, queries, valid, valid_fraction, mean_min_clearance, mean_goal_gap, max_goal_gap,
                     mean_model_goal_gap, mean_model_start_gap, mean_length, mean_length_ratio, mean_max_rotation_equal,
                     equal_orientation_queries, mean_extra_rotation, varied_orientation_queries, median_time_ms, mean_any_valid,
                     per_query)

OMPL_DDP_JSON_FIELDS(SampleProfile, setup_ms, network_ms, update_ms, cost_guidance_ms, steering_ms, scene_features_ms, decode_ms,
                     scoring_ms, network_passes, network_paths)

}  // namespace ompl_ddp::sampling

// The rows of `ddp eval` as JSON, every field under its own name (util/json.h): its field lists,
// kept by the stage that writes them (`ddp eval --json`, the snapshot validations).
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

}  // namespace ompl_ddp::sampling

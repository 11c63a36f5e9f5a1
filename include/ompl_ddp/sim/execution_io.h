// The simulator's options and the executor's results as files: JSON through one field list
// per type (util/json.h), and the full per-step log of a run as CSV.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "ompl_ddp/sim/controller.h"
#include "ompl_ddp/sim/executor.h"
#include "ompl_ddp/sim/frames.h"
#include "ompl_ddp/sim/kinematics.h"
#include "ompl_ddp/sim/panda_model.h"
#include "ompl_ddp/sim/render.h"
#include "ompl_ddp/util/json.h"

namespace ompl_ddp::sim {

/// The names of toString(StopReason); reading an unknown name throws std::invalid_argument.
void to_json(nlohmann::json& j, StopReason reason);
void from_json(const nlohmann::json& j, StopReason& reason);
/// "place" or "move"; reading another name throws std::invalid_argument.
void to_json(nlohmann::json& j, ReachMode mode);
void from_json(const nlohmann::json& j, ReachMode& mode);

OMPL_DDP_JSON_FIELDS(IkOptions, max_iterations, damping, max_step, position_tolerance, orientation_tolerance, posture_gain,
                     limit_margin)
OMPL_DDP_JSON_FIELDS(ImpedanceOptions, translational_stiffness, rotational_stiffness, translational_damping, rotational_damping,
                     nullspace_stiffness, nullspace_damping, dynamically_consistent_nullspace, pseudo_inverse_damping,
                     limit_torque_rate, max_torque_rate, velocity_feedforward)
OMPL_DDP_JSON_FIELDS(ReachOptions, mode, ik, joint_speed_fraction, joint_stiffness, settle_time_s, max_settle_time_s,
                     position_tolerance)
OMPL_DDP_JSON_FIELDS(ExecutorOptions, controller, reach, orientation, track_orientation, track_states, replan, speed_mps, state_rate_hz,
                     geometric_spacing_m, goal_tolerance_m, time_limit_s, final_hold_s, max_planner_failures,
                     path_decimation, record_log)
OMPL_DDP_JSON_FIELDS(PandaModelOptions, timestep, solid_obstacles, floor, joint_limit_timeconst, finger_offset,
                     offscreen_width, offscreen_height)
OMPL_DDP_JSON_FIELDS(CameraView, lookat, distance, azimuth_deg, elevation_deg)
OMPL_DDP_JSON_FIELDS(RenderOptions, width, height, camera, mark_contacts, contact_rgba)
OMPL_DDP_JSON_FIELDS(FrameOptions, count, columns, render, border_px)
OMPL_DDP_JSON_FIELDS(ReachResult, q_ik, ik_converged, position_error_m, orientation_error_rad, time_s, contact_steps)
// Every field but the per-step log (writeCsvLog). ee_min_clearance is null without obstacles
// (+inf), time_to_goal_s when the goal was not reached (NaN).
OMPL_DDP_JSON_FIELDS(ExecutionResult, reached, stop_reason, control_steps, arm_collisions, ee_collisions, ee_min_clearance,
                     replans, planner_failures, sim_time_s, wall_time_s, sim_wall_time_s, time_to_goal_s, path_length_m,
                     final_goal_distance_m, max_tracking_error_m, max_orientation_error_rad, max_turn_rad, max_joint_velocity_ratio, max_torque_ratio, state_rate_hz,
                     plan_time_ms, executed_path, reach)

/// The result's fields (above) and the derived real_time_factor and
/// simulation_real_time_factor.
nlohmann::json summaryJson(const ExecutionResult& result);
/// summaryJson(result) as text; `indent` < 0 gives one line.
std::string toJson(const ExecutionResult& result, int indent = 2);

/// Writes the full per-step log as CSV (t, q1..q7, tau1..tau7, TCP x y z qx qy qz qw, setpoint
/// x y z, contact flag, contacts, TCP clearance), atomically. Throws std::invalid_argument if
/// the result has no log (record_log was off), std::runtime_error naming the path on I/O errors.
void writeCsvLog(const std::string& path, const ExecutionResult& result);

}  // namespace ompl_ddp::sim

// The paper's closed loop for any planner (a callback): the simulated Panda starts at rest at
// the start pose, the first m states of each plan are streamed to the impedance controller as
// equilibrium poses, and it replans from the measured TCP pose until the goal or a time limit.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ompl_ddp/geometry/pose.h"
#include "ompl_ddp/sim/controller.h"
#include "ompl_ddp/sim/kinematics.h"
#include "ompl_ddp/sim/panda.h"

namespace ompl_ddp::sim {

class Simulator;

struct PlanRequest {
  geometry::Pose from;  ///< the measured TCP pose
  geometry::Pose goal;
};

struct PlanResponse {
  /// The path, from (about) `from` to the goal. Its orientations are tracked only with
  /// ExecutorOptions::track_orientation. Empty means the planner failed.
  std::vector<geometry::Pose> path;
  /// Planning time the planner reports (ms); < 0: the executor's own wall-clock measurement
  /// of the callback is used.
  double plan_time_ms{-1.0};
  /// true: state k is where the TCP should be at step k (a diffusion path: states are time
  /// steps, streamed at a fixed rate). false: a geometric path (RRT, PRM, ...), which the
  /// executor time-parameterises: resampled at constant spacing, so that the TCP moves at
  /// ExecutorOptions::speed_mps.
  bool time_indexed{true};
};

/// A planner as the executor sees it: asked for a path from the measured TCP pose to the goal
/// before the first window and after each one. Exceptions propagate out of execute().
using PlanCallback = std::function<PlanResponse(const PlanRequest&)>;

/// How the robot gets to the start pose before the task.
enum class ReachMode {
  /// IK from the home configuration, the arm placed there at rest, then a short settle.
  Place,
  /// IK from home, then a smooth joint-space motion from home to it under joint impedance
  /// control with gravity compensation, then a settle. Contacts on the way are reported.
  MoveFromHome,
};

struct ReachOptions {
  ReachMode mode{ReachMode::Place};
  IkOptions ik{};
  /// Joint motion at this fraction of each joint's velocity limit (MoveFromHome).
  double joint_speed_fraction{0.3};
  double joint_stiffness{200.0};  ///< Nm/rad, joint impedance of the move (MoveFromHome)
  double settle_time_s{0.5};      ///< settle under the Cartesian controller
  double max_settle_time_s{3.0};
  double position_tolerance{1e-3};  ///< m, of the TCP after settling
};

/// Throws std::invalid_argument naming the field.
void validate(const ReachOptions& options);

struct ReachResult {
  Vector7d q_ik{Vector7d::Zero()};  ///< the IK solution
  bool ik_converged{false};
  double position_error_m{0.0};       ///< TCP after settling
  double orientation_error_rad{0.0};  ///< TCP after settling
  double time_s{0.0};                 ///< simulated time of the move and settle
  int contact_steps{0};               ///< steps with robot-obstacle contact during the move
};

/// Brings the simulated robot to rest at `start` (position; orientation = `start`'s) starting
/// from the home configuration. Leaves `controller` holding the pose, with the IK solution as
/// its null-space posture. Throws std::runtime_error naming the pose if IK does not converge
/// or the TCP does not settle within ReachOptions::position_tolerance.
ReachResult reachStart(Simulator& sim, CartesianImpedanceController& controller, const geometry::Pose& start,
                       const ReachOptions& options = {});

struct ExecutorOptions {
  ImpedanceOptions controller{};
  ReachOptions reach{};
  /// The fixed TCP orientation of the run (start and setpoints) when track_orientation is off;
  /// the planners' orientations are then ignored.
  Eigen::Quaterniond orientation{experimentTcpOrientation()};
  /// true: the robot starts at the start pose's own orientation and the orientation setpoint
  /// follows the planned path's orientations (slerped between streamed states, as positions are
  /// interpolated), so a path that turns the hand turns it in the loop.
  bool track_orientation{false};
  int track_states{64};  ///< m: states streamed before replanning
  /// false: plan once and stream the whole path, then hold its last state.
  bool replan{true};
  double speed_mps{0.1};  ///< the TCP speed the setpoints move at (on the first plan)
  /// Rate at which states are streamed (Hz), fixed for the run; consecutive states are
  /// interpolated linearly. <= 0: chosen on the first plan as speed_mps / (mean spacing of its
  /// states), or speed_mps / geometric_spacing_m if that plan is geometric. Later diffusion
  /// paths, shorter as the goal nears, then move slower (their states are time steps).
  /// Geometric paths are always resampled at spacing speed_mps / rate, so they move at
  /// speed_mps and m of their states take as long as m diffusion states.
  double state_rate_hz{0.0};
  double geometric_spacing_m{0.005};
  double goal_tolerance_m{0.01};  ///< reached when the TCP is this close to the goal
  double time_limit_s{60.0};      ///< simulated time of the task (after reaching the start)
  /// When a streamed window ends at the path's last state, hold it this long waiting for the
  /// TCP to arrive before replanning.
  double final_hold_s{2.0};
  int max_planner_failures{3};  ///< consecutive empty paths before giving up
  int path_decimation{10};      ///< every n-th control step goes into executed_path
  bool record_log{false};       ///< keep one ExecutionLogRow per control step (for writeCsvLog)
};

/// Throws std::invalid_argument naming the field.
void validate(const ExecutorOptions& options);

/// One control step of a recorded run (ExecutorOptions::record_log).
struct ExecutionLogRow {
  double t{0.0};  ///< s since the task began
  Vector7d q{Vector7d::Zero()};    ///< joint positions (rad)
  Vector7d tau{Vector7d::Zero()};  ///< applied joint torques (Nm)
  geometry::Pose tcp;
  Eigen::Vector3d setpoint{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond setpoint_orientation{Eigen::Quaterniond::Identity()};
  int contacts{0};  ///< robot-obstacle contacts in this step
  double ee_clearance{0.0};  ///< m, of the TCP sphere; +inf without obstacles
};

/// Why a run ended; the names (toString) are those of the JSON and CSV files.
enum class StopReason {
  None,           ///< "": not ended (a default result)
  Reached,        ///< "reached": the TCP came within goal_tolerance_m of the goal
  TimeLimit,      ///< "time_limit": time_limit_s of simulated time passed
  PlannerFailed,  ///< "planner_failed": max_planner_failures empty paths in a row
  PathDone,       ///< "path_done": without replanning, the path was streamed to its end
  /// "stalled" and "plan_budget": the planner callback stopped planning because the robot had
  /// stopped moving or after its budget of plans (set by run::runClosedLoop for
  /// run::RunPlanner, which ends a run through empty paths).
  Stalled,
  PlanBudget,
  Error,  ///< "error": the run could not be executed (run::ClosedLoopRun::error)
};
const char* toString(StopReason reason);

struct ExecutionResult {
  bool reached{false};
  StopReason stop_reason{StopReason::None};
  int control_steps{0};
  int arm_collisions{0};  ///< control steps with any robot geom touching an obstacle
  int ee_collisions{0};   ///< control steps with the TCP sphere in collision
  double ee_min_clearance{0.0};  ///< m; +inf without obstacles
  int replans{0};       ///< plans after the first
  int planner_failures{0};
  double sim_time_s{0.0};   ///< simulated time of the task
  double wall_time_s{0.0};  ///< wall time of the task, planning included
  double sim_wall_time_s{0.0};  ///< wall time spent simulating and controlling only
  /// Simulated time until the goal was reached; NaN if it was not.
  double time_to_goal_s{std::numeric_limits<double>::quiet_NaN()};
  double path_length_m{0.0};    ///< length of the executed TCP path (every control step)
  double final_goal_distance_m{0.0};
  double max_tracking_error_m{0.0};  ///< largest |setpoint - TCP| during the task
  double max_orientation_error_rad{0.0};  ///< largest angle between TCP and orientation setpoint
  double max_turn_rad{0.0};  ///< largest angle of the TCP from its orientation when the task began
  double max_joint_velocity_ratio{0.0};  ///< largest |dq_i| / velocity limit_i
  double max_torque_ratio{0.0};          ///< largest |tau_i| / torque limit_i
  double state_rate_hz{0.0};             ///< the streaming rate used
  std::vector<double> plan_time_ms;      ///< one per plan
  std::vector<Eigen::Vector3d> executed_path;  ///< TCP positions every path_decimation steps
  ReachResult reach{};
  std::vector<ExecutionLogRow> log;  ///< if ExecutorOptions::record_log

  /// Simulated time / wall time of the whole task, planning included.
  double realTimeFactor() const { return wall_time_s > 0 ? sim_time_s / wall_time_s : 0.0; }
  /// Simulated time / wall time of simulation and control alone.
  double simulationRealTimeFactor() const { return sim_wall_time_s > 0 ? sim_time_s / sim_wall_time_s : 0.0; }
};

/// Runs the task start -> goal with `planner` on `sim`: reachStart (from the ready pose, at
/// rest, orientation = ExecutorOptions::orientation, or `start`'s with track_orientation), then plan, stream, replan until reached
/// or out of time. Exceptions from the planner propagate. Throws std::invalid_argument for bad
/// options or non-finite poses, std::runtime_error if the start cannot be reached, and
/// SimulationError if the simulation diverges.
ExecutionResult execute(Simulator& sim, const PlanCallback& planner, const geometry::Pose& start, const geometry::Pose& goal,
                        const ExecutorOptions& options = {});

}  // namespace ompl_ddp::sim

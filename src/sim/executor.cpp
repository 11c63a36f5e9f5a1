#include "ompl_ddp/sim/executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/sim/simulator.h"

namespace ompl_ddp::sim {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void requireFinite(const geometry::Pose& pose, const char* what) {
  if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite())
    throw std::invalid_argument(std::string(what) + " pose is not finite: " + geometry::formatPose(pose));
}

// Fifth-order smooth step with zero velocity and acceleration at both ends.
double smoothStep(double s) { return s * s * s * (10.0 + s * (-15.0 + 6.0 * s)); }
double smoothStepRate(double s) { return 30.0 * s * s * (1.0 - s) * (1.0 - s); }

}  // namespace

const char* toString(StopReason reason) {
  switch (reason) {
    case StopReason::None: return "";
    case StopReason::Reached: return "reached";
    case StopReason::TimeLimit: return "time_limit";
    case StopReason::PlannerFailed: return "planner_failed";
    case StopReason::PathDone: return "path_done";
    case StopReason::Stalled: return "stalled";
    case StopReason::PlanBudget: return "plan_budget";
    case StopReason::Error: return "error";
  }
  return "?";
}

// ------------------------------------------------------------------------------ reaching the start

void validate(const ReachOptions& o) {
  auto check = [](bool ok, const char* name, double v, const char* rule) {
    if (!ok) throw std::invalid_argument(std::string("ReachOptions: ") + name + " = " + std::to_string(v) + " " + rule);
  };
  check(o.joint_speed_fraction > 0.0 && o.joint_speed_fraction <= 1.0, "joint_speed_fraction", o.joint_speed_fraction,
        "must be in (0, 1]");
  check(o.joint_stiffness > 0.0 && std::isfinite(o.joint_stiffness), "joint_stiffness", o.joint_stiffness, "must be > 0");
  check(o.settle_time_s >= 0.0, "settle_time_s", o.settle_time_s, "must be >= 0");
  check(o.max_settle_time_s >= o.settle_time_s, "max_settle_time_s", o.max_settle_time_s, "must be >= settle_time_s");
  check(o.position_tolerance > 0.0, "position_tolerance", o.position_tolerance, "must be > 0");
}

ReachResult reachStart(Simulator& sim, CartesianImpedanceController& controller, const geometry::Pose& start,
                       const ReachOptions& options) {
  validate(options);
  requireFinite(start, "start");
  const Vector7d home = pandaHomeConfiguration();
  const IkResult ik = solvePandaIk(start, home, options.ik);
  if (!ik.converged)
    throw std::runtime_error("reachStart: no IK solution for start pose " + geometry::formatPose(start) +
                             " (best: position error " + std::to_string(ik.position_error) + " m, orientation error " +
                             std::to_string(ik.orientation_error) + " rad)");
  ReachResult result{ik.q, true, 0.0, 0.0, 0.0, 0};
  const double t_begin = sim.time();

  if (options.mode == ReachMode::Place) {
    sim.setState(ik.q);
  } else {
    sim.setState(home);
    // Duration: the slowest joint at joint_speed_fraction of its limit; a quintic profile
    // peaks at 1.875 times the mean speed, which the duration accounts for.
    const Vector7d delta = ik.q - home;
    double duration = 0.5;
    for (int i = 0; i < kPandaDof; ++i)
      duration = std::max(duration, 1.875 * std::abs(delta[i]) / (options.joint_speed_fraction * kJointVelocityLimit[i]));
    const double dt = sim.timestep();
    const int steps = static_cast<int>(std::ceil(duration / dt));
    for (int k = 1; k <= steps; ++k) {
      const double s = std::min(1.0, (k - 1) * dt / duration);
      const Vector7d q_d = home + smoothStep(s) * delta;
      const Vector7d dq_d = smoothStepRate(s) / duration * delta;
      // Damping critical per joint for its own inertia M_ii: a single 2 sqrt(K) would be far
      // too much for the light wrist joints at a 1 ms step.
      const Vector7d m_diag = sim.massMatrix().diagonal();
      const Vector7d damping = (4.0 * options.joint_stiffness * m_diag).cwiseSqrt();
      const Vector7d tau = options.joint_stiffness * (q_d - sim.jointPositions()) +
                           damping.cwiseProduct(dq_d - sim.jointVelocities()) + sim.biasForces();
      sim.step(tau);
      if (sim.obstacleContacts() > 0) ++result.contact_steps;
    }
  }

  controller.reset(sim);
  controller.setEquilibrium(start);
  controller.setNullspacePosture(ik.q);
  const double dt = sim.timestep();
  double settled = 0.0;
  for (double t = 0.0; t < options.max_settle_time_s; t += dt) {
    sim.step(controller.torque(sim));
    if (sim.obstacleContacts() > 0) ++result.contact_steps;
    const double error = (sim.tcpPose().position - start.position).norm();
    settled = (error < options.position_tolerance && sim.jointVelocities().cwiseAbs().maxCoeff() < 1e-2) ? settled + dt : 0.0;
    if (t >= options.settle_time_s && settled >= 0.1) break;
  }
  const geometry::Pose pose = sim.tcpPose();
  result.position_error_m = (pose.position - start.position).norm();
  result.orientation_error_rad = geometry::rotationAngle(pose.orientation, start.orientation);
  result.time_s = sim.time() - t_begin;
  if (result.position_error_m > options.position_tolerance)
    throw std::runtime_error("reachStart: TCP settled " + std::to_string(result.position_error_m) + " m from start pose " +
                             geometry::formatPose(start) + " (tolerance " + std::to_string(options.position_tolerance) +
                             " m)");
  return result;
}

// ------------------------------------------------------------------------------ the task

void validate(const ExecutorOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(std::string("ExecutorOptions: ") + name + " = " + std::to_string(v) + " must be > 0");
  };
  validate(o.controller);
  validate(o.reach);
  if (o.track_states < 1)
    throw std::invalid_argument("ExecutorOptions: track_states = " + std::to_string(o.track_states) + " must be >= 1");
  positive(o.speed_mps, "speed_mps");
  positive(o.geometric_spacing_m, "geometric_spacing_m");
  positive(o.goal_tolerance_m, "goal_tolerance_m");
  positive(o.time_limit_s, "time_limit_s");
  if (!std::isfinite(o.state_rate_hz))
    throw std::invalid_argument("ExecutorOptions: state_rate_hz is not finite");
  if (!(o.final_hold_s >= 0.0))
    throw std::invalid_argument("ExecutorOptions: final_hold_s = " + std::to_string(o.final_hold_s) + " must be >= 0");
  if (o.max_planner_failures < 1)
    throw std::invalid_argument("ExecutorOptions: max_planner_failures = " + std::to_string(o.max_planner_failures) +
                                " must be >= 1");
  if (o.path_decimation < 1)
    throw std::invalid_argument("ExecutorOptions: path_decimation = " + std::to_string(o.path_decimation) +
                                " must be >= 1");
  if (std::abs(o.orientation.norm() - 1.0) > 1e-6)
    throw std::invalid_argument("ExecutorOptions: orientation is not a unit quaternion (norm " +
                                std::to_string(o.orientation.norm()) + ")");
}

namespace {

// One run of the loop; holds the state the control steps share.
class Run {
public:
  Run(Simulator& sim, const PlanCallback& planner, const geometry::Pose& goal, const ExecutorOptions& options)
      : sim_(sim),
        planner_(planner),
        goal_(goal),
        options_(options),
        controller_(options.controller),
        state_rate_hz_(options.state_rate_hz) {}

  ExecutionResult run(const geometry::Pose& start) {
    const Eigen::Quaterniond orientation = options_.track_orientation ? start.orientation : options_.orientation;
    result_.reach = reachStart(sim_, controller_, geometry::Pose(start.position, orientation), options_.reach);
    t0_ = sim_.time();
    const Clock::time_point wall0 = Clock::now();
    setpoint_ = controller_.equilibrium().position;
    setpoint_orientation_ = controller_.equilibrium().orientation;
    initial_orientation_ = sim_.tcpPose().orientation;
    previous_tcp_ = sim_.tcpPose().position;
    result_.ee_min_clearance = sim_.tcpClearance();
    result_.executed_path.push_back(previous_tcp_);
    if ((previous_tcp_ - goal_.position).norm() < options_.goal_tolerance_m) finish(StopReason::Reached);

    int plans = 0;
    int failures = 0;
    while (!stopped()) {
      const PlanRequest request{sim_.tcpPose(), goal_};
      const Clock::time_point plan0 = Clock::now();
      const PlanResponse response = planner_(request);
      const double plan_wall_ms = 1e3 * secondsSince(plan0);
      result_.plan_time_ms.push_back(response.plan_time_ms >= 0.0 ? response.plan_time_ms : plan_wall_ms);
      if (plans++ > 0) ++result_.replans;

      bool finite = !response.path.empty();
      for (const geometry::Pose& p : response.path) finite = finite && p.position.allFinite();
      if (!finite) {
        ++result_.planner_failures;
        if (++failures >= options_.max_planner_failures) {
          finish(StopReason::PlannerFailed);
          break;
        }
        hold(0.1);  // the robot waits at its setpoint before asking again
        continue;
      }
      failures = 0;
      track(response.path, response.time_indexed);
    }
    result_.wall_time_s = secondsSince(wall0);
    result_.sim_time_s = sim_.time() - t0_;
    result_.final_goal_distance_m = (sim_.tcpPose().position - goal_.position).norm();
    result_.state_rate_hz = state_rate_hz_;
    return std::move(result_);
  }

private:
  void finish(StopReason reason) {
    if (!stopped()) result_.stop_reason = reason;
  }

  bool stopped() const { return result_.stop_reason != StopReason::None; }

  // Streams (part of) a path: returns when the window is done or the run stopped.
  void track(geometry::Path path, bool time_indexed) {
    // The streaming rate is fixed for the whole run: given, or chosen on the first plan so
    // that the TCP moves at speed_mps along it. Later (shorter) diffusion paths then move
    // slower, as their states are time steps; geometric paths are resampled at the spacing
    // that keeps speed_mps at that rate, so m of their states take as long as m diffusion
    // states.
    if (state_rate_hz_ <= 0.0) {
      double spacing = options_.geometric_spacing_m;
      if (time_indexed && path.size() > 1) spacing = geometry::pathLength(path) / static_cast<double>(path.size() - 1);
      state_rate_hz_ = std::clamp(options_.speed_mps / std::max(spacing, 1e-9), 0.1, 1.0 / sim_.timestep());
    }
    if (!time_indexed) path = geometry::resampleAtSpacing(path, options_.speed_mps / state_rate_hz_);
    const int n = static_cast<int>(path.size());
    const double period = 1.0 / state_rate_hz_;

    const int last = options_.replan ? std::min(options_.track_states, n - 1) : n - 1;
    // Enter the new path at its state nearest the current setpoint: the path starts at the
    // measured TCP, which lags the setpoint by D v / K, and going back there would brake.
    int entry = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= last; ++k) {
      const double d = (path[k].position - setpoint_).norm();
      if (d < best) {
        best = d;
        entry = k;
      }
    }
    geometry::Path window{geometry::Pose(setpoint_, setpoint_orientation_)};
    for (int k = std::min(entry + 1, last); k <= last; ++k) window.push_back(path[k]);
    if (!options_.track_orientation)
      for (geometry::Pose& p : window) p.orientation = setpoint_orientation_;

    stream(window, period);
    if (stopped()) return;
    const bool at_path_end = last == n - 1;
    if (at_path_end || !options_.replan) {
      // Wait for the TCP to catch up with the last state before replanning (or giving up).
      hold(options_.final_hold_s);
      if (!options_.replan) finish(StopReason::PathDone);
    }
  }

  void stream(const geometry::Path& window, double period) {
    const Clock::time_point wall0 = Clock::now();
    const double dt = sim_.timestep();
    const double duration = period * static_cast<double>(window.size() - 1);
    const int steps = static_cast<int>(std::ceil(duration / dt - 1e-9));
    for (int k = 1; k <= steps && !stopped(); ++k) {
      const double t = std::min(duration, k * dt);
      const std::size_t j = std::min(window.size() - 2, static_cast<std::size_t>(t / period));
      const double u = std::clamp(t / period - static_cast<double>(j), 0.0, 1.0);
      const Eigen::Vector3d& a = window[j].position;
      const Eigen::Vector3d& b = window[j + 1].position;
      controlStep(a + u * (b - a), (b - a) / period, window[j].orientation.slerp(u, window[j + 1].orientation));
    }
    result_.sim_wall_time_s += secondsSince(wall0);
  }

  void hold(double seconds) {
    const Clock::time_point wall0 = Clock::now();
    const int steps = static_cast<int>(std::ceil(seconds / sim_.timestep() - 1e-9));
    for (int k = 0; k < steps && !stopped(); ++k) controlStep(setpoint_, Eigen::Vector3d::Zero(), setpoint_orientation_);
    result_.sim_wall_time_s += secondsSince(wall0);
  }

  void controlStep(const Eigen::Vector3d& setpoint, const Eigen::Vector3d& velocity, const Eigen::Quaterniond& orientation) {
    setpoint_ = setpoint;
    setpoint_orientation_ = orientation;
    controller_.setEquilibriumPosition(setpoint, velocity);
    if (options_.track_orientation) controller_.setEquilibriumOrientation(orientation);
    sim_.step(controller_.torque(sim_));
    ++result_.control_steps;

    const geometry::Pose tcp_pose = sim_.tcpPose();
    const Eigen::Vector3d tcp = tcp_pose.position;
    result_.max_orientation_error_rad =
        std::max(result_.max_orientation_error_rad, geometry::rotationAngle(tcp_pose.orientation, controller_.equilibrium().orientation));
    result_.max_turn_rad = std::max(result_.max_turn_rad, geometry::rotationAngle(tcp_pose.orientation, initial_orientation_));
    const int contacts = sim_.obstacleContacts();
    const double clearance = sim_.tcpClearance();
    if (contacts > 0) ++result_.arm_collisions;
    if (clearance <= 0.0) ++result_.ee_collisions;
    result_.ee_min_clearance = std::min(result_.ee_min_clearance, clearance);
    result_.path_length_m += (tcp - previous_tcp_).norm();
    previous_tcp_ = tcp;
    result_.max_tracking_error_m = std::max(result_.max_tracking_error_m, (setpoint - tcp).norm());
    const Vector7d dq = sim_.jointVelocities();
    const Vector7d& tau = sim_.appliedTorque();
    for (int i = 0; i < kPandaDof; ++i) {
      result_.max_joint_velocity_ratio = std::max(result_.max_joint_velocity_ratio, std::abs(dq[i]) / kJointVelocityLimit[i]);
      result_.max_torque_ratio = std::max(result_.max_torque_ratio, std::abs(tau[i]) / kJointTorqueLimit[i]);
    }
    if (result_.control_steps % options_.path_decimation == 0) result_.executed_path.push_back(tcp);
    if (options_.record_log)
      result_.log.push_back(
          {sim_.time() - t0_, sim_.jointPositions(), tau, tcp_pose, setpoint, controller_.equilibrium().orientation, contacts, clearance});

    const double t = sim_.time() - t0_;
    if ((tcp - goal_.position).norm() < options_.goal_tolerance_m) {
      result_.reached = true;
      result_.time_to_goal_s = t;
      if (result_.control_steps % options_.path_decimation != 0) result_.executed_path.push_back(tcp);
      finish(StopReason::Reached);
    } else if (t >= options_.time_limit_s) {
      finish(StopReason::TimeLimit);
    }
  }

  Simulator& sim_;
  const PlanCallback& planner_;
  geometry::Pose goal_;
  const ExecutorOptions& options_;
  CartesianImpedanceController controller_;
  ExecutionResult result_;
  double t0_{0.0};
  double state_rate_hz_{0.0};
  Eigen::Vector3d setpoint_{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond setpoint_orientation_{Eigen::Quaterniond::Identity()};
  Eigen::Quaterniond initial_orientation_{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d previous_tcp_{Eigen::Vector3d::Zero()};
};

}  // namespace

ExecutionResult execute(Simulator& sim, const PlanCallback& planner, const geometry::Pose& start, const geometry::Pose& goal,
                        const ExecutorOptions& options) {
  validate(options);
  requireFinite(start, "start");
  requireFinite(goal, "goal");
  if (!planner) throw std::invalid_argument("execute: empty planner callback");
  Run run(sim, planner, goal, options);
  return run.run(start);
}

}  // namespace ompl_ddp::sim

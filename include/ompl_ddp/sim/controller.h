// Cartesian impedance control of the Panda at 1 kHz, after Franka's example controller and as
// the paper tracks its paths: a spring-damper pulls the TCP to an equilibrium pose, a null-space
// term holds the redundant joint near a posture, Coriolis and gravity are compensated.
#pragma once

#include "ompl_ddp/geometry/pose.h"
#include "ompl_ddp/sim/panda.h"

namespace ompl_ddp::sim {

class Simulator;

/// Every gain of the controller. Damping values <= 0 mean "critical for a unit mass",
/// 2 sqrt(K), which is what Franka's example controller uses.
struct ImpedanceOptions {
  double translational_stiffness{200.0};  ///< N/m
  double rotational_stiffness{10.0};      ///< Nm/rad
  double translational_damping{0.0};      ///< Ns/m; <= 0: 2 sqrt(translational_stiffness)
  double rotational_damping{0.0};         ///< Nms/rad; <= 0: 2 sqrt(rotational_stiffness)
  double nullspace_stiffness{0.5};        ///< Nm/rad
  double nullspace_damping{0.0};          ///< Nms/rad; <= 0: 2 sqrt(nullspace_stiffness)
  /// Null-space projector: false = I - J^T (J^T)^+ with the pseudo-inverse, as Franka's
  /// example; true = the dynamically consistent I - J^T (Lambda J M^-1).
  bool dynamically_consistent_nullspace{false};
  /// Damping lambda of the pseudo-inverse (J J^T + lambda^2 I)^-1, against singularities.
  double pseudo_inverse_damping{1e-3};
  /// Limit the change of torque per step to max_torque_rate * dt, as the real robot does.
  bool limit_torque_rate{true};
  double max_torque_rate{kJointTorqueRateLimit};  ///< Nm/s
  /// Add D * v_desired to the damping term (the setpoint's velocity, when the caller gives
  /// one). Franka's example does not: its setpoint is an equilibrium pose, so the TCP lags
  /// behind a moving setpoint by about D v / K.
  bool velocity_feedforward{false};
};

/// Throws std::invalid_argument naming the field if a gain is negative or not finite.
void validate(const ImpedanceOptions& options);

class CartesianImpedanceController {
public:
  explicit CartesianImpedanceController(const ImpedanceOptions& options = {});

  /// Starts from the robot's current state: the equilibrium becomes the current TCP pose, the
  /// null-space posture the current joints, and the previous torque (for the rate limit) the
  /// torque that holds the arm still, g(q).
  void reset(const Simulator& sim);

  void setEquilibrium(const geometry::Pose& pose);
  /// Moves the equilibrium orientation (normalised); the position setpoint is held as it is.
  void setEquilibriumOrientation(const Eigen::Quaterniond& orientation);
  /// Moves the equilibrium position; the orientation setpoint is held as it is.
  void setEquilibriumPosition(const Eigen::Vector3d& position,
                              const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());
  void setNullspacePosture(const Vector7d& q) { q_nullspace_ = q; }

  /// tau = J^T (K e - D (xdot - xdot_d)) + N (k_n (q_n - q) - d_n dq) + C dq + g, clamped to
  /// the rate limit and the Panda's torque limits. Call once per simulator step.
  Vector7d torque(const Simulator& sim);

  const geometry::Pose& equilibrium() const { return equilibrium_; }
  const ImpedanceOptions& options() const { return options_; }
  /// Pose error [position; rotation vector] of the last torque() call, world frame.
  const Eigen::Matrix<double, 6, 1>& lastError() const { return last_error_; }

private:
  ImpedanceOptions options_;
  Eigen::Matrix<double, 6, 6> stiffness_;
  Eigen::Matrix<double, 6, 6> damping_;
  double nullspace_damping_;
  geometry::Pose equilibrium_;
  Eigen::Vector3d equilibrium_velocity_{Eigen::Vector3d::Zero()};
  Vector7d q_nullspace_{Vector7d::Zero()};
  Vector7d previous_torque_{Vector7d::Zero()};
  Eigen::Matrix<double, 6, 1> last_error_{Eigen::Matrix<double, 6, 1>::Zero()};
};

}  // namespace ompl_ddp::sim

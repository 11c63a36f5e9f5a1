#include "ompl_ddp/sim/controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ompl_ddp/sim/simulator.h"

namespace ompl_ddp::sim {

namespace {

double orCritical(double damping, double stiffness) { return damping > 0.0 ? damping : 2.0 * std::sqrt(stiffness); }

}  // namespace

void validate(const ImpedanceOptions& o) {
  auto check = [](double v, const char* name) {
    if (!std::isfinite(v) || v < 0.0)
      throw std::invalid_argument(std::string("ImpedanceOptions: ") + name + " = " + std::to_string(v) +
                                  " must be finite and >= 0");
  };
  check(o.translational_stiffness, "translational_stiffness");
  check(o.rotational_stiffness, "rotational_stiffness");
  check(o.nullspace_stiffness, "nullspace_stiffness");
  check(o.pseudo_inverse_damping, "pseudo_inverse_damping");
  check(o.max_torque_rate, "max_torque_rate");
  if (!std::isfinite(o.translational_damping)) throw std::invalid_argument("ImpedanceOptions: translational_damping is not finite");
  if (!std::isfinite(o.rotational_damping)) throw std::invalid_argument("ImpedanceOptions: rotational_damping is not finite");
  if (!std::isfinite(o.nullspace_damping)) throw std::invalid_argument("ImpedanceOptions: nullspace_damping is not finite");
  if (o.limit_torque_rate && o.max_torque_rate <= 0.0)
    throw std::invalid_argument("ImpedanceOptions: max_torque_rate = " + std::to_string(o.max_torque_rate) +
                                " must be > 0 when limit_torque_rate is set");
}

CartesianImpedanceController::CartesianImpedanceController(const ImpedanceOptions& options) : options_(options) {
  validate(options_);
  stiffness_.setZero();
  damping_.setZero();
  stiffness_.topLeftCorner<3, 3>().diagonal().setConstant(options_.translational_stiffness);
  stiffness_.bottomRightCorner<3, 3>().diagonal().setConstant(options_.rotational_stiffness);
  damping_.topLeftCorner<3, 3>().diagonal().setConstant(
      orCritical(options_.translational_damping, options_.translational_stiffness));
  damping_.bottomRightCorner<3, 3>().diagonal().setConstant(
      orCritical(options_.rotational_damping, options_.rotational_stiffness));
  nullspace_damping_ = orCritical(options_.nullspace_damping, options_.nullspace_stiffness);
}

void CartesianImpedanceController::reset(const Simulator& sim) {
  equilibrium_ = sim.tcpPose();
  equilibrium_velocity_.setZero();
  q_nullspace_ = sim.jointPositions();
  // Start the rate limiter from the torque that holds the arm: from zero it would need
  // tens of milliseconds to build up gravity compensation and the arm would sag.
  previous_torque_ = sim.biasForces();
}

void CartesianImpedanceController::setEquilibrium(const geometry::Pose& pose) {
  equilibrium_ = pose;
  equilibrium_.orientation.normalize();
  equilibrium_velocity_.setZero();
}

void CartesianImpedanceController::setEquilibriumOrientation(const Eigen::Quaterniond& orientation) {
  equilibrium_.orientation = orientation.normalized();
}

void CartesianImpedanceController::setEquilibriumPosition(const Eigen::Vector3d& position,
                                                          const Eigen::Vector3d& velocity) {
  equilibrium_.position = position;
  equilibrium_velocity_ = velocity;
}

Vector7d CartesianImpedanceController::torque(const Simulator& sim) {
  const geometry::Pose pose = sim.tcpPose();
  const Jacobian j = sim.tcpJacobian();
  const Vector7d q = sim.jointPositions();
  const Vector7d dq = sim.jointVelocities();

  Eigen::Matrix<double, 6, 1> error;
  error.head<3>() = equilibrium_.position - pose.position;
  // Rotation vector (world frame) from the current orientation to the setpoint: the geodesic
  // error. Franka's example uses the quaternion's vector part instead, which is half of this
  // for small errors, so its rotational stiffness is effectively halved.
  error.tail<3>() = geometry::so3Log(equilibrium_.orientation * pose.orientation.inverse());
  last_error_ = error;

  Eigen::Matrix<double, 6, 1> velocity_error = -j * dq;
  if (options_.velocity_feedforward) velocity_error.head<3>() += equilibrium_velocity_;
  const Vector7d tau_task = j.transpose() * (stiffness_ * error + damping_ * velocity_error);

  // Null-space projector for torques, N = I - J^T Jbar^T, with Jbar a generalised inverse of J.
  Matrix7d projector;
  const Eigen::Matrix<double, 6, 6> eye6 = Eigen::Matrix<double, 6, 6>::Identity();
  const double lambda2 = options_.pseudo_inverse_damping * options_.pseudo_inverse_damping;
  if (options_.dynamically_consistent_nullspace) {
    const Matrix7d m_inv = sim.massMatrix().ldlt().solve(Matrix7d::Identity());
    const Eigen::Matrix<double, 6, 6> lambda =
        (j * m_inv * j.transpose() + lambda2 * eye6).ldlt().solve(eye6);  // Cartesian inertia
    projector = Matrix7d::Identity() - j.transpose() * lambda * j * m_inv;
  } else {
    // (J^T)^+ = (J J^T)^-1 J.
    const Eigen::Matrix<double, 6, kPandaDof> jt_pinv = (j * j.transpose() + lambda2 * eye6).ldlt().solve(j);
    projector = Matrix7d::Identity() - j.transpose() * jt_pinv;
  }
  const Vector7d tau_null =
      projector * (options_.nullspace_stiffness * (q_nullspace_ - q) - nullspace_damping_ * dq);

  Vector7d tau = tau_task + tau_null + sim.biasForces();
  if (options_.limit_torque_rate) {
    const double max_delta = options_.max_torque_rate * sim.timestep();
    tau = previous_torque_ + (tau - previous_torque_).cwiseMax(-max_delta).cwiseMin(max_delta);
  }
  for (int i = 0; i < kPandaDof; ++i) tau[i] = std::clamp(tau[i], -kJointTorqueLimit[i], kJointTorqueLimit[i]);
  previous_torque_ = tau;
  return tau;
}

}  // namespace ompl_ddp::sim

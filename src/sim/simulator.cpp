#include "ompl_ddp/sim/simulator.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>

namespace ompl_ddp::sim {

namespace {

// MuJoCo 2.2's XML parser keeps global state (the "last XML" it loaded): serialise loads.
std::mutex& loadMutex() {
  static std::mutex m;
  return m;
}

// Loads MJCF text through MuJoCo's virtual file system, so that no file is written.
mjModel* loadFromString(const std::string& xml, const std::string& scene_name) {
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB of file-name slots: keep it off the stack
  mj_defaultVFS(vfs.get());
  const char* file_name = "panda.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file_name, static_cast<int>(xml.size())) != 0)
    throw SimulationError("scene '" + scene_name + "': MuJoCo VFS refused the model text (" +
                          std::to_string(xml.size()) + " bytes)");
  const int index = mj_findFileVFS(vfs.get(), file_name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = {0};
  mjModel* model = nullptr;
  {
    std::lock_guard<std::mutex> lock(loadMutex());
    model = mj_loadXML(file_name, vfs.get(), error, sizeof(error));
  }
  mj_deleteVFS(vfs.get());
  if (model == nullptr)
    throw SimulationError("scene '" + scene_name + "': MuJoCo rejected the Panda model: " + error);
  return model;
}

bool startsWith(const char* s, const char* prefix) {
  return s != nullptr && std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

}  // namespace

void Simulator::ModelDeleter::operator()(mjModel_* m) const { mj_deleteModel(m); }
void Simulator::DataDeleter::operator()(mjData_* d) const { mj_deleteData(d); }

Simulator::Simulator(const scene::Scene& scene, const PandaModelOptions& options)
    : scene_(scene), options_(options), world_(std::make_unique<scene::CollisionWorld>(scene)) {
  model_.reset(loadFromString(pandaMjcf(scene, options), scene.name));
  data_.reset(mj_makeData(model_.get()));
  if (!data_) throw SimulationError("scene '" + scene.name + "': mj_makeData failed");
  const mjModel* m = model_.get();

  tcp_site_ = mj_name2id(m, mjOBJ_SITE, kTcpSiteName);
  if (tcp_site_ < 0) throw SimulationError("Panda model has no site '" + std::string(kTcpSiteName) + "'");
  if (m->nv != kPandaDof || m->nu != kPandaDof)
    throw SimulationError("Panda model has " + std::to_string(m->nv) + " dofs and " + std::to_string(m->nu) +
                          " actuators, expected 7 and 7");
  for (int i = 0; i < kPandaDof; ++i) {
    const std::string name = "panda_joint" + std::to_string(i + 1);
    const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (joint < 0) throw SimulationError("Panda model has no joint '" + name + "'");
    qpos_address_.push_back(m->jnt_qposadr[joint]);
    dof_address_.push_back(m->jnt_dofadr[joint]);
  }
  is_robot_geom_.assign(m->ngeom, 0);
  is_obstacle_geom_.assign(m->ngeom, 0);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (startsWith(name, kRobotGeomPrefix)) {
      robot_geoms_.push_back(g);
      is_robot_geom_[g] = 1;
    } else if (startsWith(name, kObstacleGeomPrefix)) {
      obstacle_geoms_.push_back(g);
      is_obstacle_geom_[g] = 1;
    }
  }
  // One geom per box or sphere, one or more per mesh (its pieces) or octomap (its cells):
  // "obstacle_<i>" or "obstacle_<i>_<part>"; every obstacle needs at least one.
  std::vector<char> covered(scene.obstacles.size(), 0);
  for (int g : obstacle_geoms_) {
    const std::string name = mj_id2name(m, mjOBJ_GEOM, g) + std::string(kObstacleGeomPrefix).size();
    const std::size_t i = std::stoul(name);
    if (i < covered.size()) covered[i] = 1;
  }
  for (std::size_t i = 0; i < covered.size(); ++i) {
    if (!covered[i]) {
      throw SimulationError("scene '" + scene.name + "': model has no geom for obstacles[" + std::to_string(i) + "]");
    }
  }
  setState(pandaHomeConfiguration());
}

Simulator::~Simulator() = default;

void Simulator::setState(const Vector7d& q, const Vector7d& dq) {
  if (!q.allFinite() || !dq.allFinite()) throw std::invalid_argument("Simulator::setState: non-finite joint state");
  mjData* d = data_.get();
  for (int i = 0; i < kPandaDof; ++i) {
    d->qpos[qpos_address_[i]] = q[i];
    d->qvel[dof_address_[i]] = dq[i];
  }
  mju_zero(d->qacc_warmstart, model_->nv);
  mj_forward(model_.get(), d);
}

void Simulator::step(const Vector7d& tau) {
  if (!tau.allFinite()) throw std::invalid_argument("Simulator::step: non-finite torque at t = " + std::to_string(time()));
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int i = 0; i < kPandaDof; ++i) {
    applied_torque_[i] = std::clamp(tau[i], -kJointTorqueLimit[i], kJointTorqueLimit[i]);
    d->ctrl[i] = applied_torque_[i];
  }
  const int bad_before = d->warning[mjWARN_BADQACC].number;
  // Invariant: everything position/velocity dependent (kinematics, M, bias, contacts) is up
  // to date for the current state, as after mj_step1. mj_step2 integrates; mj_step1 then
  // brings those quantities to the new state, so the controller always reads a consistent one.
  mj_step2(m, d);
  mj_step1(m, d);
  if (d->warning[mjWARN_BADQACC].number != bad_before)
    throw SimulationError("scene '" + scene_.name + "': MuJoCo reported a diverging acceleration at t = " +
                          std::to_string(d->time) + " s (it resets the state)");
}

double Simulator::time() const { return data_->time; }
double Simulator::timestep() const { return model_->opt.timestep; }

Vector7d Simulator::jointPositions() const {
  Vector7d q;
  for (int i = 0; i < kPandaDof; ++i) q[i] = data_->qpos[qpos_address_[i]];
  return q;
}

Vector7d Simulator::jointVelocities() const {
  Vector7d dq;
  for (int i = 0; i < kPandaDof; ++i) dq[i] = data_->qvel[dof_address_[i]];
  return dq;
}

geometry::Pose Simulator::tcpPose() const {
  const mjtNum* p = data_->site_xpos + 3 * tcp_site_;
  const mjtNum* r = data_->site_xmat + 9 * tcp_site_;
  Eigen::Matrix3d rot;
  rot << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];  // row-major
  return geometry::Pose(Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Quaterniond(rot).normalized());
}

Jacobian Simulator::tcpJacobian() const {
  const int nv = model_->nv;
  std::vector<mjtNum> jacp(3 * nv), jacr(3 * nv);
  mj_jacSite(model_.get(), data_.get(), jacp.data(), jacr.data(), tcp_site_);
  Jacobian j;
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < kPandaDof; ++i) {
      j(r, i) = jacp[r * nv + dof_address_[i]];
      j(r + 3, i) = jacr[r * nv + dof_address_[i]];
    }
  return j;
}

Eigen::Matrix<double, 6, 1> Simulator::tcpVelocity() const { return tcpJacobian() * jointVelocities(); }

Matrix7d Simulator::massMatrix() const {
  const int nv = model_->nv;
  std::vector<mjtNum> full(nv * nv);
  mj_fullM(model_.get(), full.data(), data_->qM);
  Matrix7d mass;
  for (int r = 0; r < kPandaDof; ++r)
    for (int c = 0; c < kPandaDof; ++c) mass(r, c) = full[dof_address_[r] * nv + dof_address_[c]];
  return mass;
}

Vector7d Simulator::biasForces() const {
  Vector7d b;
  for (int i = 0; i < kPandaDof; ++i) b[i] = data_->qfrc_bias[dof_address_[i]];
  return b;
}

int Simulator::obstacleContacts() const {
  int n = 0;
  const mjData* d = data_.get();
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const bool robot_obstacle = (is_robot_geom_[con.geom1] && is_obstacle_geom_[con.geom2]) ||
                                (is_robot_geom_[con.geom2] && is_obstacle_geom_[con.geom1]);
    if (robot_obstacle && con.dist <= 0.0) ++n;
  }
  return n;
}

std::vector<int> Simulator::robotGeomsTouchingObstacles() const {
  std::vector<int> geoms;
  const mjData* d = data_.get();
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist > 0.0) continue;
    if (is_robot_geom_[con.geom1] && is_obstacle_geom_[con.geom2]) geoms.push_back(con.geom1);
    if (is_robot_geom_[con.geom2] && is_obstacle_geom_[con.geom1]) geoms.push_back(con.geom2);
  }
  std::sort(geoms.begin(), geoms.end());
  geoms.erase(std::unique(geoms.begin(), geoms.end()), geoms.end());
  return geoms;
}

double Simulator::tcpClearance() const {
  if (scene_.obstacles.empty()) return std::numeric_limits<double>::infinity();
  return world_->clearance(tcpPose().position).distance;
}

bool Simulator::tcpInCollision() const { return tcpClearance() <= 0.0; }

}  // namespace ompl_ddp::sim

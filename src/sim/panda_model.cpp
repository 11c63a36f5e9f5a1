#include "ompl_ddp/sim/panda_model.h"

#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "ompl_ddp/sim/kinematics.h"
#include "ompl_ddp/sim/panda.h"

namespace ompl_ddp::sim {

namespace {

// Body indices: 0 = link0 (the fixed base), 1..7 = links, 8 = hand.
constexpr int kHandBody = 8;

// Collision capsules, written in the base frame with the arm at q = 0 (stretched straight up)
// and moved into each link's frame below, because the arm's outline is easy to state there.
// Radii and extents are our estimates of the link housings, rounded up: an approximation (see
// docs/SIM.md). A capsule coaxial with a joint (a motor housing) can belong to either
// neighbour: turning about its own axis does not move it.
struct Capsule {
  int body;
  Eigen::Vector3d a;
  Eigen::Vector3d b;
  double radius;
};

const std::vector<Capsule>& armCapsules() {
  static const std::vector<Capsule> capsules{
      {0, {0.0, 0.0, 0.05}, {0.0, 0.0, 0.14}, 0.07},
      {1, {0.0, 0.0, 0.16}, {0.0, 0.0, 0.30}, 0.065},
      {2, {0.0, -0.07, 0.333}, {0.0, 0.07, 0.333}, 0.06},    // joint-2 housing
      {2, {0.0, 0.0, 0.333}, {0.0, 0.0, 0.48}, 0.06},
      {3, {0.0, 0.0, 0.48}, {0.0, 0.0, 0.60}, 0.06},
      {3, {0.0825, -0.06, 0.649}, {0.0825, 0.06, 0.649}, 0.055},  // joint-4 housing
      {4, {0.0825, 0.0, 0.66}, {0.0, 0.0, 0.74}, 0.055},     // elbow
      {5, {0.0, 0.0, 0.74}, {0.0, 0.0, 0.98}, 0.055},        // forearm
      {6, {0.0, -0.05, 1.033}, {0.0, 0.05, 1.033}, 0.055},   // joint-6 housing
      {6, {0.0, 0.0, 1.033}, {0.088, 0.0, 1.033}, 0.05},     // wrist offset
      {7, {0.088, 0.0, 1.06}, {0.088, 0.0, 0.94}, 0.045},    // joint-7 housing down to the flange
  };
  return capsules;
}

// Boxes in the frame of their body (the hand frame: z along the fingers, y the finger axis).
struct BoxGeom {
  int body;
  std::string name;
  Eigen::Vector3d center;
  Eigen::Vector3d half;
};

std::vector<BoxGeom> boxes(const PandaModelOptions& options) {
  // Hand (our estimates): about 20 cm along the finger axis, 6 cm thick, 5.84 cm from the
  // flange to the finger roots. Fingers: 4.5 cm long, ending at the TCP (0.1034 m from the
  // flange), so a TCP exactly on an obstacle's surface means the fingertips touch it.
  const double finger_half_length = 0.5 * (kHandTcpOffset - 0.0584);
  const double finger_z = kHandTcpOffset - finger_half_length;
  return {
      {0, "panda_link0_foot", {-0.05, 0.0, 0.03}, {0.12, 0.09, 0.03}},
      {kHandBody, "panda_hand_body", {0.0, 0.0, 0.03}, {0.03, 0.1, 0.03}},
      {kHandBody, "panda_finger_left", {0.0, options.finger_offset, finger_z}, {0.01, 0.01, finger_half_length}},
      {kHandBody, "panda_finger_right", {0.0, -options.finger_offset, finger_z}, {0.01, 0.01, finger_half_length}},
  };
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << (std::abs(v) < 1e-15 ? 0.0 : v);
  return s.str();
}

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::string quat(const Eigen::Quaterniond& q) {  // MuJoCo order: w x y z
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

Eigen::Matrix3d inertiaMatrix(const std::array<double, 6>& i) {
  Eigen::Matrix3d m;
  m << i[0], i[1], i[2],  //
      i[1], i[3], i[4],   //
      i[2], i[4], i[5];
  return m;
}

// <inertial> with the centre of mass and inertia given in `frame` coordinates, where `frame`
// is expressed in the body frame (identity for the links; flange-in-hand for the hand).
std::string inertial(const LinkInertia& link, const Eigen::Matrix3d& frame) {
  const Eigen::Vector3d com = frame * Eigen::Vector3d(link.com[0], link.com[1], link.com[2]);
  const Eigen::Matrix3d i = frame * inertiaMatrix(link.inertia) * frame.transpose();
  // fullinertia order: Ixx Iyy Izz Ixy Ixz Iyz.
  return "<inertial pos=\"" + vec(com) + "\" mass=\"" + num(link.mass) + "\" fullinertia=\"" + num(i(0, 0)) + " " +
         num(i(1, 1)) + " " + num(i(2, 2)) + " " + num(i(0, 1)) + " " + num(i(0, 2)) + " " + num(i(1, 2)) + "\"/>";
}

void checkOptions(const PandaModelOptions& o) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("PandaModelOptions: " + what); };
  if (!(o.timestep > 0.0 && o.timestep <= 0.01)) fail("timestep " + num(o.timestep) + " s is not in (0, 0.01]");
  if (!(o.joint_limit_timeconst >= 2.0 * o.timestep))
    fail("joint_limit_timeconst " + num(o.joint_limit_timeconst) + " s is below twice the timestep " + num(o.timestep));
  if (!(o.finger_offset >= 0.01 && o.finger_offset <= 0.05))
    fail("finger_offset " + num(o.finger_offset) + " m is not in [0.01, 0.05]");
  if (o.offscreen_width < 1 || o.offscreen_height < 1 || o.offscreen_width > 8192 || o.offscreen_height > 8192)
    fail("offscreen size " + std::to_string(o.offscreen_width) + "x" + std::to_string(o.offscreen_height) +
         " is not within 1..8192");
}

// The robot's collision geoms, by body: the capsules moved from base coordinates into their
// link's frame, and the boxes (base foot, hand, fingers).
std::vector<std::string> robotGeoms(const PandaModelOptions& options) {
  // Link frames at q = 0, to move the capsules (written in base coordinates) into link frames.
  const PandaFrames zero = pandaFrames(Vector7d::Zero());
  std::vector<Eigen::Isometry3d> body_frame(kHandBody + 1, Eigen::Isometry3d::Identity());
  for (int i = 0; i < kPandaDof; ++i) body_frame[i + 1] = zero.joint[i];
  body_frame[kHandBody] = zero.flange * Eigen::AngleAxisd(kHandYaw, Eigen::Vector3d::UnitZ());

  std::vector<std::ostringstream> geoms(kHandBody + 1);
  std::vector<int> count(kHandBody + 1, 0);
  const std::string robot_contact = " contype=\"1\" conaffinity=\"0\" group=\"1\"";
  for (const Capsule& c : armCapsules()) {
    const Eigen::Isometry3d inv = body_frame[c.body].inverse();
    const std::string name = "panda_link" + std::to_string(c.body) + "_c" + std::to_string(count[c.body]++);
    geoms[c.body] << "<geom name=\"" << name << "\" type=\"capsule\" fromto=\"" << vec(inv * c.a) << " "
                  << vec(inv * c.b) << "\" size=\"" << num(c.radius) << "\"" << robot_contact
                  << " rgba=\"0.92 0.92 0.95 1\"/>\n";
  }
  for (const BoxGeom& b : boxes(options)) {
    geoms[b.body] << "<geom name=\"" << b.name << "\" type=\"box\" pos=\"" << vec(b.center) << "\" size=\""
                  << vec(b.half) << "\"" << robot_contact
                  << (b.body == kHandBody ? " rgba=\"0.25 0.25 0.28 1\"" : " rgba=\"0.92 0.92 0.95 1\"") << "/>\n";
  }
  std::vector<std::string> out;
  for (const auto& g : geoms) out.push_back(g.str());
  return out;
}

// The obstacles as MuJoCo sees them: mesh assets and static geoms of the world body.
struct ObstacleXml {
  std::string assets;
  std::string geoms;
};

// MuJoCo collides a mesh through its convex hull: each connected piece of the mesh is a geom of
// its own, so a table of boxes collides exactly and a concave piece as its hull. The vertices
// are in the world frame; a mesh geom without pos sits where they say.
void addMeshPieces(const scene::TriangleMesh& mesh, const std::string& name, const std::string& common, ObstacleXml& xml) {
  std::ostringstream mesh_assets;
  std::ostringstream geoms_out;
  const auto pieces = scene::connectedPieces(mesh);
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const std::string piece = name + "_p" + std::to_string(k);
    mesh_assets << "<mesh name=\"" << piece << "\" vertex=\"";
    std::map<int, int> local;
    for (int t : pieces[k]) {
      for (int c = 0; c < 3; ++c) {
        const int v = mesh.triangles[static_cast<std::size_t>(t)][c];
        if (local.emplace(v, static_cast<int>(local.size())).second) {
          mesh_assets << (local.size() > 1 ? " " : "") << vec(mesh.vertices[static_cast<std::size_t>(v)]);
        }
      }
    }
    mesh_assets << "\" face=\"";
    for (std::size_t t = 0; t < pieces[k].size(); ++t) {
      const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(pieces[k][t])];
      mesh_assets << (t > 0 ? " " : "") << local[tri[0]] << " " << local[tri[1]] << " " << local[tri[2]];
    }
    mesh_assets << "\"/>\n";
    geoms_out << "<geom name=\"" << piece << "\" type=\"mesh\" mesh=\"" << piece << "\"" << common << "/>\n";
  }
  xml.assets += mesh_assets.str();
  xml.geoms += geoms_out.str();
}

// Ghost obstacles keep their contacts in mjData.contact (so they are counted) but a gap larger
// than any penetration keeps them out of the constraint solver, so they exert no force.
ObstacleXml obstacleXml(const scene::Scene& scene, const PandaModelOptions& options) {
  const std::string ghost = options.solid_obstacles ? "" : " gap=\"10\"";
  ObstacleXml xml;
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const std::string name = kObstacleGeomPrefix + std::to_string(i);
    const std::string common = " contype=\"0\" conaffinity=\"1\" group=\"2\" rgba=\"0.95 0.55 0.15 0.45\"" + ghost;
    std::ostringstream geoms_out;
    const auto box = [&](const std::string& geom, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
      geoms_out << "<geom name=\"" << geom << "\" type=\"box\" pos=\"" << vec(0.5 * (lo + hi)) << "\" size=\""
        << vec(0.5 * (hi - lo)) << "\"" << common << "/>\n";
    };
    const scene::Obstacle& o = scene.obstacles[i];
    if (const auto* b = std::get_if<scene::Box>(&o)) {
      box(name, b->min, b->max);
    } else if (const auto* sp = std::get_if<scene::Sphere>(&o)) {
      geoms_out << "<geom name=\"" << name << "\" type=\"sphere\" pos=\"" << vec(sp->center) << "\" size=\""
        << num(sp->radius) << "\"" << common << "/>\n";
    } else if (const auto* m = std::get_if<scene::Mesh>(&o)) {
      addMeshPieces(*m->geometry, name, common, xml);
    } else {
      const auto& cells = std::get<scene::Octomap>(o).map->cells;
      for (std::size_t k = 0; k < cells.size(); ++k) box(name + "_c" + std::to_string(k), cells[k].min, cells[k].max);
    }
    xml.geoms += geoms_out.str();
  }
  return xml;
}

// The arm: bodies nested in DH order. Craig's Rx(alpha) Tx(a) Rz(q) Tz(d) equals the fixed
// transform Tx(a) Rx(alpha) Tz(d) followed by Rz(q), because Rz and Tz commute: so each body
// sits at (a, -d sin alpha, d cos alpha) turned by alpha about x, with its hinge on local z.
std::string armBodies(const std::vector<std::string>& geoms, const PandaModelOptions& options) {
  std::ostringstream x;
  x << "<body name=\"panda_link0\">\n" << geoms[0];
  const std::string limit_solref = num(options.joint_limit_timeconst) + " 1";
  for (int i = 0; i < kPandaDof; ++i) {
    const DhRow& dh = kPandaDh[i];
    const Eigen::Vector3d pos(dh.a, -dh.d * std::sin(dh.alpha), dh.d * std::cos(dh.alpha));
    const Eigen::Quaterniond q(Eigen::AngleAxisd(dh.alpha, Eigen::Vector3d::UnitX()));
    const int n = i + 1;
    x << "<body name=\"panda_link" << n << "\" pos=\"" << vec(pos) << "\" quat=\"" << quat(q) << "\">\n"
      << inertial(kPandaLinkInertia[i], Eigen::Matrix3d::Identity()) << "\n"
      << "<joint name=\"panda_joint" << n << "\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\""
      << num(kJointLowerLimit[i]) << " " << num(kJointUpperLimit[i]) << "\" solreflimit=\"" << limit_solref
      << "\"/>\n"
      << geoms[n];
  }
  // Flange and hand. The hand's inertia is given in the flange frame: rotate it into the hand.
  const Eigen::Matrix3d flange_in_hand =
      Eigen::AngleAxisd(-kHandYaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  x << "<site name=\"flange\" pos=\"0 0 " << num(kFlangeOffset) << "\" size=\"0.004\" group=\"3\"/>\n"
    << "<body name=\"panda_hand\" pos=\"0 0 " << num(kFlangeOffset) << "\" quat=\""
    << quat(Eigen::Quaterniond(Eigen::AngleAxisd(kHandYaw, Eigen::Vector3d::UnitZ()))) << "\">\n"
    << inertial(kHandInertia, flange_in_hand) << "\n"
    << geoms[kHandBody] << "<site name=\"" << kTcpSiteName << "\" pos=\"0 0 " << num(kHandTcpOffset)
    << "\" size=\"0.005\" rgba=\"0.1 0.8 0.1 1\" group=\"3\"/>\n"
    << "</body>\n";
  for (int i = 0; i < kPandaDof; ++i) x << "</body>\n";
  x << "</body>\n";
  return x.str();
}

// Torque-controlled joints: ctrl is the joint torque, clamped by MuJoCo to the Panda's limits.
std::string actuators() {
  std::ostringstream x;
  x << "<actuator>\n";
  for (int i = 0; i < kPandaDof; ++i)
    x << "<motor name=\"panda_motor" << i + 1 << "\" joint=\"panda_joint" << i + 1
      << "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"" << num(-kJointTorqueLimit[i]) << " "
      << num(kJointTorqueLimit[i]) << "\"/>\n";
  x << "</actuator>\n";
  return x.str();
}

}  // namespace

std::string pandaMjcf(const scene::Scene& scene, const PandaModelOptions& options) {
  checkOptions(options);
  const std::vector<std::string> geoms = robotGeoms(options);
  const ObstacleXml obstacles = obstacleXml(scene, options);
  std::ostringstream x;
  x << "<mujoco model=\"panda_" << scene.name << "\">\n"
    << "<compiler angle=\"radian\"/>\n"
    << "<option timestep=\"" << num(options.timestep) << "\" gravity=\"0 0 -9.81\" integrator=\"Euler\"/>\n"
    // Room for a hand pressed flat against a box (MuJoCo 2.2 sizes these buffers at load).
    << "<size nconmax=\"400\" njmax=\"2000\"/>\n"
    << "<visual><global offwidth=\"" << options.offscreen_width << "\" offheight=\"" << options.offscreen_height
    << "\"/><quality shadowsize=\"1024\"/></visual>\n"
    << "<asset><texture type=\"skybox\" builtin=\"gradient\" rgb1=\"1 1 1\" rgb2=\"0.80 0.84 0.90\" width=\"64\""
       " height=\"64\"/><texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.82 0.84 0.86\" rgb2=\"0.72 0.74 0.77\""
       " width=\"256\" height=\"256\"/><material name=\"grid\" texture=\"grid\" texrepeat=\"8 8\"/>"
    << obstacles.assets << "</asset>\n"
    << "<worldbody>\n"
    << "<light name=\"top\" pos=\"0.4 -0.6 2.0\" dir=\"-0.2 0.3 -1\" directional=\"true\" diffuse=\"0.7 0.7 0.7\"/>\n";
  if (options.floor)
    x << "<geom name=\"floor\" type=\"plane\" size=\"1.5 1.5 0.05\" material=\"grid\" contype=\"0\" conaffinity=\"1\""
         " group=\"0\"/>\n";
  x << obstacles.geoms << armBodies(geoms, options) << "</worldbody>\n" << actuators() << "</mujoco>\n";
  return x.str();
}

}  // namespace ompl_ddp::sim

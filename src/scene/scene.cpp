#include "ompl_ddp/scene/scene.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/hash.h"

#include "ompl_ddp/scene/world.h"

namespace ompl_ddp::scene {

namespace {

std::string number(double v) { return util::format("%.9g", v); }

const char* axisName(int i) { return i == 0 ? "x" : (i == 1 ? "y" : "z"); }

// Walks the YAML tree and turns every problem into "<origin>: line L: <field>: <problem>".
class Reader {
public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw SceneError(origin_ + ": " + field + ": " + problem);
  }
  [[noreturn]] void fail(const std::string& field, const std::string& problem, const YAML::Node& at) const {
    const int line = at.IsDefined() ? at.Mark().line : -1;
    if (line < 0) fail(field, problem);
    throw SceneError(origin_ + ": line " + std::to_string(line + 1) + ": " + field + ": " + problem);
  }

  static std::string describe(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Null: return "nothing";
      case YAML::NodeType::Scalar: return "\"" + n.Scalar() + "\"";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Map: return "a map";
      default: return "an undefined value";
    }
  }

  void checkKeys(const YAML::Node& map, const std::string& field, const std::set<std::string>& allowed,
                 const std::set<std::string>& required) const {
    if (!map.IsMap()) fail(field, "expected a map, got " + describe(map), map);
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(field, "keys must be names", map);
      const std::string key = kv.first.Scalar();
      if (allowed.count(key) == 0) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(field.empty() ? key : field + "." + key, "unknown key (allowed: " + list + ")", kv.first);
      }
    }
    for (const auto& key : required) {
      if (!map[key]) fail(field.empty() ? key : field + "." + key, "missing", map);
    }
  }

  double scalar(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, "expected a number, got " + describe(n), n);
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(field, "expected a number, got " + describe(n), n);
    }
    if (!std::isfinite(v)) fail(field, "must be finite, got " + n.Scalar(), n);
    return v;
  }

  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(field, "expected a non-empty name, got " + describe(n), n);
    return n.Scalar();
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& field, std::size_t lo, std::size_t hi) const {
    if (!n.IsSequence()) fail(field, "expected a list of numbers, got " + describe(n), n);
    if (n.size() < lo || n.size() > hi) {
      const std::string want = lo == hi ? std::to_string(lo) : std::to_string(lo) + " or " + std::to_string(hi);
      fail(field, "expected " + want + " numbers, got " + std::to_string(n.size()), n);
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(scalar(n[i], field + "[" + std::to_string(i) + "]"));
    return out;
  }

  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& field) const {
    const auto v = numbers(n, field, 3, 3);
    return {v[0], v[1], v[2]};
  }

  Eigen::Quaterniond quaternion(const YAML::Node& n, const std::string& field) const {
    const auto v = numbers(n, field, 4, 4);
    Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
    if (q.norm() < 1e-9) fail(field, "quaternion [qx, qy, qz, qw] has zero length", n);
    return q.normalized();
  }

  geometry::Pose pose(const YAML::Node& n, const std::string& field, const Eigen::Quaterniond& default_q) const {
    const auto v = numbers(n, field, 3, 7);
    if (v.size() != 3 && v.size() != 7) fail(field, "expected 3 numbers (x y z) or 7 (x y z qx qy qz qw)", n);
    if (v.size() == 3) return geometry::Pose({v[0], v[1], v[2]}, default_q);
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (q.norm() < 1e-9) fail(field, "quaternion [qx, qy, qz, qw] has zero length", n);
    return geometry::Pose({v[0], v[1], v[2]}, q.normalized());
  }

  const std::string& origin() const { return origin_; }

  /// A file named in the scene: relative names are taken from the scene file's folder.
  std::string resolve(const std::string& file) const {
    const std::filesystem::path f(file);
    if (f.is_absolute() || origin_.empty() || origin_.front() == '<') return file;
    return (std::filesystem::path(origin_).parent_path() / f).lexically_normal().string();
  }

private:
  std::string origin_;
};

void checkInWorkspace(const Reader& r, const Scene& s, const Eigen::Vector3d& p, const std::string& field,
                      const YAML::Node& at) {
  for (int i = 0; i < 3; ++i) {
    if (p[i] < s.workspace_min[i] || p[i] > s.workspace_max[i]) {
      r.fail(field, std::string(axisName(i)) + " " + number(p[i]) + " is outside the workspace [" +
                        number(s.workspace_min[i]) + ", " + number(s.workspace_max[i]) + "]",
             at);
    }
  }
}

void parseWorkspace(const YAML::Node& ws, const Reader& r, Scene& s) {
  r.checkKeys(ws, "workspace", {"min", "max"}, {"min", "max"});
  s.workspace_min = r.vec3(ws["min"], "workspace.min");
  s.workspace_max = r.vec3(ws["max"], "workspace.max");
  for (int i = 0; i < 3; ++i) {
    if (!(s.workspace_max[i] > s.workspace_min[i])) {
      r.fail("workspace", std::string("max.") + axisName(i) + " " + number(s.workspace_max[i]) + " <= min." +
                              axisName(i) + " " + number(s.workspace_min[i]),
             ws);
    }
  }
}

Box parseBox(const YAML::Node& o, const std::string& field, const Reader& r) {
  r.checkKeys(o, field, {"type", "min", "max"}, {"min", "max"});
  Box b{r.vec3(o["min"], field + ".min"), r.vec3(o["max"], field + ".max")};
  for (int k = 0; k < 3; ++k) {
    if (!(b.max[k] > b.min[k])) {
      r.fail(field, std::string("max.") + axisName(k) + " " + number(b.max[k]) + " <= min." + axisName(k) + " " +
                        number(b.min[k]),
             o);
    }
  }
  return b;
}

Sphere parseSphere(const YAML::Node& o, const std::string& field, const Reader& r) {
  r.checkKeys(o, field, {"type", "center", "radius"}, {"center", "radius"});
  Sphere sp{r.vec3(o["center"], field + ".center"), r.scalar(o["radius"], field + ".radius")};
  if (!(sp.radius > 0)) r.fail(field + ".radius", "must be > 0, got " + number(sp.radius), o["radius"]);
  return sp;
}

Mesh parseMesh(const YAML::Node& o, const std::string& field, const Reader& r) {
  r.checkKeys(o, field, {"type", "file", "position", "orientation", "scale"}, {"file"});
  Mesh m;
  m.file = r.text(o["file"], field + ".file");
  m.path = r.resolve(m.file);
  if (o["position"]) m.position = r.vec3(o["position"], field + ".position");
  if (o["orientation"]) m.orientation = r.quaternion(o["orientation"], field + ".orientation");
  if (o["scale"]) {
    const YAML::Node sc = o["scale"];
    if (sc.IsScalar()) {
      m.scale.setConstant(r.scalar(sc, field + ".scale"));
    } else {
      m.scale = r.vec3(sc, field + ".scale");
    }
    for (int k = 0; k < 3; ++k) {
      if (!(m.scale[k] > 0)) r.fail(field + ".scale", "must be > 0, got " + number(m.scale[k]), sc);
    }
  }
  try {
    m.geometry = readMeshFile(m.path, m.position, m.orientation, m.scale);
  } catch (const SceneError& e) {
    r.fail(field + ".file", e.what(), o["file"]);
  }
  return m;
}

Octomap parseOctomap(const YAML::Node& o, const std::string& field, const Reader& r) {
  r.checkKeys(o, field, {"type", "file", "position"}, {"file"});
  Octomap m;
  m.file = r.text(o["file"], field + ".file");
  m.path = r.resolve(m.file);
  if (o["position"]) m.position = r.vec3(o["position"], field + ".position");
  try {
    m.map = readOctomapFile(m.path, m.position);
  } catch (const SceneError& e) {
    r.fail(field + ".file", e.what(), o["file"]);
  }
  return m;
}

Obstacle parseObstacle(const YAML::Node& o, const std::string& field, const Reader& r) {
  if (!o.IsMap()) r.fail(field, "expected a map, got " + Reader::describe(o), o);
  if (!o["type"]) r.fail(field + ".type", "missing (box, sphere, mesh or octomap)", o);
  const std::string type = r.text(o["type"], field + ".type");
  if (type == "box") return parseBox(o, field, r);
  if (type == "sphere") return parseSphere(o, field, r);
  if (type == "mesh") return parseMesh(o, field, r);
  if (type == "octomap") return parseOctomap(o, field, r);
  r.fail(field + ".type", "expected \"box\", \"sphere\", \"mesh\" or \"octomap\", got \"" + type + "\"", o["type"]);
}

// An obstacle that does not reach into the workspace is almost always a unit or sign mistake
// (millimetres for metres); refuse it rather than plan around nothing.
void checkReachesWorkspace(const Obstacle& obstacle, const Scene& s, const std::string& field, const YAML::Node& o,
                           const Reader& r) {
  const Box extent = bounds(obstacle);
  const Eigen::Vector3d lo = extent.min;
  const Eigen::Vector3d hi = extent.max;
  for (int k = 0; k < 3; ++k) {
    if (hi[k] < s.workspace_min[k] || lo[k] > s.workspace_max[k]) {
      r.fail(field, std::string("lies outside the workspace along ") + axisName(k) + ": [" + number(lo[k]) + ", " +
                        number(hi[k]) + "] does not meet [" + number(s.workspace_min[k]) + ", " +
                        number(s.workspace_max[k]) + "]",
             o);
    }
  }
}

void parseQueries(const YAML::Node& qs, const Reader& r, Scene& s) {
  if (!qs.IsSequence()) r.fail("queries", "expected a list, got " + Reader::describe(qs), qs);
  std::set<std::string> names;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const YAML::Node q = qs[i];
    const std::string field = "queries[" + std::to_string(i) + "]";
    r.checkKeys(q, field, {"name", "start", "goal"}, {"name", "start", "goal"});
    Query query;
    query.name = r.text(q["name"], field + ".name");
    if (!names.insert(query.name).second) r.fail(field + ".name", "duplicate query name \"" + query.name + "\"", q);
    query.start = r.pose(q["start"], field + ".start", s.default_orientation);
    query.goal = r.pose(q["goal"], field + ".goal", s.default_orientation);
    checkInWorkspace(r, s, query.start.position, field + ".start", q["start"]);
    checkInWorkspace(r, s, query.goal.position, field + ".goal", q["goal"]);
    s.queries.push_back(query);
  }
}

Scene parseNode(const YAML::Node& root, const Reader& r) {
  Scene s;
  s.source = r.origin();
  if (!root || root.IsNull()) r.fail("(file)", "is empty");
  r.checkKeys(root, "", {"name", "workspace", "end_effector_radius", "default_orientation", "obstacles", "queries"},
              {"name", "workspace", "obstacles"});
  s.name = r.text(root["name"], "name");
  parseWorkspace(root["workspace"], r, s);
  if (root["end_effector_radius"]) {
    s.end_effector_radius = r.scalar(root["end_effector_radius"], "end_effector_radius");
    if (s.end_effector_radius < 0) {
      r.fail("end_effector_radius", "must be >= 0, got " + number(s.end_effector_radius), root["end_effector_radius"]);
    }
  }
  if (root["default_orientation"]) s.default_orientation = r.quaternion(root["default_orientation"], "default_orientation");

  const YAML::Node obstacles = root["obstacles"];
  if (!obstacles.IsSequence()) r.fail("obstacles", "expected a list, got " + Reader::describe(obstacles), obstacles);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const std::string field = "obstacles[" + std::to_string(i) + "]";
    s.obstacles.push_back(parseObstacle(obstacles[i], field, r));
    checkReachesWorkspace(s.obstacles.back(), s, field, obstacles[i], r);
  }
  if (root["queries"]) parseQueries(root["queries"], r, s);
  return s;
}

// Queries must be plannable: their start and goal lie in free space.
void checkQueriesFree(const Scene& s) {
  if (s.queries.empty()) return;
  const CollisionWorld world(s);
  for (std::size_t i = 0; i < s.queries.size(); ++i) {
    const Query& q = s.queries[i];
    for (const auto& [which, pose] : {std::pair<const char*, const geometry::Pose&>{"start", q.start},
                                      std::pair<const char*, const geometry::Pose&>{"goal", q.goal}}) {
      const auto d = world.clearance(pose.position);
      if (d.distance <= 0) {
        throw SceneError(s.source + ": queries[" + std::to_string(i) + "]." + which + ": (" + number(pose.position.x()) +
                         ", " + number(pose.position.y()) + ", " + number(pose.position.z()) +
                         ") is inside obstacles[" + std::to_string(d.obstacle) + "] (clearance " +
                         number(d.distance) + " m)");
      }
    }
  }
}

}  // namespace

Box bounds(const Obstacle& obstacle) {
  if (const auto* b = std::get_if<Box>(&obstacle)) return *b;
  if (const auto* sp = std::get_if<Sphere>(&obstacle)) {
    return {sp->center.array() - sp->radius, sp->center.array() + sp->radius};
  }
  if (const auto* m = std::get_if<Mesh>(&obstacle)) return {m->geometry->min, m->geometry->max};
  const auto& map = *std::get<Octomap>(obstacle).map;
  return {map.min, map.max};
}

std::vector<std::vector<int>> connectedPieces(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  for (std::size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<int>(v);
  const auto root = [&parent](int v) {
    while (parent[static_cast<std::size_t>(v)] != v) v = parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  };
  for (const auto& t : mesh.triangles) {
    parent[static_cast<std::size_t>(root(t[1]))] = root(t[0]);
    parent[static_cast<std::size_t>(root(t[2]))] = root(t[0]);
  }
  std::map<int, std::size_t> piece_of_root;
  std::vector<std::vector<int>> pieces;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto [it, added] = piece_of_root.try_emplace(root(mesh.triangles[i][0]), pieces.size());
    if (added) pieces.emplace_back();
    pieces[it->second].push_back(static_cast<int>(i));
  }
  return pieces;
}

bool closedSurface(const std::vector<Eigen::Vector3i>& triangles) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      if (++directed[{t[k], t[(k + 1) % 3]}] > 1) return false;
    }
  }
  for (const auto& entry : directed) {
    if (directed.count({entry.first.second, entry.first.first}) == 0) return false;
  }
  return !triangles.empty();
}

const char* typeName(const Obstacle& obstacle) {
  constexpr const char* names[] = {"box", "sphere", "mesh", "octomap"};
  return names[obstacle.index()];
}

bool Scene::inWorkspace(const Eigen::Vector3d& p) const {
  return (p.array() >= workspace_min.array()).all() && (p.array() <= workspace_max.array()).all();
}

std::uint64_t Scene::geometryHash() const {
  std::ostringstream canon;
  const auto put = [&canon](const Eigen::Vector3d& v) { canon << number(v.x()) << ',' << number(v.y()) << ',' << number(v.z()) << ';'; };
  put(workspace_min);
  put(workspace_max);
  canon << number(end_effector_radius) << ';';
  for (const auto& o : obstacles) {
    if (const auto* b = std::get_if<Box>(&o)) {
      canon << "box:";
      put(b->min);
      put(b->max);
    } else if (const auto* sp = std::get_if<Sphere>(&o)) {
      canon << "sphere:";
      put(sp->center);
      canon << number(sp->radius) << ';';
    } else if (const auto* m = std::get_if<Mesh>(&o)) {
      // The triangles as placed in the world, not the file's name: the same file moved is
      // another geometry, a copy of it elsewhere is the same.
      canon << "mesh:" << m->geometry->vertices.size() << ',' << m->geometry->triangles.size() << ';';
      for (const auto& v : m->geometry->vertices) put(v);
      for (const auto& t : m->geometry->triangles) canon << t[0] << ',' << t[1] << ',' << t[2] << ';';
    } else {
      const auto& map = *std::get<Octomap>(o).map;
      canon << "octomap:" << map.cells.size() << ';';
      for (const auto& c : map.cells) {
        put(c.min);
        put(c.max);
      }
    }
  }
  return util::fnv1a(canon.str());
}

const Query& Scene::query(const std::string& query_name) const {
  std::string known;
  for (const auto& q : queries) {
    if (q.name == query_name) return q;
    known += (known.empty() ? "" : ", ") + q.name;
  }
  throw std::invalid_argument("scene '" + name + "' has no query \"" + query_name + "\" (known: " +
                              (known.empty() ? "none" : known) + ")");
}

std::string formatHash(std::uint64_t hash) { return util::format("0x%016llx", static_cast<unsigned long long>(hash)); }

Scene parseScene(const std::string& yaml_text, const std::string& origin) {
  const Reader reader(origin);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw SceneError(origin + ": line " + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  Scene s;
  try {
    s = parseNode(root, reader);
  } catch (const YAML::Exception& e) {
    throw SceneError(origin + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  checkQueriesFree(s);
  return s;
}

Scene loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open scene file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(path + ": cannot read scene file");
  return parseScene(text.str(), path);
}

}  // namespace ompl_ddp::scene
